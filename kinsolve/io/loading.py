"""YAML -> validated model: robots (``robots.yaml``) and problems, with clear errors.

Every failure is an :class:`~kinsolve.errors.InputError` that names the file,
the field and the line.  Expression text goes through the project's own
whitelist parser (:mod:`kinsolve.io.expressions`), never through ``eval`` or
``sympify``.
"""
from __future__ import annotations

import dataclasses
import re
from pathlib import Path
from typing import Mapping

import sympy
from sympy import ImmutableMatrix

from . import yamlsource
from ..errors import ExpressionError, InputError
from ..symbolic.constants import ConstantAngle, with_atoms
from .expressions import RESERVED_NAMES, identifiers, parse_angle, parse_expression
from ..model.robot import CONVENTIONS, JOINT_TYPES, DHRow, JointFieldError, Robot, joint_variable, rate_scale
from ..model.problem import Expected, Problem, Tolerance, Tool, Wrench
from ..solvers.registry import SOLVER_SYMBOLS, TASKS
from .yamlsource import Node

ROBOT_FIELDS = ("title", "source", "convention", "links", "parameters", "description")
ROW_FIELDS = ("joint", "theta", "d", "a", "alpha")
PROBLEM_FIELDS = ("title", "source", "robot", "task", "configuration", "parameters", "symbols",
                  "wrench", "tool", "expected", "tolerance", "description", "frame", "joint_velocities",
                  "base_velocity", "method", "rows", "cartesian_velocity", "threshold", "damping")
JACOBIAN_METHODS = ("all", "velocity", "force", "geometric")
NAME_RE = re.compile(r"[A-Za-z][A-Za-z0-9_]*")


# --- expressions in fields -------------------------------------------------------------------

def expression(node: Node, names: Mapping[str, sympy.Basic], *, angle: bool = False,
               joint_angles: Mapping[int, sympy.Symbol] | None = None) -> sympy.Expr:
    """Parse one field's value as an (angle) expression; errors name the field."""
    parse = parse_angle if angle else parse_expression
    try:
        return parse(node.value, names, joint_angles=joint_angles)
    except ExpressionError as exc:
        raise node.error(exc.what) from None


def matrix(node: Node, names, shape: tuple[int, int] | None = None, **kw) -> ImmutableMatrix:
    """A scalar, list or list of lists of expressions; ``shape`` (rows, cols) is enforced if given."""
    value = node.value
    if isinstance(value, list) and value and all(isinstance(v, list) for v in value):
        rows = [[expression(c, names, **kw) for c in r.items()] for r in node.items()]
        if len({len(r) for r in rows}) != 1:
            raise node.error("rows of a matrix must have the same length")
        m = ImmutableMatrix(rows)
    elif isinstance(value, list):
        m = ImmutableMatrix([expression(c, names, **kw) for c in node.items()])
    else:
        m = ImmutableMatrix([[expression(node, names, **kw)]])
    if shape is not None and m.shape != shape:
        want = f"a vector of {shape[0]} entries" if shape[1] == 1 else f"a {shape[0]}x{shape[1]} matrix"
        raise node.error(f"expected {want}, got shape {m.shape[0]}x{m.shape[1]}")
    if not m:
        raise node.error("expected at least one entry")
    return m


# --- robots ----------------------------------------------------------------------------------

