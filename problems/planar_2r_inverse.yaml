title: Planar 2R arm — joint rates for a wanted tip velocity (lecture example)
source: "TU Kaiserslautern, Robot modelling III, slides: Inverse Jacobian Matrix; Singularities, Example: Planar Robot"
robot: planar_2r
task: inverse
rows: [vx, vy]
frame: 0
configuration: {theta1: 30 deg, theta2: 60 deg}
parameters: {a1: 1, a2: 1}
# the tip should move along x at unit speed
cartesian_velocity: [1, 0]
expected:
  J_inv:
    - [a2*c12/(a1*a2*s2),            a2*s12/(a1*a2*s2)]
    - [(-a1*c1 - a2*c12)/(a1*a2*s2), (-a1*s1 - a2*s12)/(a1*a2*s2)]
  # at theta = (30°, 60°), a1 = a2 = 1: J^-1 (1, 0) = (c12, -c1 - c12)/s2 = (0, -sqrt(3)/2)/(sqrt(3)/2)
  joint_rates: [0, -1]
