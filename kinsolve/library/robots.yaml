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
  source: "J. J. Craig, Introduction to Robotics: Mechanics and Control, 3rd ed., section 3.7, PUMA 560 link parameters; numeric values as in Robotics Toolbox models.DH.Puma560 (Corke and Armstrong-Helouvry 1994); inertial parameters, motors and friction those Robotics Toolbox 1.5 ships (Armstrong, Khatib and Burdick 1986; Corke and Armstrong-Helouvry 1994), moved into Craig's frames"
  description: >-
    The base frame is at the shoulder: Robotics Toolbox's standard-DH Puma560 adds a
    0.67183 m pedestal below it and uses other frame axes. Each link's centre of mass and
    inertia tensor are the toolbox's, expressed in Craig's frame of the row; the friction is on
    the joint's side of the gear (the toolbox's motor-side B times G², Tc times |G|). The published
    tensors of link 1, diag(0, 0, 0.35) (about the shoulder's vertical axis only), and link 3,
    diag(0.066, 0.0125, 0.086), break the triangle inequality: no body has them.
  convention: modified
  parameters: {a2: 0.4318, a3: 0.0203, d3: 0.15005, d4: 0.4318}
  links:
    - {joint: revolute, alpha: 0,       a: 0,  d: 0,   theta: theta1,
       mass: 0, com: [0, 0, 0], inertia: {xx: 0, yy: 0, zz: 0.35},
       motor_inertia: 0.0002, gear_ratio: -62.6111,
       friction: {viscous: 1.48e-3*62.6111^2, coulomb: [.395*62.6111, -.435*62.6111]}}
    - {joint: revolute, alpha: -90 deg, a: 0,  d: 0,   theta: theta2,
       mass: 17.4, com: [0.068, 0.006, 0.2275], inertia: {xx: 0.13, yy: 0.524, zz: 0.539},
       motor_inertia: 0.0002, gear_ratio: 107.815,
       friction: {viscous: 0.817e-3*107.815^2, coulomb: [.126*107.815, -.071*107.815]}}
    - {joint: revolute, alpha: 0,       a: a2, d: d3,  theta: theta3,
       mass: 4.8, com: [0, 0.07, 0.0141], inertia: {xx: 0.066, yy: 0.0125, zz: 0.086},
       motor_inertia: 0.0002, gear_ratio: -53.7063,
       friction: {viscous: 1.38e-3*53.7063^2, coulomb: [.132*53.7063, -.105*53.7063]}}
    - {joint: revolute, alpha: -90 deg, a: a3, d: d4,  theta: theta4,
       mass: 0.82, com: [0, 0, 0.019], inertia: {xx: 0.0018, yy: 0.0018, zz: 0.0013},
       motor_inertia: 33e-6, gear_ratio: 76.0364,
       friction: {viscous: 71.2e-6*76.0364^2, coulomb: [11.2e-3*76.0364, -16.9e-3*76.0364]}}
    - {joint: revolute, alpha: 90 deg,  a: 0,  d: 0,   theta: theta5,
       mass: 0.34, com: [0, 0, 0], inertia: {xx: 0.0003, yy: 0.0003, zz: 0.0004},
       motor_inertia: 33e-6, gear_ratio: 71.923,
       friction: {viscous: 82.6e-6*71.923^2, coulomb: [9.26e-3*71.923, -14.5e-3*71.923]}}
    - {joint: revolute, alpha: -90 deg, a: 0,  d: 0,   theta: theta6,
       mass: 0.09, com: [0, 0, 0.032], inertia: {xx: 0.00015, yy: 0.00015, zz: 0.00004},
       motor_inertia: 33e-6, gear_ratio: 76.686,
       friction: {viscous: 36.7e-6*76.686^2, coulomb: [3.96e-3*76.686, -10.5e-3*76.686]}}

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
  source: "Franka Control Interface documentation, robot and interface specifications: Denavit-Hartenberg parameters (Craig's convention), joints 1-7 and the flange; the same as Robotics Toolbox for Python 1.5, models.DH.Panda. Inertial parameters: C. Gaz, M. Cognetti, A. Oliva, P. Robuffo Giordano, A. De Luca, Dynamic Identification of the Franka Emika Panda Robot With Retrieval of Feasible Parameters Using Penalty-Based Optimization, IEEE RA-L 4(4), 2019, supplementary material, tables VIII and IX (as the authors' repository FrankaEmikaPandaDynModel lists them)"
  description: >-
    Frame 8 is the flange, 0.107 m along z7. The hand (0.1034 m further, turned by -45 deg
    about z) is not part of the table; give it as a tool. The links' masses, centres of mass
    (in frame i) and tensors about the centre of mass (frame i's axes) are the identified,
    physically feasible ones of Gaz et al.; their friction model (a sigmoid) is not given here.
  convention: modified
  links:
    - {joint: revolute, alpha: 0,       a: 0,       d: 0.333, theta: theta1,
       mass: 4.970684, com: [3.875e-03, 2.081e-03, 0],
       inertia: {xx: 7.0337e-01, yy: 7.0661e-01, zz: 9.1170e-03, xy: -1.3900e-04, yz: 1.9169e-02, xz: 6.7720e-03}}
    - {joint: revolute, alpha: -90 deg, a: 0,       d: 0,     theta: theta2,
       mass: 0.646926, com: [-3.141e-03, -2.872e-02, 3.495e-03],
       inertia: {xx: 7.9620e-03, yy: 2.8110e-02, zz: 2.5995e-02, xy: -3.9250e-03, yz: 7.0400e-04, xz: 1.0254e-02}}
    - {joint: revolute, alpha: 90 deg,  a: 0,       d: 0.316, theta: theta3,
       mass: 3.228604, com: [2.7518e-02, 3.9252e-02, -6.6502e-02],
       inertia: {xx: 3.7242e-02, yy: 3.6155e-02, zz: 1.0830e-02, xy: -4.7610e-03, yz: -1.2805e-02, xz: -1.1396e-02}}
    - {joint: revolute, alpha: 90 deg,  a: 0.0825,  d: 0,     theta: theta4,
       mass: 3.587895, com: [-5.317e-02, 1.04419e-01, 2.7454e-02],
       inertia: {xx: 2.5853e-02, yy: 1.9552e-02, zz: 2.8323e-02, xy: 7.7960e-03, yz: 8.6410e-03, xz: -1.3320e-03}}
    - {joint: revolute, alpha: -90 deg, a: -0.0825, d: 0.384, theta: theta5,
       mass: 1.225946, com: [-1.1953e-02, 4.1065e-02, -3.8437e-02],
       inertia: {xx: 3.5549e-02, yy: 2.9474e-02, zz: 8.6270e-03, xy: -2.1170e-03, yz: 2.2900e-04, xz: -4.0370e-03}}
    - {joint: revolute, alpha: 90 deg,  a: 0,       d: 0,     theta: theta6,
       mass: 1.666555, com: [6.0149e-02, -1.4117e-02, -1.0517e-02],
       inertia: {xx: 1.9640e-03, yy: 4.3540e-03, zz: 5.4330e-03, xy: 1.0900e-04, yz: 3.4100e-04, xz: -1.1580e-03}}
    - {joint: revolute, alpha: 90 deg,  a: 0.088,   d: 0,     theta: theta7,
       mass: 7.35522e-01, com: [1.0517e-02, -4.252e-03, 6.1597e-02],
       inertia: {xx: 1.2516e-02, yy: 1.0027e-02, zz: 4.8150e-03, xy: -4.2800e-04, yz: -7.4100e-04, xz: -1.1960e-03}}
    - {joint: fixed,    alpha: 0,       a: 0,       d: 0.107, theta: 0}

planar_3r:
  title: Planar 3R arm
  source: "B. Siciliano, L. Sciavicco, L. Villani, G. Oriolo, Robotics: Modelling, Planning and Control, 2009, section 2.9.1 (three-link planar arm); Robotics Toolbox for Python models.DH.Planar3 with unit lengths"
  convention: standard
  links:
    - {joint: revolute, theta: theta1, d: 0, a: a1, alpha: 0}
    - {joint: revolute, theta: theta2, d: 0, a: a2, alpha: 0}
    - {joint: revolute, theta: theta3, d: 0, a: a3, alpha: 0}
