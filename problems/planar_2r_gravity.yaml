title: Planar 2R arm — the torques that hold it against gravity (uniform links)
source: "Uniform links: each link's centre of mass at its middle"
description: >-
  The arm lies in a vertical plane, y₀ pointing up; the links are uniform rods of masses m1 and m2
  and a load of weight F hangs from the tip.
robot:
  title: Planar 2R arm with uniform links
  convention: standard
  links:
    - {joint: revolute, theta: theta1, d: 0, a: l1, alpha: 0, mass: m1, com: [-l1/2, 0, 0],
       inertia: {xx: 0, yy: m1*l1**2/12, zz: m1*l1**2/12}}
    - {joint: revolute, theta: theta2, d: 0, a: l2, alpha: 0, mass: m2, com: [-l2/2, 0, 0],
       inertia: {xx: 0, yy: m2*l2**2/12, zz: m2*l2**2/12}}
task: statics
gravity: [0, -g, 0]
symbols: [F]
wrench:
  # the tip holds the load up (+y₀), written in frame 2
  frame: 2
  force: [F*sin(theta1 + theta2), F*cos(theta1 + theta2), 0]
  moment: [0, 0, 0]
expected:
  tau:
    - g*(m1*l1*c1/2 + m2*(l1*c1 + l2*c12/2)) + F*(l1*c1 + l2*c12)
    - g*m2*l2*c12/2 + F*l2*c12
