title: Planar 3R arm — singular configurations (position and orientation in the plane)
source: "robot: Siciliano et al., Robotics: Modelling, Planning and Control, section 2.9.1; answer key: the known det J = a1·a2·s2, checked with Robotics Toolbox for Python (jacob0)"
robot: planar_3r
task: singularity
rows: [vx, vy, wz]
frame: 0
expected:
  det: a1*a2*s2
