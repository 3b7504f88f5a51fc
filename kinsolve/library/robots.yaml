# Robots by name. Each row is the DH table row as printed on its sheet, whatever the
# convention; angles carry units ("90 deg", "90°", or radians with pi). See docs/formats.md.

planar_2r:
  title: Planar 2R arm (lecture "Robot modelling III")
  source: TU Kaiserslautern, Robot modelling III, planar robot example
  convention: standard
  links:
    - {joint: revolute, theta: theta1, d: 0, a: a1, alpha: 0}
    - {joint: revolute, theta: theta2, d: 0, a: a2, alpha: 0}

tum_4r:
  title: 4R arm with a force-torque sensor in frame 4 (sheet 03, problem 1)
  source: TUM IN2067 tutorial, exercise sheet 03, problem 1 (robot of sheet 01, problem 10)
  convention: modified
  links:
    - {joint: revolute, alpha: 0,      a: 0,       d: 0,       theta: theta1}
    - {joint: revolute, alpha: 0,      a: 1,       d: 0,       theta: theta2}
    - {joint: revolute, alpha: 45 deg, a: 0,       d: sqrt(2), theta: theta3}
    - {joint: revolute, alpha: 0,      a: sqrt(2), d: 0,       theta: theta4}

tum_3r:
  title: 3R arm with an end-effector frame (sheet 03, problem 2)
  source: TUM IN2067 tutorial, exercise sheet 03, problem 2
  convention: modified
  links:
    - {joint: revolute, alpha: 0,      a: 0,  d: 0, theta: theta1}
    - {joint: revolute, alpha: 90 deg, a: l1, d: 0, theta: theta2}
    - {joint: revolute, alpha: 0,      a: l2, d: 0, theta: theta3}
    - {joint: fixed,    alpha: 0,      a: l3, d: 0, theta: 0}

# --- Robot library: industrial and textbook arms. Every table is checked against Peter Corke's
# Robotics Toolbox for Python (tests/data/reference.json, tools/make_reference.py); see docs/robots.md.

