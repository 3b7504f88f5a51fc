"""The equations of motion against independent references.

* the frozen M, C (Christoffel's) and g of the reference arms (Pinocchio's, cross-checked by
  Robotics Toolbox and by the numpy routes of ``tests/dynamics_reference.py``), every arm: both
  conventions, fixed rows before, between and after the joints, prismatic joints first, geared
  motors, a turned base (M, C and g stay those of frame 0);
* Craig's closed forms for the two-link arm, written out here;
* Newton–Euler's τ = Mq̈ + Cq̇ + g, exactly, on the bundled arms;
* random arms of 2–7 joints against the Lagrange route of the reference (M from the link
  Jacobians, g from the potential energy, C from differences of M);
* the forward dynamics: the q̈ it gives, fed to the numeric Newton–Euler, returns the given τ.
"""
from __future__ import annotations

import json
import random

import numpy as np
import pytest
import sympy
from hypothesis import HealthCheck, given, settings, strategies as st
from typer.testing import CliRunner

from kinsolve.cli.commands import app
from kinsolve.derivation import NoteCode
from kinsolve.derivation.step import evaluate
from kinsolve.io.problems import load_problem
from kinsolve.kinematics.dynamics import inverse_dynamics
from kinsolve.model.inertia import LinkInertia
from kinsolve.model.robot import DHRow, Robot, joint_variable
from kinsolve.solvers.registry import make_problem, solve
from tests import dynamics_reference as dyn
from tests.conftest import ROOT
from tests.test_dynamics import ARMS, TOLERANCE, _random_arm, robot_of

# the reference arms with generic angles and full tensors in floating point take the symbolic
# derivation tens of seconds each (the slow tier's); those of five joints and more, minutes (their
# M is checked numerically in tests/test_dynamics.py, the PUMA's symbolically from the library below)
QUICK = ("craig_two_link", "craig_two_link_standard", "three_link")
SYMBOLIC = tuple(n for n, e in ARMS.items() if sum(r["joint"] != "fixed" for r in e["rows"]) <= 4)


def exact_arm(rng: random.Random, joints: int, convention: str) -> dict:
    """A random arm (as the reference file writes one) whose numbers are short decimals and whose
    twists are 0 or ±90°, so that the symbolic derivation stays exact and small: fixed rows, prismatic
    joints, full inertia tensors, motors and friction as :func:`tests.test_dynamics._random_arm` has them."""
    entry = _random_arm(rng, joints, convention)
    for row in entry["rows"]:
        for key in ("theta", "d", "a", "mass"):
            row[key] = round(row[key], 1) or 0.5
        row["alpha"] = rng.choice([0.0, np.pi / 2, -np.pi / 2])
        row["com"] = [round(x, 1) for x in row["com"]]
        row["inertia"] = {k: round(v, 2) for k, v in row["inertia"].items()}
        row["inertia"].update(xx=row["inertia"]["xx"] + 0.2, yy=row["inertia"]["yy"] + 0.2, zz=row["inertia"]["zz"] + 0.2)
        if "motor_inertia" in row:
            row["motor_inertia"] = round(row["motor_inertia"], 5)
            row["friction"] = {"viscous": round(row["friction"]["viscous"], 2),
                               "coulomb": [round(c, 2) for c in row["friction"]["coulomb"]]}
    return entry


def exact_robot(entry: dict) -> Robot:
    """The kinsolve robot of :func:`exact_arm`'s entry, its numbers exact (±90° as π/2)."""
    def exact(x: float):
        if abs(abs(x) - np.pi / 2) < 1e-12:
            return sympy.sign(x) * sympy.pi / 2
        return sympy.Rational(repr(round(float(x), 6)))
    rows = []
    for i, row in enumerate(entry["rows"], start=1):
        joint, q = row["joint"], joint_variable(i, row["joint"])
        theta, d = exact(row["theta"]), exact(row["d"])
        theta, d = (theta + q, d) if joint == "revolute" else (theta, d + q) if joint == "prismatic" else (theta, d)
        rows.append(DHRow(joint, theta, d, exact(row["a"]), exact(row["alpha"])))
    inertias = []
    for row in entry["rows"]:
        e = {k: exact(row["inertia"].get(k, 0.0)) for k in ("xx", "yy", "zz", "xy", "yz", "xz")}
        friction = row.get("friction", {})
        coulomb = tuple(exact(c) for c in friction.get("coulomb", (0.0, 0.0)))
        inertias.append(LinkInertia(exact(row["mass"]), [exact(x) for x in row["com"]],
                                    sympy.Matrix([[e["xx"], e["xy"], e["xz"]], [e["xy"], e["yy"], e["yz"]],
                                                  [e["xz"], e["yz"], e["zz"]]]),
                                    exact(row.get("motor_inertia", 0.0)), exact(row.get("gear_ratio", 1.0)),
                                    exact(friction.get("viscous", 0.0)), coulomb))
    return Robot.from_rows("exact", entry["convention"], rows, inertias=inertias)


