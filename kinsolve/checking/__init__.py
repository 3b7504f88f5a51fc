"""The one checking core: tolerances, equivalence, verdicts, the answer-key check.

``verdicts`` (reason codes, closeness of numbers), ``points`` (the seeded random points),
``numeric`` (numpy evaluation at all points at once), ``exact`` (the exact test under a time
budget), ``entries`` (the rules: one entry against its target), ``sets`` (a singular set: its
values or its condition), ``answer_key`` (a problem
file's ``expected:`` items).  Grading uses the same modules; the rules are described once in
``docs/grading.md`` (*Checking*).

May import: ``kinsolve.derivation``, ``kinsolve.model``, ``kinsolve.symbolic``, ``kinsolve.errors``.
"""
