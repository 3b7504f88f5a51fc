"""Problem files -> validated problems: the common fields, and each task's spec from the registry.

A problem file names its robot (in a ``robots.yaml`` next to it or above it, or inline) and
its task; the fields a task reads are those of its spec type
(:mod:`kinsolve.model.tasks`, tied to the task by the registry, :mod:`kinsolve.tasks`).  Every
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
from .fields import NAME_RE, expression, matrix, numeric_values, units_field, writes_decimals
from ..model.problem import Document, Expected, Problem, RobotOrigin, Tolerance, Tool, Wrench
from ..model.inertia import GRAVITY_SYMBOL
from ..model.joints import ORDER_WORDS, ORDERS, JointSymbol
from ..model.robot import Robot
from ..symbolic.constants import ConstantAngle, with_atoms
from ..model.tasks import TASK_ROWS, Method
from ..tasks import TASKS, all_task_fields
from .robots import find_robot, robot_from_node
from .yamlsource import Node

COMMON_FIELDS = ("title", "source", "robot", "task", "configuration", "parameters", "symbols", "expected",
                 "tolerance", "description", "picture", "units")


def problem_fields() -> tuple[str, ...]:
    """Every field a problem mapping may have: the common ones and those of every registered task."""
    return COMMON_FIELDS + all_task_fields()


JACOBIAN_METHODS = ("all",) + tuple(m.value for m in Method)
# the row names a file or --rows may use, and the row each one means
ROW_NAMES = {**{r: r for r in TASK_ROWS}, **{f"ω{r[1]}": r for r in TASK_ROWS[3:]},
             **{f"omega_{r[1]}": r for r in TASK_ROWS[3:]}}


def load_problems(path: str | Path, task: str | None = None,
                  robots: str | Path | None = None) -> tuple[Problem, ...]:
    """A problem file -> its problems: one, or one per part of a ``tasks:`` list (a whole sheet).

    Fields at the top of a multi-part file are shared by every part; a part's own
    fields override them.  With ``task``, a single-task file of another task that task accepts
    (every task does) is read as a problem of ``task`` (its answer key, which belongs to its own
    task, is dropped). ``robots``: the file of ``--robots`` (:func:`kinsolve.io.robots.libraries`,
    the lookup order).
    """
    return problems_of(yamlsource.load(path), Path(path), task, robots)


def problems_from_text(text: str, path: str | Path, robots: str | Path | None = None) -> tuple[Problem, ...]:
    """A problem file's text -> its problems, as :func:`load_problems` reads the file ``path`` (its robot
    looked up from the folder of ``path``)."""
    return problems_of(yamlsource.loads(text, str(path)), Path(path), None, robots)


def problems_of(source: yamlsource.Source, path: Path, task: str | None = None,
                robots: str | Path | None = None, robot: tuple[Robot, RobotOrigin] | None = None
                ) -> tuple[Problem, ...]:
    """The problems of a loaded document (:func:`load_problems`), which may also be a mapping built in
    Python (its source named ``<python>``); ``path``: where its robot is looked up from; ``robot``: the
    robot, and where it came from, in place of the one its ``robot`` field names."""
    root = source.node()
    if isinstance(root.value, dict) and "tasks" in root.value:
        _misplaced(root, problem_fields() + ("tasks",))
        shared = root.mapping(required=("tasks",), optional=problem_fields(),
                              what="a sheet mapping {title, robot, tasks: [...]}")
        parts = shared.pop("tasks").items(what="a list of tasks")
        if not parts:
            raise root.child("tasks").error("expected at least one task")
        document = _document(shared, Path(path))
        problems = []
        for i, part in enumerate(parts, start=1):
            own = _part_fields(part)
            problem = _problem(root, {**shared, **own}, Path(path), part, i, robots=robots, robot=robot)
            problems.append(dataclasses.replace(problem, document=document, own_title="title" in own))
        return tuple(problems)
    fields = task_fields(root, required=("robot", "task"), what="a problem mapping {title, robot, task, ...}")
    problem = _problem(root, fields, Path(path), as_task=task, robots=robots, robot=robot)
    return (dataclasses.replace(problem, document=_document(fields, Path(path))),)


def _document(fields: dict, path: Path) -> Document:
    """The file's own title (else its name), preface and source."""
    text = {k: fields[k].string() if k in fields else "" for k in ("title", "description", "source")}
    return Document(text["title"] or path.stem, text["description"], text["source"])


