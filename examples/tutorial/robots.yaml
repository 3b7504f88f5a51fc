# The robots of the tutorial (docs/tutorial.md): a problem in this folder finds them by name.
two_link:
  title: Two-link planar arm of the tutorial
  convention: standard        # distal DH: joint i turns about z of frame i-1
  units: SI
  links:
    - {joint: revolute, theta: theta1, d: 0, a: a1, alpha: 0}
    - {joint: revolute, theta: theta2, d: 0, a: a2, alpha: 0}
  parameters: {a1: 0.5, a2: 0.3}
