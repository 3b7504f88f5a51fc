title: PUMA 560 — inverse dynamics by Newton–Euler
source: "robot: J. J. Craig, Introduction to Robotics, section 3.7; inertial parameters, motors and friction as Robotics Toolbox for Python 1.5 ships them (Armstrong, Khatib and Burdick 1986; Corke and Armstrong-Helouvry 1994), moved into Craig's frames"
description: >-
  The six joint torques of the PUMA 560 as functions of the joint variables, rates and
  accelerations, with the motors' armature G²·I_m and the joints' viscous and Coulomb friction;
  gravity acts along −z₀. With numbers for every parameter, `--samples N` evaluates them at N
  random states.
robot: puma560
task: dynamics
