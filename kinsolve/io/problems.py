"""Problem files -> validated problems: the common fields, and each task's spec from the registry.

A problem file names its robot (in a ``robots.yaml`` next to it or above it, or inline) and
its task; the fields a task reads are those of its spec type
(:mod:`kinsolve.model.tasks`, tied to the task by :mod:`kinsolve.solvers.registry`).  Every
failure is an :class:`~kinsolve.errors.InputError` that names the file, the field and the line.
"""
from __future__ import annotations

import dataclasses
from pathlib import Path

import sympy
from sympy import ImmutableMatrix

from . import yamlsource
from ..errors import InputError
from .expressions import RESERVED_NAMES
from .fields import NAME_RE, expression, matrix, numeric_values
from ..model.problem import Expected, Problem, Tolerance, Tool, Wrench
from ..model.robot import Robot
from ..model.tasks import TASK_ROWS, Method
from ..solvers.registry import TASK_FIELDS, TASKS
from .robots import find_robot, robot_from_node
from .yamlsource import Node

COMMON_FIELDS = ("title", "source", "robot", "task", "configuration", "parameters", "symbols", "expected",
                 "tolerance", "description")
PROBLEM_FIELDS = COMMON_FIELDS + TASK_FIELDS
JACOBIAN_METHODS = ("all",) + tuple(m.value for m in Method)
# the row names a file or --rows may use, and the row each one means
ROW_NAMES = {**{r: r for r in TASK_ROWS}, **{f"ω{r[1]}": r for r in TASK_ROWS[3:]},
             **{f"omega_{r[1]}": r for r in TASK_ROWS[3:]}}


def load_problems(path: str | Path, task: str | None = None) -> tuple[Problem, ...]:
    """A problem file -> its problems: one, or one per part of a ``tasks:`` list (a whole sheet).

    Fields at the top of a multi-part file are shared by every part; a part's own
    fields override them.  With ``task``, a single-task file of another task that task accepts
    (every task does) is read as a problem of ``task`` (its answer key, which belongs to its own
    task, is dropped).
    """
    source = yamlsource.load(path)
    root = source.node()
    if isinstance(root.value, dict) and "tasks" in root.value:
        shared = root.mapping(required=("tasks",), optional=PROBLEM_FIELDS,
                              what="a sheet mapping {title, robot, tasks: [...]}")
        parts = shared.pop("tasks").items(what="a list of tasks")
        if not parts:
            raise root.child("tasks").error("expected at least one task")
        return tuple(_problem(root, {**shared, **_part_fields(part)}, Path(path), part, i)
                     for i, part in enumerate(parts, start=1))
    fields = root.mapping(required=("robot", "task"), optional=PROBLEM_FIELDS,
                          what="a problem mapping {title, robot, task, ...}")
    return (_problem(root, fields, Path(path), as_task=task),)


def load_problem(path: str | Path, task: str | None = None) -> Problem:
    """A single-task problem file -> Problem (a multi-part sheet is an error here); ``task``: as
    for :func:`load_problems`."""
    problems = load_problems(path, task)
    if len(problems) != 1:
        raise InputError(f"this file holds {len(problems)} tasks; run 'kinsolve solve' on it",
                         file=str(path), field="tasks")
    return problems[0]


def _part_fields(part: Node) -> dict:
    return part.mapping(required=("task",), optional=PROBLEM_FIELDS + ("part",),
                        what="a task mapping {task, ...}")


def _problem(root: Node, fields: dict, path: Path, part_node: Node | None = None, number: int = 0,
             as_task: str | None = None) -> Problem:
    where = part_node or root
    if "robot" not in fields:
        raise where.error("missing field 'robot'")
    robot = _problem_robot(fields["robot"], path)
    task = fields["task"].value
    if task not in TASKS:
        raise fields["task"].error(f"unknown task {yamlsource.describe(task)}; expected one of {', '.join(TASKS)}")
    names = _names(robot, fields.get("symbols"), TASKS[task].symbols, fields["task"])
    context = (robot, names, robot.angles)
    read = {key: FIELD_READERS[key](node, *context) for key, node in fields.items() if key in FIELD_READERS}
    common = dict(title=fields["title"].string() if "title" in fields else path.stem,
                  path=str(path), robot=robot,
                  source=fields["source"].string() if "source" in fields else "",
                  symbols=tuple(s for s in names.values() if s not in set(robot.symbols)
                                | set(robot.joint_variables) | set(robot.joint_rates)),
                  **{k: read[k] for k in ("configuration", "parameters", "expected", "tolerance") if k in read})
    if part_node is not None:
        common["part"] = str(fields["part"].value) if "part" in fields else str(number)
    if as_task is not None and as_task != task:
        if task not in TASKS[as_task].accepts:
            raise InputError(f"the task is {task!r}; run 'kinsolve {task} {path}'", file=str(path), field="task")
        task, common["expected"] = as_task, ()
    for key in TASKS[task].required:
        if key not in read:
            raise where.error(f"task {task!r} needs the field {key!r}")
    spec = TASKS[task].spec(**{k: read[k] for k in TASKS[task].fields if k in read})
    return Problem(task=task, spec=spec, **common)


