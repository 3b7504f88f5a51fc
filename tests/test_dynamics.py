"""kinsolve's inverse dynamics against references it does not share code with.

* Craig's closed τ of the two-link arm with point masses (Example 6.6), by an exact zero test of
  the difference with the symbolic derivation;
* τ of every arm of ``tests/data/dynamics_reference.json`` (frozen from Pinocchio, cross-checked
  against two numpy routes) to 1e-9 — both conventions, prismatic joints, fixed rows between the
  joints and at the ends, turned bases, motors, gears and friction, an end wrench;
* random arms of 2–7 joints with random inertial parameters against ``tests/dynamics_reference.py``'s
  Newton–Euler route in world axes (hypothesis), with reversed and scaled joints;
* the symbolic derivation of small random arms evaluated at a point = the numeric route.
"""
from __future__ import annotations

import json
import random

import numpy as np
import pytest
import sympy
from hypothesis import HealthCheck, given, settings, strategies as st

from kinsolve.kinematics.dynamics import inverse_dynamics
from kinsolve.model.inertia import LinkInertia
from kinsolve.model.robot import DHRow, Robot, joint_variable
from kinsolve.solvers.registry import make_problem, solve
from tests import dynamics_reference as dyn
from tests.conftest import ROOT, random_rows
from tests.test_recursions import check_graph

REFERENCE = json.loads((ROOT / "tests/data/dynamics_reference.json").read_text(encoding="utf-8"))
ARMS = REFERENCE["arms"]
TOLERANCE = 1e-9


def _inertia(row: dict) -> LinkInertia:
    e = {k: float(row.get("inertia", {}).get(k, 0.0)) for k in ("xx", "yy", "zz", "xy", "yz", "xz")}
    tensor = [[e["xx"], e["xy"], e["xz"]], [e["xy"], e["yy"], e["yz"]], [e["xz"], e["yz"], e["zz"]]]
    friction = row.get("friction", {})
    tc = friction.get("coulomb", 0.0)
    coulomb = tuple(tc) if isinstance(tc, (list, tuple)) else (tc, -tc)
    return LinkInertia(sympy.Float(row.get("mass", 0.0)), [sympy.Float(x) for x in row.get("com", (0, 0, 0))],
                       sympy.Matrix(tensor).applyfunc(sympy.Float), row.get("motor_inertia", 0),
                       row.get("gear_ratio", 1), friction.get("viscous", 0), coulomb)


def robot_of(entry: dict, scales=None) -> Robot:
    """A kinsolve robot of a reference arm (the joint field is k·q + its constant part; k = 1 unless
    ``scales`` gives one per row)."""
    rows = []
    for i, row in enumerate(entry["rows"], start=1):
        joint, q = row["joint"], joint_variable(i, row["joint"])
        k = 1 if scales is None else scales[i - 1]
        theta, d = (sympy.Float(row[f]) for f in ("theta", "d"))
        if joint == "revolute":
            theta = k * q + theta
        elif joint == "prismatic":
            d = k * q + d
        rows.append(DHRow(joint, theta, d, sympy.Float(row["a"]), sympy.Float(row["alpha"])))
    return Robot.from_rows("reference", entry["convention"], rows, atoms=False,
                           inertias=[_inertia(r) for r in entry["rows"]])


@pytest.mark.parametrize("name", tuple(ARMS))
def test_tau_of_every_reference_arm(name):
    entry = ARMS[name]
    robot = robot_of(entry)
    cases = entry["cases"]
    q, qd, qdd = (np.array([c[k] for c in cases]) for k in ("q", "qd", "qdd"))
    for case, tau in zip(cases, inverse_dynamics(robot, q, qd, qdd, gravity=entry["gravity_in_frame_0"],
                                                 wrench=None)
                         if not any(any(c["wrench"]) for c in cases) else [None] * len(cases)):
        if tau is None:
            w = case["wrench"]
            tau = inverse_dynamics(robot, case["q"], case["qd"], case["qdd"], gravity=entry["gravity_in_frame_0"],
                                   wrench=(w[:3], w[3:]))[0]
        assert dyn.relative(tau, case["tau"]) < TOLERANCE, (name, tau, case["tau"])


