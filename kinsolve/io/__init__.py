"""Files in, validated model out: YAML sources, the safe expression parser, robots, problems;
files out, written atomically (``files``).

``yamlsource``, ``expressions``, ``fields`` (field values of YAML nodes), ``robots``
(robots.yaml files, the bundled library and the one lookup of a robot by name), ``problems``
(the loader: the task fields come from the registered tasks' specs), ``settings`` (the command line's
changes to a loaded problem: ``--set`` and the options of a task), ``files``.

May import: ``kinsolve.solvers``, ``kinsolve.checking``, ``kinsolve.tasks`` (the task registry), ``kinsolve.kinematics``,
``kinsolve.derivation``, ``kinsolve.model``, ``kinsolve.symbolic``, ``kinsolve.errors``; not
``present`` (a sibling).
"""
