title: Two-link arm — the joint torques that hold a load at the tip
robot: two_link
task: statics
configuration: {theta1: 30 deg, theta2: 60 deg}
wrench: {frame: 2, force: [0, -10, 0], moment: [0, 0, 0]}
expected:
  # the lecture's tau_1 = a2*f2y + s2*a1*f2x + c2*a1*f2y, tau_2 = a2*f2y, with f = (0, -10, 0)
  tau: [-10*a2 - 10*a1*c2, -10*a2]
