"""The constant model: DH conventions, joints, links, robots, problems, task specs, formula names.

``robot`` (Joint, DHRow, Link, Convention, Robot), ``problem`` (Wrench, Tool, Tolerance,
Problem), ``tasks`` (one spec per task, the task-space rows), ``formulas`` (the Recursion
identifiers).

May import: ``kinsolve.symbolic``, ``kinsolve.errors``.
"""
