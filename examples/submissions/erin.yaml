# Numbers at the configuration where formulas are asked, a word where a number is asked,
# and fields and items this sheet does not have.
student: erin
name: Erin Evans
matrikel: 1234567
answers:
  p1:
    f_3: [0, 6, 0]
    n_3: [7, 0, 16.485]
    tau: [18.707, 12.707, 16.485, 8]
    tau_value: [18.707, 12.707, 16.485, 8]
    tool_moment: [61, 0, 8]
    tool_force_z: zero
    n_9: [1, 2, 3]
  p3:
    x: 1
