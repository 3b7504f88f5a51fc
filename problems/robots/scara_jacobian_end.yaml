title: SCARA (Cobra 600) — the Jacobian in the end frame {4}
source: "robot and answer key: Robotics Toolbox for Python, models.DH.Cobra600 and jacobe (tools/make_reference.py)"
robot: scara
task: jacobian
frame: 4
configuration: {theta1: 30 deg, theta2: -45 deg, d3: 0.1, theta4: 60 deg}
# the answer key: Robotics Toolbox's jacobe at this configuration, to 6 decimals
tolerance: {relative: 1e-5, absolute: 1e-6}
expected:
  J:
    - [-0.552083, -0.238157, 0, 0]
    - [-0.053384, -0.1375, 0, 0]
    - [0, 0, 1, 0]
    - [0, 0, 0, 0]
    - [0, 0, 0, 0]
    - [-1, -1, 0, 1]