@pytest.mark.parametrize("name", tuple(ARMS))
def test_gravity_torques_of_every_reference_arm(name):
    """At rest, without a wrench: τ = g(q) of the reference."""
    entry = ARMS[name]
    robot = robot_of(entry)
    q = np.array([c["q"] for c in entry["cases"]])
    tau = inverse_dynamics(robot, q, 0 * q, 0 * q, gravity=entry["gravity_in_frame_0"])
    for t, case in zip(tau, entry["cases"]):
        assert dyn.relative(t, case["g"]) < TOLERANCE


def test_mass_matrix_from_unit_accelerations():
    """M(q) e_k = τ(q, 0, e_k) without gravity: the frozen M of the reference (the numeric path's
    route to the equations of motion)."""
    for name in ("three_link", "puma560", "random_modified_base"):
        entry = ARMS[name]
        robot = robot_of(entry)
        for case in entry["cases"]:
            n = len(case["q"])
            q = np.tile(case["q"], (n, 1))
            M = inverse_dynamics(robot, q, np.zeros((n, n)), np.eye(n), gravity=[0, 0, 0])
            assert dyn.relative(M.T, case["M"]) < TOLERANCE


def test_craig_two_link_symbolic():
    """Craig's τ₁, τ₂ (Example 6.6, gravity along −y₀): the difference is exactly zero."""
    t1, t2 = (joint_variable(i, "revolute") for i in (1, 2))
    l1, l2, m1, m2, g = sympy.symbols("l1 l2 m1 m2 g")
    arm = Robot.from_rows("craig", "modified", [DHRow("revolute", t1, 0, 0, 0), DHRow("revolute", t2, 0, l1, 0)],
                          inertias=[LinkInertia(m1, [l1, 0, 0]), LinkInertia(m2, [l2, 0, 0])])
    d = solve(make_problem("craig", "craig.yaml", arm, "dynamics", gravity=sympy.ImmutableMatrix([0, -g, 0])))
    (dd1, dd2), (a1, a2) = arm.joint_rates, arm.joint_accelerations
    c1, c2, s2, c12 = sympy.cos(t1), sympy.cos(t2), sympy.sin(t2), sympy.cos(t1 + t2)
    tau1 = (m2 * l2 ** 2 * (a1 + a2) + m2 * l1 * l2 * c2 * (2 * a1 + a2) + (m1 + m2) * l1 ** 2 * a1
            - m2 * l1 * l2 * s2 * dd2 ** 2 - 2 * m2 * l1 * l2 * s2 * dd1 * dd2 + m2 * l2 * g * c12 + (m1 + m2) * l1 * g * c1)
    tau2 = m2 * l1 * l2 * c2 * a1 + m2 * l1 * l2 * s2 * dd1 ** 2 + m2 * l2 * g * c12 + m2 * l2 ** 2 * (a1 + a2)
    tau = d.result.tau.expression
    assert sympy.simplify(sympy.expand_trig(tau[0] - tau1)) == 0
    assert sympy.simplify(sympy.expand_trig(tau[1] - tau2)) == 0


# --- random arms against the reference's route -------------------------------------------------------

def _random_arm(rng: random.Random, joints: int, convention: str) -> dict:
    """A random arm as the reference file writes one: rows with fixed ones between and at the ends,
    boxes of random sides turned against their frames, motors and friction on some joints."""
    rows = []
    kinds = [rng.choice(["revolute", "revolute", "prismatic"]) for _ in range(joints)]
    for kind in kinds:
        if rng.random() < 0.2:
            rows.append("fixed")
        rows.append(kind)
    if rng.random() < 0.4:
        rows.append("fixed")
    out = []
    for k, joint in enumerate(rows):
        sides = np.array([rng.uniform(0.05, 0.5) for _ in range(3)])
        mass = rng.uniform(0.2, 4.0)
        box = mass / 12 * np.diag([sides[1] ** 2 + sides[2] ** 2, sides[0] ** 2 + sides[2] ** 2,
                                   sides[0] ** 2 + sides[1] ** 2])
        a, b, c = (rng.uniform(-np.pi, np.pi) for _ in range(3))
        turn = (np.array([[np.cos(a), -np.sin(a), 0], [np.sin(a), np.cos(a), 0], [0, 0, 1]])
                @ np.array([[1, 0, 0], [0, np.cos(b), -np.sin(b)], [0, np.sin(b), np.cos(b)]])
                @ np.array([[np.cos(c), -np.sin(c), 0], [np.sin(c), np.cos(c), 0], [0, 0, 1]]))
        row = {"joint": joint, "theta": rng.uniform(-np.pi, np.pi), "d": rng.uniform(-0.4, 0.4),
               "a": rng.uniform(-0.5, 0.5), "alpha": rng.choice([0.0, np.pi / 2, -np.pi / 2, rng.uniform(-3, 3)]),
               "mass": mass, "com": [rng.uniform(-0.2, 0.2) for _ in range(3)],
               "inertia": dyn.tensor_entries(turn @ box @ turn.T)}
        if joint != "fixed" and rng.random() < 0.5:
            row.update(motor_inertia=rng.uniform(0, 1e-3), gear_ratio=rng.choice([1.0, 50.0, -30.0]),
                       friction={"viscous": rng.uniform(0, 1), "coulomb": [rng.uniform(0, 0.5), -rng.uniform(0, 0.5)]})
        out.append(row)
    return {"convention": convention, "rows": out}


