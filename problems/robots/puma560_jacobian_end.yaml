title: PUMA 560 — the Jacobian in the end frame {6}
source: "robot: J. J. Craig, Introduction to Robotics, section 3.7; answer key: Robotics Toolbox for Python, jacobe (tools/make_reference.py)"
robot: puma560
task: jacobian
frame: 6
configuration: {theta1: 10 deg, theta2: -30 deg, theta3: 45 deg, theta4: 20 deg, theta5: 60 deg, theta6: -15 deg}
# the answer key: Robotics Toolbox's jacobe at this configuration, to 6 decimals
tolerance: {relative: 1e-5, absolute: 1e-6}
expected:
  J:
    - [-0.024133, 0.203801, -0.217209, 0, 0, 0]
    - [-0.229293, 0.09939, 0.094693, 0, 0, 0]
    - [0.220836, 0.265736, 0.361548, 0, 0, 0]
    - [-0.948385, 0.078027, 0.078027, 0.836516, 0.258819, 0]
    - [-0.162475, -0.951934, -0.951934, 0.224144, -0.965926, 0]
    - [-0.272337, 0.296198, 0.296198, 0.5, 0, 1]
