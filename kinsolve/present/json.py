"""The derivation as one JSON object.

Every entry of ``expression`` is a string that ``sympy.sympify`` reads back;
``value`` holds floats, or ``null`` where symbols remain.
"""
from __future__ import annotations

import sympy

from ..checking.answer_key import Check
from ..symbolic.constants import has_atoms
from ..derivation import Derivation, Step, flat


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


def step_json(step: Step) -> dict:
    return {"name": step.name, "latex": step.label.latex, "frame": step.frame,
            **({"group": step.group} if step.group else {}),
            "formula": step.formula.latex if step.formula else None,
            "expression": _expression(step), "value": _value(step),
            **({"note": step.note} if step.note else {}),
            **({"factored": _factored(step)} if step.factored is not None else {})}


def _factored(step: Step) -> dict:
    """The factored form c·N of a matrix step: c and N as sympify-able strings."""
    inner = step.factored.matrix
    return {"factor": sympy.sstr(step.factored.factor),
            "matrix": flat([[sympy.sstr(inner[i, j]) for j in range(inner.cols)] for i in range(inner.rows)])}


def derivation_json(derivation: Derivation, checks: tuple[Check, ...] = (), *,
                    steps: bool = True) -> dict:
    robot = derivation.robot
    out = {"task": derivation.task, "title": derivation.title, "robot": robot.name,
           "convention": robot.convention.name,
           "steps": [step_json(s) for s in derivation.steps] if steps else [],
           "result": {r.name: {"expression": _expression(r), "value": _value(r)} for r in derivation.result}}
    out["result"].update(dict(derivation.meta))
    if robot.constants:
        out["constants"] = [constant_json(c) for c in robot.constants]
    if derivation.failures:
        out["failures"] = list(derivation.failures)
    if derivation.notes:
        out["notes"] = list(derivation.notes)
    if checks:
        out["checks"] = [{"name": c.name, "passed": c.passed, "detail": c.detail,
                          **({"skipped": True} if c.skipped else {})} for c in checks]
    return out

