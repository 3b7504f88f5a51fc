title: Sheet 03, problem 2 — forward kinematics of the 3R arm
source: TUM IN2067 tutorial, exercise sheet 03, problem 2
robot: tum_3r
task: fk
expected:
  T:
    - [c1*c23, -c1*s23,  s1, (l1 + l2*c2 + l3*c23)*c1]
    - [s1*c23, -s1*s23, -c1, (l1 + l2*c2 + l3*c23)*s1]
    - [s23,     c23,      0,  l2*s2 + l3*s23]
    - [0,       0,        0,  1]
