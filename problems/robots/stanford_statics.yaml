title: Stanford arm — joint loads from a wrist sensor, and a rotated tool
robot: stanford
task: statics
configuration: {theta1: 30 deg, theta2: 60 deg, d3: 0.5, theta4: 20 deg, theta5: 45 deg, theta6: -30 deg}
wrench: {frame: 6, force: [1, 2, 3], moment: [0.1, 0.2, 0.3]}
tool: {frame: 6, position: [0, 0, 0.1], rotation: [[0, -1, 0], [1, 0, 0], [0, 0, 1]]}
# The answer key, computed apart from kinsolve: tau = J^T F with J from central differences of a
# numpy forward kinematics of the DH table and F the wrench turned into the base frame (the
# symbolic loads checked so at random configurations); the tool's wrench by hand:
# 7f7 = 6_7R^T 6f6, 7n7 = 6_7R^T (6n6 - 6P7 x 6f6).
expected:
  tau_3: s5*(2*s6 - c6) + 3*c5
  tau_5: s6/10 + c6/5
  tau_6: 3/10
  tau: [-1.628589, 0.886095, 0.801841, 0.080184, 0.123205, 0.3]
  tool_force: [2, -1, 3]
  tool_moment: [0.1, -0.3, 0.3]