def _row(node: Node, index: int, parameter_names: dict, variables: frozenset) -> DHRow:
    """One DH row; ``variables`` are the names of every row's joint variable (theta<i>, d<i>)."""
    fields = node.mapping(required=ROW_FIELDS, what="a DH row {joint, theta, d, a, alpha}")
    joint = fields["joint"].value
    if joint not in JOINT_TYPES:
        raise fields["joint"].error(f"expected one of {', '.join(JOINT_TYPES)}, got {yamlsource.describe(joint)}")
    q = joint_variable(index, joint)
    own = {"revolute": "theta", "prismatic": "d"}.get(joint)
    values = {}
    for name in ("theta", "d", "a", "alpha"):
        field = fields[name]
        names = dict(parameter_names)
        for ident in _identifiers(field):
            if ident in names or ident in RESERVED_NAMES:
                continue
            if q is not None and ident == q.name:
                if name != own:
                    raise field.error(f"the joint variable {q.name} belongs in the {own} field")
                names[ident] = q
            elif ident in variables or re.fullmatch(r"theta\d+", ident):
                raise field.error(f"{ident!r} is " + ("another row's joint variable" if ident in variables
                                                       else "the name of a joint angle") + f"; row {index} is "
                                  f"{joint}" + (f" with variable {q.name}" if q else ""))
            else:
                parameter_names[ident] = names[ident] = sympy.Symbol(ident)
        values[name] = expression(field, names, angle=name in ("theta", "alpha"))
    if q is not None and q not in values[own].free_symbols:
        raise fields[own].error(f"row {index} is {joint}: this field must contain its joint variable "
                                f"{q.name} (optionally with an offset, e.g. '{q.name} - 90 deg')")
    if q is not None:
        try:
            rate_scale(values[own], q)
        except JointFieldError as exc:
            raise fields[own].error(f"row {index} is {joint}: {exc.what}; write its {own} as k*{q.name} + c "
                                    f"with a non-zero number k and a constant c (e.g. '{q.name}', "
                                    f"'-{q.name}', '2*{q.name} + 90 deg')") from None
    return DHRow(joint, **values)


def _identifiers(node: Node) -> tuple[str, ...]:
    if not isinstance(node.value, str):
        return ()
    try:
        return identifiers(node.value)
    except ExpressionError as exc:
        raise node.error(exc.what) from None


def robot_from_node(name: str, node: Node) -> Robot:
    """One robot mapping -> Robot (the name is its key in robots.yaml, or 'inline')."""
    rows, convention, options = _robot_spec(name, node)
    return Robot.from_rows(name, convention, rows, **options)


def _robot_spec(name: str, node: Node) -> tuple[list, str, dict]:
    """A robot mapping validated and parsed: (rows, convention, options), nothing resolved yet."""
    fields = node.mapping(required=("convention", "links"), optional=ROBOT_FIELDS,
                          what="a robot mapping {title, convention, links, parameters}")
    convention = fields["convention"].value
    if convention not in CONVENTIONS:
        raise fields["convention"].error(f"expected one of {', '.join(CONVENTIONS)}, got "
                                         f"{yamlsource.describe(convention)}")
    rows_nodes = fields["links"].items(what="a list of DH rows")
    if not rows_nodes:
        raise fields["links"].error("a robot needs at least one row")
    parameter_names: dict = {}
    variables = frozenset(q.name for i, r in enumerate(rows_nodes, start=1) if isinstance(r.value, dict)
                          for q in [joint_variable(i, r.value.get("joint"))] if q is not None)
    rows = [_row(r, i, parameter_names, variables) for i, r in enumerate(rows_nodes, start=1)]
    if not any(r.joint != "fixed" for r in rows):
        raise fields["links"].error("a robot needs at least one revolute or prismatic joint")
    parameters = {}
    if "parameters" in fields:
        parameters = numeric_values(fields["parameters"], parameter_names, "a parameter of this robot")
    title = fields["title"].string() if "title" in fields else name
    source = fields["source"].string() if "source" in fields else ""
    return rows, convention, dict(title=title, parameters=parameters, source=source)


def numeric_values(node: Node, known: Mapping[str, sympy.Symbol], what: str) -> dict:
    """{symbol: exact number} from a mapping name -> number or constant expression."""
    if not isinstance(node.value, dict):
        raise node.error(f"expected a mapping name -> value, got {yamlsource.describe(node.value)}")
    result = {}
    for key in node.value:
        child = node.child(key)
        if key not in known:
            choices = ", ".join(sorted(known)) or "none"
            raise child.error(f"unknown symbol {key!r}: expected {what} ({choices})")
        result[known[key]] = expression(child, {})
    return result


