"""The step graph: every propagation step names its formula, its inputs and its constants, and the
one recursion function the solver called gives the step again from numbers.

The reference is the derivation's own symbolic value at random numbers (checked elsewhere
against finite differences of an independent FK, the three Jacobian methods and Robotics
Toolbox); what this shows is that the *numeric* route -- the pure functions of
kinematics/recursions.py fed numbers, one point at a time and many points in one call, as
grading will call them -- is the same computation, on random arms of both conventions with
prismatic and fixed rows, rate scales k and tools on any frame.
"""
from __future__ import annotations

import random

import numpy as np
import pytest
import sympy
from hypothesis import given, settings
from hypothesis import strategies as st

from kinsolve.derivation import Quantity
from kinsolve.kinematics.recursions import RECURSIONS, SYMBOLIC_ONLY, NotNumeric, apply
from kinsolve.model.problem import Tool, Wrench
from kinsolve.solvers.jacobian import solve_jacobian
from kinsolve.solvers.registry import make_problem
from kinsolve.solvers.statics import solve_statics
from kinsolve.solvers.velocity import solve_velocity
from tests.conftest import random_rows, robot_from

PROPAGATED = (Quantity.F, Quantity.N, Quantity.OMEGA, Quantity.V, Quantity.TAU)


def _number(M, point) -> np.ndarray:
    return np.array(sympy.Matrix(M).xreplace(point).evalf(), dtype=float)


def _point(derivation, rng) -> dict:
    """Random numbers for every symbol any step or constant holds."""
    symbols = set()
    for step in derivation.steps:
        symbols |= step.expression.free_symbols
        for _, operand in step.operands:
            symbols |= operand.free_symbols
    return {s: sympy.Float(rng.uniform(-1.5, 1.5)) for s in sorted(symbols, key=lambda s: s.name)}


def check_graph(derivation, seed: int) -> int:
    """Every step with a recursion function, re-applied to numbers; returns how many were checked."""
    rng = random.Random(seed)
    points = [_point(derivation, rng) for _ in range(2)]
    by_name = {s.name: s for s in derivation.steps}
    numbers = {}                                 # step name -> its value at each point (as N x r x c)

    def at_points(step):
        if step.name not in numbers:
            numbers[step.name] = np.stack([_number(step.expression, p) for p in points])
        return numbers[step.name]

    checked = 0
    for step in derivation.steps:
        if step.quantity in PROPAGATED and step.inputs:
            assert step.recursion in RECURSIONS, step.name
        if step.recursion not in RECURSIONS:
            continue
        assert all(name in by_name for name in step.inputs), (step.name, step.inputs)
        inputs = [at_points(by_name[name]) for name in step.inputs]
        operands = {k: np.stack([_number(v, p) for p in points]) for k, v in step.operands}
        function, want = RECURSIONS[step.recursion], at_points(step)
        if step.recursion in SYMBOLIC_ONLY:          # a derivative: refused on numbers, applied to formulas
            with pytest.raises(NotNumeric):
                function(*[x[0] for x in inputs], **{n: v[0] for n, v in operands.items()})
            again = apply(step, [by_name[name].expression for name in step.inputs])
            np.testing.assert_allclose(np.stack([_number(again, p) for p in points]), want, atol=1e-9,
                                       err_msg=step.name)
            checked += 1
            continue
        one_by_one = np.stack([function(*[x[k] for x in inputs], **{n: v[k] for n, v in operands.items()})
                               for k in range(len(points))])
        batch = function(*inputs, **operands)
        np.testing.assert_allclose(one_by_one.reshape(want.shape), want, atol=1e-9, err_msg=step.name)
        np.testing.assert_allclose(np.broadcast_to(batch, want.shape), want, atol=1e-9, err_msg=step.name)
        checked += 1
    return checked


def _arm(seed: int, n: int = 4):
    rng = random.Random(seed)
    rows = random_rows(rng, n)
    scales = [rng.choice([1, 1, -1, 2]) for _ in rows]
    return rng, robot_from(rows, rng.choice(["standard", "modified"]), scales=scales)


