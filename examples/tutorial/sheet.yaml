title: Tutorial sheet
problems:
  p1:
    file: statics.yaml
    items:
      f_1: {points: 1}
      tau: {points: 2, accept: formula}
      tau_value: {key: tau, points: 1, accept: number, title: "τ at θ = (30°, 60°)"}
