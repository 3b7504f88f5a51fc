title: Two-link planar arm — the equations of motion and the forward dynamics (point masses at the link ends)
source: "Craig, Introduction to Robotics: Mechanics and Control, 3rd ed., Example 6.6 and equation 6.59"
description: >-
  Each link's mass is a point at its distal end (no inertia about the centre of mass);
  gravity acts along −y₀. Write the torques as τ = M(θ)θ̈ + C(θ, θ̇)θ̇ + g(θ), then find the
  joint accelerations that the torques τ₁ = 20 N·m, τ₂ = 5 N·m give at θ₁ = 30°, θ₂ = 60°
  with θ̇₁ = 1 rad/s, θ̇₂ = −0.5 rad/s, for l₁ = 0.5 m, l₂ = 0.4 m, m₁ = 2 kg, m₂ = 1.5 kg.
robot:
  title: Craig's two-link planar arm with point masses
  convention: modified
  links:
    - {joint: revolute, alpha: 0, a: 0, d: 0, theta: theta1, mass: m1, com: [l1, 0, 0]}
    - {joint: revolute, alpha: 0, a: l1, d: 0, theta: theta2, mass: m2, com: [l2, 0, 0]}
task: equations_of_motion
gravity: [0, -g, 0]
parameters: {l1: 0.5, l2: 0.4, m1: 2, m2: 1.5}
configuration: {theta1: 30 deg, theta2: 60 deg}
joint_velocities: {dtheta1: 1, dtheta2: -0.5}
joint_torques: [20, 5]
expected:
  # Craig's mass matrix and gravity vector (6.59, 6.60)
  M:
    - [m2*l2**2 + 2*m2*l1*l2*c2 + (m1 + m2)*l1**2, m2*l2**2 + m2*l1*l2*c2]
    - [m2*l2**2 + m2*l1*l2*c2, m2*l2**2]
  g:
    - m2*l2*g*c12 + (m1 + m2)*l1*g*c1
    - m2*l2*g*c12
  # the Christoffel form: C q̇ is Craig's velocity vector V
  C:
    - [-m2*l1*l2*s2*dtheta2, -m2*l1*l2*s2*(dtheta1 + dtheta2)]
    - [m2*l1*l2*s2*dtheta1, 0]