def _problem_robot(node: Node, path: Path) -> Robot:
    if isinstance(node.value, str):
        if not NAME_RE.fullmatch(node.value):
            raise node.error(f"expected a robot name or an inline robot mapping, got {yamlsource.describe(node.value)}")
        return find_robot(node.value, path, node)
    if isinstance(node.value, dict):
        return robot_from_node("inline", node)
    raise node.error(f"expected a robot name or an inline robot mapping, got {yamlsource.describe(node.value)}")


def _names(robot: Robot, symbols_node: Node | None, task_symbols=(), task_node=None) -> dict[str, sympy.Symbol]:
    names = {s.name: s for s in (*robot.symbols, *robot.joint_variables, *robot.joint_rates)}
    for name in task_symbols:
        if name in names:
            raise task_node.error(f"the robot's symbol {name!r} clashes with a symbol this task introduces")
        names[name] = sympy.Symbol(name)
    if symbols_node is not None:
        for child in symbols_node.items(what="a list of symbol names"):
            name = child.value
            if not isinstance(name, str) or not NAME_RE.fullmatch(name) or name in RESERVED_NAMES \
                    or name.startswith("_"):
                raise child.error(f"expected a symbol name (a word such as f2x), got {yamlsource.describe(name)}")
            if name in names:
                raise child.error(f"symbol {name!r} is already defined by the robot")
            names[name] = sympy.Symbol(name)
    return names


def _configuration(node: Node, robot: Robot) -> dict:
    variables = robot.joint_variables
    if isinstance(node.value, list):
        items = node.items(len(variables), what=f"a list of joint values ({', '.join(v.name for v in variables)})")
        pairs = list(zip(variables, items))
    else:
        fields = node.mapping(required=tuple(v.name for v in variables),
                              what="a mapping joint variable -> value")
        pairs = [(v, fields[v.name]) for v in variables]
    return {q: expression(child, {}, angle=robot.is_angle(q)) for q, child in pairs}


def _wrench(node: Node, robot: Robot, names) -> Wrench:
    fields = node.mapping(required=("frame", "force", "moment"), what="a wrench {frame, force, moment}")
    return Wrench(fields["frame"].integer(0, robot.n),
                  matrix(fields["force"], names, (3, 1)), matrix(fields["moment"], names, (3, 1)))


ROTATION_TOLERANCE = 1e-9


def improper_rotation(rotation) -> str | None:
    """Why a constant 3x3 matrix is not a proper rotation (None: it is one, or it has symbols).

    A rotation is orthonormal (R·Rᵀ = I) and keeps the handedness of the frame (det R = +1);
    an orthonormal matrix with det R = -1 is a reflection, which would flip the sign of every
    moment and angular velocity through the tool.

    >>> improper_rotation(sympy.Matrix([[1, 0, 0], [0, 0, 1], [0, 1, 0]]))[:40]
    'the rotation is a reflection (det R = -1'
    >>> improper_rotation(sympy.eye(3)) is None
    True
    """
    residue = rotation * rotation.T - sympy.eye(3)
    if residue.free_symbols:
        return None
    if max(abs(float(x)) for x in residue) > ROTATION_TOLERANCE:
        return "the rotation is not orthonormal (R·Rᵀ ≠ I): its rows must be unit vectors at right angles"
    det = float(rotation.det())
    if abs(det - 1) > ROTATION_TOLERANCE:
        return (f"the rotation is a reflection (det R = {det:.6g}, a rotation has det R = +1): "
                "swap the sign of one column (or of one row) to make it a proper rotation")
    return None


def _tool(node: Node, robot: Robot, names) -> Tool:
    fields = node.mapping(required=("frame", "position"), optional=("rotation",),
                          what="a tool {frame, position, rotation}")
    rotation = ImmutableMatrix.eye(3)
    if "rotation" in fields:
        rotation = matrix(fields["rotation"], names, (3, 3))
        wrong = improper_rotation(rotation)
        if wrong:
            raise fields["rotation"].error(wrong)
    return Tool(fields["frame"].integer(0, robot.n), matrix(fields["position"], names, (3, 1)), rotation)


def _tolerance(node: Node) -> Tolerance:
    if isinstance(node.value, dict):
        fields = node.mapping(optional=("relative", "absolute"), what="a tolerance {relative, absolute}")
        values = {k: v.number() for k, v in fields.items()}
    else:
        values = {"relative": node.number()}
    for key, value in values.items():
        if not 0 <= value < 1:
            raise node.error(f"{key} tolerance must be a number in [0, 1), got {value}")
    return Tolerance(**values)


def _expected(node: Node, names, joint_angles) -> tuple[Expected, ...]:
    items = []
    for key, child in node.mapping(optional=tuple(node.value) if isinstance(node.value, dict) else (),
                                   what="a mapping result name -> expected value").items():
        if not isinstance(key, str) or not NAME_RE.fullmatch(key):
            raise child.error(f"expected a result name, got {key!r}")
        value = matrix(child, names, joint_angles=joint_angles)
        items.append(Expected(key, value, yamlsource.field_name(child.path),
                              child.source.line(child.path)))
    return tuple(items)


