"""``robots.yaml`` -> robots: DH rows validated and resolved, and the one lookup of a robot by name.

A robot named in a problem is looked up in every ``robots.yaml`` in the problem's folder and
above it, then in ``--robots FILE`` (or the file ``KINSOLVE_ROBOTS`` names), then in the
library bundled with the package (``kinsolve/library/robots.yaml``, read as package data).

Every failure is an :class:`~kinsolve.errors.InputError` that names the file, the field and
the line.
"""
from __future__ import annotations

import os
from importlib import resources
from pathlib import Path

import sympy

from . import yamlsource
from ..errors import InputError
from .expressions import RESERVED_NAMES
from .fields import NAME_RE, expression, identifiers_of, numeric_values, units_field, writes_decimals
from ..model.robot import (CONVENTIONS, JOINT_TYPES, DHRow, Joint, JointFieldError, Robot, is_angle_name,
                           joint_variable, rate_scale)
from ..model.joints import ORDER_WORDS, ORDERS
from ..model.problem import RobotOrigin
from .yamlsource import Node, unknown

ROBOT_FIELDS = ("title", "source", "convention", "links", "parameters", "description", "units")
ROW_FIELDS = ("joint", "theta", "d", "a", "alpha")
ROBOTS_FILE = "robots.yaml"
ROBOTS_ENV = "KINSOLVE_ROBOTS"
BUNDLED_FILE = "kinsolve/library/robots.yaml"     # how messages name the library that ships with kinsolve


def _row(node: Node, index: int, parameter_names: dict, variables: frozenset, derived: dict) -> DHRow:
    """One DH row; ``variables`` are the names of every row's joint variable (theta<i>, d<i>),
    ``derived`` those of their rates and accelerations (dtheta<i>, ddd<i>) and what each is."""
    fields = node.mapping(required=ROW_FIELDS, what="a DH row {joint, theta, d, a, alpha}")
    joint = fields["joint"].value
    if joint not in JOINT_TYPES:
        raise fields["joint"].error(f"expected one of {', '.join(JOINT_TYPES)}, got {yamlsource.describe(joint)}")
    q = joint_variable(index, joint)
    own = Joint(joint).field
    values = {}
    for name in ("theta", "d", "a", "alpha"):
        field = fields[name]
        names = dict(parameter_names)
        for ident in identifiers_of(field):
            if ident in names or ident in RESERVED_NAMES:
                continue
            if q is not None and ident == q.name:
                if name != own:
                    raise field.error(f"the joint variable {q.name} belongs in the {own} field")
                names[ident] = q
            elif ident in derived:
                raise field.error(f"{ident!r} is the name of {derived[ident]}; no parameter may take it")
            elif ident in variables or is_angle_name(ident):
                raise field.error(f"{ident!r} is " + ("another row's joint variable" if ident in variables
                                                       else "the name of a joint angle") + f"; row {index} is "
                                  f"{joint}" + (f" with variable {q.name}" if q else ""))
            else:
                parameter_names[ident] = names[ident] = sympy.Symbol(ident)
        values[name] = expression(field, names, angle=name in ("theta", "alpha"))
    offset = "90 deg" if own == "theta" else "0.1"        # an offset in the field's unit
    if q is not None and q not in values[own].free_symbols:
        raise fields[own].error(f"row {index} is {joint}: this field must contain its joint variable "
                                f"{q.name} (optionally with an offset, e.g. '{q.name} - {offset}')")
    if q is not None:
        try:
            rate_scale(values[own], q)
        except JointFieldError as exc:
            raise fields[own].error(f"row {index} is {joint}: {exc.what}; write its {own} as k*{q.name} + c "
                                    f"with a non-zero number k and a constant c (e.g. '{q.name}', "
                                    f"'-{q.name}', '2*{q.name} + {offset}')") from None
    return DHRow(joint, **values)


