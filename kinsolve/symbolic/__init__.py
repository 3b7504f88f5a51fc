"""Symbolic helpers on sympy alone, one module per job.

The polynomial core: ``ring`` (the one polynomial ring, reduced modulo $c^2 = 1 - s^2$),
``normal`` (the canonical form on it and the exact zero test), ``calculus`` (derivatives, with
the one chain rule through intermediates).  The compact form: ``simplify`` (compaction), with
``recombine`` (angle sums), ``nesting`` (nested sums), ``lecture`` (rate sums, a common factor)
and ``sizes`` (expression sizes).  A derivation's state: ``context`` (the solve context passed
explicitly: its ``budget`` of time per simplification, its ring, its ``intermediates``).  And
``constants`` (constant angles as atoms), ``evaluation`` (the numbers of atoms and
intermediates), ``deadline`` (deadlines and allowances), ``floats`` (computed floats kept exactly).

May import: nothing of kinsolve but ``kinsolve.errors``.
"""
