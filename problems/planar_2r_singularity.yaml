title: Planar 2R arm — singular configurations (lecture example)
source: "TU Kaiserslautern, Robot modelling III, slides: Singularities, Example: Planar Robot"
robot: planar_2r
task: singularity
rows: [vx, vy]
frame: 0
expected:
  det: a1*a2*s2
