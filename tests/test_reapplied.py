"""Every step is its formula applied: each Recursion has its function, and on every bundled problem
each step -- results too -- is that function applied to the steps it names and its constants.

The reference is the step's own expression at the problem's random points and configuration
(the same evaluation answer keys use); the re-application is the function of
kinsolve/kinematics/recursions.py fed the expressions of the steps named as inputs.  A lost
direction is a direction: it agrees when it is parallel.  The one kind of step that cannot be
re-applied is a lost direction of a singular set with neither a closed form nor numbers (a
condition such as $a_2c_2 + a_3c_{23} = 0$): there is no point to take J at.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import sympy

from kinsolve.app.pipeline import solve_file
from kinsolve.checking.numeric import matrix_values
from kinsolve.checking.points import problem_points
from kinsolve.derivation import Recursion
from kinsolve.kinematics.recursions import RECURSIONS, SYMBOLIC_ONLY, NotNumeric, apply

ROOT = Path(__file__).resolve().parent.parent
BUNDLED = sorted(p.relative_to(ROOT).as_posix() for p in [*ROOT.glob("problems/*.yaml"),
                                                           *ROOT.glob("problems/robots/*.yaml")])
SLOW = {"problems/robots/puma560_singularity.yaml", "problems/robots/generic_7dof.yaml"}


def test_every_recursion_has_its_function():
    assert sorted(set(Recursion) - set(RECURSIONS)) == []


@pytest.mark.parametrize("recursion", sorted(SYMBOLIC_ONLY))
def test_the_formulas_of_the_symbols_refuse_numbers(recursion):
    """A derivative has no form on numbers: given numbers it says so, never a plausible matrix."""
    x = np.ones((3, 1))
    with pytest.raises(NotNumeric):
        RECURSIONS[recursion](x, **{name: x for name in _keywords(RECURSIONS[recursion])})


def _keywords(function) -> list[str]:
    import inspect
    return [p.name for p in inspect.signature(function).parameters.values() if p.kind is p.KEYWORD_ONLY]


def _parallel(a: np.ndarray, b: np.ndarray) -> bool:
    a, b = a.ravel(), b.ravel()
    return bool(np.linalg.matrix_rank(np.stack([a, b]), tol=1e-7 * max(1.0, np.abs(a).max(), np.abs(b).max())) <= 1
                and np.abs(a).max() > 1e-9)


def _derivations(path: str):
    found = solve_file(ROOT / path)
    for solution in found if isinstance(found, (list, tuple)) else [found]:
        yield solution.problem, solution.derivation


def _check_lost_direction(step, again, derivation) -> None:
    """A lost direction: parallel to the step's at the set's numbers, or as formulas at the points."""
    if step.value is not None and not again.free_symbols:
        want = np.array([[np.nan if x is None else x for x in row] for row in step.value], dtype=float)
        assert _parallel(np.array(again.evalf(), dtype=float), want), step.name
        return
    values = dict(derivation.values)
    ratio = sympy.Matrix(again).xreplace(values), sympy.Matrix(step.expression).xreplace(values)
    for point in range(3):
        at = {s: sympy.Rational(3 + point, 7 + 2 * k) for k, s in enumerate(sorted(ratio[0].free_symbols |
                                                                                 ratio[1].free_symbols, key=str))}
        a, b = (np.array(m.xreplace(at).evalf(), dtype=float) for m in ratio)
        assert _parallel(a, b), step.name


@pytest.mark.parametrize("path", [pytest.param(p, marks=pytest.mark.slow) if p in SLOW else p for p in BUNDLED])
def test_every_step_of_every_bundled_problem_is_its_formula_applied(path):
    checked = 0
    for problem, d in _derivations(path):
        points = problem_points(problem, f"reapplied/{path}", values=dict(d.values))
        computed, sources = d.computed(), d.sources()
        for step, found in zip(computed, sources):
            if step.recursion is None:
                assert not step.inputs
                continue
            inputs = [computed[k].expression for k in found]
            if step.recursion is Recursion.LOST_DIRECTION:
                try:
                    again = apply(step, inputs)
                except ArithmeticError:             # a set with neither a closed form nor numbers
                    assert not dict(step.operands)["q"]
                    continue
                _check_lost_direction(step, sympy.ImmutableMatrix(again), d)
                checked += 1
                continue
            again = sympy.ImmutableMatrix(apply(step, inputs))
            got = matrix_values(again, points.env, points.config, points.size)
            want = matrix_values(step.expression, points.env, points.config, points.size)
            constant = not step.expression.free_symbols      # numbers at the configuration (the rates)
            if not constant:
                np.testing.assert_allclose(got.points, want.points, rtol=1e-8, atol=1e-8, err_msg=step.name)
            if want.config is not None:
                np.testing.assert_allclose(got.config, want.config, rtol=1e-8, atol=1e-8, err_msg=step.name)
            checked += 1
    assert checked
