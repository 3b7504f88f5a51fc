# Exercise sheet 03 with a variant per student: problem 1's configuration and sensor wrench, and
# problem 2's link lengths and configuration, are drawn for each student from the seed
# (docs/variants.md). The items are those of sheets/sheet03.yaml, with problem 2's J also as numbers.
title: Sheet 03 (variants)
source: TUM IN2067 tutorial, exercise sheet 03
seed: ws2026-sheet03
tolerance: {relative: 1e-3, absolute: 1e-6}
problems:
  p1:
    file: ../problems/p01.yaml
    title: Joint torques from a force-torque sensor, and a screwdriver tip
    randomize:
      theta2: {choices: [60 deg, 90 deg, 120 deg]}
      theta3: {from: -120 deg, to: -60 deg, step: 15 deg}
      force_y: {from: 2, to: 9, step: 1}
      moment_x: {from: 3, to: 9, step: 1}
      moment_z: {from: 4, to: 10, step: 2}
      well_conditioned: 0.05
    items:
      f_3: {points: 1, accept: formula}
      n_3: {points: 1, accept: formula}
      f_2: {points: 1, accept: formula}
      n_2: {points: 2, accept: formula}
      f_1: {points: 1, accept: formula}
      n_1: {points: 2, accept: formula}
      tau: {points: 2, accept: formula}
      tau_value: {key: tau, points: 2, accept: number, title: "τ at the configuration"}
      tool_force: {points: 1, accept: number}
      tool_moment: {points: 2, accept: number}
  p2:
    problem:
      title: The Jacobian of the 3R arm with respect to frame {4}, at a configuration
      robot: tum_3r
      task: jacobian
      frame: 4
      parameters: {l1: 1, l2: 1, l3: 1}
      configuration: {theta1: 0, theta2: 30 deg, theta3: 60 deg}
    randomize:
      l1: {from: 0.5, to: 1.5, step: 0.1}
      l2: {from: 0.5, to: 1.5, step: 0.1}
      l3: {from: 0.2, to: 0.8, step: 0.1}
      theta2: {from: 0 deg, to: 90 deg, step: 15 deg}
      theta3: {from: 15 deg, to: 165 deg, step: 15 deg}
      well_conditioned: 0.1
    items:
      J: {points: 4, accept: formula}
      J_value: {key: J, points: 2, accept: number, title: "J at the configuration"}
