student: gina
answers:
  p1:
    f_3: [-6*s4, 6*c4, 0
    n_3: [7*c4, 7*s4]