@pytest.mark.slow
@settings(max_examples=30, deadline=None, database=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.integers(0, 2 ** 32 - 1), st.integers(2, 7), st.sampled_from(["standard", "modified"]))
def test_random_arms_against_the_route(seed, joints, convention):
    _against_the_route(seed, joints, convention)


@settings(max_examples=3, deadline=None, database=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.integers(0, 2 ** 32 - 1), st.integers(2, 4), st.sampled_from(["standard", "modified"]))
def test_a_few_random_arms_against_the_route(seed, joints, convention):
    _against_the_route(seed, joints, convention)


def _against_the_route(seed, joints, convention):
    rng = random.Random(seed)
    entry = _random_arm(rng, joints, convention)
    arm = dyn.Arm.from_json(entry)
    K = 4
    q = np.array([[rng.uniform(-np.pi, np.pi) if r[0] == "revolute" else rng.uniform(-0.5, 0.5)
                   for r in arm.rows if r[0] != "fixed"] for _ in range(K)])
    qd, qdd = (np.array([[rng.uniform(-2, 2) for _ in range(arm.n)] for _ in range(K)]) for _ in range(2))
    gravity = [rng.uniform(-10, 10) for _ in range(3)]
    wrench = np.array([rng.uniform(-5, 5) for _ in range(6)])
    ours = inverse_dynamics(robot_of(entry), q, qd, qdd, gravity=gravity, wrench=(wrench[:3], wrench[3:]))
    theirs = dyn.inverse_dynamics(arm, q, qd, qdd, gravity=gravity, wrench=wrench)
    assert dyn.relative(ours, theirs) < 1e-9


@settings(max_examples=3, deadline=None, database=None)
@given(st.integers(0, 2 ** 32 - 1), st.sampled_from(["standard", "modified"]))
def test_reversed_and_scaled_joints(seed, convention):
    """A joint field k·q + c: the joint moves by k·q̇, k·q̈ and its torque is k times the load about its
    axis -- the reference arm at q' = k·q, with τ = k·τ' (the motor and friction act on q itself, so
    none here)."""
    rng = random.Random(seed)
    entry = _random_arm(rng, rng.randint(2, 5), convention)
    for row in entry["rows"]:
        row.pop("motor_inertia", None), row.pop("gear_ratio", None), row.pop("friction", None)
    arm = dyn.Arm.from_json(entry)
    scales = [rng.choice([1, -1, 2, -0.5]) if r["joint"] != "fixed" else 1 for r in entry["rows"]]
    k = np.array([s for s, r in zip(scales, entry["rows"]) if r["joint"] != "fixed"], dtype=float)
    q, qd, qdd = (np.array([rng.uniform(-1, 1) for _ in range(arm.n)]) for _ in range(3))
    ours = inverse_dynamics(robot_of(entry, scales), q, qd, qdd)
    theirs = dyn.inverse_dynamics(arm, k * q, k * qd, k * qdd)
    assert dyn.relative(ours[0], k * theirs) < 1e-9


@pytest.mark.parametrize("seed,convention", [(1, "standard"), (2, "modified"),
                                             pytest.param(3, "standard", marks=pytest.mark.slow),
                                             pytest.param(4, "modified", marks=pytest.mark.slow)])
