title: Two-link planar arm — inverse dynamics by Newton–Euler (point masses at the link ends)
source: "Craig, Introduction to Robotics: Mechanics and Control, 3rd ed., Example 6.6"
description: >-
  Each link's mass is a point at its distal end (no inertia about the centre of mass);
  gravity acts along −y₀.
robot:
  title: Craig's two-link planar arm with point masses
  convention: modified
  links:
    - {joint: revolute, alpha: 0, a: 0, d: 0, theta: theta1, mass: m1, com: [l1, 0, 0]}
    - {joint: revolute, alpha: 0, a: l1, d: 0, theta: theta2, mass: m2, com: [l2, 0, 0]}
task: dynamics
gravity: [0, -g, 0]
expected:
  # Craig's outward steps of the example
  dv_1: [g*s1, g*c1, 0]
  dvc_1: [-l1*dtheta1**2 + g*s1, l1*ddtheta1 + g*c1, 0]
  domega_2: [0, 0, ddtheta1 + ddtheta2]
  dv_2: [l1*ddtheta1*s2 - l1*dtheta1**2*c2 + g*s12, l1*ddtheta1*c2 + l1*dtheta1**2*s2 + g*c12, 0]
  # Craig's closed forms (6.60)
  tau:
    - m2*l2**2*(ddtheta1 + ddtheta2) + m2*l1*l2*c2*(2*ddtheta1 + ddtheta2) + (m1 + m2)*l1**2*ddtheta1
      - m2*l1*l2*s2*dtheta2**2 - 2*m2*l1*l2*s2*dtheta1*dtheta2 + m2*l2*g*c12 + (m1 + m2)*l1*g*c1
    - m2*l1*l2*c2*ddtheta1 + m2*l1*l2*s2*dtheta1**2 + m2*l2*g*c12 + m2*l2**2*(ddtheta1 + ddtheta2)
