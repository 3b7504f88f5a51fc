student: frank
name: Frank Fischer
answers:
  p1:
    tool_force: [0, 6, 0]
    tool_moment: [61, 0, 8]