def test_symbolic_derivation_at_a_point(seed, convention):
    """The symbolic τ of a small random arm (exact numbers in its rows), at a point = the route."""
    rng = random.Random(seed)
    entry = _random_arm(rng, 2, convention)
    for row in entry["rows"]:
        for key in ("theta", "d", "a", "alpha", "mass"):
            row[key] = round(row[key], 1)
    robot = robot_of(entry)
    derivation = solve(make_problem("r", "r.yaml", robot, "dynamics"))
    q, qd, qdd = ([rng.uniform(-1, 1) for _ in range(robot.n and len(robot.joints))] for _ in range(3))
    values = {**dict(zip(robot.joint_variables, q)), **dict(zip(robot.joint_rates, qd)),
              **dict(zip(robot.joint_accelerations, qdd)), sympy.Symbol("g"): 9.81}
    ours = np.array([float(e.xreplace(values)) for e in derivation.result.tau.expression])
    theirs = dyn.inverse_dynamics(dyn.Arm.from_json(entry), q, qd, qdd)
    assert dyn.relative(ours, theirs) < 1e-9


# --- the step graph ------------------------------------------------------------------------------------

@pytest.mark.slow
@settings(max_examples=6, deadline=None, database=None)
@given(st.integers(0, 10_000))
def test_dynamics_steps_are_their_recursions_applied(seed):
    """Every step re-applied to numbers, one point at a time and in one batch, gives the step again
    (random arms of both conventions with prismatic and fixed rows, rate scales, symbolic masses,
    full tensors, motors and friction)."""
    rng = random.Random(seed)
    rows = random_rows(rng, 3, fixed=rng.random() < 0.5)
    scales = [rng.choice([1, 1, -1, 2]) for _ in rows]
    inertias = []
    for i, (joint, *_ ) in enumerate(rows, start=1):
        r = [sympy.Rational(rng.randint(-5, 5), 10) for _ in range(6)]
        tensor = sympy.Matrix([[2 + r[0], r[3], r[5]], [r[3], 2 + r[1], r[4]], [r[5], r[4], 2 + r[2]]])
        drive = {} if joint == "fixed" or rng.random() < 0.5 else dict(
            motor_inertia=sympy.Rational(1, 100), gear_ratio=rng.choice([1, -20]), viscous=sympy.Symbol(f"B{i}"),
            coulomb=(sympy.Rational(1, 5), -sympy.Rational(1, 10)))
        inertias.append(LinkInertia(sympy.Symbol(f"m{i}"), [sympy.Rational(rng.randint(-3, 3), 10) for _ in range(3)],
                                    tensor, **drive))
    dh = []
    for i, ((joint, theta, d, a, alpha), k) in enumerate(zip(rows, scales), start=1):
        q = joint_variable(i, joint)
        dh.append(DHRow(joint, theta + k * q if joint == "revolute" else theta,
                        d + k * q if joint == "prismatic" else d, a, alpha))
    robot = Robot.from_rows("r", rng.choice(["standard", "modified"]), dh, inertias=inertias)
    d = solve(make_problem("t", "t.yaml", robot, "dynamics"))
    assert check_graph(d, seed) >= 4 * robot.n + len(robot.joints)


# --- the gravity load in statics -------------------------------------------------------------------------

@pytest.mark.parametrize("name", ["craig_two_link", "craig_two_link_standard", "three_link",
                                  *(pytest.param(n, marks=pytest.mark.slow) for n in (
                                      "random_standard_rpr", "random_modified_fixed_end", "random_standard_fixed_first"))])
def test_statics_gravity_load_is_the_reference_g(name):
    """Statics with the links' masses and gravity, no wrench: τ = the reference's g(q) = the dynamics'
    τ at rest (q̇ = q̈ = 0)."""
    from kinsolve.model.problem import Wrench
    entry = ARMS[name]
    robot = robot_of(entry)
    zero = sympy.ImmutableMatrix.zeros(3, 1)
    for case in entry["cases"][:2]:
        configuration = tuple(zip(robot.joint_variables, (sympy.Float(x) for x in case["q"])))
        gravity = sympy.ImmutableMatrix([sympy.Float(x) for x in entry["gravity_in_frame_0"]])
        statics = solve(make_problem("s", "s.yaml", robot, "statics", configuration=configuration,
                                     wrench=Wrench(robot.n, zero, zero), gravity=gravity))
        tau = np.array(statics.result.tau.value, dtype=float).ravel()
        assert dyn.relative(tau, case["g"]) < TOLERANCE, name
        n = len(case["q"])
        at_rest = inverse_dynamics(robot, case["q"], np.zeros(n), np.zeros(n), gravity=entry["gravity_in_frame_0"])[0]
        assert dyn.relative(tau, at_rest) < TOLERANCE


