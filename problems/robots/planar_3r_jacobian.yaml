title: Planar 3R arm — the Jacobian in the base frame
source: "robot: Siciliano et al., Robotics: Modelling, Planning and Control, section 2.9.1; answer key: Robotics Toolbox for Python, jacob0 (tools/make_reference.py)"
robot: planar_3r
task: jacobian
frame: 0
parameters: {a1: 1, a2: 0.8, a3: 0.5}
configuration: {theta1: 30 deg, theta2: 45 deg, theta3: -60 deg}
# the answer key: Robotics Toolbox's jacob0 at this configuration, to 6 decimals
tolerance: {relative: 1e-5, absolute: 1e-6}
expected:
  J:
    - [-1.40215, -0.90215, -0.12941]
    - [1.556044, 0.690018, 0.482963]
    - [0, 0, 0]
    - [0, 0, 0]
    - [0, 0, 0]
    - [1, 1, 1]