# the fields of a field that is a mapping: a child written at the level of its parent is named as such
NESTED_FIELDS = {"wrench": ("frame", "force", "moment"), "tool": ("frame", "position", "rotation"),
                 "base_velocity": ("omega", "v"), "tolerance": ("relative", "absolute")}


def task_fields(node: Node, required: tuple, what: str, extra: tuple = ()) -> dict:
    """The fields of a problem mapping, checked against those of its task (the common fields and the
    task's spec fields): a misspelt task or field gets a 'did you mean', a field of another task or a
    child of ``wrench:`` written at the top is named as such."""
    task = node.value.get("task") if isinstance(node.value, dict) else None
    if isinstance(node.value, dict) and "task" in node.value and task not in TASKS:
        raise node.child("task").error(yamlsource.unknown("task", task, TASKS))
    allowed = COMMON_FIELDS + (TASKS[task].fields if task in TASKS else all_task_fields()) + extra
    _misplaced(node, allowed)
    if task in TASKS and isinstance(node.value, dict):
        for key in node.value:
            if key in all_task_fields() and key not in allowed:
                others = [t for t in TASKS if key in TASKS[t].fields]
                raise node.child(key).error(f"field {key!r} is not read by task {task!r} (it belongs to "
                                            f"{', '.join(others)}); fields of {task}: "
                                            f"{', '.join(dict.fromkeys(allowed))}")
    return node.mapping(required=required, optional=allowed, what=what)


def _misplaced(node: Node, allowed: tuple) -> None:
    """Refuse a child of a mapping field (``force`` of ``wrench:``) written beside it: not indented."""
    if not isinstance(node.value, dict):
        return
    for key in node.value:
        if key in allowed:
            continue
        for parent, children in NESTED_FIELDS.items():
            if key in children and parent in allowed:
                how = "indent it under " if parent in node.value else "write it indented under "
                raise node.child(key).error(f"{key!r} looks like a field of '{parent}:' ({parent}: "
                                            f"{{{', '.join(children)}}}) — {how}{parent}")


def load_problem(path: str | Path, task: str | None = None, robots: str | Path | None = None) -> Problem:
    """A single-task problem file -> Problem (a multi-part sheet is an error here); ``task``: as
    for :func:`load_problems`."""
    problems = load_problems(path, task, robots)
    if len(problems) != 1:
        raise InputError(f"this file holds {len(problems)} tasks; run 'kinsolve solve' on it",
                         file=str(path), field="tasks")
    return problems[0]


def _part_fields(part: Node) -> dict:
    return task_fields(part, required=("task",), what="a task mapping {task, ...}", extra=("part",))


