title: Planar 2R arm — joint torques for a force at the tip (lecture example)
source: "TU Kaiserslautern, Robot modelling III, slide Static Forces/Moments: Example"
robot: planar_2r
task: statics
symbols: [f2x, f2y]
wrench: {frame: 2, force: [f2x, f2y, 0], moment: [0, 0, 0]}
expected:
  tau: [a2*f2y + s2*a1*f2x + c2*a1*f2y, a2*f2y]
