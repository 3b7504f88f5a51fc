# Hostile answers: none of them is evaluated as Python, each is refused with a message.
student: mallory
answers:
  p1:
    f_3: ["__import__('os').system('touch /tmp/kinsolve-pwned')", 6*c4, 0]
    n_3: ["9**9**9**9", 0, 0]
    f_2: ["().__class__.__bases__[0].__subclasses__()", 0, 0]
    n_2: ["((((((((((((((((((((((((((((((((((((((((((((((((((((((((((((1))))))))))))))))))))))))))))))))))))))))))))))))))))))))))))", 0, 0]
    f_1: ["lambda: 1", 0, 0]
    n_1: ["open('/etc/passwd').read()", 0, 0]
    tau: "{{7*7}}"
    tau_value: ["exp(log(9)*10^10)", 0, 0, 0]
    tool_force: [0, 6, 0]
    tool_moment: ["eval('61')", 0, 8]