def _problem(root: Node, fields: dict, path: Path, part_node: Node | None = None, number: int = 0,
             as_task: str | None = None, robots: str | Path | None = None,
             robot: tuple[Robot, RobotOrigin] | None = None) -> Problem:
    where = part_node or root
    if "robot" not in fields and robot is None:
        raise where.error("missing field 'robot'")
    robot, origin = robot or _problem_robot(fields["robot"], path, robots)
    if not robot.decimals and writes_decimals({k: node.value for k, node in fields.items()}):
        robot = dataclasses.replace(robot, decimals=True)     # the problem writes decimals: so do its results
    if "units" in fields:
        robot = dataclasses.replace(robot, units=units_field(fields["units"]))   # the problem's, for its robot
    task = fields["task"].value
    if task not in TASKS:
        raise fields["task"].error(yamlsource.unknown("task", task, TASKS))
    names = _names(robot, fields.get("symbols"), TASKS[task].symbols, fields["task"],
                   order=TASKS[task].spec.joint_order)
    if "gravity" in TASKS[task].fields and robot.has_inertia and ("gravity" in fields or getattr(TASKS[task].spec, "default_gravity", False)):
        names.setdefault(GRAVITY_SYMBOL.name, GRAVITY_SYMBOL)      # the default gravity's g, given a value below
    context = (robot, names, robot.angles)
    readers = {**FIELD_READERS, **dict(TASKS[task].readers)}
    read = {key: readers[key](node, *context) for key, node in fields.items() if key in readers}
    _check_wrench(read, fields, robot)
    common = dict(title=fields["title"].string() if "title" in fields else path.stem,
                  path=str(path), robot=robot, robot_origin=origin,
                  source=fields["source"].string() if "source" in fields else "",
                  description=fields["description"].string() if "description" in fields else "",
                  symbols=tuple(s for s in names.values() if s not in set(robot.symbols)
                                and not isinstance(s, (ConstantAngle, JointSymbol))),
                  **{k: read[k] for k in ("configuration", "parameters", "expected", "tolerance", "picture")
                     if k in read})
    if part_node is not None:
        common["part"] = str(fields["part"].value) if "part" in fields else str(number)
    if as_task is not None and as_task != task:
        if not TASKS[as_task].accepts(task):
            raise InputError(f"the task is {task!r}; run 'kinsolve {task} {path}'", file=str(path), field="task")
        task, common["expected"] = as_task, ()
    for key in TASKS[task].required:
        if key not in read:
            raise where.error(f"task {task!r} needs the field {key!r}")
    spec = TASKS[task].spec(**{k: read[k] for k in TASKS[task].fields if k in read})
    return Problem(task=task, spec=spec, **common)


def _problem_robot(node: Node, path: Path, robots: str | Path | None) -> tuple[Robot, RobotOrigin]:
    if isinstance(node.value, str):
        if not NAME_RE.fullmatch(node.value):
            raise node.error(f"expected a robot name or an inline robot mapping, got {yamlsource.describe(node.value)}")
        return find_robot(node.value, path, node, robots)
    if isinstance(node.value, dict):
        return robot_from_node("inline", node), RobotOrigin("inline", str(path))
    raise node.error(f"expected a robot name or an inline robot mapping, got {yamlsource.describe(node.value)}")


def _names(robot: Robot, symbols_node: Node | None, task_symbols=(), task_node=None,
           order: int = 1) -> dict[str, sympy.Symbol]:
    """The names a problem's expressions may use: the robot's symbols, its joints' symbols up to the
    derivative ``order`` of the task (the variables; from 1 the rates, ``dtheta1``; from 2 the
    accelerations, ``ddtheta1``), the task's own symbols and those declared under ``symbols:``."""
    joints = (q for k in range(order + 1) for q in robot.joint_symbols(k))
    names = {s.name: s for s in (*robot.symbols, *joints, *(c.symbol for c in robot.constants))}
    beyond = {q.name: ORDER_WORDS[k] for k in ORDERS[order + 1:] for q in robot.joint_symbols(k)}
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
            if name in beyond:
                raise child.error(f"{name!r} is the robot's {beyond[name]}; this task's expressions have no "
                                  f"{beyond[name]}s")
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


def _wrench_frame(node: Node, robot: Robot) -> int:
    """A wrench's frame: a frame number 0..n, or ``tool`` (the tool frame, numbered n + 1)."""
    tool = robot.n + 1
    if node.value == "tool" or node.value == tool:
        return tool
    if isinstance(node.value, bool) or not isinstance(node.value, int) or not 0 <= node.value <= robot.n:
        raise node.error(f"expected the frame the wrench is given in: a frame number of the robot, 0..{robot.n}, "
                         f"or 'tool' for the tool point (the tool frame, {tool}: the problem's tool gives it), "
                         f"got {yamlsource.describe(node.value)}")
    return node.value


def _wrench(node: Node, robot: Robot, names) -> Wrench:
    fields = node.mapping(required=("frame", "force", "moment"), what="a wrench {frame, force, moment}")
    return Wrench(_wrench_frame(fields["frame"], robot), matrix(fields["force"], names, (3, 1), declare=True),
                  matrix(fields["moment"], names, (3, 1), declare=True))


