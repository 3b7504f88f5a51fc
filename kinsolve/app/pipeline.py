"""The application pipeline, one way through it for every command: load -> solve -> check.

``kinsolve statics FILE`` and the other task commands, ``kinsolve solve`` and ``kinsolve
report`` all read problem files with :mod:`kinsolve.io.problems`, derive them through the task
registry (:func:`kinsolve.solvers.registry.solve`) and check their answer keys with
:func:`kinsolve.checking.answer_key.check_answers`; grading prepares its answer key from the
same loader and the same solve.
"""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from ..checking.answer_key import Check, check_answers
from ..derivation import Derivation
from ..model.problem import Problem


@dataclass(frozen=True)
class Solution:
    """A solved problem (one part of a file): the derivation and its answer-key checks."""

    problem: Problem
    derivation: Derivation
    checks: tuple[Check, ...]

    def findings(self) -> list[str]:
        """Every answer-key mismatch and every failure, each naming the problem, part and item."""
        from ..present.labels import note_text
        where = self.problem.path + (f", part {self.problem.part} ({self.problem.task})" if self.problem.part else "")
        found = [f"{where}: {c.name}: MISMATCH: {c.detail}" for c in self.checks if not c.passed]
        return found + [f"{where}: FAILED: {note_text(f, self.derivation.robot)}" for f in self.derivation.failures]


def solve_problem(problem: Problem, *, strict: bool = True) -> Solution:
    """Derive a problem and check its answer key (``strict`` off: items this derivation does not
    give are skipped, as when the command line chose one Jacobian method)."""
    from ..solvers.registry import solve
    derivation = solve(problem)
    return Solution(problem, derivation, check_answers(problem, derivation, strict=strict))


def solve_file(path: str | Path) -> tuple[Solution, ...]:
    """Load a problem file and solve every part of it, in order, through its task's solver."""
    from ..io.problems import load_problems
    return tuple(solve_problem(problem) for problem in load_problems(path))


def solve_task(path: str | Path, task: str, **overrides) -> Solution:
    """One problem file solved as ``task`` (a file of another task that ``task`` accepts too), with
    command-line ``overrides`` (frame, method, rows, threshold) applied to its spec."""
    from ..io.problems import apply_overrides, load_problem
    problem = apply_overrides(load_problem(path, task), **overrides)
    return solve_problem(problem, strict=overrides.get("method") is None)
