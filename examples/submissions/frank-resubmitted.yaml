# The same student id as frank.yaml: neither file is exported until someone decides.
student: frank
name: Frank Fischer
answers:
  p1:
    tool_force: [0, 6, 0]
    tool_moment: [61, 0, 8]
    tool_force_z: 0
    tool_moment_z: 8
