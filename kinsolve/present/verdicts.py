"""The words of the checking core's verdicts: one place for an answer key's check and a student's feedback.

The checking core returns codes and data (:class:`kinsolve.checking.verdicts.Verdict`: a reason, what
was seen -- a :class:`~kinsolve.checking.verdicts.Why` -- and the numbers or forms it names); this
module writes them as text, numbers through the notation layer.

>>> from kinsolve.checking.verdicts import Verdict, Reason, Why
>>> verdict_text(Verdict(False, Reason.DIFFERS, Why.NUMBERS_DIFFER, (-0.1149048, 0.1149048)))
'-0.114905 ≠ 0.114905'
>>> verdict_text(Verdict(True, Reason.EXACT)), how(Reason.EXACT)
('exact', 'exactly equal')
"""
from __future__ import annotations

import cmath

from ..checking.exact import MAX_POWER, Form
from ..checking.verdicts import Reason, Verdict, Why
from .notation import number

__all__ = ["how", "why_text", "verdict_text", "value_text", "FORM_WORDS", "HOW"]

# how a right entry was found right, where that is worth saying
HOW = {Reason.EXACT: "exactly equal", Reason.NUMERIC: "equal within tolerance",
       Reason.AT_CONFIGURATION: "at the configuration",
       Reason.UNCONFIRMED: "equal at the random points; the exact check did not finish, so this is not confirmed"}

FORM_WORDS = {      # each form the exact test cannot settle, as the reason for a person names it
    Form.ATAN2: "atan2", Form.INVERSE: "asin, acos or atan",
    Form.ANGLE: "a half angle (or another angle the exact check cannot expand)", Form.TANGENT: "tan",
    Form.EXP_LOG: "exp or log", Form.ABS: "abs", Form.ROOT: "a root (a power that is not whole)",
    Form.HIGH_POWER: f"a power above {MAX_POWER}", Form.IMAGINARY: "sqrt(-1)", Form.OTHER: "another function",
}

WORDS = {
    Why.NO_VALUE_HERE: "cannot be evaluated at the configuration",
    Why.NOT_REAL_NUMBER: "not a real number: {0}",
    Why.NUMBERS_DIFFER: "{0} ≠ {1}",
    Why.FORMULA_ASKED: "a formula is asked for, not a number",
    Why.FORMULA_ASKED_NO_CONFIGURATION: "a formula is asked for (there is no configuration to check a number at)",
    Why.RIGHT_AT_CONFIGURATION_ONLY: "right at the configuration, but not as a formula",
    Why.FORMULA_DIFFERS: "formula differs",
    Why.ROUNDED_BUT_DIFFERENT: ("agrees within tolerance at the random points, but is not the expected formula "
                                "(checked exactly)"),
    Why.NOT_REAL_AT_POINTS: "not a real number at the random points",
    Why.NOT_REAL_AT_CONFIGURATION: "not a real number at the configuration: {0}",
    Why.NO_COEFFICIENTS: ("agrees within tolerance at the random points but is not exactly equal, and its "
                          "coefficients cannot be compared"),
    Why.NOT_CHECKED: "could not be checked automatically",
    Why.UNSETTLED_FORMS: ("agrees at the random points, but uses {forms}, which the expected formula does not, "
                          "and the exact check cannot settle it"),
    Why.MISSING_VALUE: "no value given matches it",
    Why.EXTRA_VALUE: "not a value of this singular set",
    Why.CONDITION_NOT_EVALUABLE: "the condition cannot be evaluated at every point",
    Why.VANISHES_IDENTICALLY: "vanishes identically: it is no condition",
    Why.NOT_ON_WHOLE_SET: "does not vanish on the whole singular set",
    Why.TOO_FEW_POINTS: "the condition cannot be compared at enough points",
    Why.NOT_PROPORTIONAL: ("vanishes on the singular set, but is not proportional to its condition (it vanishes "
                           "elsewhere too, or to another order)"),
}


def value_text(value: complex | None) -> str:
    """A value a verdict names: the terminal's 6 significant digits, the imaginary part only when there is one.

    >>> value_text(18.70710678), value_text(-1e-12), value_text(1 + 2j), value_text(None)
    ('18.7071', '0', '1 + 2i', '—')
    """
    if value is None or not cmath.isfinite(value):
        return "—"
    value = complex(value)
    if abs(value.imag) <= 1e-12 * max(1.0, abs(value.real)):
        return number(value.real)
    return f"{number(value.real)} + {number(value.imag)}i"


def why_text(why: Why | None, values: tuple = ()) -> str:
    """What was seen, in words (empty for no ``why``)."""
    if why is None:
        return ""
    if why is Why.UNSETTLED_FORMS:
        return WORDS[why].format(forms=", ".join(FORM_WORDS[f] for f in values))
    return WORDS[why].format(*(value_text(v) for v in values))


def verdict_text(verdict: Verdict) -> str:
    """A verdict in words: what was seen, else its reason code."""
    return why_text(verdict.why, verdict.values) or verdict.reason.value


def how(reason: Reason | str) -> str | None:
    """How a right entry was found right, where that is worth saying (None: it is not)."""
    try:
        return HOW.get(Reason(reason))
    except ValueError:
        return None
