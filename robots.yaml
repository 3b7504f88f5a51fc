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
