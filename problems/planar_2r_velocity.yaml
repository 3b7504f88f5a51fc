title: Planar 2R arm — velocity of the tip, link by link (lecture example)
source: "TU Kaiserslautern, Robot modelling III, slides: velocity of the robot parts, TCP linear velocity"
robot: planar_2r
task: velocity
frame: 2
expected:
  # in frame 2, as on the slides
  omega_2: [0, 0, dtheta1 + dtheta2]
  v_2: [s2*a1*dtheta1, a1*c2*dtheta1 + a2*(dtheta1 + dtheta2), 0]
  # TCP velocity in the base frame
  v_0: [-s1*a1*dtheta1 - s12*a2*(dtheta1 + dtheta2), c1*a1*dtheta1 + c12*a2*(dtheta1 + dtheta2), 0]
  omega_0: [0, 0, dtheta1 + dtheta2]