def _eom(robot: Robot, gravity=None, **spec):
    g = None if gravity is None else sympy.ImmutableMatrix([sympy.Rational(repr(x)) for x in gravity])
    return solve(make_problem("eom", "eom.yaml", robot, "equations_of_motion", gravity=g, **spec))


def _at(M, robot: Robot, q, qd=None) -> np.ndarray:
    values = {**dict(zip(robot.joint_variables, q)), sympy.Symbol("g"): 9.81}
    if qd is not None:
        values.update(zip(robot.joint_rates, qd))
    return np.array(evaluate(sympy.ImmutableMatrix(M), values), dtype=float)   # through its u_k and atoms


@pytest.mark.parametrize("name", [n if n in QUICK else pytest.param(n, marks=pytest.mark.slow) for n in SYMBOLIC])
def test_m_c_g_of_every_reference_arm(name):
    entry = ARMS[name]
    robot = robot_of(entry)
    d = _eom(robot, entry["gravity_in_frame_0"])
    assert not d.failures, d.failures
    M, C, g = (d.result.M.expression, d.result.C.expression, d.result.g.expression)
    for case in entry["cases"]:
        assert dyn.relative(_at(M, robot, case["q"]), case["M"]) < TOLERANCE, name
        assert dyn.relative(_at(C, robot, case["q"], case["qd"]), case["C"]) < TOLERANCE, name
        assert dyn.relative(_at(g, robot, case["q"])[:, 0], case["g"]) < TOLERANCE, name


@pytest.mark.slow
def test_the_library_puma560_has_the_reference_m_c_g():
    """The bundled PUMA 560 problem's symbolic M, C, g at the reference states: Pinocchio's, frozen."""
    problem = load_problem(ROOT / "problems/robots/puma560_eom.yaml")
    d = solve(problem)
    assert not d.failures, d.failures
    robot, entry = problem.robot, ARMS["puma560_craig"]
    values = dict(d.values)
    for case in entry["cases"]:
        point = {**values, **dict(zip(robot.joint_variables, case["q"])), **dict(zip(robot.joint_rates, case["qd"]))}
        M, C, g = (np.array(evaluate(X.expression, point), dtype=float) for X in (d.result.M, d.result.C, d.result.g))
        assert dyn.relative(M, case["M"]) < TOLERANCE and dyn.relative(C, case["C"]) < TOLERANCE
        assert dyn.relative(g[:, 0], case["g"]) < TOLERANCE


def _craig():
    t1, t2 = (joint_variable(i, "revolute") for i in (1, 2))
    l1, l2, m1, m2, g = sympy.symbols("l1 l2 m1 m2 g")
    arm = Robot.from_rows("craig", "modified", [DHRow("revolute", t1, 0, 0, 0), DHRow("revolute", t2, 0, l1, 0)],
                          inertias=[LinkInertia(m1, [l1, 0, 0]), LinkInertia(m2, [l2, 0, 0])])
    return arm, (t1, t2, l1, l2, m1, m2, g)


def test_craig_two_link_closed_forms():
    """Craig's M and G (6.59–6.60) and the Christoffel C of his V = Cq̇, entry by entry, exactly."""
    arm, (t1, t2, l1, l2, m1, m2, g) = _craig()
    d = solve(make_problem("craig", "craig.yaml", arm, "equations_of_motion",
                           gravity=sympy.ImmutableMatrix([0, -g, 0])))
    (d1, d2) = arm.joint_rates
    c1, c2, s2, c12 = sympy.cos(t1), sympy.cos(t2), sympy.sin(t2), sympy.cos(t1 + t2)
    M = sympy.Matrix([[m2 * l2 ** 2 + 2 * m2 * l1 * l2 * c2 + (m1 + m2) * l1 ** 2, m2 * l2 ** 2 + m2 * l1 * l2 * c2],
                      [m2 * l2 ** 2 + m2 * l1 * l2 * c2, m2 * l2 ** 2]])
    h = -m2 * l1 * l2 * s2
    C = sympy.Matrix([[h * d2, h * (d1 + d2)], [-h * d1, 0]])
    G = sympy.Matrix([m2 * l2 * g * c12 + (m1 + m2) * l1 * g * c1, m2 * l2 * g * c12])
    for ours, theirs in ((d.result.M.expression, M), (d.result.C.expression, C), (d.result.g.expression, G)):
        assert sympy.simplify(sympy.expand_trig(sympy.Matrix(ours) - theirs)) == sympy.zeros(*theirs.shape)
    codes = {n.code for n in d.notes}
    assert {NoteCode.EOM_ROUTE, NoteCode.MASS_MATRIX_SYMMETRIC, NoteCode.SKEW_SYMMETRIC,
            NoteCode.EQUATIONS_MATCH} <= codes
    assert NoteCode.FRICTION_APART not in codes and not d.failures


