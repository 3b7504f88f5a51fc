"""Solvers: pure functions from a validated problem to a :class:`~kinsolve.derivation.Derivation`.

One module per task (``statics``, ``fk``, ``velocity``, ``jacobian``, ``singularity``,
``inverse``), independent of each other; what they share is ``propagation`` (the propagations
as steps). ``registry`` runs a task's solver (the tasks are registered in :mod:`kinsolve.tasks`), ``timelimit`` the time limit per problem.
None prints or touches a file.

May import: ``kinsolve.kinematics``, ``kinsolve.derivation``, ``kinsolve.model``,
``kinsolve.symbolic``, ``kinsolve.tasks``, ``kinsolve.errors``; not ``checking`` (a sibling).
"""
