title: Sheet 03, problem 2 — where the 3R arm loses a degree of freedom
source: TUM IN2067 tutorial, exercise sheet 03, problem 2 (the Jacobian of the 3R arm)
robot: tum_3r
task: singularity
rows: [vx, vy, vz]
frame: 4
expected:
  # det of the position rows of 4J: -l2*l3*s3*(l1 + l2*c2 + l3*c23) (the sheet's 4J, expanded by hand)
  det: -l2*l3*s3*(l1 + l2*c2 + l3*c23)