@pytest.mark.parametrize("path", ["problems/craig_two_link_dynamics.yaml", "problems/three_link_dynamics.yaml"])
def test_newton_euler_tau_is_m_qdd_plus_c_qd_plus_g_exactly(path):
    """On the bundled arms: the τ of the dynamics task minus Mq̈ + Cq̇ + g of this one is exactly 0."""
    problem = load_problem(ROOT / path)
    tau = solve(problem).result.tau.expression
    d = solve(make_problem("eom", path, problem.robot, "equations_of_motion", gravity=problem.spec.gravity))
    robot = problem.robot
    qd, qdd = sympy.Matrix(robot.joint_rates), sympy.Matrix(robot.joint_accelerations)
    rest = sympy.Matrix(tau) - (sympy.Matrix(d.result.M.expression) * qdd + sympy.Matrix(d.result.C.expression) * qd
                                + sympy.Matrix(d.result.g.expression))
    assert sympy.simplify(sympy.expand_trig(sympy.expand(rest))) == sympy.zeros(len(robot.joints), 1)


def _against_lagrange(seed: int, joints: int, convention: str) -> None:
    rng = random.Random(seed)
    entry = exact_arm(rng, joints, convention)
    arm = dyn.Arm.from_json(entry)
    robot = exact_robot(entry)
    gravity = [round(rng.uniform(-10, 10), 1) for _ in range(3)]
    d = _eom(robot, gravity)
    assert not d.failures, d.failures
    q = [rng.uniform(-np.pi, np.pi) if r[0] == "revolute" else rng.uniform(-0.5, 0.5) for r in arm.rows if r[0] != "fixed"]
    qd = [rng.uniform(-2, 2) for _ in range(arm.n)]
    M = _at(d.result.M.expression, robot, q)
    assert _close(M, dyn.lagrange_mass_matrix(arm, np.array(q)), 1e-7)
    assert _close(_at(d.result.g.expression, robot, q)[:, 0], dyn.lagrange_gravity(arm, np.array(q), gravity), 1e-7)
    C = _at(d.result.C.expression, robot, q, qd)
    assert _close(C, dyn.lagrange_coriolis(arm, np.array(q), np.array(qd)), 1e-6)


def _close(ours, theirs, tolerance: float) -> bool:
    """Within ``tolerance`` of the larger of 1 and the largest entry (the route's differences leave
    noise of about 1e-12 where an entry is 0)."""
    return float(np.abs(np.asarray(ours) - theirs).max()) <= tolerance * max(1.0, float(np.abs(theirs).max()))


@settings(max_examples=3, deadline=None, database=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.integers(0, 2 ** 32 - 1), st.just(2), st.sampled_from(["standard", "modified"]))
def test_a_few_random_arms_against_lagrange(seed, joints, convention):
    _against_lagrange(seed, joints, convention)


@pytest.mark.slow
@settings(max_examples=8, deadline=None, database=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.integers(0, 2 ** 32 - 1), st.integers(2, 4), st.sampled_from(["standard", "modified"]))
def test_random_arms_against_lagrange(seed, joints, convention):
    _against_lagrange(seed, joints, convention)


