title: KUKA LBR iiwa 14 — the Jacobian in the base frame (6x7, redundant)
source: "answer key: Robotics Toolbox for Python, jacob0 of the same DH table (tools/make_reference.py)"
robot: iiwa14
task: jacobian
frame: 0
configuration: {theta1: 10 deg, theta2: 30 deg, theta3: -20 deg, theta4: -60 deg, theta5: 15 deg, theta6: 45 deg, theta7: 0}
# the answer key: Robotics Toolbox's jacob0 at this configuration, to 6 decimals
tolerance: {relative: 1e-5, absolute: 1e-6}
expected:
  J:
    - [0.017471, 0.283425, 0.040118, 0.083399, 0.010969, -0.08505, 0]
    - [0.695151, 0.049975, 0.460306, 0.073752, 0.088055, 0.01886, 0]
    - [0, -0.681556, -0.068959, 0.483969, 0.007995, -0.091032, 0]
    - [0, -0.173648, 0.492404, -0.128522, 0.991699, 0.123113, 0.727475]
    - [0, 0.984808, 0.086824, -0.976851, -0.125904, 0.988327, -0.028376]
    - [1, 0, 0.866025, 0.17101, 0.026114, 0.089734, -0.685547]
