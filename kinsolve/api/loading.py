"""Problems and robots in Python: from files, by name, from Python values -- each read by the
validating reader a YAML file goes through, so a value is refused with the same message.

:func:`load` reads a problem file (a sheet of several parts too), :func:`robot` finds a robot as a
problem file's ``robot: NAME`` is found, :func:`robot_from_dict` builds one from the fields of a
``robots.yaml`` entry, and :func:`task_function` makes the function of a task of the registry
(``kinsolve.statics(robot, wrench=..., ...)``), whose keyword arguments are the task's fields in a
problem file.  Their values are read as a file's (:mod:`kinsolve.api.values`).
"""
from __future__ import annotations

import dataclasses
import inspect
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Iterator, Mapping, Sequence, Union

from ..model.problem import RobotOrigin
from .derived import Derivation
from .values import SOURCE, plain, source

PYTHON = RobotOrigin("python", "")


@dataclass(frozen=True)
class Robot:
    """A robot (:class:`kinsolve.model.robot.Robot`, ``model``) and where it was found (``origin``).
    Its attributes are the model's: ``name``, ``convention``, ``rows``, ``n``, ``joint_variables`` …"""

    model: Any
    origin: RobotOrigin = PYTHON
    tool: Any = None            # a tool frame that came with it (a Robotics Toolbox model's), as a tool: field

    @classmethod
    def from_dict(cls, data: Mapping[str, Any], name: str = "robot") -> "Robot":
        """A robot from the fields of a ``robots.yaml`` entry: ``{convention, links: [{joint, theta, d,
        a, alpha}, ...], parameters, title, source, units}``."""
        return robot_from_dict(data, name)

    def __getattr__(self, name: str):
        if name.startswith("_"):
            raise AttributeError(name)
        return getattr(self.model, name)

    def __repr__(self) -> str:
        return f"<Robot {self.model.name}: {self.model.n} joints, {self.model.convention.name} DH>"

    def _repr_html_(self) -> str:
        from .display import robot_html
        return robot_html(self)

    def _repr_markdown_(self) -> str:
        from .display import robot_markdown
        return robot_markdown(self)


def robot(name: str, robots: str | Path | None = None) -> Robot:
    """The robot called ``name``, looked up as the command line looks it up: each ``robots.yaml`` in the
    working folder and above it, then ``robots`` (``--robots FILE``) or the file ``KINSOLVE_ROBOTS``
    names, then the bundled library."""
    from ..io.robots import find_robot
    node = source({"robot": name}).node().child("robot")
    if not isinstance(name, str):
        raise node.error(f"expected a robot name, got {type(name).__name__}")
    model, origin = find_robot(name, Path.cwd() / SOURCE, node, robots)
    return Robot(model, origin)


def robot_from_dict(data: Mapping[str, Any], name: str = "robot") -> Robot:
    """A robot built in Python from its DH rows and fields (those of a ``robots.yaml`` entry), read and
    validated as a file's robot is; messages name the source ``<python>``.

    >>> arm = robot_from_dict({"convention": "standard", "parameters": {"a1": 1},
    ...                        "links": [{"joint": "revolute", "theta": "theta1", "d": 0, "a": "a1", "alpha": 0}]})
    >>> arm.name, arm.n, [q.name for q in arm.joint_variables]
    ('robot', 1, ['theta1'])
    """
    from ..io.robots import robot_from_node
    from ..io.fields import NAME_RE
    if not isinstance(name, str) or not NAME_RE.fullmatch(name):
        from ..errors import InputError
        raise InputError(f"robot name {name!r} must be a word (letters, digits, _)", file=SOURCE, field="name")
    return Robot(robot_from_node(name, source(data).node()), PYTHON)


@dataclass(frozen=True)
class Problem:
    """A problem, validated (``model``: :class:`kinsolve.model.problem.Problem`); :meth:`solve` derives it."""

    model: Any

    @property
    def task(self) -> str:
        return self.model.task

    @property
    def robot(self) -> Robot:
        return Robot(self.model.robot, self.model.robot_origin)

    @property
    def title(self) -> str:
        return self.model.title

    def solve(self, timeout: float | None = None) -> Derivation:
        """Derive the problem with its task's solver and check its answer key, as the command line does;
        ``timeout``: stop after that many seconds with a :class:`kinsolve.errors.TimeLimitError`, as
        ``--timeout`` does (default: no limit; where no timer can be set, as outside the main thread,
        none is kept)."""
        from ..app.pipeline import solve_problem
        from ..solvers.timelimit import within
        return Derivation(within(timeout, self.model.path, solve_problem, self.model))

    def __repr__(self) -> str:
        return f"<Problem {self.task}: {self.title}>"


