"""Pure kinematics algorithms that run on a Robot: one function per textbook operation.

``recursions`` (each recursion step as one pure function, sympy or numpy), ``applied`` (a
recursion applied and simplified), ``statics`` (inward), ``velocity`` (outward), ``jacobian``
(the pieces of the three methods), ``taskspace`` (rows, conditioning), ``singular``
(singularities), ``roots`` (a factor's closed forms in one joint), ``folds`` (boundary or interior,
stretched or folded), ``zeros`` (where a factor of the rank measure vanishes), ``inverse``, ``poses`` (the frames in numbers), ``batch`` (many configurations).

May import: ``kinsolve.derivation``, ``kinsolve.model``, ``kinsolve.symbolic``, ``kinsolve.errors``.
"""
