"""The one error family of kinsolve, and the one signal that a method does not apply.

Solvers and loaders raise the errors; only the command-line edge turns them into a
message and an exit status (input errors: 2, a wrong answer key or methods that
disagree: 1). :class:`Unsupported` is no error: it never leaves kinsolve.
"""
from __future__ import annotations


class KinsolveError(Exception):
    """Base of every error kinsolve raises on purpose."""

    exit_code = 2

    def message(self) -> str:
        return str(self)


class InputError(KinsolveError):
    """Bad input: names the file, the field and, when known, the YAML line.

    >>> print(InputError("expected a number", file="p.yaml", field="wrench.force[1]", line=7).message())
    p.yaml:7: wrench.force[1]: expected a number
    """

    def __init__(self, what: str, *, file: str | None = None, field: str | None = None,
                 line: int | None = None) -> None:
        super().__init__(what)
        self.what = what
        self.file = file
        self.field = field
        self.line = line

    def message(self) -> str:
        where = self.file or ""
        if where and self.line is not None:
            where += f":{self.line}"
        parts = [p for p in (where, self.field) if p]
        return ": ".join(parts + [self.what])


class TimeLimitError(InputError):
    """A computation that did not finish within its time limit (``--timeout``); says what it was doing."""


class ExpressionError(KinsolveError):
    """Text that is not an admissible expression.

    ``reason`` is a short code for statistics (``syntax``, ``unknown_name``,
    ``too_long``, ``too_deep``, ``too_large``, ``angle_unit`` ...) and
    ``position`` the 0-based character offset where the problem was seen.
    """

    def __init__(self, what: str, *, reason: str = "syntax", position: int | None = None) -> None:
        super().__init__(what)
        self.what = what
        self.reason = reason
        self.position = position


class GradingError(KinsolveError):
    """A grading run that cannot go on (a broken sheet, not a broken submission)."""


class Unsupported(Exception):
    """An input outside the class a method handles -- an expression that is no polynomial of the
    ring (:mod:`kinsolve.symbolic.ring`), one a numeric evaluator cannot evaluate
    (:mod:`kinsolve.checking.numeric`): the caller falls back to another method. Never reaches the
    command line."""
