title: Three-link arm (modified DH) — inverse dynamics by Newton–Euler
source: "An elbow arm: a vertical first joint, then two parallel joints; uniform links"
description: >-
  Link 1 turns about the vertical z₀ and carries its mass on that axis; links 2 and 3 are
  uniform rods along their x axes, of lengths l2 and l3 (their centres of mass at the middle).
  Gravity acts along −z₀.
robot:
  title: Elbow arm with uniform links
  convention: modified
  links:
    - {joint: revolute, alpha: 0, a: 0, d: 0, theta: theta1, mass: m1, com: [0, 0, 0],
       inertia: {xx: I1, yy: I1, zz: I1}}
    - {joint: revolute, alpha: 90 deg, a: 0, d: 0, theta: theta2, mass: m2, com: [l2/2, 0, 0],
       inertia: {xx: 0, yy: m2*l2**2/12, zz: m2*l2**2/12}}
    - {joint: revolute, alpha: 0, a: l2, d: 0, theta: theta3, mass: m3, com: [l3/2, 0, 0],
       inertia: {xx: 0, yy: m3*l3**2/12, zz: m3*l3**2/12}}
task: dynamics
