title: SCARA (Cobra 600) — the Jacobian in the base frame
source: "robot and answer key: Robotics Toolbox for Python, models.DH.Cobra600 and jacob0 (tools/make_reference.py)"
robot: scara
task: jacobian
frame: 0
configuration: {theta1: 30 deg, theta2: -45 deg, d3: 0.1, theta4: 60 deg}
# the answer key: Robotics Toolbox's jacob0 at this configuration, to 6 decimals
tolerance: {relative: 1e-5, absolute: 1e-6}
expected:
  J:
    - [-0.091325, 0.071175, 0, 0]
    - [0.547088, 0.26563, 0, 0]
    - [0, 0, -1, 0]
    - [0, 0, 0, 0]
    - [0, 0, 0, 0]
    - [1, 1, 0, -1]
