title: UR5 — the Jacobian in the base frame
source: "robot and answer key: Robotics Toolbox for Python, models.DH.UR5 and jacob0 (tools/make_reference.py)"
robot: ur5
task: jacobian
frame: 0
configuration: {theta1: 15 deg, theta2: -60 deg, theta3: 80 deg, theta4: -110 deg, theta5: -90 deg, theta6: 30 deg}
# the answer key: Robotics Toolbox's jacob0 at this configuration, to 6 decimals
tolerance: {relative: 1e-5, absolute: 1e-6}
expected:
  J:
    - [0.280326, -0.146438, 0.209082, 0.079496, 0.021301, 0]
    - [-0.624469, -0.039238, 0.056023, 0.021301, -0.079496, 0]
    - [0, -0.675744, -0.463244, -0.09465, 0, 0]
    - [0, 0.258819, 0.258819, 0.258819, -0.965926, 0]
    - [0, -0.965926, -0.965926, -0.965926, -0.258819, 0]
    - [1, 0, 0, 0, 0, -1]
