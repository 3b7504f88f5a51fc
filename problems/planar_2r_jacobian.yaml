title: Planar 2R arm — the Jacobian in the base frame (lecture example)
source: "TU Kaiserslautern, Robot modelling III, slides: Example: Jacobian Matrix"
robot: planar_2r
task: jacobian
frame: 0
expected:
  J:
    - [-s1*a1 - s12*a2, -s12*a2]
    - [c1*a1 + c12*a2,   c12*a2]
    - [0, 0]
    - [0, 0]
    - [0, 0]
    - [1, 1]
