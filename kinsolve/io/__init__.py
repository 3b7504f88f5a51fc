"""Files in, validated model out: YAML sources, the safe expression parser, robots, problems;
files out, written atomically (``files``).

May import: ``kinsolve.solvers`` (the task registry), ``kinsolve.checking``, ``kinsolve.model``,
``kinsolve.symbolic``, ``kinsolve.errors``.
"""
