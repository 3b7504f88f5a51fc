# Partly wrong: a sign slip in 3f3 and in the tool moment (7 - 54 instead of 7 + 54), numbers
# where the torques are asked as formulas, the Jacobian transposed, and steps left out.
student: dave
name: Dave Diaz
answers:
  p1:
    f_3: [6*s4, 6*c4, 0]
    n_3: [7*c4, 7*s4, 8 + 6*sqrt(2)*c4]
    f_2: [-6*s34, 3*sqrt(2)*c34, 3*sqrt(2)*c34]
    tau: [18.707, 12.707, 16.485, 8]
    tau_value: [18.707, 12.707, 16.485, 8]
    tool_force: [0, 6, 0]
    tool_moment: [-47, 0, 8]
    tool_force_z: 0
    tool_moment_z: 8
  p2:
    J:
      - [0, 0, -(l1 + l2*c2 + l3*c23), s23, c23, 0]
      - [l2*s3, l2*c3 + l3, 0, 0, 0, 1]
      - [0, l3, 0, 0, 0, 1]
