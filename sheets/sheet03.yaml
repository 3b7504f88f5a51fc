# Exercise sheet 03 (statics and the Jacobian): what a submission answers and what each
# answer is worth. Problems are the bundled problem files; every expected value is
# derived by kinsolve from them. Fields: docs/grading.md.
title: Sheet 03
source: TUM IN2067 tutorial, exercise sheet 03
tolerance: {relative: 1e-3, absolute: 1e-6}
problems:
  p1:
    file: ../problems/p01.yaml
    title: Joint torques from a force-torque sensor, and a screwdriver tip
    items:
      # the propagation, inward from the sensor frame {4}, as formulas in s4, c34, ...
      f_3: {points: 1, accept: formula}
      n_3: {points: 1, accept: formula}
      f_2: {points: 1, accept: formula}
      n_2: {points: 2, accept: formula}
      f_1: {points: 1, accept: formula}
      n_1: {points: 2, accept: formula}
      # the joint torques: as formulas, and their values at theta = (0, 90°, -90°, 0)
      tau: {points: 2, accept: formula}
      tau_value: {key: tau, points: 2, accept: number, title: "τ at θ = (0, 90°, −90°, 0)"}
      # the wrench at the screwdriver tip, frame {5}
      tool_force: {points: 1, accept: number}
      tool_moment: {points: 2, accept: number}
      tool_force_z: {points: 0.5, accept: number}
      tool_moment_z: {points: 0.5, accept: number}
  p2:
    file: ../problems/p02.yaml
    title: The Jacobian of the 3R arm with respect to frame {4}
    items:
      J: {points: 6, accept: formula}
