title: UR5 — the Jacobian in the end frame {6}
source: "robot and answer key: Robotics Toolbox for Python, models.DH.UR5 and jacobe (tools/make_reference.py)"
robot: ur5
task: jacobian
frame: 6
configuration: {theta1: 15 deg, theta2: -60 deg, theta3: 80 deg, theta4: -110 deg, theta5: -90 deg, theta6: 30 deg}
# the answer key: Robotics Toolbox's jacobe at this configuration, to 6 decimals
tolerance: {relative: 1e-5, absolute: 1e-6}
expected:
  J:
    - [-0.530637, -0.075802, 0.108229, 0.04115, -0.071274, 0]
    - [0.432399, -0.131292, 0.187458, 0.071274, 0.04115, 0]
    - [0, 0.675744, 0.463244, 0.09465, 0, 0]
    - [0, -0.866025, -0.866025, -0.866025, -0.5, 0]
    - [0, 0.5, 0.5, 0.5, -0.866025, 0]
    - [-1, 0, 0, 0, 0, 1]
