student: ann
answers:
  p1:
    f_1: [10*s2, -10*c2, 0]
    tau: [-10*a2 - 10*a1*c2, -10*a2]
    tau_value: [-5.5, -3]
