title: Stanford arm — the Jacobian in the base frame
source: "robot and answer key: Robotics Toolbox for Python, models.DH.Stanford and jacob0 (tools/make_reference.py)"
robot: stanford
task: jacobian
frame: 0
configuration: {theta1: 20 deg, theta2: 40 deg, d3: 0.5, theta4: 30 deg, theta5: 50 deg, theta6: 10 deg}
# the answer key: Robotics Toolbox's jacob0 at this configuration, to 6 decimals
tolerance: {relative: 1e-5, absolute: 1e-6}
expected:
  J:
    - [-0.23556, 0.359923, 0.604023, 0, 0, 0]
    - [0.256283, 0.131001, 0.219846, 0, 0, 0]
    - [0, -0.321394, 0.766044, 0, 0, 0]
    - [0, -0.34202, 0, 0.604023, 0.452395, 0.890876]
    - [0, 0.939693, 0, 0.219846, 0.696747, -0.381738]
    - [1, 0, 0, 0.766044, -0.55667, 0.246202]
