"""Pure kinematics algorithms that run on a Robot: one function per textbook operation.

May import: ``kinsolve.derivation``, ``kinsolve.model``, ``kinsolve.symbolic``, ``kinsolve.errors``.
"""
