title: Franka Emika Panda — the Jacobian of the flange in the base frame (6x7, redundant)
source: "robot: Franka Control Interface documentation (DH parameters); answer key: Robotics Toolbox for Python, models.DH.Panda without its hand, jacob0 (tools/make_reference.py)"
robot: panda
task: jacobian
frame: 0
configuration: {theta1: 10 deg, theta2: -20 deg, theta3: 15 deg, theta4: -120 deg, theta5: 20 deg, theta6: 100 deg, theta7: 45 deg}
# the answer key: Robotics Toolbox's jacob0 at this configuration, to 6 decimals
tolerance: {relative: 1e-5, absolute: 1e-6}
expected:
  J:
    - [-0.232244, 0.225976, -0.231866, 0.06691, -0.030386, 0.109199, 0]
    - [0.392854, 0.039846, 0.44645, 0.076579, 0.081728, 0.017451, 0]
    - [0, -0.427214, -0.054893, 0.478563, 0.022672, 0.08345, 0]
    - [0, -0.173648, -0.336824, 0.407247, 0.903616, 0.337276, -0.103129]
    - [0, 0.984808, -0.059391, -0.909018, 0.386934, -0.907148, 0.230099]
    - [1, 0, 0.939693, 0.088521, -0.183741, -0.251648, -0.967687]
