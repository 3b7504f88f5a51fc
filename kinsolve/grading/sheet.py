"""A sheet file -> a validated :class:`Sheet`: its problems and, per problem, the gradable items.

A sheet names its problems (a problem file relative to the sheet, or a problem
written inline) and, for each, the items a submission answers: how many points
an item is worth, which result or step of the derivation it is checked against
(``key``, default the item's name), what kind of answer is accepted and with
which tolerance.  See ``docs/grading.md`` for every field.
"""
from __future__ import annotations

import re
from dataclasses import dataclass
from fractions import Fraction
from pathlib import Path

from ..io import problems as loading
from ..io import yamlsource
from ..io.fields import expression
from ..errors import InputError
from ..model.problem import DEFAULT_TOLERANCE, Problem, Tolerance
from ..io.yamlsource import Node

SHEET_FIELDS = ("title", "source", "description", "tolerance", "follow_through", "problems", "export")
PROBLEM_FIELDS = ("file", "part", "problem", "title", "tolerance", "follow_through", "items", "column", "canvas_id")
ITEM_FIELDS = ("points", "key", "accept", "tolerance", "partial", "follow_through", "title")
EXPORT_FIELDS = ("total", "total_column", "canvas_total_id", "canvas_identifier", "moodle_identifier")
ACCEPT = ("formula", "number", "either")
CANVAS_IDENTIFIERS = ("SIS User ID", "SIS Login ID", "ID")
MOODLE_IDENTIFIERS = ("ID number", "Username", "Email address")
FULL_CREDIT = Fraction(1)     # what follow-through earns unless the sheet says otherwise
WORD_RE = re.compile(r"[A-Za-z][A-Za-z0-9_]*")


@dataclass(frozen=True)
class SheetItem:
    """One gradable answer: ``name`` in submissions, checked against the derivation's ``key``."""

    name: str
    key: str
    points: Fraction
    accept: str = "either"
    tolerance: Tolerance = DEFAULT_TOLERANCE
    partial: bool = True
    follow_through: Fraction = FULL_CREDIT   # the share of an entry's credit follow-through earns (0: none)
    title: str = ""
    field: str = ""
    line: int | None = None


@dataclass(frozen=True)
class SheetProblem:
    """A problem of the sheet with its items, in the order the sheet lists them."""

    id: str
    title: str
    problem: Problem
    items: tuple[SheetItem, ...]
    column: str
    canvas_id: int | None = None
    field: str = ""
    line: int | None = None

    @property
    def points(self) -> Fraction:
        return sum((item.points for item in self.items), Fraction(0))


@dataclass(frozen=True)
class Export:
    """Gradebook column conventions: the total's column, which column holds the student id."""

    total_column: str
    canvas_total_id: int | None = None
    canvas_identifier: str = "SIS User ID"
    moodle_identifier: str = "ID number"
    total: bool | None = None        # a total column; None: Moodle yes, Canvas no (it computes its own)

    def has_total(self, lms: str) -> bool:
        return self.total if self.total is not None else lms == "moodle"


@dataclass(frozen=True)
class Sheet:
    title: str
    path: str
    problems: tuple[SheetProblem, ...]
    export: Export
    source: str = ""

    @property
    def points(self) -> Fraction:
        return sum((p.points for p in self.problems), Fraction(0))


def _tolerance(node: Node, default: Tolerance) -> Tolerance:
    """``1e-3`` (relative) or ``{relative: .., absolute: ..}``; missing parts keep ``default``."""
    if isinstance(node.value, dict):
        fields = node.mapping(optional=("relative", "absolute"), what="a tolerance {relative, absolute}")
        values = {k: _number(v) for k, v in fields.items()}
    else:
        values = {"relative": _number(node)}
    for key, value in values.items():
        if not 0 <= value < 1:
            raise node.error(f"{key} tolerance must be a number in [0, 1), got {value}")
    return Tolerance(values.get("relative", default.relative), values.get("absolute", default.absolute))


