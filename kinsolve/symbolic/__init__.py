"""Symbolic helpers on sympy alone: trigonometric normal forms, simplification, deadlines;
constant angles as atoms (``constants``), nested sums (``nesting``), expression sizes (``sizes``),
computed floats kept exactly (``floats``).

May import: nothing of kinsolve but ``kinsolve.errors``.
"""
