title: Stanford arm — the Jacobian in the end frame {6}
source: "robot and answer key: Robotics Toolbox for Python, models.DH.Stanford and jacobe (tools/make_reference.py)"
robot: stanford
task: jacobian
frame: 6
configuration: {theta1: 20 deg, theta2: 40 deg, d3: 0.5, theta4: 30 deg, theta5: 50 deg, theta6: 10 deg}
# the answer key: Robotics Toolbox's jacobe at this configuration, to 6 decimals
tolerance: {relative: 1e-5, absolute: 1e-6}
expected:
  J:
    - [-0.131273, 0.233447, -0.754407, 0, 0, 0]
    - [0.096256, 0.39853, 0.133022, 0, 0, 0]
    - [-0.307688, 0.191511, 0.642788, 0, 0, 0]
    - [-0.878023, -0.461389, 0, -0.754407, 0.173648, 0]
    - [-0.410439, 0.589069, 0, 0.133022, 0.984808, 0]
    - [0.246202, -0.663414, 0, 0.642788, 0, 1]