def _number(node: Node) -> float:
    """A number, also written as text (YAML reads ``1e-3`` as text): ``1e-3``, ``1/2``."""
    if isinstance(node.value, str):
        value = expression(node, {})
        if not value.is_number:
            raise node.error(f"expected a number, got {yamlsource.describe(node.value)}")
        return float(value)
    return node.number()


def _points(node: Node) -> Fraction:
    value = _number(node)
    if not 0 < value <= 1000:
        raise node.error(f"points must be a number in (0, 1000], got {value}")
    return Fraction(value).limit_denominator(1000)


def _boolean(node: Node) -> bool:
    if not isinstance(node.value, bool):
        raise node.error(f"expected true or false, got {yamlsource.describe(node.value)}")
    return node.value


def _share(node: Node) -> Fraction:
    """``follow_through``: ``true`` (full credit), ``false`` (none) or the share of it, a number in [0, 1]."""
    if isinstance(node.value, bool):
        return FULL_CREDIT if node.value else Fraction(0)
    wrong = f"follow_through must be true, false or a number in [0, 1], got {yamlsource.describe(node.value)}"
    try:
        value = _number(node)
    except InputError:
        raise node.error(wrong) from None
    if not 0 <= value <= 1:
        raise node.error(wrong)
    return Fraction(value).limit_denominator(1000)


def _word(node: Node, what: str) -> str:
    if not isinstance(node.value, str) or not WORD_RE.fullmatch(node.value):
        raise node.error(f"expected {what} (a word: letters, digits, _), got {yamlsource.describe(node.value)}")
    return node.value


def _named(node: Node, what: str, build) -> list:
    """``build(name, child)`` for each entry of a non-empty mapping whose keys are words."""
    if not isinstance(node.value, dict) or not node.value:
        raise node.error(f"expected a mapping {what} with at least one entry")
    built = []
    for name in node.value:
        child = node.child(name)
        if not isinstance(name, str) or not WORD_RE.fullmatch(name):
            raise child.error(f"{name!r} must be a word (letters, digits, _)")
        built.append(build(name, child))
    return built


def _item(name: str, node: Node, tolerance: Tolerance, follow_through: Fraction) -> SheetItem:
    fields = node.mapping(required=("points",), optional=ITEM_FIELDS,
                          what="an item {points, key, accept, tolerance}")
    accept = fields["accept"].value if "accept" in fields else "either"
    if accept not in ACCEPT:
        raise fields["accept"].error(f"expected one of {', '.join(ACCEPT)}, got {yamlsource.describe(accept)}")
    return SheetItem(
        name=name, key=_word(fields["key"], "a result or step name") if "key" in fields else name,
        points=_points(fields["points"]), accept=accept,
        tolerance=_tolerance(fields["tolerance"], tolerance) if "tolerance" in fields else tolerance,
        partial=_boolean(fields["partial"]) if "partial" in fields else True,
        follow_through=_share(fields["follow_through"]) if "follow_through" in fields else follow_through,
        title=fields["title"].string() if "title" in fields else "",
        field=yamlsource.field_name(node.path), line=node.source.line(node.path))


def _load_problem(fields: dict, sheet_path: Path, where: Node, robots: str | Path | None = None) -> Problem:
    """The problem a sheet entry names: ``file`` (with ``part`` for a multi-task file) or inline;
    ``robots``: the file of ``--robots``, looked up as everywhere (:func:`kinsolve.io.robots.libraries`)."""
    if ("file" in fields) == ("problem" in fields):
        raise where.error("give either 'file' (a problem file) or 'problem' (the problem inline)")
    if "problem" in fields:
        node = fields["problem"]
        inline = node.mapping(required=("robot", "task"), optional=loading.problem_fields(),
                              what="a problem mapping {title, robot, task, ...}")
        return loading._problem(node, inline, sheet_path, robots=robots)  # the loader's own validation, no file
    file_node = fields["file"]
    path = sheet_path.parent / file_node.string()
    if path.suffix.lower() not in (".yaml", ".yml"):
        raise file_node.error("a problem file is a .yaml or .yml file")
    if not path.is_file():
        raise file_node.error(f"no problem file {str(path)!r}")
    problems = loading.load_problems(path, robots=robots)
    if "part" in fields:
        part = str(fields["part"].value)
        found = [p for p in problems if p.part == part]
        if not found:
            raise fields["part"].error(f"no part {part!r} in {path.name}; parts: "
                                       + ", ".join(p.part for p in problems))
        return found[0]
    if len(problems) != 1:
        raise file_node.error(f"{path.name} holds {len(problems)} tasks; name one with 'part'")
    return problems[0]


