title: A calibrated five-joint arm with measured twists
source: kinsolve test data (DH constants as a calibration reports them)
description: |
  Five revolute joints whose twists are measured numbers, so that the Jacobian's long parts
  are named as intermediate quantities.
robot:
  title: calibrated 5R arm
  convention: standard
  links:
    - {joint: revolute, theta: theta1, d: 0.2892, a: 0.0305, alpha: -29.195 deg}
    - {joint: revolute, theta: theta2, d: 0, a: 0.4318, alpha: -98.488 deg}
    - {joint: revolute, theta: theta3, d: 0.1501, a: -0.0203, alpha: 71.3 deg}
    - {joint: revolute, theta: theta4, d: 0.4318, a: 0.012, alpha: -47.61 deg}
    - {joint: revolute, theta: theta5, d: 0.05, a: 0.1, alpha: 33.9 deg}
task: jacobian
configuration: [30 deg, -45 deg, 60 deg, 20 deg, -10 deg]
