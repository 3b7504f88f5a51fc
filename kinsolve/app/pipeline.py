"""The application pipeline, one way through it for every command: load -> solve -> check.

``kinsolve statics FILE`` and the other task commands, ``kinsolve solve`` and ``kinsolve
report`` all read problem files with :mod:`kinsolve.io.problems`, derive them through the task
registry (:func:`kinsolve.solvers.registry.solve`) and check their answer keys with
:func:`kinsolve.checking.answer_key.check_answers`; grading prepares its answer key from the
same loader and the same solve.
"""
from __future__ import annotations

from dataclasses import dataclass, replace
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
    key_skipped: bool = False        # settings (``--set``) changed the problem: its answer key was not checked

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


def solve_file(path: str | Path, robots: str | Path | None = None,
               settings: tuple[str, ...] = ()) -> tuple[Solution, ...]:
    """Load a problem file and solve every part of it, in order, through its task's solver (``robots``:
    the file of ``--robots``; ``settings``: ``--set NAME=VALUE``, applied to the parts that have the name)."""
    from ..io.problems import apply_settings_to_parts, load_problems
    given = load_problems(path, robots=robots)
    problems = apply_settings_to_parts(given, settings)
    return tuple(replace(solve_problem(p), key_skipped=bool(g.expected) and not p.expected)
                 for g, p in zip(given, problems))


def solve_task(path: str | Path, task: str, robots: str | Path | None = None, settings: tuple[str, ...] = (),
               **overrides) -> Solution:
    """One problem file solved as ``task`` (a file of another task that ``task`` accepts too), with
    command-line ``overrides`` (frame, method, rows, threshold) applied to its spec and ``settings``
    (``--set NAME=VALUE``) to its values; ``robots``: the file of ``--robots``."""
    from ..io.problems import apply_overrides, apply_settings, load_problem
    given = apply_overrides(load_problem(path, task, robots), **overrides)
    problem = apply_settings(given, settings)
    solution = solve_problem(problem, strict=overrides.get("method") is None)
    return replace(solution, key_skipped=bool(given.expected) and not problem.expected)