@dataclass(frozen=True)
class Sheet(Sequence[Problem]):
    """A file of several parts (``tasks: [...]``): its problems in order; :meth:`solve` derives each."""

    parts: tuple[Problem, ...]

    def __getitem__(self, index):
        return self.parts[index]

    def __len__(self) -> int:
        return len(self.parts)

    def __iter__(self) -> Iterator[Problem]:
        return iter(self.parts)

    def solve(self) -> tuple[Derivation, ...]:
        return tuple(p.solve() for p in self.parts)


def load(path: str | Path, robots: str | Path | None = None) -> Union[Problem, Sheet]:
    """A problem file: a :class:`Problem`, or a :class:`Sheet` of its parts when it has ``tasks:``.
    ``robots``: a robots file, as ``--robots FILE``."""
    from ..io.problems import load_problems
    found = load_problems(path, robots=robots)
    if len(found) == 1 and not found[0].part:
        return Problem(found[0])
    return Sheet(tuple(Problem(p) for p in found))


def derive(path: str | Path, task: str, robots: str | Path | None = None, settings: Sequence[str] = (),
           **overrides) -> Derivation:
    """A problem file derived as ``task`` with the command line's options (``frame``, ``method``,
    ``rows``, ``threshold``; ``settings``: ``--set NAME=VALUE``): what ``kinsolve TASK FILE`` derives."""
    from ..app.pipeline import solve_task
    return Derivation(solve_task(path, task, robots, tuple(settings), **overrides))


def derive_files(path: str | Path, robots: str | Path | None = None,
                 settings: Sequence[str] = ()) -> tuple[Derivation, ...]:
    """Every part of a problem file derived (``kinsolve solve FILE``)."""
    from ..app.pipeline import solve_file
    return tuple(Derivation(s) for s in solve_file(path, robots, tuple(settings)))


# --- one function per task -------------------------------------------------------------------------

# the fields of a problem file that every task function takes, beside the task's own
COMMON = ("configuration", "parameters", "symbols", "expected", "tolerance", "title", "source", "description",
          "picture", "units")


def problem_of(task: str, robot: Union[str, Robot, Any], fields: Mapping[str, Any],
               robots: str | Path | None = None) -> Problem:
    """The problem a task function's arguments describe, read as a problem file of ``task`` is."""
    from ..io.problems import problems_of
    from ..model.robot import Robot as ModelRobot
    given = None
    if isinstance(robot, Robot):
        given = (robot.model, robot.origin)
    elif isinstance(robot, ModelRobot):
        given = (robot, PYTHON)
    name = robot.name if given else robot
    document = {"robot": name, "task": task, "title": f"{task} · {name}" if isinstance(name, str) else task,
                **{k: v for k, v in fields.items() if v is not None}}
    return Problem(problems_of(source(document), Path(SOURCE), robots=robots, robot=given)[0])


def task_function(task: str):
    """The function of ``task``: ``f(robot, *, <its fields>, <the common fields>, robots=None)`` ->
    the :class:`Derivation`; its docstring lists the fields, ``inspect.signature`` shows them."""
    from ..tasks import TASKS
    spec = TASKS[task]
    own = spec.fields
    required = set(spec.required)

    def solve_task(robot, /, **fields) -> Derivation:
        robots = fields.pop("robots", None)
        return problem_of(task, robot, fields, robots).solve()

    keyword = inspect.Parameter.KEYWORD_ONLY
    parameters = [inspect.Parameter("robot", inspect.Parameter.POSITIONAL_ONLY, annotation="str | Robot")]
    parameters += [inspect.Parameter(f, keyword, **({} if f in required else {"default": None}))
                   for f in own + tuple(c for c in COMMON if c not in own)]
    parameters.append(inspect.Parameter("robots", keyword, default=None))
    solve_task.__signature__ = inspect.Signature(parameters, return_annotation="Derivation")
    solve_task.__name__ = solve_task.__qualname__ = task
    solve_task.__module__ = "kinsolve"
    solve_task.__doc__ = _task_doc(task, spec)
    return solve_task


def _task_doc(task: str, spec) -> str:
    """The docstring of a task function: what the task does (its spec's docstring), and its fields."""
    about = inspect.cleandoc(spec.spec.__doc__ or "")
    own = [f"    {f.name}{'' if f.name in spec.required else ' (optional)'}: {_kind(f.type)}"
           for f in dataclasses.fields(spec.spec)]
    return "\n".join([
        f"Solve {'an' if task[0] in 'aeiou' else 'a'} {task} problem: the task ``{task}`` of a problem file, with its fields as keyword arguments.",
        "", about, "",
        "robot: a robot name (looked up as a problem file's is; ``robots``: a robots file, as --robots)"
        " or a Robot (kinsolve.robot, kinsolve.robot_from_dict).", "",
        f"The fields of {task} (written as in a problem file: text such as '30 deg', numbers, lists, mappings):",
        *own, "",
        "The fields every task takes: " + ", ".join(COMMON) + " (docs/formats.md).", "",
        "Returns the Derivation; bad input raises kinsolve.errors.InputError with the file's message."])


def _kind(annotation) -> str:
    return str(annotation).replace("typing.", "")