def load_robots(path: str | Path, only: str | None = None) -> dict[str, Robot]:
    """The robots of a robots.yaml file; with ``only``, just that one is read (the others map to None).

    The file as a whole is always valid YAML without duplicate keys; a broken entry of
    another robot is reported when that robot is used (or listed with ``kinsolve robots``).
    """
    source = yamlsource.load(path)
    root = source.node()
    if not isinstance(root.value, dict) or not root.value:
        raise root.error("expected a mapping of robot names to robots")
    robots = {}
    for name, node in root.mapping(optional=tuple(root.value)).items():
        if not isinstance(name, str) or not NAME_RE.fullmatch(name):
            raise node.error(f"robot name {name!r} must be a word (letters, digits, _)")
        if only is None or name == only:
            rows, convention, options = _robot_spec(name, node)
            robots[name] = Robot.from_rows(name, convention, rows, **options)
        else:
            robots[name] = None
    return robots


def find_robot(name: str, problem_file: Path, node: Node) -> Robot:
    """The robot called ``name`` in the robots.yaml next to the problem or in a parent folder."""
    searched = []
    for folder in [problem_file.resolve().parent, *problem_file.resolve().parents]:
        candidate = folder / "robots.yaml"
        if candidate.is_file():
            robots = load_robots(candidate, only=name)
            searched.append((candidate, robots))
            if name in robots:
                return robots[name]
    if not searched:
        raise node.error(f"unknown robot {name!r}: no robots.yaml next to the problem or above it")
    known = sorted({n for _, r in searched for n in r})
    raise node.error(f"unknown robot {name!r}; known robots: {', '.join(known)}")


# --- problems --------------------------------------------------------------------------------

