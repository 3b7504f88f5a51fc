title: Franka Emika Panda — the Jacobian of the flange in the end frame {8} (6x7, redundant)
source: "robot: Franka Control Interface documentation (DH parameters); answer key: Robotics Toolbox for Python, models.DH.Panda without its hand, jacobe (tools/make_reference.py)"
robot: panda
task: jacobian
frame: 8
configuration: {theta1: 10 deg, theta2: -20 deg, theta3: 15 deg, theta4: -120 deg, theta5: 20 deg, theta6: 100 deg, theta7: 45 deg}
# the answer key: Robotics Toolbox's jacobe at this configuration, to 6 decimals
tolerance: {relative: 1e-5, absolute: 1e-6}
expected:
  J:
    - [-0.363179, 0.268618, -0.373479, -0.060366, -0.063706, 0.07566, 0]
    - [-0.251589, -0.059911, -0.290332, -0.176275, -0.063706, -0.07566, 0]
    - [0.114346, 0.399274, 0.17976, -0.452379, 0, -0.088, 0]
    - [-0.189218, -0.542667, -0.457701, 0.706459, 0.696364, 0.707107, 0]
    - [-0.166667, -0.803571, 0.038814, 0.622467, -0.696364, 0.707107, 0]
    - [-0.967687, 0.244512, -0.888258, -0.336824, 0.173648, 0, 1]
