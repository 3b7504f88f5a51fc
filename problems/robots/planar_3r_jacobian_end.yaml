title: Planar 3R arm — the Jacobian in the end frame {3}
source: "robot: Siciliano et al., Robotics: Modelling, Planning and Control, section 2.9.1; answer key: Robotics Toolbox for Python, jacobe (tools/make_reference.py)"
robot: planar_3r
task: jacobian
frame: 3
parameters: {a1: 1, a2: 0.8, a3: 0.5}
configuration: {theta1: 30 deg, theta2: 45 deg, theta3: -60 deg}
# the answer key: Robotics Toolbox's jacobe at this configuration, to 6 decimals
tolerance: {relative: 1e-5, absolute: 1e-6}
expected:
  J:
    - [-0.951639, -0.69282, 0]
    - [1.865926, 0.9, 0.5]
    - [0, 0, 0]
    - [0, 0, 0]
    - [0, 0, 0]
    - [1, 1, 1]
