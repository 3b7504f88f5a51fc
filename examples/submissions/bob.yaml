# Follow-through: the z entry of 3n3 forgets the sqrt(2) (8 + 6*c4 instead of 8 + 6*sqrt(2)*c4);
# every later step is propagated correctly from that wrong value. In J, row 3 has c3 for c23.
student: bob
name: Bob Brown
email: bob@example.org
lms_id: 52018
answers:
  p1:
    f_3: [-6*s4, 6*c4, 0]
    n_3: [7*c4, 7*s4, 8 + 6*c4]
    f_2: [-6*s34, 3*sqrt(2)*c34, 3*sqrt(2)*c34]
    n_2:
      - (7 - 6*sqrt(2))*c34
      - (7*sqrt(2)/2 - 6)*s34 - 3*sqrt(2)*c4 - 4*sqrt(2)
      - (7*sqrt(2)/2 - 6)*s34 + 3*sqrt(2)*c4 + 4*sqrt(2)
    f_1: [-3*sqrt(2)*s2*c34 - 6*c2*s34, 3*sqrt(2)*c2*c34 - 6*s2*s34, 3*sqrt(2)*c34]
    n_1:
      - (7 - 6*sqrt(2))*c2*c34 - s2*((7*sqrt(2)/2 - 6)*s34 - 3*sqrt(2)*c4 - 4*sqrt(2))
      - (7 - 6*sqrt(2))*s2*c34 + c2*((7*sqrt(2)/2 - 6)*s34 - 3*sqrt(2)*c4 - 4*sqrt(2)) - 3*sqrt(2)*c34
      - -6*s2*s34 + (7*sqrt(2)/2 - 6)*s34 + 3*sqrt(2)*c2*c34 + 3*sqrt(2)*c4 + 4*sqrt(2)
    tau:
      - -6*s2*s34 + (7*sqrt(2)/2 - 6)*s34 + 3*sqrt(2)*c2*c34 + 3*sqrt(2)*c4 + 4*sqrt(2)
      - (7*sqrt(2)/2 - 6)*s34 + 3*sqrt(2)*c4 + 4*sqrt(2)
      - 8 + 6*c4
      - 8
    tau_value: [16.95, 10.95, 14, 8]
    tool_force: [0, 6, 0]
    tool_moment: [61, 0, 8]
    tool_force_z: 0
    tool_moment_z: 8
  p2:
    J:
      - [0, l2*s3, 0]
      - [0, l2*c3 + l3, l3]
      - [-(l1 + l2*c2 + l3*c3), 0, 0]
      - [s23, 0, 0]
      - [c23, 0, 0]
      - [0, 1, 1]
