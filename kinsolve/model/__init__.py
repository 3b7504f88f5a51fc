"""The constant model: DH conventions, joints, links, robots, problems and task specs.

May import: ``kinsolve.symbolic``, ``kinsolve.errors``.
"""
