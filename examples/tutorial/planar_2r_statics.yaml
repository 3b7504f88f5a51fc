title: Planar 2R arm — joint torques for a force at the tip
robot:
  convention: standard        # distal DH: joint i turns about z of frame i-1
  links:
    - {joint: revolute, theta: theta1, d: 0, a: a1, alpha: 0}
    - {joint: revolute, theta: theta2, d: 0, a: a2, alpha: 0}
task: statics
symbols: [f2x, f2y]
wrench: {frame: 2, force: [f2x, f2y, 0], moment: [0, 0, 0]}
