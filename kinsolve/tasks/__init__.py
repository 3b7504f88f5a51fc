r"""The task registry: each task is one plug-in object, a :class:`Task`, and nothing else in
kinsolve switches on a task's name.

A :class:`Task` holds everything that makes a task: its name, what a problem of it reads (the
``spec`` type, whose fields the loader reads and whose ``joint_order`` says how far its symbols
reach into the joints' derivatives), its solver, its result type, the task in words (its
``statement``), what the Given section lists, which result steps the arm's picture draws as
arrows, the kinds of extra picture it has, the symbols it introduces, readers of fields of its
own, its survey at random states (``--samples``) and its command (help, examples, the options
it takes).  The loader, the command line, the reports, the pictures, the answer keys and
grading read all of that from here.

The built-in tasks are in :mod:`kinsolve.tasks.builtin`; another package adds a task through
the entry-point group ``kinsolve.tasks`` (each entry point a :class:`Task`), and a program or a
test for the length of a ``with`` block through :func:`registered`.  :data:`TASKS` is a
read-only view of the tasks registered now.

>>> TASKS["statics"].spec.__name__, TASKS["jacobian"].symbols[:3]
('StaticsSpec', ('F1', 'F2', 'F3'))
>>> TASKS["singularity"].accepts("fk"), TASKS["velocity"].cli.options
(True, ('frame',))
"""
from __future__ import annotations

import contextlib
import importlib
from collections.abc import Iterator, Mapping
from dataclasses import MISSING, dataclass, fields
from typing import TYPE_CHECKING, Callable

if TYPE_CHECKING:
    from ..derivation import Derivation, Quantity
    from ..model.problem import Problem
    from ..symbolic.context import SolveContext

ENTRY_POINTS = "kinsolve.tasks"   # the entry-point group of tasks from other packages


@dataclass(frozen=True)
class Cli:
    """A task's command: its help line, its examples and the options it takes beyond those every
    task command has (FILE, --json, --steps, --set, --robots, --no-color, --timeout): names from
    ``kinsolve.cli.options.TASK_OPTIONS`` (``frame``, ``method``, ``samples``, ``rows``,
    ``threshold``)."""

    help: str
    examples: tuple[str, ...] = ()
    options: tuple[str, ...] = ()


@dataclass(frozen=True)
class Task:
    """One task, whole (see the module's docstring).

    ``solver`` is the function ``(problem, context) -> Derivation`` (``context``: the problem's
    :class:`~kinsolve.symbolic.context.SolveContext`, which it passes to every symbolic function
    it calls) or, so that a command imports only the solver it runs, its place
    ``"module:function"``.  ``accepted``: the tasks whose problem files
    this task also runs on (None: every task's -- a file has a robot and maybe a configuration;
    what the task needs beyond that, the file must give).  ``arrows``: the result quantities the
    arm's picture draws at their point (with answers shown).  ``pictures``: the kinds of extra
    picture (``kinsolve.present.figures.PICTURE_KINDS``).  ``readers``: (field, reader) for spec
    fields no built-in reader knows (a reader is called as the loader's are:
    ``reader(node, robot, names, angles)``).  ``survey``: the function ``(problem, derivation, samples)
    -> record`` that evaluates the derived result at ``samples`` random states (``--samples``), or its
    place ``"module:function"``; the record is a dataclass, its fields the JSON's ``survey``, and the
    terminal shows it by its type (None: the task has no survey).
    """

    name: str
    spec: type
    solver: "str | Callable[[Problem, SolveContext], Derivation]"
    result: type
    statement: "Callable[[Problem], str]"
    cli: Cli
    symbols: tuple[str, ...] = ()
    accepted: tuple[str, ...] | None = None
    lists_rates: bool = False          # the Given section lists the joint rates (their values, or symbolic)
    arrows: "tuple[Quantity, ...]" = ()
    pictures: tuple[str, ...] = ()
    readers: tuple[tuple[str, Callable], ...] = ()
    survey: "str | Callable[[Problem, Derivation, int], object] | None" = None

    @property
    def fields(self) -> tuple[str, ...]:
        """The fields a problem of this task reads, in the spec's order."""
        return tuple(f.name for f in fields(self.spec))

    @property
    def required(self) -> tuple[str, ...]:
        """The fields a problem of this task cannot do without (those without a default)."""
        return tuple(f.name for f in fields(self.spec) if f.default is MISSING and f.default_factory is MISSING)

    @property
    def joint_order(self) -> int:
        """0: its expressions use the joint variables only; 1: their rates too; 2: accelerations too."""
        return self.spec.joint_order

    def accepts(self, task: str) -> bool:
        """Whether this task runs on a problem file of ``task``."""
        return self.accepted is None or task == self.name or task in self.accepted

    def load_solver(self) -> "Callable[[Problem, SolveContext], Derivation]":
        """The solver function (imported now if the task names its place)."""
        return _load(self.solver)

    def load_survey(self) -> "Callable[[Problem, Derivation, int], object] | None":
        """The survey function (imported now if the task names its place); None without one."""
        return None if self.survey is None else _load(self.survey)


def _load(place):
    """A function, or the one ``"module:function"`` names, imported now."""
    if callable(place):
        return place
    module, _, function = place.partition(":")
    return getattr(importlib.import_module(module), function)


_tasks: dict[str, Task] | None = None


def _discovered() -> dict[str, Task]:
    from importlib.metadata import entry_points
    from .builtin import BUILTIN
    found = {t.name: t for t in BUILTIN}
    for point in entry_points(group=ENTRY_POINTS):
        task = point.load()
        if not isinstance(task, Task):
            raise TypeError(f"entry point {point.name!r} of {ENTRY_POINTS!r} is not a kinsolve Task")
        found.setdefault(task.name, task)       # a built-in task keeps its name
    return found


def _current() -> dict[str, Task]:
    global _tasks
    if _tasks is None:
        _tasks = _discovered()
    return _tasks


class _Registry(Mapping):
    """The tasks registered now, by name, read-only (in the order they were registered)."""

    def __getitem__(self, name: str) -> Task:
        return _current()[name]

    def __iter__(self) -> Iterator[str]:
        return iter(tuple(_current()))

    def __len__(self) -> int:
        return len(_current())

    def __repr__(self) -> str:
        return f"TASKS({', '.join(self)})"


TASKS: Mapping[str, Task] = _Registry()


def all_task_fields() -> tuple[str, ...]:
    """Every field any registered task reads, once each, in order."""
    return tuple(dict.fromkeys(f for t in TASKS.values() for f in t.fields))


@contextlib.contextmanager
def registered(*tasks: Task):
    """Within the block, ``tasks`` are registered too (a name already taken is an error)."""
    global _tasks
    before = dict(_current())
    taken = [t.name for t in tasks if t.name in before]
    if taken:
        raise ValueError(f"a task named {taken[0]!r} is registered already")
    _tasks = {**before, **{t.name: t for t in tasks}}
    try:
        yield
    finally:
        _tasks = before
