title: Sheet 03, problem 1 — joint torques from a force-torque sensor, and a screwdriver tip
source: TUM IN2067 tutorial, exercise sheet 03, problem 1
robot: tum_4r
task: statics
configuration: {theta1: 0, theta2: 90 deg, theta3: -90 deg, theta4: 0}
# The sensor in frame {4} reports f = (0, 6, 0), n = (7, 0, 8).
wrench: {frame: 4, force: [0, 6, 0], moment: [7, 0, 8]}
# The screwdriver tip, 9 length units along z of frame {4}, no rotation: frame {5}.
tool: {frame: 4, position: [0, 0, 9]}
expected:
  # symbolic steps, as on the sheet
  f_3: [-6*s4, 6*c4, 0]
  n_3: [7*c4, 7*s4, 8 + 6*sqrt(2)*c4]
  f_2: [-6*s34, 3*sqrt(2)*c34, 3*sqrt(2)*c34]
  n_2: ["(7 - 6*sqrt(2))*c34", "(7*sqrt(2)/2 - 6)*s34 - 6*c4 - 4*sqrt(2)", "(7*sqrt(2)/2 - 6)*s34 + 6*c4 + 4*sqrt(2)"]
  f_1: [-3*sqrt(2)*s2*c34 - 6*c2*s34, 3*sqrt(2)*c2*c34 - 6*s2*s34, 3*sqrt(2)*c34]
  tau_1: -6*s2*s34 + (7*sqrt(2)/2 - 6)*s34 + 3*sqrt(2)*c2*c34 + 6*c4 + 4*sqrt(2)
  tau_2: (7*sqrt(2)/2 - 6)*s34 + 6*c4 + 4*sqrt(2)
  tau_3: 8 + 6*sqrt(2)*c4
  tau_4: 8
  # at theta = (0, 90°, -90°, 0)
  tau: [18.707, 12.707, 16.485, 8]
  tool_force: [0, 6, 0]
  tool_moment: [61, 0, 8]
  tool_force_z: 0
  tool_moment_z: 8