def _parameters(node: Node, robot: Robot, names, joint_angles) -> tuple:
    known = {s.name: s for s in robot.symbols}
    return tuple(numeric_values(node, known, "a parameter of the robot").items())


def _joint_velocities(node: Node, robot: Robot, names, joint_angles) -> tuple:
    """Joint rates: a mapping {dtheta1: 0.5, dd3: 0.1} naming every joint, or a list in joint order."""
    rates = robot.joint_rates
    if isinstance(node.value, list):
        items = node.items(len(rates), what=f"a list of joint rates ({', '.join(r.name for r in rates)})")
        pairs = list(zip(rates, items))
    else:
        fields = node.mapping(required=tuple(r.name for r in rates), what="a mapping joint rate -> value")
        pairs = [(r, fields[r.name]) for r in rates]
    return tuple((r, expression(child, {})) for r, child in pairs)


def _base_velocity(node: Node, robot: Robot, names, joint_angles) -> tuple:
    fields = node.mapping(optional=("omega", "v"), what="a base velocity {omega, v} in frame 0")
    zero = ImmutableMatrix.zeros(3, 1)
    return tuple(matrix(fields[k], names, (3, 1)) if k in fields else zero for k in ("omega", "v"))


def _method(node: Node, *context) -> Method | None:
    """A Jacobian method; ``all`` is None (every method)."""
    if node.value not in JACOBIAN_METHODS:
        raise node.error(f"expected one of {', '.join(JACOBIAN_METHODS)}, got {yamlsource.describe(node.value)}")
    return method_of(node.value)


def method_of(name: str) -> Method | None:
    """``all`` -> None (every method), else the Method."""
    return None if name == "all" else Method(name)


def _rows(node: Node, *context) -> tuple[str, ...]:
    items = node.items(what="a list of task-space rows (vx, vy, vz, wx, wy, wz)")
    rows = []
    for child in items:
        if child.value not in ROW_NAMES:
            raise child.error(f"expected one of vx, vy, vz, wx, wy, wz, got {yamlsource.describe(child.value)}")
        if ROW_NAMES[child.value] in rows:
            raise child.error(f"row {child.value} is named twice")
        rows.append(ROW_NAMES[child.value])
    if not rows:
        raise node.error("expected at least one row")
    return tuple(rows)                   # in the user's order: cartesian_velocity follows it


def _positive(node: Node, *context) -> float:
    value = node.number()
    if not value > 0:
        raise node.error(f"expected a positive number, got {value}")
    return value


# field -> reader(node, robot, names, joint_angles); a field without a reader is only validated
FIELD_READERS = {
    "configuration": lambda node, robot, names, ja: tuple(_configuration(node, robot).items()),
    "parameters": _parameters,
    "wrench": lambda node, robot, names, ja: _wrench(node, robot, names),
    "tool": lambda node, robot, names, ja: _tool(node, robot, names),
    "tolerance": lambda node, robot, names, ja: _tolerance(node),
    "expected": lambda node, robot, names, ja: _expected(node, names, ja),
    "frame": lambda node, robot, names, ja: node.integer(0, robot.n),
    "joint_velocities": _joint_velocities,
    "base_velocity": _base_velocity,
    "method": _method,
    "rows": _rows,
    "cartesian_velocity": lambda node, robot, names, ja: matrix(node, names),
    "threshold": _positive,
    "damping": _positive,
}


def apply_overrides(problem: Problem, **overrides) -> Problem:
    """The problem with command-line options (``frame``, ``method``, ``rows``, ``threshold``) applied to
    its spec."""
    changes = {k: v for k, v in overrides.items() if v is not None}
    where = dict(file=problem.path)
    if "rows" in changes:
        names = [r.strip() for r in changes["rows"].split(",") if r.strip()]
        bad = [r for r in names if r not in ROW_NAMES]
        if bad or not names or len({ROW_NAMES[r] for r in names}) != len(names):
            raise InputError(f"expected distinct rows from vx, vy, vz, wx, wy, wz separated by commas, "
                             f"got {changes['rows']!r}", field="--rows", **where)
        changes["rows"] = tuple(ROW_NAMES[r] for r in names)
    if "threshold" in changes and not changes["threshold"] > 0:
        raise InputError(f"expected a positive number, got {changes['threshold']}", field="--threshold", **where)
    if "frame" in changes and not 0 <= changes["frame"] <= problem.robot.n:
        raise InputError(f"frame {changes['frame']} is out of range 0..{problem.robot.n}", field="--frame", **where)
    if "method" in changes:
        if changes["method"] not in JACOBIAN_METHODS:
            raise InputError(f"expected one of {', '.join(JACOBIAN_METHODS)}, got {changes['method']!r}",
                             field="--method", **where)
        changes["method"] = method_of(changes["method"])
    if not changes:
        return problem
    return dataclasses.replace(problem, spec=dataclasses.replace(problem.spec, **changes))