def _problem(pid: str, node: Node, sheet_path: Path, sheet_title: str, tolerance: Tolerance,
             follow_through: Fraction, robots: str | Path | None = None) -> SheetProblem:
    fields = node.mapping(required=("items",), optional=PROBLEM_FIELDS,
                          what="a sheet problem {file or problem, items}")
    problem = _load_problem(fields, sheet_path, node, robots)
    if "tolerance" in fields:
        tolerance = _tolerance(fields["tolerance"], tolerance)
    if "follow_through" in fields:
        follow_through = _share(fields["follow_through"])
    items = _named(fields["items"], "item name -> {points, ...}",
                   lambda name, child: _item(name, child, tolerance, follow_through))
    return SheetProblem(
        id=pid, title=fields["title"].string() if "title" in fields else problem.title, problem=problem,
        items=tuple(items), column=fields["column"].string() if "column" in fields else f"{sheet_title} {pid}",
        canvas_id=fields["canvas_id"].integer(1, 10 ** 12, "an assignment id") if "canvas_id" in fields else None,
        field=yamlsource.field_name(node.path), line=node.source.line(node.path))


def _export(node: Node | None, title: str) -> Export:
    if node is None:
        return Export(total_column=f"{title} total")
    fields = node.mapping(optional=EXPORT_FIELDS, what="export settings {total, total_column, canvas_identifier, "
                                                        "moodle_identifier}")
    return Export(
        total_column=fields["total_column"].string() if "total_column" in fields else f"{title} total",
        canvas_total_id=fields["canvas_total_id"].integer(1, 10 ** 12, "an assignment id")
        if "canvas_total_id" in fields else None,
        canvas_identifier=_choice(fields.get("canvas_identifier"), CANVAS_IDENTIFIERS),
        moodle_identifier=_choice(fields.get("moodle_identifier"), MOODLE_IDENTIFIERS),
        total=_boolean(fields["total"]) if "total" in fields else None)


def _choice(node: Node | None, choices: tuple[str, ...]) -> str:
    """One of ``choices`` (the first when the field is not given)."""
    if node is None:
        return choices[0]
    if node.value not in choices:
        raise node.error(f"expected one of {', '.join(choices)}, got {yamlsource.describe(node.value)}")
    return node.value


def load_sheet(path: str | Path, robots: str | Path | None = None) -> Sheet:
    """Read and validate a sheet file and the problems it names (every error an InputError); their
    robots are looked up as everywhere, ``robots`` being the file of ``--robots``."""
    path = Path(path)
    source = yamlsource.load(path)
    root = source.node()
    fields = root.mapping(required=("title", "problems"), optional=SHEET_FIELDS,
                          what="a sheet mapping {title, problems}")
    title = fields["title"].string()
    tolerance = _tolerance(fields["tolerance"], DEFAULT_TOLERANCE) if "tolerance" in fields else DEFAULT_TOLERANCE
    problems_node = fields["problems"]
    follow_through = _share(fields["follow_through"]) if "follow_through" in fields else FULL_CREDIT
    problems = _named(problems_node, "problem id -> problem",
                      lambda pid, child: _problem(pid, child, path, title, tolerance, follow_through, robots))
    columns = [p.column for p in problems]
    if len(set(columns)) != len(columns):
        raise problems_node.error("two problems have the same gradebook column name")
    return Sheet(title, str(path), tuple(problems), _export(fields.get("export"), title),
                 fields["source"].string() if "source" in fields else "")


def sheet_error(sheet: Sheet, what: str, field: str | None = None, line: int | None = None) -> InputError:
    """An input error located in the sheet file."""
    return InputError(what, file=sheet.path, field=field, line=line)
