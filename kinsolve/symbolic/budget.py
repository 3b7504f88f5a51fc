"""The time budget of each simplification in a derivation, and the forms it has found.

Every compaction of one derivation may take at most :attr:`Budget.seconds`; one that takes
longer is abandoned and its expression kept as derived -- exact, only not simplified -- and
listed in :attr:`Budget.fallbacks`, so that the derivation can say so.  The limit is a timer
signal (:mod:`.deadline`), so it applies in the main thread of a process on systems that have
``setitimer``; elsewhere simplification is unlimited, and so is a nested one (a compaction
inside a compaction runs under the outer one's time).

>>> budget = Budget(30.0)
>>> budget.run(sum, (1, 2)), budget.fallbacks
((True, 3), [])
"""
from __future__ import annotations

from dataclasses import dataclass, field

from . import deadline

__all__ = ["Budget"]


class _OverBudget(Exception):
    pass


@dataclass
class Budget:
    """One derivation's time per simplification (None: unlimited), the expressions left as
    derived, and the compact forms found so far (``memo``: an immutable expression always
    compacts to the same form)."""

    seconds: float | None = None
    fallbacks: list = field(default_factory=list)
    memo: dict = field(default_factory=dict)
    running: bool = False

    def timed(self) -> bool:
        """Whether the next simplification runs under its own deadline."""
        return self.seconds is not None and not self.running and deadline.available()

    def run(self, function, expr, *args) -> tuple[bool, object]:
        """(True, ``function(expr, *args)``) within the budget; when it runs out, (False, ``expr``)
        -- the expression as it is, noted in :attr:`fallbacks`."""
        if not self.timed():
            return True, function(expr, *args)
        self.running = True
        try:
            with deadline.deadline(self.seconds, _OverBudget):
                return True, function(expr, *args)
        except _OverBudget:
            self.fallbacks.append(expr)
            return False, expr
        finally:
            self.running = False
