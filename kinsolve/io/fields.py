"""Field values of YAML nodes: expressions, matrices and numeric mappings, with errors that name the field.

Expression text goes through the project's own whitelist parser
(:mod:`kinsolve.io.expressions`), never through ``eval`` or ``sympify``.
"""
from __future__ import annotations

import re
from typing import Mapping

import sympy
from sympy import ImmutableMatrix

from . import yamlsource
from ..errors import ExpressionError
from ..model.units import FORCES, LENGTHS, SYSTEMS, TIMES, Units
from .expressions import identifiers, parse_angle, parse_expression
from .yamlsource import Node

NAME_RE = re.compile(r"[A-Za-z][A-Za-z0-9_]*")
DECIMAL_RE = re.compile(r"(?<![\w.])(\d+\.\d*|\.\d+)(?![\w.])")
# what is not a given of the problem: its words, its answer key (rounded numbers), the checks' settings
NOT_GIVENS = frozenset({"title", "source", "description", "task", "part", "robot", "symbols", "expected",
                        "tolerance", "threshold", "damping", "picture"})


def expression(node: Node, names: Mapping[str, sympy.Basic], *, angle: bool = False,
               joint_angles: Mapping[int, sympy.Symbol] | None = None, declare: bool = False) -> sympy.Expr:
    """Parse one field's value as an (angle) expression; errors name the field. With ``declare``, an
    unknown name is one the file may declare: the message says how (``symbols: [F]``)."""
    parse = parse_angle if angle else parse_expression
    try:
        return parse(node.value, names, joint_angles=joint_angles)
    except ExpressionError as exc:
        what = exc.what
        if declare and exc.reason == "unknown_name" and isinstance(node.value, str) and exc.position is not None:
            name = NAME_RE.match(node.value, exc.position)
            if name:
                what += (f"; to use {name.group()!r} as a symbol, declare it under 'symbols:' "
                         f"(symbols: [{name.group()}])")
        raise node.error(what) from None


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


def identifiers_of(node: Node) -> tuple[str, ...]:
    if not isinstance(node.value, str):
        return ()
    try:
        return identifiers(node.value)
    except ExpressionError as exc:
        raise node.error(exc.what) from None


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


def writes_decimals(value) -> bool:
    """Whether a file's givens (any field but its words -- title, source, description … -- its answer key
    and the checks' settings) are written with a decimal point (``0.412``, ``-29.195 deg``): its results
    then show terminating fractions as decimals too (docs/conventions.md, *Numbers as written*).

    >>> writes_decimals({"title": "0.5", "links": [{"d": 0.412}]}), writes_decimals({"a": "1/2", "expected": [0.5]})
    (True, False)
    """
    if isinstance(value, dict):
        return any(writes_decimals(v) for k, v in value.items() if k not in NOT_GIVENS)
    if isinstance(value, list):
        return any(writes_decimals(v) for v in value)
    if isinstance(value, float):
        return True
    return isinstance(value, str) and bool(DECIMAL_RE.search(value))


def units_field(node: Node) -> Units:
    """``units: SI``, or the base units one by one: ``units: {length: mm, force: N, time: s}`` (what is
    left out is SI's)."""
    if isinstance(node.value, str):
        if node.value not in SYSTEMS:
            raise node.error(yamlsource.unknown("system of units", node.value, SYSTEMS)
                             + " (or give them one by one: {length: m, force: N, time: s})")
        return SYSTEMS[node.value]
    allowed = {"length": LENGTHS, "force": FORCES, "time": TIMES}
    fields = node.mapping(optional=tuple(allowed), what="SI, or units {length, force, time}")
    chosen = {}
    for key, child in fields.items():
        if child.value not in allowed[key]:
            raise child.error(yamlsource.unknown(f"{key} unit", child.value, allowed[key]))
        chosen[key] = child.value
    return Units(**chosen)
