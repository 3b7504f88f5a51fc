student: hugo
name: Hugo Muñoz
answers:
  p1:
    tool_force: [0, 6, 0]
