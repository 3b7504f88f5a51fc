title: PUMA 560 — the joint torques that hold it against gravity
source: "robot: J. J. Craig, Introduction to Robotics, section 3.7; inertial parameters as Robotics Toolbox for Python 1.5 ships them (Armstrong, Khatib and Burdick 1986), moved into Craig's frames; compare its gravload"
description: >-
  The arm is held still at θ₁ = 0°, θ₂ = −45°, θ₃ = 30°, θ₄ = 0°, θ₅ = 60°, θ₆ = 0°, with
  gravity along −z₀ (g = 9.81 m/s²) and nothing at the end. Find the torque each joint must
  apply, link by link from the wrist to the base.
robot: puma560
task: statics
gravity: [0, 0, -g]
configuration: {theta1: 0 deg, theta2: -45 deg, theta3: 30 deg, theta4: 0 deg, theta5: 60 deg, theta6: 0 deg}
wrench:
  # nothing held at the end
  frame: 6
  force: [0, 0, 0]
  moment: [0, 0, 0]