def _tool(rng, robot):
    if rng.random() < 0.5:
        return None
    R = sympy.ImmutableMatrix(sympy.rot_axis1(sympy.pi / 2) if rng.random() < 0.5 else sympy.eye(3))
    return Tool(rng.randint(0, robot.n), sympy.ImmutableMatrix([rng.randint(-3, 3) / 4 for _ in range(3)]), R)


@settings(max_examples=8, deadline=None, database=None)
@given(st.integers(0, 10_000))
def test_statics_steps_are_their_recursions_applied(seed):
    rng, robot = _arm(seed, 3)
    frame = rng.randint(1, robot.n)
    wrench = Wrench(frame, sympy.ImmutableMatrix([rng.randint(-3, 3) for _ in range(3)]),
                    sympy.ImmutableMatrix(sympy.symbols("m1 m2 m3")))
    d = solve_statics(make_problem("t", "t.yaml", robot, "statics", wrench=wrench, tool=_tool(rng, robot)))
    assert check_graph(d, seed) >= 2 * (frame - 1) + len(robot.joints)


@settings(max_examples=8, deadline=None, database=None)
@given(st.integers(0, 10_000))
def test_velocity_steps_are_their_recursions_applied(seed):
    rng, robot = _arm(seed, 3)
    base = tuple(sympy.ImmutableMatrix([rng.randint(-2, 2) for _ in range(3)]) for _ in range(2)) \
        if rng.random() < 0.3 else None                                       # sometimes a moving base
    d = solve_velocity(make_problem("t", "t.yaml", robot, "velocity", base_velocity=base, tool=_tool(rng, robot)))
    assert check_graph(d, seed) >= 2 * robot.n


@settings(max_examples=4, deadline=None, database=None)
@given(st.integers(0, 10_000))
def test_jacobian_steps_of_every_method_are_their_recursions_applied(seed):
    rng, robot = _arm(seed, 3)
    d = solve_jacobian(make_problem("t", "t.yaml", robot, "jacobian", frame=rng.randint(0, robot.n),
                                    tool=_tool(rng, robot)))
    assert check_graph(d, seed) >= 4 * robot.n


@settings(max_examples=4, deadline=None, database=None)
@given(st.integers(0, 10_000))
def test_singularity_and_inverse_steps_are_their_recursions_applied(seed):
    """The rows analysed (S J), the rank measure of a square, tall or wide J, the inverse from adj J
    and det J, and the rates from it -- on numbers as on formulas."""
    from kinsolve.solvers.inverse import solve_inverse
    from kinsolve.solvers.singularity import solve_singularity
    rng, robot = _arm(seed, 2)
    rows = rng.choice([None, ("vx", "vy"), ("vx", "vy", "vz"), ("vx",)])
    d = solve_singularity(make_problem("t", "t.yaml", robot, "singularity", rows=rows))
    assert check_graph(d, seed) >= 1 + (d.result.det is not None)
    y = sympy.ImmutableMatrix(sympy.symbols("y1 y2"))
    d = solve_inverse(make_problem("t", "t.yaml", robot, "inverse", rows=("vx", "vy"), cartesian_velocity=y))
    assert check_graph(d, seed) >= 1


def test_the_lectures_planar_arm_records_the_lectures_graph():
    """Standard DH: the bracket in frame i first, then turned into frame i+1 -- names, formulas, inputs."""
    rows = [("revolute", 0, 0, 1, 0), ("revolute", 0, 0, 1, 0)]
    d = solve_velocity(make_problem("t", "t.yaml", robot_from(rows, "standard"), "velocity"))
    graph = {s.name: (str(s.recursion) if s.recursion else None, s.inputs) for s in d.steps}
    assert graph == {"omega_0_0": (None, ()), "v_0_0": (None, ()),
                     "omega_0_1": ("angular_rate", ("omega_0_0",)), "omega_1": ("rotate", ("omega_0_1",)),
                     "v_0_1": ("lever_u", ("v_0_0", "omega_0_1")), "v_1": ("rotate", ("v_0_1",)),
                     "omega_1_2": ("angular_rate", ("omega_1",)), "omega_2": ("rotate", ("omega_1_2",)),
                     "v_1_2": ("lever_u", ("v_1", "omega_1_2")), "v_2": ("rotate", ("v_1_2",))}


