"""Symbolic helpers on sympy alone: trigonometric normal forms, simplification, deadlines.

May import: nothing of kinsolve but ``kinsolve.errors``.
"""
