"""A computed float as a sympy number that prints back to the very same float.

A numeric result (a lost direction, joint rates) becomes part of an expression: JSON writes the
expression as text and the value beside it, so the text must read back to the value. The float
is kept exactly (its binary value) and printed with 17 significant digits, which read back to it
whether the reader is Python's ``float`` or ``sympy.sympify`` (whose 17-digit number rounds once
more to a float: 17 digits leave room for that); rounding for display is the presenters'
business (:mod:`kinsolve.present.notation`).

>>> x = 0.1 + 0.2
>>> e = exact_float(x)
>>> float(sympy.sympify(sympy.sstr(e))) == x, float(sympy.sstr(e)) == x, float(e) == x
(True, True, True)
"""
from __future__ import annotations

import sympy


def exact_float(x: float) -> sympy.Float:
    """``x`` as a :class:`sympy.Float` whose printed digits read back to ``x``."""
    return sympy.Float(float(x), 17)
