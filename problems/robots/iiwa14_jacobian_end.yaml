title: KUKA LBR iiwa 14 — the Jacobian in the end frame {7} (6x7, redundant)
source: "answer key: Robotics Toolbox for Python, jacobe of the same DH table (tools/make_reference.py)"
robot: iiwa14
task: jacobian
frame: 7
configuration: {theta1: 10 deg, theta2: 30 deg, theta3: -20 deg, theta4: -60 deg, theta5: 15 deg, theta6: 45 deg, theta7: 0}
# the answer key: Robotics Toolbox's jacobe at this configuration, to 6 decimals
tolerance: {relative: 1e-5, absolute: 1e-6}
expected:
  J:
    - [0.092257, 0.308578, 0.09164, -0.394912, 0, 0.126, 0]
    - [0.689188, 0.023127, 0.453684, 0.126587, 0.089095, 0, 0]
    - [-0.007016, 0.672005, 0.063397, -0.273205, 0, 0, 0]
    - [-0.722477, 0.264617, -0.94506, -0.183013, -0.707107, 0, 0]
    - [0.089734, 0.951934, 0.224144, -0.965926, 0, 1, 0]
    - [-0.685547, -0.15427, -0.237953, -0.183013, 0.707107, 0, 1]
