"""A simplification that runs out of time: reported, and the result still right."""
import numpy as np
import sympy

from kinsolve.io.problems import load_problem
from kinsolve.symbolic.context import SolveContext
from kinsolve.symbolic.simplify import compact
from kinsolve.solvers.registry import solve
from tests.conftest import ROOT, note_texts


def test_fallback_is_reported_and_numerically_equal():
    problem = load_problem(ROOT / "problems/p02.yaml")
    full = solve(problem)
    hurried = solve(problem, seconds=1e-6)
    assert any("took longer than" in n and "exact, not simplified" in n for n in note_texts(hurried))
    assert not any("took longer than" in n for n in note_texts(full))
    assert not hurried.failures                      # the three methods still agree exactly
    a, b = full.quantity("J").expression, hurried.quantity("J").expression
    symbols = sorted(a.free_symbols | b.free_symbols, key=lambda s: s.name)
    rng = np.random.default_rng(2)
    for _ in range(5):
        x = dict(zip(symbols, rng.uniform(-2, 2, len(symbols))))
        np.testing.assert_allclose(np.array(a.xreplace(x).evalf(), float), np.array(b.xreplace(x).evalf(), float),
                                   atol=1e-12)


def test_without_budget_or_when_not_hurried_nothing_changes():
    t2, t3 = sympy.symbols("theta2 theta3")
    e = sympy.sin(t2) * sympy.cos(t3) + sympy.cos(t2) * sympy.sin(t3)
    context = SolveContext.new(30)
    assert compact(e, context=context) == sympy.sin(t2 + t3) == compact(e)
    assert context.budget.fallbacks == []
    hurried = SolveContext.new(1e-6)
    kept = compact(e, context=hurried)
    assert hurried.budget.fallbacks and sympy.simplify(kept - e) == 0