def load_problems(path: str | Path) -> tuple[Problem, ...]:
    """A problem file -> its problems: one, or one per part of a ``tasks:`` list (a whole sheet).

    Fields at the top of a multi-part file are shared by every part; a part's own
    fields override them.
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
    return (_problem(root, fields, Path(path)),)


def load_problem(path: str | Path) -> Problem:
    """A single-task problem file -> Problem (a multi-part sheet is an error here)."""
    problems = load_problems(path)
    if len(problems) != 1:
        raise InputError(f"this file holds {len(problems)} tasks; run 'kinsolve solve' on it",
                         file=str(path), field="tasks")
    return problems[0]


def _part_fields(part: Node) -> dict:
    return part.mapping(required=("task",), optional=PROBLEM_FIELDS + ("part",),
                        what="a task mapping {task, ...}")


def _problem(root: Node, fields: dict, path: Path, part_node: Node | None = None, number: int = 0) -> Problem:
    where = part_node or root
    if "robot" not in fields:
        raise where.error("missing field 'robot'")
    robot = _problem_robot(fields["robot"], path)
    task = fields["task"].value
    if task not in TASKS:
        raise fields["task"].error(f"unknown task {yamlsource.describe(task)}; expected one of {', '.join(TASKS)}")
    names = _names(robot, fields.get("symbols"), SOLVER_SYMBOLS.get(task, ()), fields["task"])
    context = (robot, names, {int(q.name[5:]): q for q in robot.joint_variables if q.name.startswith("theta")})
    problem = dict(title=fields["title"].string() if "title" in fields else path.stem,
                   path=str(path), robot=robot, task=task,
                   source=fields["source"].string() if "source" in fields else "",
                   symbols=tuple(s for s in names.values() if s not in set(robot.symbols)
                                 | set(robot.joint_variables) | set(robot.joint_rates)
                                 and not isinstance(s, ConstantAngle)))
    if part_node is not None:
        problem["part"] = str(fields["part"].value) if "part" in fields else str(number)
    for key, node in fields.items():
        if key in FIELD_READERS:
            problem[key] = FIELD_READERS[key](node, *context)
    for key in TASK_NEEDS.get(task, ()):
        if key not in fields:
            raise where.error(f"task {task!r} needs the field {key!r}")
    return Problem(**problem)


def _problem_robot(node: Node, path: Path) -> Robot:
    if isinstance(node.value, str):
        if not NAME_RE.fullmatch(node.value):
            raise node.error(f"expected a robot name or an inline robot mapping, got {yamlsource.describe(node.value)}")
        return find_robot(node.value, path, node)
    if isinstance(node.value, dict):
        return robot_from_node("inline", node)
    raise node.error(f"expected a robot name or an inline robot mapping, got {yamlsource.describe(node.value)}")


def _names(robot: Robot, symbols_node: Node | None, task_symbols=(), task_node=None) -> dict[str, sympy.Symbol]:
    names = {s.name: s for s in (*robot.symbols, *robot.joint_variables, *robot.joint_rates,
                                 *(c.symbol for c in robot.constants))}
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
    return {q: expression(child, {}, angle=q.name.startswith("theta")) for q, child in pairs}


def _wrench(node: Node, robot: Robot, names) -> Wrench:
    fields = node.mapping(required=("frame", "force", "moment"), what="a wrench {frame, force, moment}")
    return Wrench(fields["frame"].integer(0, robot.n),
                  matrix(fields["force"], names, (3, 1)), matrix(fields["moment"], names, (3, 1)))


def _tool(node: Node, robot: Robot, names) -> Tool:
    fields = node.mapping(required=("frame", "position"), optional=("rotation",),
                          what="a tool {frame, position, rotation}")
    rotation = ImmutableMatrix.eye(3)
    if "rotation" in fields:
        rotation = matrix(fields["rotation"], names, (3, 3))
        residue = (rotation * rotation.T - sympy.eye(3))
        if not residue.free_symbols and max(abs(float(x)) for x in residue) > 1e-9:
            raise fields["rotation"].error("the rotation is not orthonormal (R·Rᵀ ≠ I)")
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
        value = ImmutableMatrix(with_atoms(matrix(child, names, joint_angles=joint_angles),
                                           [s for s in names.values() if isinstance(s, ConstantAngle)]))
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


def _method(node: Node, *context) -> str:
    if node.value not in JACOBIAN_METHODS:
        raise node.error(f"expected one of {', '.join(JACOBIAN_METHODS)}, got {yamlsource.describe(node.value)}")
    return node.value


ROW_NAMES = {"vx": "vx", "vy": "vy", "vz": "vz", "wx": "wx", "wy": "wy", "wz": "wz",
             "ωx": "wx", "ωy": "wy", "ωz": "wz", "omega_x": "wx", "omega_y": "wy", "omega_z": "wz"}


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
# task -> the fields it cannot do without
TASK_NEEDS = {"statics": ("wrench",), "inverse": ("cartesian_velocity",)}


# a command may run on a problem file of another task that carries what it needs
RETASKABLE = {"singularity": ("jacobian", "velocity", "inverse"), "jacobian": ("velocity", "singularity", "inverse"),
              "velocity": ("jacobian", "singularity", "inverse")}


def retask(problem: Problem, task: str) -> Problem:
    """The problem's arm and data under another task; its answer key belongs to its own task and is dropped."""
    if problem.task not in RETASKABLE.get(task, ()):
        raise InputError(f"the task is {problem.task!r}; run 'kinsolve {problem.task} {problem.path}'",
                         file=problem.path, field="task")
    return dataclasses.replace(problem, task=task, expected=())


def apply_overrides(problem: Problem, **overrides) -> Problem:
    """The problem with command-line options (``frame``, ``method``, ``rows``, ``threshold``) applied."""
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
    if "method" in changes and changes["method"] not in JACOBIAN_METHODS:
        raise InputError(f"expected one of {', '.join(JACOBIAN_METHODS)}, got {changes['method']!r}",
                         field="--method", **where)
    return dataclasses.replace(problem, **changes) if changes else problem