@settings(max_examples=10, deadline=None, database=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.integers(0, 2 ** 32 - 1), st.integers(2, 7), st.sampled_from(["standard", "modified"]))
def test_newton_euler_is_the_lagrange_equations_on_random_arms(seed, joints, convention):
    """Numerically, generic arms of 2–7 joints (floating-point angles, full tensors, fixed rows, prismatic
    joints, motors): kinsolve's Newton–Euler τ = M q̈ + C q̇ + g (+ friction) of the reference's Lagrange
    route (link Jacobians by differences of the forward kinematics)."""
    rng = random.Random(seed)
    entry = _random_arm(rng, joints, convention)
    arm = dyn.Arm.from_json(entry)
    q = np.array([rng.uniform(-np.pi, np.pi) if r[0] == "revolute" else rng.uniform(-0.5, 0.5)
                  for r in arm.rows if r[0] != "fixed"])
    qd, qdd = (np.array([rng.uniform(-2, 2) for _ in range(arm.n)]) for _ in range(2))
    gravity = [rng.uniform(-10, 10) for _ in range(3)]
    ours = inverse_dynamics(robot_of(entry), q, qd, qdd, gravity=gravity)[0]
    theirs = dyn.lagrange_torques(arm, q, qd, qdd, gravity)          # friction included
    assert _close(ours, theirs, 1e-7)


def test_forward_dynamics_returns_the_given_torques():
    """q̈ of the bundled problem, fed to the numeric Newton–Euler (another path), gives back τ."""
    problem = load_problem(ROOT / "problems/craig_two_link_eom.yaml")
    d = solve(problem)
    values = dict(d.values)
    q = [float(values[s]) for s in problem.robot.joint_variables]
    qd = [float(values[s]) for s in problem.robot.joint_rates]
    qdd = [x[0] for x in d.result.ddq.value]
    tau = inverse_dynamics(problem.robot, q, qd, qdd, gravity=[0, -9.81, 0], values=values)
    np.testing.assert_allclose(tau[0], [20, 5], rtol=1e-12)


def test_forward_dynamics_with_friction_and_motors():
    """A random geared arm with friction: Newton–Euler at the forward dynamics' q̈ gives back τ, and the
    friction is noted as kept apart."""
    rng = random.Random(7)
    entry = exact_arm(rng, 3, "modified")
    for row in entry["rows"]:
        if row["joint"] != "fixed":
            row.update(motor_inertia=2e-4, gear_ratio=40.0, friction={"viscous": 0.3, "coulomb": [0.2, -0.1]})
    robot = exact_robot(entry)
    q, qd = [0.3, -0.7, 0.2], [0.5, -1.0, 0.25]
    config = tuple(zip(robot.joint_variables, (sympy.Float(x) for x in q)))
    d = _eom(robot, [0, 0, -9.81], configuration=config,
             joint_velocities=tuple(zip(robot.joint_rates, (sympy.Float(x) for x in qd))),
             joint_torques=sympy.ImmutableMatrix([1.5, -2.0, 0.5]))
    assert NoteCode.FRICTION_APART in {n.code for n in d.notes}
    qdd = [x[0] for x in d.result.ddq.value]
    tau = inverse_dynamics(robot, q, qd, qdd, gravity=[0, 0, -9.81])
    np.testing.assert_allclose(tau[0], [1.5, -2.0, 0.5], rtol=1e-9, atol=1e-12)
    definite = [n for n in d.notes if n.code is NoteCode.MASS_MATRIX_POSITIVE_DEFINITE]
    M = inverse_dynamics(robot, np.tile(q, (3, 1)), np.zeros((3, 3)), np.eye(3), gravity=[0, 0, 0])
    assert definite and abs(definite[0]["smallest"] - np.linalg.eigvalsh(M.T)[0]) < 1e-9


def test_the_command_writes_m_c_g_in_json():
    result = CliRunner().invoke(app, ["equations_of_motion", str(ROOT / "problems/craig_two_link_eom.yaml"), "--json"])
    assert result.exit_code == 0, result.output
    out = json.loads(result.output)
    assert {"M", "C", "g", "ddq"} <= set(out["result"])
    assert len(out["result"]["M"]["expression"]) == 2 and len(out["result"]["C"]["value"]) == 2


@pytest.mark.parametrize("text,field", [
    ("joint_torques: [1, 2, 3]\n", "joint_torques"),
    ("joint_torques: [1, 2]\nconfiguration: {theta1: 0, theta2: 0}\n", "joint_torques"),   # no rates: C has symbols
])
def test_bad_forward_dynamics_input_gets_one_message(tmp_path, text, field):
    source = (ROOT / "problems/craig_two_link_eom.yaml").read_text(encoding="utf-8")
    head = source.split("parameters:")[0]
    path = tmp_path / "p.yaml"
    path.write_text(head + "parameters: {l1: 0.5, l2: 0.4, m1: 2, m2: 1.5}\n" + text, encoding="utf-8")
    result = CliRunner().invoke(app, ["equations_of_motion", str(path)])
    assert result.exit_code == 2, result.output
    assert field in result.output and "Traceback" not in result.output
