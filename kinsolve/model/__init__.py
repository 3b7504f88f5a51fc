"""The constant model: DH conventions, joints, links, robots, problems, task specs, formula names.

``joints`` (Joint, JointSymbol: each joint's variable, rate and acceleration), ``robot`` (DHRow,
Link, Convention, Robot; it creates the joints' symbols), ``problem`` (Wrench, Tool, Tolerance,
Problem), ``tasks`` (one spec per task, the task-space rows), ``formulas`` (the Recursion
identifiers).

May import: ``kinsolve.symbolic``, ``kinsolve.errors``.
"""
