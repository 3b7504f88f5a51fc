title: PUMA 560 — the equations of motion
source: "robot: J. J. Craig, Introduction to Robotics, section 3.7; inertial parameters, motors and friction as Robotics Toolbox for Python 1.5 ships them (Armstrong, Khatib and Burdick 1986; Corke and Armstrong-Helouvry 1994), moved into Craig's frames"
description: >-
  Write the six joint torques of the PUMA 560 as τ = M(θ)θ̈ + C(θ, θ̇)θ̇ + g(θ) + τ_f: the mass
  matrix M with the motors' armature G²·I_m, the Coriolis and centrifugal matrix C, the gravity
  torques g, and the joints' viscous and Coulomb friction τ_f apart from C and g; gravity acts
  along −z₀.
robot: puma560
task: equations_of_motion
