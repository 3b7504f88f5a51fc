title: A calibrated arm — twists, an offset and a tool angle that are measured numbers
source: kinsolve example (DH constants as a calibration reports them)
robot:
  title: calibrated 3R arm with a fixed tool row
  convention: standard
  links:
    - {joint: revolute, theta: theta1, d: 0.2892, a: 0.0305, alpha: -29.195 deg}
    - {joint: revolute, theta: theta2 + 12.5 deg, d: 0, a: 0.4318, alpha: -98.488 deg}
    - {joint: revolute, theta: theta3, d: 0.1501, a: -0.0203, alpha: 90 deg}
    - {joint: fixed, theta: 5.588 deg, d: 0.0563, a: 0, alpha: 0}
task: fk
configuration: [30 deg, -45 deg, 60 deg]
expected:
  # the atom (cos(alpha1)) and the angle written out (cos(-29.195 deg)) are the same number
  T_0_1: [[c1, -s1*cos(alpha1), s1*sin(alpha1), 0.0305*c1],
          [s1, c1*cos(-29.195 deg), -c1*sin(-29.195 deg), 0.0305*s1],
          [0, sin(alpha1), cos(alpha1), 0.2892],
          [0, 0, 0, 1]]
  position: [0.489776, 0.172942, 0.368780]   # an independent numpy forward kinematics