puma560:
  title: Unimation PUMA 560 (Craig's modified DH table)
  source: "J. J. Craig, Introduction to Robotics: Mechanics and Control, 3rd ed., section 3.7, PUMA 560 link parameters; numeric values as in Robotics Toolbox models.DH.Puma560 (Corke and Armstrong-Helouvry 1994)"
  description: >-
    The base frame is at the shoulder: Robotics Toolbox's standard-DH Puma560 adds a
    0.67183 m pedestal below it and uses other frame axes.
  convention: modified
  parameters: {a2: 0.4318, a3: 0.0203, d3: 0.15005, d4: 0.4318}
  links:
    - {joint: revolute, alpha: 0,       a: 0,  d: 0,   theta: theta1}
    - {joint: revolute, alpha: -90 deg, a: 0,  d: 0,   theta: theta2}
    - {joint: revolute, alpha: 0,       a: a2, d: d3,  theta: theta3}
    - {joint: revolute, alpha: -90 deg, a: a3, d: d4,  theta: theta4}
    - {joint: revolute, alpha: 90 deg,  a: 0,  d: 0,   theta: theta5}
    - {joint: revolute, alpha: -90 deg, a: 0,  d: 0,   theta: theta6}

stanford:
  title: Stanford arm (Scheinman), prismatic joint 3
  source: "Robotics Toolbox for Python 1.5, models.DH.Stanford (standard DH; kinematic data from Stanford AIM-177, fig. 2.3)"
  convention: standard
  links:
    - {joint: revolute,  theta: theta1,  d: 0.412, a: 0,      alpha: -90 deg}
    - {joint: revolute,  theta: theta2,  d: 0.154, a: 0,      alpha: 90 deg}
    - {joint: prismatic, theta: -90 deg, d: d3,    a: 0.0203, alpha: 0}
    - {joint: revolute,  theta: theta4,  d: 0,     a: 0,      alpha: -90 deg}
    - {joint: revolute,  theta: theta5,  d: 0,     a: 0,      alpha: 90 deg}
    - {joint: revolute,  theta: theta6,  d: 0,     a: 0,      alpha: 0}

scara:
  title: SCARA Omron Adept Cobra 600 (R R P R)
  source: "Robotics Toolbox for Python 1.5, models.DH.Cobra600 (standard DH)"
  convention: standard
  links:
    - {joint: revolute,  theta: theta1, d: 0.387, a: 0.325, alpha: 0}
    - {joint: revolute,  theta: theta2, d: 0,     a: 0.275, alpha: 180 deg}
    - {joint: prismatic, theta: 0,      d: d3,    a: 0,     alpha: 0}
    - {joint: revolute,  theta: theta4, d: 0,     a: 0,     alpha: 0}

ur5:
  title: Universal Robots UR5
  source: "Robotics Toolbox for Python 1.5, models.DH.UR5 (standard DH, Universal Robots' table; d1 = 0.089459 as in the toolbox, Universal Robots lists 0.089159)"
  convention: standard
  links:
    - {joint: revolute, theta: theta1, d: 0.089459, a: 0,        alpha: 90 deg}
    - {joint: revolute, theta: theta2, d: 0,        a: -0.425,   alpha: 0}
    - {joint: revolute, theta: theta3, d: 0,        a: -0.39225, alpha: 0}
    - {joint: revolute, theta: theta4, d: 0.10915,  a: 0,        alpha: 90 deg}
    - {joint: revolute, theta: theta5, d: 0.09465,  a: 0,        alpha: -90 deg}
    - {joint: revolute, theta: theta6, d: 0.0823,   a: 0,        alpha: 0}

iiwa14:
  title: KUKA LBR iiwa 14 R820 (7 joints)
  source: "the standard DH table commonly given for the LBR iiwa 14 R820 (KUKA's dimensions 0.36, 0.42, 0.4 m, flange 0.126 m); the joint frames of Robotics Toolbox's URDF model models.URDF.LBR, whose 0.44 mm shoulder and elbow offsets it leaves out"
  convention: standard
  links:
    - {joint: revolute, theta: theta1, d: 0.36,  a: 0, alpha: -90 deg}
    - {joint: revolute, theta: theta2, d: 0,     a: 0, alpha: 90 deg}
    - {joint: revolute, theta: theta3, d: 0.42,  a: 0, alpha: 90 deg}
    - {joint: revolute, theta: theta4, d: 0,     a: 0, alpha: -90 deg}
    - {joint: revolute, theta: theta5, d: 0.4,   a: 0, alpha: -90 deg}
    - {joint: revolute, theta: theta6, d: 0,     a: 0, alpha: 90 deg}
    - {joint: revolute, theta: theta7, d: 0.126, a: 0, alpha: 0}

panda:
  title: Franka Emika Panda (7 joints) with its flange
  source: "Franka Control Interface documentation, robot and interface specifications: Denavit-Hartenberg parameters (Craig's convention), joints 1-7 and the flange; the same as Robotics Toolbox for Python 1.5, models.DH.Panda"
  description: >-
    Frame 8 is the flange, 0.107 m along z7. The hand (0.1034 m further, turned by -45 deg
    about z) is not part of the table; give it as a tool.
  convention: modified
  links:
    - {joint: revolute, alpha: 0,       a: 0,       d: 0.333, theta: theta1}
    - {joint: revolute, alpha: -90 deg, a: 0,       d: 0,     theta: theta2}
    - {joint: revolute, alpha: 90 deg,  a: 0,       d: 0.316, theta: theta3}
    - {joint: revolute, alpha: 90 deg,  a: 0.0825,  d: 0,     theta: theta4}
    - {joint: revolute, alpha: -90 deg, a: -0.0825, d: 0.384, theta: theta5}
    - {joint: revolute, alpha: 90 deg,  a: 0,       d: 0,     theta: theta6}
    - {joint: revolute, alpha: 90 deg,  a: 0.088,   d: 0,     theta: theta7}
    - {joint: fixed,    alpha: 0,       a: 0,       d: 0.107, theta: 0}

planar_3r:
  title: Planar 3R arm
  source: "B. Siciliano, L. Sciavicco, L. Villani, G. Oriolo, Robotics: Modelling, Planning and Control, 2009, section 2.9.1 (three-link planar arm); Robotics Toolbox for Python models.DH.Planar3 with unit lengths"
  convention: standard
  links:
    - {joint: revolute, theta: theta1, d: 0, a: a1, alpha: 0}
    - {joint: revolute, theta: theta2, d: 0, a: a2, alpha: 0}
    - {joint: revolute, theta: theta3, d: 0, a: a3, alpha: 0}
