title: PUMA 560 — the Jacobian in the base frame
source: "robot: J. J. Craig, Introduction to Robotics, section 3.7; answer key: Robotics Toolbox for Python, jacob0 (tools/make_reference.py)"
robot: puma560
task: jacobian
frame: 0
configuration: {theta1: 10 deg, theta2: -30 deg, theta3: 45 deg, theta4: 20 deg, theta5: 60 deg, theta6: -15 deg}
# the answer key: Robotics Toolbox's jacob0 at this configuration, to 6 decimals
tolerance: {relative: 1e-5, absolute: 1e-6}
expected:
  J:
    - [-0.196704, -0.203304, -0.415924, 0, 0, 0]
    - [0.251463, -0.035848, -0.073339, 0, 0, 0]
    - [0, -0.2818, 0.09215, 0, 0, 0]
    - [0, -0.173648, -0.173648, -0.254887, 0.162171, -0.953004]
    - [0, 0.984808, 0.984808, -0.044943, 0.982784, 0.132727]
    - [1, 0, 0, -0.965926, -0.088521, -0.272337]