def robot_from_node(name: str, node: Node) -> Robot:
    """One robot mapping -> Robot (the name is its key in robots.yaml, or 'inline')."""
    rows, convention, options = _robot_spec(name, node)
    return Robot.from_rows(name, convention, rows, decimals=writes_decimals(node.value), **options)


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
    joints = [q for i, r in enumerate(rows_nodes, start=1) if isinstance(r.value, dict)
              for q in [joint_variable(i, r.value.get("joint"))] if q is not None]
    variables = frozenset(q.name for q in joints)
    derived = {q.derivative(k).name: f"joint {q.joint}'s {ORDER_WORDS[k].split()[-1]}"
               for q in joints for k in ORDERS[1:]}
    rows = [_row(r, i, parameter_names, variables, derived) for i, r in enumerate(rows_nodes, start=1)]
    if not any(r.joint is not Joint.FIXED for r in rows):
        raise fields["links"].error("a robot needs at least one revolute or prismatic joint")
    parameters = {}
    if "parameters" in fields:
        parameters = numeric_values(fields["parameters"], parameter_names, "a parameter of this robot")
    title = fields["title"].string() if "title" in fields else name
    source = fields["source"].string() if "source" in fields else ""
    units = units_field(fields["units"]) if "units" in fields else None
    return rows, convention, dict(title=title, parameters=parameters, source=source, units=units)


def load_robots(path: str | Path, only: str | None = None) -> dict[str, Robot]:
    """The robots of a robots.yaml file; with ``only``, just that one is read (the others map to None).

    The file as a whole is always valid YAML without duplicate keys; a broken entry of
    another robot is reported when that robot is used (or listed with ``kinsolve robots``).
    """
    return robots_of(yamlsource.load(path), only)


def robots_of(source: yamlsource.Source, only: str | None = None) -> dict[str, Robot]:
    """The robots of a loaded robots.yaml (see :func:`load_robots`)."""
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


def load_library(origin: RobotOrigin, only: str | None = None) -> dict[str, Robot]:
    """The robots of one library of the lookup (:func:`libraries`)."""
    if origin.kind == "bundled":
        text = resources.files("kinsolve").joinpath("library", ROBOTS_FILE).read_text(encoding="utf-8")
        return robots_of(yamlsource.loads(text, BUNDLED_FILE), only)
    return load_robots(origin.file, only)


def robots_files(folder: Path) -> list[Path]:
    """Every ``robots.yaml`` in ``folder`` and the folders above it, the nearest first."""
    folder = folder.resolve()
    return [f / ROBOTS_FILE for f in (folder, *folder.parents) if (f / ROBOTS_FILE).is_file()]


def libraries(folder: Path | None, robots_file: str | Path | None = None) -> list[RobotOrigin]:
    """Where robots are looked up, in order: every robots.yaml in ``folder`` and above it (the nearest
    first), then ``robots_file`` (``--robots FILE``) or else the file the environment variable
    ``KINSOLVE_ROBOTS`` names, then the library bundled with kinsolve.  A file met twice is kept once."""
    found = [RobotOrigin("nearby", str(f)) for f in robots_files(folder)] if folder is not None else []
    named = os.environ.get(ROBOTS_ENV, "").strip()
    if robots_file is not None:
        found.append(RobotOrigin("option", str(robots_file)))
    elif named:
        found.append(RobotOrigin("environment", named))
    seen, unique = set(), []
    for origin in found:
        key = Path(origin.file).resolve()
        if key not in seen:
            seen.add(key)
            unique.append(origin)
    return unique + [RobotOrigin("bundled", BUNDLED_FILE)]


def find_robot(name: str, problem_file: Path, node: Node,
               robots_file: str | Path | None = None) -> tuple[Robot, RobotOrigin]:
    """The robot called ``name`` and where it was found, in the order of :func:`libraries`."""
    known: set[str] = set()
    for origin in libraries(problem_file.resolve().parent, robots_file):
        robots = load_library(origin, only=name)
        if name in robots:
            return robots[name], origin
        known.update(robots)
    raise node.error(unknown("robot", name, sorted(known)) + f" (searched robots.yaml next to the problem and "
                     f"above it, --robots FILE or {ROBOTS_ENV}, and the bundled library)")