@pytest.mark.parametrize("convention, moment", [("standard", "moment_u"), ("modified", "moment_p")])
def test_each_convention_names_its_own_moment_formula(convention, moment):
    rows = [("revolute", 0, 0, 1, 0), ("revolute", 0, 0, 1, 0)]
    wrench = Wrench(2, sympy.ImmutableMatrix([0, 1, 0]), sympy.ImmutableMatrix([0, 0, 0]))
    d = solve_statics(make_problem("t", "t.yaml", robot_from(rows, convention), "statics", wrench=wrench))
    n_1 = next(s for s in d.steps if s.name == "n_1")
    assert str(n_1.recursion) == moment and n_1.inputs == ("n_2", "f_1")
    assert [name for name, _ in n_1.operands] == ["R", "P"]


@pytest.mark.parametrize("seed", range(6))
def test_every_quantity_of_every_task_has_a_name_of_its_own(seed):
    """On random arms of both conventions, with prismatic and fixed rows and a tool on an inner or
    the last frame, no two quantities of a derivation share a name (one that shares it with itself --
    a result that is a step again -- is one quantity); velocities in the base and in the end frame."""
    from kinsolve.solvers.registry import solve
    rng = random.Random(seed)
    convention = ("standard", "modified")[seed % 2]
    rows = random_rows(rng, 3, fixed=seed % 3 == 0)
    robot = robot_from(rows, convention)
    tool = Tool(rng.randint(1, len(rows)), sympy.ImmutableMatrix([sympy.Rational(1, 2), 0, sympy.Rational(1, 4)]))
    wrench = Wrench(len(rows), sympy.ImmutableMatrix([1, 2, 3]), sympy.ImmutableMatrix([0, 1, 0]))
    problems = [("statics", dict(wrench=wrench, tool=tool)), ("velocity", dict(frame=0)), ("velocity", dict(tool=tool)),
                ("jacobian", dict(frame=len(rows), tool=tool)), ("jacobian", dict(frame=0)), ("fk", {}),
                ("singularity", {}), ("inverse", dict(rows=("vx", "vy", "vz"),
                                                      cartesian_velocity=sympy.ImmutableMatrix([1, 0, 0])))]
    for task, fields in problems:
        d = solve(make_problem(task, f"{task}.yaml", robot, task, **fields))
        assert d.clashes() == ()
        distinct = {}
        for step in d.computed():
            distinct.setdefault(step.name, []).append(step)
        for name, steps in distinct.items():
            assert all(s.quantity == steps[0].quantity and s.frame == steps[0].frame and s.of == steps[0].of
                       for s in steps), (task, name)


def test_an_inverse_of_rows_that_lose_rank_everywhere_is_refused_not_written_with_infinities():
    """vz and ωz of a planar arm: det J is identically zero, so adj J / det J does not exist -- no
    J⁻¹ step, a note that says why, joint rates from the numbers (least squares or damped)."""
    from kinsolve.derivation import NoteCode
    from kinsolve.solvers.inverse import solve_inverse
    robot = robot_from([("revolute", 0, 0, 1, 0), ("revolute", 0, 0, 1, 0)], "standard")
    q = robot.joint_variables
    d = solve_inverse(make_problem("t", "t.yaml", robot, "inverse", rows=("vz", "wz"),
                                   cartesian_velocity=sympy.ImmutableMatrix([0, 1]),
                                   configuration=((q[0], sympy.pi / 6), (q[1], sympy.pi / 3))))
    assert "J_inv" not in d.names() and NoteCode.ALWAYS_SINGULAR in [n.code for n in d.notes]
    assert not any(s.expression.has(sympy.zoo, sympy.oo, sympy.nan) for s in d.steps)
    rates = np.array(d.result.joint_rates.value, dtype=float).ravel()
    assert rates.sum() == pytest.approx(1.0, abs=1e-2)      # ω_z = θ̇₁ + θ̇₂, the one row J can reach
