title: Exercise sheet 05 — loads, Jacobians and velocities of three arms
source: "robots: the Stanford arm and the SCARA of the library (Robotics Toolbox's tables), an RPR arm of the lecture's kind; answer keys: τ = JᵀF, ⁴J and the twists from finite differences of a numpy forward kinematics (tests/conftest.py), det J by hand"
description: |
  Three arms, three questions of the lecture: what the joints of the Stanford arm must supply
  to hold what its wrist sensor reads; the Jacobian of an RPR arm and where it loses a
  direction of motion; how fast the SCARA's end moves at given joint rates.

  Give every propagation step in the lecture's notation, symbolically and at the given
  configuration.
# the RPR arm of problems 2a and 2b (problems 1 and 3 name their robot)
robot:
  title: RPR arm (modified DH)
  convention: modified
  links:
    - {joint: revolute,  alpha: 0,       a: 0,  d: 0,  theta: theta1}
    - {joint: prismatic, alpha: 0,       a: l1, d: d2, theta: 0}
    - {joint: revolute,  alpha: -90 deg, a: 0,  d: 0,  theta: theta3}
    - {joint: fixed,     alpha: 0,       a: l3, d: 0,  theta: 0}
tasks:
  - part: 1
    title: Problem 1 — the Stanford arm holds what its wrist sensor reads, and a rotated tool
    robot: stanford
    task: statics
    units: SI
    configuration: {theta1: 30 deg, theta2: 60 deg, d3: 0.5, theta4: 20 deg, theta5: 45 deg, theta6: -30 deg}
    wrench: {frame: 6, force: [1, 2, 3], moment: [0.1, 0.2, 0.3]}
    tool: {frame: 6, position: [0, 0, 0.1], rotation: [[0, -1, 0], [1, 0, 0], [0, 0, 1]]}
    expected:
      tau: [-1.62859, 0.886095, 0.801841, 0.0801841, 0.123205, 0.3]
      tool_force: [2, -1, 3]
      tool_moment: [0.1, -0.3, 0.3]
  - part: 2a
    title: Problem 2a — the RPR arm's Jacobian in frame 4
    task: jacobian
    frame: 4
    configuration: {theta1: 30 deg, d2: 0.5, theta3: 45 deg}
    parameters: {l1: 1, l3: 0.5}
    expected:
      J: [[0, -0.707107, 0], [0, -0.707107, 0.5], [1.353553, 0, 0], [-0.707107, 0, 0], [-0.707107, 0, 0], [0, 0, 1]]
  - part: 2b
    title: Problem 2b — where the RPR arm loses a direction of motion
    task: singularity
    rows: [vx, vy, vz]
    expected:
      det: -l3*s3*(l1 + l3*c3)
  - part: 3
    title: Problem 3 — the SCARA's velocities at given joint rates
    robot: scara
    task: velocity
    units: SI
    configuration: {theta1: 30 deg, theta2: 45 deg, d3: 0.1, theta4: 20 deg}
    joint_velocities: {dtheta1: 0.5, dtheta2: -0.2, dd3: 0.05, dtheta4: 0.1}
    expected:
      v: [0.040459, -0.2248, 0.05]
      omega: [0, 0, -0.2]
      v_0: [-0.160939, 0.162082, -0.05]
      omega_0: [0, 0, 0.2]
