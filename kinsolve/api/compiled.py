"""Closed forms as numpy functions: a derived matrix compiled once, evaluated on many configurations.

:func:`compile` is the compiled closed form the ``jacobian --samples`` survey evaluates
(:func:`kinsolve.kinematics.batch.compile_matrix`): one vectorised function of the joint
variables, the robot's parameters bound to their values -- or, with ``parameters=True``, taken as
keyword arguments.  A batch ``Q`` of shape (n, joints) gives shape (n, rows, cols); one
configuration (joints,) gives (rows, cols).
"""
from __future__ import annotations

from typing import Any, Callable

import numpy as np


def compile(quantity, of, *, parameters: bool = False) -> Callable[..., np.ndarray]:  # noqa: A001
    """``quantity`` -- a sympy matrix or expression in the robot's joint symbols, or the name of a
    result quantity of the derivation ``of`` (``"J"``) -- as a numpy function of the joint variables
    (and of the joint rates, where it has them).  ``of``: a derivation, a problem or a robot, whose
    parameters' values are bound (``parameters=True``: passed as keyword arguments instead)."""
    from .derived import Derivation
    problem = _problem(of)
    if isinstance(quantity, str):
        if not isinstance(of, Derivation):
            from ..errors import InputError
            raise InputError(f"a quantity named {quantity!r} needs a derivation to take it from", file="<python>",
                             field="compile")
        quantity = of.result.step(quantity).expression
    return compile_quantity(quantity, problem, parameters=parameters)


def _problem(of) -> Any:
    """The model problem (or the model robot) behind a derivation, a problem or a robot."""
    from .derived import Derivation
    from .loading import Problem, Robot
    if isinstance(of, Derivation):
        return of.problem
    if isinstance(of, (Problem, Robot)):
        return of.model
    return of


def compile_quantity(M, problem, *, parameters: bool = False) -> Callable[..., np.ndarray]:
    """See :func:`compile`; ``problem``: a model problem (its values bound) or a model robot."""
    import sympy
    from ..errors import InputError
    from ..kinematics.batch import compile_matrix, unvalued
    robot = getattr(problem, "robot", problem)
    values = problem.values if hasattr(problem, "values") else {**robot.constant_values, **dict(robot.parameters)}
    M = sympy.ImmutableMatrix(M) if isinstance(M, sympy.MatrixBase) else sympy.ImmutableMatrix([[M]])
    free = M.free_symbols
    variables = list(robot.joint_variables) + [q for q in robot.joint_rates if q in free]
    constants = {s: v for s, v in values.items() if s not in set(robot.joint_variables)}
    named = []
    if parameters:
        named = [s for s in robot.symbols if s in free or s in constants]
        constants = {s: v for s, v in constants.items() if s not in set(named)}
    missing = unvalued(M, variables + named, constants)
    if missing:
        raise InputError("no values for " + ", ".join(sorted(s.name for s in missing)) + " (a closed form of "
                         "the joint variables needs a number for every other symbol)", file="<python>",
                         field="compile")
    evaluate = compile_matrix(M, variables + named, constants)
    names = [s.name for s in named]

    def closed_form(Q, **given) -> np.ndarray:
        Q = np.asarray(Q, dtype=float)
        single = Q.ndim == 1
        batch = np.atleast_2d(Q)
        if batch.shape[1] != len(variables):
            raise ValueError(f"expected {len(variables)} values per configuration "
                             f"({', '.join(q.name for q in variables)}), got {batch.shape[1]}")
        if set(given) != set(names):
            raise TypeError(f"expected the parameters {', '.join(names) or 'none'}, got {', '.join(given) or 'none'}")
        columns = [np.broadcast_to(np.asarray(given[n], dtype=float), batch.shape[:1]) for n in names]
        out = evaluate(np.column_stack([batch, *columns]) if columns else batch)
        return out[0] if single else out

    closed_form.variables = tuple(q.name for q in variables)
    closed_form.parameters = tuple(names)
    return closed_form
