title: Sheet 03, problem 2 — the Jacobian of the 3R arm with respect to frame {4}, three ways
source: TUM IN2067 tutorial, exercise sheet 03, problem 2
robot: tum_3r
task: jacobian
frame: 4
expected:
  J:
    - [0,                           l2*s3,      0]
    - [0,                           l2*c3 + l3, l3]
    - [-(l1 + l2*c2 + l3*c23),      0,          0]
    - [s23,                         0,          0]
    - [c23,                         0,          0]
    - [0,                           1,          1]
  # intermediate velocities (the sheet's last lines; some of its earlier lines carry index slips)
  omega_4: [dtheta1*s23, dtheta1*c23, dtheta2 + dtheta3]
  v_4: [l2*s3*dtheta2, (l2*c3 + l3)*dtheta2 + l3*dtheta3, -(l1 + l2*c2 + l3*c23)*dtheta1]
  tau: [-F3*(l1 + l2*c2 + l3*c23) + N1*s23 + N2*c23, F1*l2*s3 + F2*(l2*c3 + l3) + N3, F2*l3 + N3]
