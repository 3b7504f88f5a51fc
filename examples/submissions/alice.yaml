# Every answer right, written as on the sheet's worked solution.
student: alice
name: Alice Adams
email: alice@example.org
lms_id: 52017                # Canvas's user id: grades.csv for Canvas puts it in the ID column
answers:
  p1:
    f_3: [-6*s4, 6*c4, 0]
    n_3: [7*c4, 7*s4, 8 + 6*sqrt(2)*c4]
    f_2: [-6*s34, 3*sqrt(2)*c34, 3*sqrt(2)*c34]
    n_2: ["(7 - 6*sqrt(2))*c34", "(7*sqrt(2)/2 - 6)*s34 - 6*c4 - 4*sqrt(2)", "(7*sqrt(2)/2 - 6)*s34 + 6*c4 + 4*sqrt(2)"]
    f_1: [-3*sqrt(2)*s2*c34 - 6*c2*s34, 3*sqrt(2)*c2*c34 - 6*s2*s34, 3*sqrt(2)*c34]
    n_1: ["((-7*sqrt(2)/2 + 6)*s34 + 6*c4 + 4*sqrt(2))*s2 + (7 - 6*sqrt(2))*c2*c34", "-((-7*sqrt(2)/2 + 6)*s34 + 6*c4 + 4*sqrt(2))*c2 + (7 - 6*sqrt(2))*s2*c34 - 3*sqrt(2)*c34", "-6*s2*s34 + (7*sqrt(2)/2 - 6)*s34 + 3*sqrt(2)*c2*c34 + 6*c4 + 4*sqrt(2)"]
    tau: [-6*s2*s34 + (7*sqrt(2)/2 - 6)*s34 + 3*sqrt(2)*c2*c34 + 6*c4 + 4*sqrt(2), (7*sqrt(2)/2 - 6)*s34 + 6*c4 + 4*sqrt(2), 8 + 6*sqrt(2)*c4, 8]
    tau_value: [18.707, 12.707, 16.485, 8]
    tool_force: [0, 6, 0]
    tool_moment: [61, 0, 8]
    tool_force_z: 0
    tool_moment_z: 8
  p2:
    J:
      - [0, l2*s3, 0]
      - [0, l2*c3 + l3, l3]
      - [-(l1 + l2*c2 + l3*c23), 0, 0]
      - [s23, 0, 0]
      - [c23, 0, 0]
      - [0, 1, 1]
