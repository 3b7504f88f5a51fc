"""Command-line changes to a loaded problem: ``--frame``, ``--method``, ``--rows``, ``--threshold``
(:func:`apply_overrides`) and ``--set NAME=VALUE`` (:func:`apply_settings`).

Values go through the whitelist parser as a file's do; every failure is an
:class:`~kinsolve.errors.InputError` that names the file and the option.
"""
from __future__ import annotations

import dataclasses

import sympy

from . import yamlsource
from ..errors import ExpressionError, InputError
from ..model.joints import ORDER_WORDS, JointSymbol
from ..model.problem import Problem
from .expressions import parse_angle, parse_expression
from .problems import GIVEN_ORDERS, JACOBIAN_METHODS, ROW_NAMES, method_of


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


def _settable(problem: Problem) -> tuple[dict[str, sympy.Symbol], dict[str, int]]:
    """The names ``--set`` may change in ``problem`` -- joint variables, robot parameters, and the joints'
    symbols whose values its task's spec gives (the rates where it has ``joint_velocities``) -- and
    those spec fields with the derivative order each gives."""
    robot = problem.robot
    fields = {f.name for f in dataclasses.fields(problem.spec)} if problem.spec else set()
    given = {f: k for f, k in GIVEN_ORDERS.items() if f in fields}
    names = (*robot.joint_variables, *robot.symbols, *(q for k in given.values() for q in robot.joint_symbols(k)))
    return {q.name: q for q in names}, given


def setting_name(setting: str) -> str:
    """The name a ``--set NAME=VALUE`` setting changes."""
    return setting.partition("=")[0].strip()


def _what_is_settable(given: dict[str, int]) -> str:
    """' (a joint variable, a robot parameter or a joint rate)'; without given rates, that it has none."""
    if not given:
        return " (a joint variable, a robot parameter; this task has no joint rates)"
    kinds = ["a joint variable", "a robot parameter", *(f"a {ORDER_WORDS[k]}" for k in given.values())]
    return f" ({', '.join(kinds[:-1])} or {kinds[-1]})"


def apply_settings(problem: Problem, settings: tuple[str, ...] | list[str]) -> Problem:
    """The problem with ``--set NAME=VALUE`` settings applied: a joint variable sets the configuration,
    a robot parameter its value, a joint rate (tasks with ``joint_velocities``) that rate, a joint
    acceleration (tasks with ``joint_accelerations``) that acceleration.  Values go through the
    whitelist parser (angles with a unit, as in a file); an unknown name is refused with the names
    this problem can set.  A changed problem is another question: its answer key is dropped, and
    ``changed`` records the values set.
    """
    if not settings:
        return problem
    robot = problem.robot
    settable, given = _settable(problem)
    configuration, parameters = dict(problem.configuration), dict(problem.parameters)
    derived = {k: dict(getattr(problem.spec, f)) for f, k in given.items()}   # order -> {symbol: value}
    changed = {}
    for setting in settings:
        where = dict(file=problem.path, field=f"--set {setting}")
        name, equals, text = (part.strip() for part in setting.partition("="))
        if not equals or not name or not text:
            raise InputError("expected NAME=VALUE, e.g. --set 'theta2=30 deg'", **where)
        if name not in settable:
            raise InputError(yamlsource.unknown("name", name, settable) + _what_is_settable(given), **where)
        symbol = settable[name]
        try:
            value = (parse_angle if robot.is_angle(symbol) else parse_expression)(text, {})
        except ExpressionError as exc:
            raise InputError(exc.what, **where) from None
        order = symbol.order if isinstance(symbol, JointSymbol) else None
        target = parameters if order is None else configuration if order == 0 else derived[order]
        target[symbol] = changed[symbol] = value
    for values, order in ((configuration, 0), *((derived[k], k) for k in given.values())):
        missing = [q.name for q in robot.joint_symbols(order) if values and q not in values]
        if missing:
            what = "configuration" if order == 0 else ORDER_WORDS[order] + "s"
            raise InputError(f"the problem has no {what}: set all of them ({', '.join(missing)} missing)",
                             file=problem.path, field="--set")
    spec = dataclasses.replace(problem.spec, **{f: tuple(derived[k].items()) for f, k in given.items()}) \
        if given else problem.spec
    return dataclasses.replace(problem, spec=spec, expected=(), parameters=tuple(parameters.items()),
                               configuration=tuple((q, configuration[q]) for q in robot.joint_variables
                                                   if q in configuration),
                               changed=problem.changed + tuple(changed.items()))


def apply_settings_to_parts(problems: tuple[Problem, ...], settings: tuple[str, ...] | list[str]) -> tuple[Problem, ...]:
    """``--set`` on every part of a file: each setting changes the parts that have its name (a joint rate
    only the parts whose task has joint rates); a name that no part has is refused as for one problem.
    A part the settings do not reach keeps its answer key."""
    if not settings:
        return problems
    for setting in settings:
        if not any(setting_name(setting) in _settable(p)[0] for p in problems):
            apply_settings(problems[0], (setting,))         # raises: the message names what it can set
    return tuple(apply_settings(p, [s for s in settings if setting_name(s) in _settable(p)[0]])
                 for p in problems)
