"""Verdicts of the checking core: a yes/no/undecided with a reason code, and closeness of numbers.

The reason codes are the "answer notes" of STACK: short, stable words for statistics
and scripts (grading's ``ItemResult.code``, the answer key's ``Check.reason``).  The
rules that lead to each are described once, in ``docs/grading.md`` (*Checking*).

>>> weakest([Reason.EXACT, Reason.UNCONFIRMED, Reason.NUMBER]).value
'unconfirmed'
"""
from __future__ import annotations

import cmath
from dataclasses import dataclass
from enum import Enum
from typing import Iterable

from ..model.problem import Tolerance

__all__ = ["Reason", "Why", "Verdict", "weakest", "close", "close_value", "imaginary", "shape_error"]


class Reason(str, Enum):
    """Why an entry was found right, wrong or undecided (the values are the codes written out)."""

    EXACT = "exact"                        # equal: the exact zero test proved it
    NUMERIC = "numeric"                    # not equal exactly, but every coefficient within tolerance
    UNCONFIRMED = "unconfirmed"            # equal at the random points; the exact test could not decide
    NUMBER = "number"                      # a number within tolerance of a constant
    AT_CONFIGURATION = "at_configuration"  # a number within tolerance of the value at the configuration
    FOLLOW_THROUGH = "follow_through"      # right from the student's own earlier values (grading)
    ON_SET = "on_set"                      # a condition that vanishes on the singular set, proportional to
    #                                        its factor (at points of the set and pairs of random points)
    DIFFERS = "differs"                    # not equal: a counterexample, or the exact test
    NOT_REAL = "not_real"                  # an imaginary part above the absolute tolerance (the target has none)
    FORMULA_EXPECTED = "formula_expected"  # a number where the quantity is a formula here
    NO_VALUE = "no_value"                  # not numeric at the configuration (the answer)
    SHAPE = "shape"                        # not the quantity's shape
    TIMEOUT = "timeout"                    # the exact test ran out of time and the points cannot decide
    UNSETTLED = "unsettled"                # for a person: equal at the points, not settled exactly, and
    #                                        holding a form the expected formula does not (exact.Form)
    UNDECIDED = "undecided"                # for a person: neither the numbers nor the exact test decide


# weakest first: what an item's verdict rests on when its entries were decided differently
ORDER = (Reason.UNDECIDED, Reason.UNSETTLED, Reason.TIMEOUT, Reason.SHAPE, Reason.DIFFERS, Reason.NOT_REAL,
         Reason.FORMULA_EXPECTED, Reason.NO_VALUE, Reason.UNCONFIRMED, Reason.ON_SET, Reason.FOLLOW_THROUGH,
         Reason.AT_CONFIGURATION, Reason.NUMERIC, Reason.EXACT, Reason.NUMBER)

class Why(str, Enum):
    """What exactly was seen, beside the reason code: the data a verdict's words are made of (worded by
    :mod:`kinsolve.present.verdicts`, the one place its text is written).  ``Verdict.values`` holds
    the numbers or forms it names."""

    NO_VALUE_HERE = "no_value_here"                  # the answer has no value at the configuration
    NOT_REAL_NUMBER = "not_real_number"              # values: (the number,)
    NUMBERS_DIFFER = "numbers_differ"                # values: (the answer's number, the target's)
    FORMULA_ASKED = "formula_asked"                  # a number where a formula is asked for
    FORMULA_ASKED_NO_CONFIGURATION = "formula_asked_no_configuration"   # a number, and no configuration
    RIGHT_AT_CONFIGURATION_ONLY = "right_at_configuration_only"         # a counterexample, right there
    FORMULA_DIFFERS = "formula_differs"              # a counterexample, or the exact test
    ROUNDED_BUT_DIFFERENT = "rounded_but_different"  # within tolerance at the points, another formula
    NOT_REAL_AT_POINTS = "not_real_at_points"
    NOT_REAL_AT_CONFIGURATION = "not_real_at_configuration"             # values: (the number,)
    NO_COEFFICIENTS = "no_coefficients"              # within tolerance at the points, not exact, no coefficients
    NOT_CHECKED = "not_checked"                      # neither the points nor the exact test decide
    UNSETTLED_FORMS = "unsettled_forms"              # values: the forms (exact.Form) the key does not hold
    MISSING_VALUE = "missing_value"                  # a value of a singular set no given value matches
    EXTRA_VALUE = "extra_value"                      # a given value that is no value of the set
    CONDITION_NOT_EVALUABLE = "condition_not_evaluable"
    VANISHES_IDENTICALLY = "vanishes_identically"
    NOT_ON_WHOLE_SET = "not_on_whole_set"
    TOO_FEW_POINTS = "too_few_points"
    NOT_PROPORTIONAL = "not_proportional"


@dataclass(frozen=True)
class Verdict:
    """``ok`` True (right), False (wrong) or None (undecided: for a person to review); ``why`` and
    ``values``: what was seen, as codes and data (no text)."""

    ok: bool | None
    reason: Reason
    why: Why | None = None
    values: tuple = ()

    @property
    def code(self) -> str:
        """The reason code as text."""
        return self.reason.value


def weakest(reasons: Iterable[Reason]) -> Reason:
    """The weakest of the reasons (see ``ORDER``): what a verdict over several entries rests on."""
    found = set(reasons)
    return next(r for r in ORDER if r in found)


def close(a: complex, b: complex, tol: Tolerance) -> bool:
    """|a - b| <= max(relative * max(|a|, |b|), absolute).

    >>> close(18.7071, 18.707, Tolerance()), close(1.0, 1.01, Tolerance()), close(0, 5e-7, Tolerance())
    (True, False, True)
    """
    return abs(a - b) <= max(tol.relative * max(abs(a), abs(b)), tol.absolute)


def close_value(a: complex | None, b: complex | None, tol: Tolerance) -> bool:
    """Two finite numbers (complex too) within tolerance, by :func:`close`.

    >>> close_value(18.7071, 18.707, Tolerance()), close_value(12.5, 12.707, Tolerance()), close_value(None, 1, Tolerance())
    (True, False, False)
    """
    return a is not None and b is not None and cmath.isfinite(a) and cmath.isfinite(b) and close(a, b, tol)


def imaginary(value: complex | None, tol: Tolerance) -> bool:
    """A finite value whose imaginary part is above the absolute tolerance: not a real number.

    >>> imaginary(8 + 0.005j, Tolerance()), imaginary(8 + 1e-9j, Tolerance()), imaginary(None, Tolerance())
    (True, False, False)
    """
    return value is not None and cmath.isfinite(value) and abs(complex(value).imag) > tol.absolute


def _describe(shape: tuple[int, int]) -> str:
    rows, cols = shape
    if shape == (1, 1):
        return "a single value"
    return f"a vector of {rows} entries" if cols == 1 else f"a {rows}x{cols} matrix"


def shape_error(got: tuple[int, int], want: tuple[int, int]) -> str | None:
    """Why an answer of shape ``got`` does not fit a quantity of shape ``want`` (None: it does);
    the reason code of such an answer is :attr:`Reason.SHAPE`.

    >>> shape_error((3, 1), (3, 1)), shape_error((2, 1), (3, 1))
    (None, 'expected a vector of 3 entries, got a vector of 2 entries')
    >>> shape_error((3, 2), (2, 3))
    'expected a 2x3 matrix, got a 3x2 matrix (it looks transposed)'
    """
    if got == want:
        return None
    hint = " (it looks transposed)" if got == want[::-1] else ""
    return f"expected {_describe(want)}, got {_describe(got)}{hint}"
