title: PUMA 560 — wrist, elbow and shoulder singularities
source: "robot: J. J. Craig, Introduction to Robotics, section 3.7; answer key: the published factors of det J, sign checked with Robotics Toolbox for Python (det of jacob0)"
# The description is the problem's statement: reports show it to every audience, students too.
# Why the key holds (not for the sheet): the end frame's origin is the wrist centre, so
# J = [[A, 0], [B, C]] and det J = det A · det C, the arm's 3x3 block A and the wrist's axes C.
# Singular when s5 = 0 (wrist: axes 4 and 6 line up), a3·s3 + d4·c3 = 0 (elbow: the arm
# stretched or folded) or a2·c2 + a3·c23 - d4·s23 = 0 (shoulder: the wrist centre as close to
# the axis of joint 1 as the offset d3 lets it come).
description: >-
  Craig's frames put the origin of the end frame at the wrist centre, where the axes of joints
  4, 5 and 6 meet. Factor det J and say which part of the arm each factor belongs to: the
  wrist, the elbow or the shoulder.
robot: puma560
task: singularity
frame: 0
expected:
  det: -a2*(a3*s3 + d4*c3)*(a2*c2 + a3*c23 - d4*s23)*s5