@pytest.mark.slow
def test_statics_gravity_steps_are_their_recursions_applied():
    from kinsolve.model.problem import Wrench
    for seed, convention in ((5, "standard"), (6, "modified")):
        rng = random.Random(seed)
        entry = _random_arm(rng, 3, convention)
        for row in entry["rows"]:
            for key in ("theta", "d", "a", "alpha", "mass"):
                row[key] = round(row[key], 1)
        robot = robot_of(entry)
        F = sympy.ImmutableMatrix(sympy.symbols("F1:4"))
        d = solve(make_problem("s", "s.yaml", robot, "statics", wrench=Wrench(robot.n, F, F),
                               gravity=sympy.ImmutableMatrix([0, 0, -sympy.Symbol("g")])))
        assert check_graph(d, seed) >= 2 * len(robot.joints)


def test_the_library_puma560_has_the_toolbox_parameters():
    """The bundled PUMA 560 (Craig's table with the toolbox's inertial parameters, motors and friction
    moved into Craig's frames) gives the reference's τ (Pinocchio's, frozen) at its states; the published
    tensors of links 1 (0 + 0 < 0.35) and 3 (0.066 + 0.0125 < 0.086) break the triangle inequality: noted."""
    from kinsolve.io.robots import load_library
    from kinsolve.model.problem import RobotOrigin
    from kinsolve.solvers.propagation import inertia_notes
    robot = load_library(RobotOrigin("bundled", "kinsolve/library/robots.yaml"), only="puma560")["puma560"]
    entry = ARMS["puma560_craig"]
    for case in entry["cases"]:
        w = case["wrench"]
        tau = inverse_dynamics(robot, case["q"], case["qd"], case["qdd"], gravity=entry["gravity_in_frame_0"],
                               wrench=(w[:3], w[3:]), values=robot.parameter_values)[0]
        assert dyn.relative(tau, case["tau"]) < TOLERANCE
    assert {(n["row"], n["reason"]) for n in inertia_notes(robot)} == {(1, "triangle"), (3, "triangle")}


def test_the_library_panda_has_feasible_parameters_and_the_routes_torques():
    """The bundled Panda's identified parameters (Gaz et al. 2019) are physically consistent (no note),
    and kinsolve's τ on it equals the reference's route on the same numbers."""
    from kinsolve.io.robots import load_library
    from kinsolve.model.problem import RobotOrigin
    from kinsolve.solvers.propagation import inertia_notes
    robot = load_library(RobotOrigin("bundled", "kinsolve/library/robots.yaml"), only="panda")["panda"]
    assert inertia_notes(robot) == () and sum(float(l.inertia.mass) for l in robot.joints) == pytest.approx(16.062132, abs=1e-9)   # the tables' masses, summed
    rows = []
    for row, link in zip(robot.rows, robot.links):
        fields = {k: float(getattr(row, k).subs(link.q, 0)) if link.q is not None else float(getattr(row, k))
                  for k in ("theta", "d", "a", "alpha")}
        entry = {"joint": row.joint.value, **fields}
        if link.inertia is not None:
            I = np.array(link.inertia.inertia, dtype=float)
            entry.update(mass=float(link.inertia.mass), com=[float(x) for x in link.inertia.com],
                         inertia=dyn.tensor_entries(I))
        rows.append(entry)
    arm = dyn.Arm.from_json({"convention": "modified", "rows": rows})
    rng = np.random.default_rng(4)
    q, qd, qdd = (rng.uniform(-2, 2, (5, 7)) for _ in range(3))
    assert dyn.relative(inverse_dynamics(robot, q, qd, qdd), dyn.inverse_dynamics(arm, q, qd, qdd)) < 1e-9
