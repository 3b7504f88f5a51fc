"""The application pipeline, one way through it for every command: load -> solve -> check.

``kinsolve statics FILE`` and the other task commands, ``kinsolve solve`` and ``kinsolve
report`` all read problem files with :mod:`kinsolve.io.problems`, derive them through the task
registry (:func:`kinsolve.solvers.registry.solve`, the solver of the task registered in :mod:`kinsolve.tasks`) and check their answer keys with
:func:`kinsolve.checking.answer_key.check_answers`; grading prepares its answer key from the
same loader and the same solve.
"""
from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from pathlib import Path

from ..checking.answer_key import Check, Question, Skip, check_answers, skipped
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
        from ..present.labels import check_detail, note_text
        where = self.problem.path + (f", part {self.problem.part} ({self.problem.task})" if self.problem.part else "")
        robot = self.derivation.robot
        found = [f"{where}: {c.name}: MISMATCH: {check_detail(c, robot)}" for c in self.checks if not c.passed]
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
    from ..io.problems import load_problems
    from ..io.settings import apply_settings_to_parts
    given = load_problems(path, robots=robots)
    problems = apply_settings_to_parts(given, settings)
    return tuple(dataclasses.replace(solve_problem(p), key_skipped=bool(g.expected) and not p.expected)
                 for g, p in zip(given, problems))


# options that change only the way to the quantities, never a quantity: a key item either is
# derived and applies, or is not derived at all
ROUTE_OPTIONS = ("method",)


def solve_task(path: str | Path, task: str, robots: str | Path | None = None, settings: tuple[str, ...] = (),
               **overrides) -> Solution:
    """One problem file solved as ``task`` (a file of another task that ``task`` accepts too), with
    command-line ``overrides`` (frame, method, rows, threshold) applied to its spec and ``settings``
    (``--set NAME=VALUE``) to its values; ``robots``: the file of ``--robots``.

    The file's answer key answers the file's question. Where the command asks another one,
    an item is checked only if its quantity is the same in both (a velocity step under another
    ``--frame``), and skipped with the reason otherwise -- the file's question is derived too
    for that comparison, unless only the way to the quantities (``--method``) changed. A value
    changed by ``--set`` changes every quantity: the key is not checked at all.
    """
    from ..io.problems import load_problem
    from ..io.settings import apply_overrides, apply_settings
    from ..solvers.registry import solve
    own = load_problem(path, robots=robots)
    if own.task != task:
        problem = apply_settings(apply_overrides(load_problem(path, task, robots), **overrides), settings)
        derivation = solve(problem)
        question = Question(own.task)
        return Solution(problem, derivation, tuple(skipped(item, Skip.OTHER_TASK, question) for item in own.expected))
    changed = apply_overrides(own, **overrides)
    problem = apply_settings(changed, settings)
    derivation = solve(problem)
    if changed.expected and not problem.expected:          # --set: another problem
        return Solution(problem, derivation, (), key_skipped=True)
    differ = tuple((f.name, getattr(own.spec, f.name), getattr(problem.spec, f.name))
                   for f in dataclasses.fields(own.spec)
                   if getattr(own.spec, f.name) != getattr(problem.spec, f.name))
    if not differ or not own.expected:
        return Solution(problem, derivation, check_answers(problem, derivation))
    question = Question(own.task, tuple(d for d in differ if d[0] not in ROUTE_OPTIONS),
                        tuple(d for d in differ if d[0] in ROUTE_OPTIONS))
    reference = None
    if question.changed:       # the file's question, by the command's route
        route = {name: new for name, _, new in question.route}
        reference = solve(dataclasses.replace(own, spec=dataclasses.replace(own.spec, **route)))
    checks = check_answers(problem, derivation, strict=False, question=question, reference=reference)
    return Solution(problem, derivation, checks)
