"""The derivation as one JSON object: steps, the typed result, notes and checks.

Every entry of ``expression`` is a string that ``sympy.sympify`` reads back;
``value`` holds floats, or ``null`` where symbols remain.  A result is serialised from
its dataclass (:mod:`kinsolve.derivation.results`): its quantities first, under their
names, then its other fields under theirs (a nested record such as the conditioning
numbers is merged in; a field that is None is left out).
"""
from __future__ import annotations

from dataclasses import fields, is_dataclass
from enum import Enum

import sympy

from ..checking.answer_key import Check
from ..derivation import Derivation, Factored, Product, Step, flat
from ..derivation.results import NoZero, Singularity
from .formulas import formula
from ..symbolic.constants import has_atoms
from .labels import check_detail, group_title, label, note_text, step_note
from .notation import latex
from .units import entry_units


def _sstr(e) -> str:
    """sympify-able text; the large expressions of constant angles keep their terms' order (faster)."""
    return sympy.sstr(e, order="none") if has_atoms(e) else sympy.sstr(e)


def _expression(step: Step):
    rows = [[_sstr(step.expression[i, j]) for j in range(step.expression.cols)]
            for i in range(step.expression.rows)]
    return rows[0][0] if step.is_scalar else flat(rows)


def _value(step: Step):
    if step.value is None:
        rows = [[None] * step.expression.cols for _ in range(step.expression.rows)]
    else:
        rows = [list(r) for r in step.value]
    return rows[0][0] if step.is_scalar else flat(rows)


def constant_json(c) -> dict:
    """An atom of the robot: its name in the expressions, exact angle, and its sine and cosine."""
    s, co = c.numbers()
    return {"name": c.symbol.name, "role": c.role, "angle": sympy.sstr(c.value), "degrees": c.degrees,
            "sin": {"expression": f"sin({c.symbol.name})", "value": s},
            "cos": {"expression": f"cos({c.symbol.name})", "value": co}}


def step_json(step: Step, derivation: Derivation) -> dict:
    applied, note, group = formula(step, derivation), step_note(step, derivation), group_title(step.method)
    return {"name": step.name, "latex": label(step).latex, "frame": step.frame,
            **({"group": group} if group else {}),
            "formula": applied.latex if applied else None,
            "recursion": step.recursion.value if step.recursion else None, "inputs": list(step.inputs),
            "expression": _expression(step), "value": _value(step),
            **_unit(step, derivation.robot),
            **({"note": note} if note else {}),
            **({"factored": _factored(step)} if isinstance(step.factored, Factored) else {})}


def _unit(step: Step, robot) -> dict:
    """``unit``: the quantity's unit (a list, entry by entry, where they differ, as in τ), where the
    robot or problem names its units; nothing otherwise."""
    units = entry_units(step, robot)
    if not units:
        return {}
    return {"unit": units[0] if len(set(units)) == 1 else list(units)}


def _factored(step: Step) -> dict:
    """The factored form c·N of a matrix step: c and N as sympify-able strings."""
    inner = step.factored.matrix
    return {"factor": sympy.sstr(step.factored.factor),
            "matrix": flat([[sympy.sstr(inner[i, j]) for j in range(inner.cols)] for i in range(inner.rows)])}


def _singularity(item: Singularity) -> dict:
    if item.fixed:
        (q, v), = item.fixed
        condition = f"{q.name} = {sympy.sstr(v)}"
    else:
        condition = f"{sympy.sstr(item.factor)} = 0"
    out = {"condition": condition, "kind": str(item.kind), "shape": item.shape,
           "lost_direction": [_number_or_text(x) for x in item.lost_direction], "verified": item.verified}
    if item.real_where is not None:
        out["real_where"] = f"Abs({sympy.sstr(item.real_where)}) <= 1"
    if item.at:
        out["at"] = {q.name: _number_or_text(v) for q, v in item.at}
        out["at_chosen"] = item.chosen
    if item.drawn:
        out["drawn"] = {s.name: _number_or_text(v) for s, v in item.drawn}
    return out


