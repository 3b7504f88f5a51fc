"""A variant's problem: its file as text (the problem as written, the drawn values in place) and the
:class:`~kinsolve.model.problem.Problem` that file reads as, built without reading it.

The file writes the drawn values as a person would (``l2: 1.2``, ``theta2: 120 deg``, ``1/3``) and
leaves every other field as the sheet's problem wrote it; a robot found elsewhere than in the bundled
library is written out inline, so the file reads the same wherever it is put.
"""
from __future__ import annotations

import dataclasses
from pathlib import Path
from typing import TYPE_CHECKING, Sequence

import sympy
import yaml

from ..io.expressions import parse_angle, parse_expression
from ..model.problem import Problem
from .sheet import Sheet, SheetProblem

if TYPE_CHECKING:
    from .variants import Template


def document_of(sheet: Sheet, sp: SheetProblem) -> dict:
    """The fields of the problem as written (its file, or the sheet's inline ``problem:``), with its robot
    written out where it was found elsewhere than in the bundled library, and no answer key."""
    problem = sp.problem
    if sp.problem.path != sheet.path:
        document = yaml.safe_load(Path(problem.path).read_text(encoding="utf-8"))
    else:
        document = dict(yaml.safe_load(Path(sheet.path).read_text(encoding="utf-8"))["problems"][sp.id]["problem"])
    origin = problem.robot_origin
    if isinstance(document.get("robot"), str) and origin.kind != "bundled":
        document["robot"] = yaml.safe_load(Path(origin.file).read_text(encoding="utf-8"))[document["robot"]]
    document.pop("expected", None)
    return document


def problem_text(t: "Template", written: Sequence[tuple[str, str]], sheet: Sheet, student: str) -> str:
    """The variant's problem file: the problem as written, the drawn values in place."""
    document = {k: (dict(v) if isinstance(v, dict) else v) for k, v in t.document.items()}
    robot = t.sp.problem.robot
    values = {name: _written(text) for name, text in written}
    configuration = document.get("configuration")
    if isinstance(configuration, list):
        configuration = {q.name: v for q, v in zip(robot.joint_variables, configuration)}
    for q in robot.joint_variables:
        if q.name in values:
            configuration[q.name] = values[q.name]
    if configuration is not None:
        document["configuration"] = configuration
    parameters = {s.name: values[s.name] for s in robot.symbols if s.name in values}
    if parameters:
        document["parameters"] = {**document.get("parameters", {}), **parameters}
    rates = getattr(t.sp.problem.spec, "joint_velocities", ())
    if any(q.name in values for q, _ in rates):
        given = document["joint_velocities"]
        if isinstance(given, list):
            given = {q.name: v for q, v in zip(robot.joint_rates, given)}
        document["joint_velocities"] = {**given, **{q.name: values[q.name] for q, _ in rates if q.name in values}}
    if t.wrench:
        wrench = {k: (list(v) if isinstance(v, list) else v) for k, v in document["wrench"].items()}
        for name in t.wrench:
            part, axis = name.split("_")
            wrench[part]["xyz".index(axis)] = values[name]
        document["wrench"] = wrench
    head = (f"# {sheet.title}, problem {t.sp.id}: the variant of student {student} (drawn from the sheet's seed)\n")
    return head + yaml.safe_dump(document, sort_keys=False, allow_unicode=True, width=100, default_flow_style=None)


def _written(text: str):
    """A drawn value as the file writes it: a number as a YAML number, a fraction or an angle as text.

    >>> _written("2"), _written("-0.5"), _written("1/3"), _written("30 deg")
    (2, -0.5, '1/3', '30 deg')
    """
    try:
        return int(text)
    except ValueError:
        pass
    try:
        return float(text) if "/" not in text and " " not in text else text
    except ValueError:
        return text


def variant_problem(t: "Template", written: Sequence[tuple[str, str]], path: Path) -> Problem:
    """The variant's problem as its file reads (:func:`problem_text`), built from the sheet's problem:
    the drawn values read by the parser a file's are read by, the robot writing decimals where a drawn
    value is a decimal (:func:`check_fresh` compares it with the file read afresh)."""
    problem = t.sp.problem
    robot = problem.robot
    values = dict(written)
    configuration = tuple((q, parse_angle(values[q.name]) if q.name in values else v)
                          for q, v in problem.configuration)
    parameters = dict(problem.parameters)
    parameters.update({s: parse_expression(values[s.name]) for s in robot.symbols if s.name in values})
    spec = problem.spec
    if any(q.name in values for q, _ in getattr(spec, "joint_velocities", ())):
        spec = dataclasses.replace(spec, joint_velocities=tuple(
            (q, parse_expression(values[q.name]) if q.name in values else v) for q, v in spec.joint_velocities))
    if t.wrench:
        given = spec.wrench
        force = [parse_expression(values[f"force_{c}"]) if f"force_{c}" in values else given.force[i]
                 for i, c in enumerate("xyz")]
        moment = [parse_expression(values[f"moment_{c}"]) if f"moment_{c}" in values else given.moment[i]
                  for i, c in enumerate("xyz")]
        spec = dataclasses.replace(spec, wrench=dataclasses.replace(
            given, force=sympy.ImmutableMatrix(force), moment=sympy.ImmutableMatrix(moment)))
    if not robot.decimals and any("." in text for _, text in written):
        robot = dataclasses.replace(robot, decimals=True)
    return dataclasses.replace(problem, path=str(path), robot=robot, spec=spec, configuration=configuration,
                               parameters=tuple(parameters.items()), expected=())
