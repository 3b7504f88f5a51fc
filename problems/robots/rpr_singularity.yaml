title: RPR arm — where it loses a direction of motion, and which
source: "robot: a modified-DH RPR arm of the lecture's kind (a column at radius l1 on a turntable, an elbow about a horizontal axis); answer key: det J and the lost directions derived by hand, checked against the smallest singular value of finite-difference Jacobians (tests/test_singularity_solved.py)"
# Why the key holds (not for the sheet): the end point is at radius l1 + l3*c3 from the axis of
# joint 1, at height d2 - l3*s3, on the ray at angle theta1. In frame 1 the position rows of J are
# [[0, 0, -l3*s3], [l1 + l3*c3, 0, 0], [0, 1, -l3*c3]], so det J = -l3*s3*(l1 + l3*c3):
# s3 = 0, the link l3 horizontal, stretched (theta3 = 0) or folded back (pi): the radial direction
# (c1, s1, 0) is lost; l1 + l3*c3 = 0, the end point on the axis of joint 1 (theta3 = ±arccos(-l1/l3),
# real where l3 >= l1): turning joint 1 does not move it, the tangential direction (-s1, c1, 0) is lost.
description: >-
  The arm turns about a vertical axis (joint 1), slides along a vertical column at the distance l1
  from that axis (joint 2) and swings its last link, of length l3, about a horizontal axis at the
  top of the column (joint 3). Find where the position rows of its Jacobian lose rank, the
  direction the end point cannot move in there, and what each singular set looks like.
robot:
  title: RPR arm (modified DH)
  convention: modified
  links:
    - {joint: revolute,  alpha: 0,       a: 0,  d: 0,  theta: theta1}
    - {joint: prismatic, alpha: 0,       a: l1, d: d2, theta: 0}
    - {joint: revolute,  alpha: -90 deg, a: 0,  d: 0,  theta: theta3}
    - {joint: fixed,     alpha: 0,       a: l3, d: 0,  theta: 0}
task: singularity
rows: [vx, vy, vz]
frame: 0
configuration: {theta1: 30 deg, d2: 0.5, theta3: 45 deg}
expected:
  det: -l3*s3*(l1 + l3*c3)
  singularity_1: [c1, s1, 0]
  singularity_2: [c1, s1, 0]
  singularity_3: [-s1, c1, 0]
  singularity_4: [-s1, c1, 0]