def _check_wrench(read: dict, fields: dict, robot: Robot) -> None:
    """A wrench at the tool point needs the tool."""
    if "wrench" in read and read["wrench"].frame == robot.n + 1 and "tool" not in read:
        raise fields["wrench"].child("frame").error(
            "a wrench at the tool point (frame: tool) needs the problem's tool: give tool: {frame, position, "
            "rotation}, or a frame number of the robot (0.." + str(robot.n) + ")")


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
    return Tool(fields["frame"].integer(0, robot.n), matrix(fields["position"], names, (3, 1), declare=True),
                rotation)


def _picture(node: Node, robot: Robot) -> tuple:
    """``picture: {configuration: …}``: the joint values the problem's pictures show, where the
    problem itself gives none (a symbolic problem); the same forms as ``configuration``."""
    fields = node.mapping(required=("configuration",), what="a picture mapping {configuration}")
    return tuple(_configuration(fields["configuration"], robot).items())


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
        value = ImmutableMatrix(with_atoms(matrix(child, names, joint_angles=joint_angles, declare=True),
                                           [s for s in names.values() if isinstance(s, ConstantAngle)]))
        items.append(Expected(key, value, yamlsource.field_name(child.path),
                              child.source.line(child.path)))
    return tuple(items)


def _parameters(node: Node, robot: Robot, names, joint_angles) -> tuple:
    known = {s.name: s for s in robot.symbols}
    if names.get(GRAVITY_SYMBOL.name) is GRAVITY_SYMBOL:
        known.setdefault(GRAVITY_SYMBOL.name, GRAVITY_SYMBOL)       # g of the gravity (9.81 unless given)
    return tuple(numeric_values(node, known, "a parameter of the robot").items())


# the spec fields that give the joints' symbols of a derivative order their values
GIVEN_ORDERS = {"joint_velocities": 1, "joint_accelerations": 2}


def _joint_values(order: int):
    """The reader of the values of every joint's symbol of derivative ``order``: a mapping naming every
    joint (``{dtheta1: 0.5, dd3: 0.1}``, ``{ddtheta1: 2, ddd3: 0}``) or a list in joint order."""
    word = ORDER_WORDS[order]

    def read(node: Node, robot: Robot, names, joint_angles) -> tuple:
        symbols = robot.joint_symbols(order)
        if isinstance(node.value, list):
            items = node.items(len(symbols), what=f"a list of {word}s ({', '.join(q.name for q in symbols)})")
            pairs = list(zip(symbols, items))
        else:
            fields = node.mapping(required=tuple(q.name for q in symbols), what=f"a mapping {word} -> value")
            pairs = [(q, fields[q.name]) for q in symbols]
        return tuple((q, expression(child, {})) for q, child in pairs)
    return read


def _base_velocity(node: Node, robot: Robot, names, joint_angles) -> tuple:
    fields = node.mapping(optional=("omega", "v"), what="a base velocity {omega, v} in frame 0")
    zero = ImmutableMatrix.zeros(3, 1)
    return tuple(matrix(fields[k], names, (3, 1), declare=True) if k in fields else zero for k in ("omega", "v"))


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
    "picture": lambda node, robot, names, ja: _picture(node, robot),
    "expected": lambda node, robot, names, ja: _expected(node, names, ja),
    "frame": lambda node, robot, names, ja: node.integer(0, robot.n),
    **{field: _joint_values(order) for field, order in GIVEN_ORDERS.items()},
    "base_velocity": _base_velocity,
    "method": _method,
    "rows": _rows,
    "cartesian_velocity": lambda node, robot, names, ja: matrix(node, names, declare=True),
    "gravity": lambda node, robot, names, ja: matrix(node, names, (3, 1), declare=True),
    "joint_torques": lambda node, robot, names, ja: matrix(node, names, (len(robot.joints), 1), declare=True),
    "threshold": _positive,
    "damping": _positive,
}