def _number_or_text(x):
    """A float where the expression is a number, else its sympify-able text."""
    x = sympy.sympify(x)
    return sympy.sstr(x) if x.free_symbols else float(x)


def _no_zero(value: NoZero) -> dict:
    out = {"factor": sympy.sstr(value.factor), "lower_bound": value.lower_bound, "smallest": value.smallest}
    if value.unreal is not None:
        out["no_real_solution"] = {"trig": sympy.sstr(value.unreal.trig), "ratio": sympy.sstr(value.unreal.ratio),
                                   "value": value.unreal.value}
    return out


CONVERTED = (Enum, Singularity, NoZero, Product, sympy.Basic, tuple)


def _data(value):
    """A result field's value as JSON data."""
    if isinstance(value, Enum):
        return value.value
    if isinstance(value, Singularity):
        return _singularity(value)
    if isinstance(value, NoZero):
        return _no_zero(value)
    if isinstance(value, Product):
        return [sympy.sstr(f) for f, _ in value.factors]
    if isinstance(value, sympy.Basic):
        return sympy.sstr(value)
    if isinstance(value, tuple):
        return [_data(v) for v in value]
    return value


def result_json(result, robot=None) -> dict:
    """A typed result: {name: {expression, value (, unit)}} for its quantities, then its data fields."""
    out = {step.name: {"expression": _expression(step), "value": _value(step), **_unit(step, robot)}
           for step in result.steps()}
    for f in fields(result):
        value = getattr(result, f.name)
        if value is None or isinstance(value, Step) or (isinstance(value, tuple) and value
                                                          and all(isinstance(v, Step) for v in value)):
            continue
        if value == () and f.type.startswith("tuple[Step"):
            continue
        if is_dataclass(value) and not isinstance(value, CONVERTED):     # a record: its fields merged in
            out.update({g.name: _data(getattr(value, g.name)) for g in fields(value)})
        else:
            out[f.name] = _data(value)
    return out


def intermediate_json(named, robot) -> dict:
    """An intermediate quantity: its name in the expressions (``u3``), its LaTeX symbol, its
    definition (sympify-able, and in LaTeX) and its value at the configuration (null without one)."""
    u = named.symbol
    return {"name": u.name, "latex": latex(u), "expression": _sstr(named.definition),
            "definition_latex": latex(named.definition, robot),
            "value": None if named.value is None else float(named.value)}


def derivation_json(derivation: Derivation, checks: tuple[Check, ...] = (), *,
                    steps: bool = True) -> dict:
    robot = derivation.robot
    out = {"task": derivation.task, "title": derivation.title, "robot": robot.name,
           "convention": robot.convention.name,
           "steps": [step_json(s, derivation) for s in derivation.steps] if steps else [],
           "result": result_json(derivation.result, robot)}
    if robot.constants:
        out["constants"] = [constant_json(c) for c in robot.constants]
    if derivation.intermediates:
        out["intermediates"] = [intermediate_json(u, robot) for u in derivation.intermediates]
    if derivation.failures:
        out["failures"] = [note_text(f, robot) for f in derivation.failures]
    if derivation.notes:
        out["notes"] = [note_text(n, robot) for n in derivation.notes]
    if checks:
        out["checks"] = [check_json(c, robot) for c in checks]
    return out


def check_json(c: Check, robot=None) -> dict:
    """An answer-key check: its verdict in words, the code it rests on (``reason``, when checked),
    and for scripts why it was skipped (``skip``) or
    each entry that is not right (``entries``: row and column from 1, the reason code, the key's
    and the derived entry as sympify-able strings)."""
    out = {"name": c.name, "passed": c.passed, "detail": check_detail(c, robot)}
    if c.reason and not c.skipped:
        out["reason"] = c.reason
    if c.skipped:
        out.update(skipped=True, skip=c.skip.value if c.skip else None)
    wrong = [e for e in c.entries if not e.ok]
    if wrong:
        out["entries"] = [{"row": e.row + 1, "column": e.column + 1, "reason": e.reason.value,
                           "expected": sympy.sstr(e.expected), "got": sympy.sstr(e.got)} for e in wrong]
    return out
