"""Joint fields k·q + c: velocities, torques and Jacobians use the rate k·q̇, against finite
differences of an independent forward kinematics; anything not affine in q is refused."""
import random

import numpy as np
import pytest
import sympy
from typer.testing import CliRunner

from kinsolve.cli.commands import app
from kinsolve.model.robot import DHRow, JointFieldError, Robot
from kinsolve.model.problem import Tool, Wrench
from kinsolve.present.formulas import formula
from kinsolve.solvers.jacobian import solve_jacobian
from kinsolve.solvers.statics import solve_statics
from kinsolve.solvers.velocity import solve_velocity
from kinsolve.solvers.registry import make_problem
from tests.conftest import float_rows, numeric_frames, numeric_jacobian, robot_from

runner = CliRunner()


def _numbers(M, subs) -> np.ndarray:
    return np.array(sympy.Matrix(M).xreplace(subs).evalf(), dtype=float)


def _planar(convention: str, k2):
    """The lecture's planar 2R arm with the second field k2·θ2 (a1 = 1, a2 = 0.7)."""
    rows = [("revolute", 0, 0, 1, 0), ("revolute", 0, 0, sympy.Rational(7, 10), 0)]
    return rows, robot_from(rows, convention, scales=[1, k2])


@pytest.mark.parametrize("convention", ["standard", "modified"])
def test_the_negative_second_joint_of_the_planar_arm(convention):
    """The planar arm with theta2 written -theta2: ⁰ω₂z = θ̇₁ − θ̇₂ and τ2 = −a2·fy (standard DH)."""
    rows, robot = _planar(convention, -1)
    rng = np.random.default_rng(1)
    q, qd = rng.uniform(-3, 3, 2), rng.uniform(-2, 2, 2)
    subs = {**dict(zip(robot.joint_variables, q)), **dict(zip(robot.joint_rates, qd))}
    J = numeric_jacobian(float_rows(rows), convention, q, scales=[1, -1])
    velocity = solve_velocity(make_problem("t", "t.yaml", robot, "velocity", frame=0))
    np.testing.assert_allclose(_numbers(velocity.quantity("omega").expression, subs).ravel(), J[3:] @ qd, atol=1e-8)
    np.testing.assert_allclose(_numbers(velocity.quantity("v").expression, subs).ravel(), J[:3] @ qd, atol=1e-8)
    assert J[5].tolist() == pytest.approx([1, -1])
    # a force at the tip, in frame 2: τ = Jᵀ F with F in the base
    f = np.array([0.3, -1.2, 0.0])
    wrench = Wrench(robot.n, sympy.ImmutableMatrix([sympy.Rational(3, 10), sympy.Rational(-6, 5), 0]),
                    sympy.ImmutableMatrix([0, 0, 0]))
    tau = solve_statics(make_problem("t", "t.yaml", robot, "statics", wrench=wrench)).quantity("tau").expression
    R = numeric_frames(float_rows(rows), convention, q, scales=[1, -1])[-1][:3, :3]
    np.testing.assert_allclose(_numbers(tau, subs).ravel(), J.T @ np.r_[R @ f, 0, 0, 0], atol=1e-8)
    if convention == "standard":   # in closed form: tau2 = -a2·fy (fy in frame 2)
        assert sympy.simplify(tau[1] + sympy.Rational(7, 10) * sympy.Rational(-6, 5)) == 0


def _scaled_arm(rng, n):
    """Random rows (revolute, prismatic, fixed; exact twists) and a rate scale per row."""
    rows, scales = [], []
    for i in range(n):
        joint = rng.choice(["revolute", "revolute", "prismatic", "fixed"]) if i else "revolute"
        alpha = sympy.pi * rng.choice([0, 1, -1, 2]) / 2
        a, d = (sympy.Rational(rng.randint(-10, 10), 10) for _ in range(2))
        theta = sympy.pi * rng.choice([-1, 0, 1]) / 2 if joint != "revolute" else sympy.pi * rng.choice([0, 1]) / 4
        rows.append((joint, theta, d, a, alpha))
        scales.append(rng.choice([1, -1, 2, -2, 3]) if joint != "fixed" else 1)
    return rows, scales


@pytest.mark.parametrize("convention", ["standard", "modified"])
@pytest.mark.parametrize("seed", range(3))
def test_scaled_fields_give_the_jacobian_and_torques_of_the_finite_differences(convention, seed):
    rng = random.Random(40 + seed)
    rows, scales = _scaled_arm(rng, rng.randint(2, 4))
    robot = robot_from(rows, convention, scales=scales)
    k = rng.randint(1, robot.n)                                   # the tool's frame: maybe an inner one
    P = [sympy.Rational(rng.randint(-5, 5), 5) for _ in range(3)]
    tool = Tool(k, sympy.ImmutableMatrix(P))
    d = solve_jacobian(make_problem("t", "t.yaml", robot, "jacobian", frame=0, tool=tool))
    assert not d.failures, d.failures
    q = np.array([rng.uniform(-3, 3) for _ in robot.joint_variables])
    subs = dict(zip(robot.joint_variables, q))
    J = numeric_jacobian(float_rows(rows), convention, q, frame=k, scales=scales, point=[float(x) for x in P])
    np.testing.assert_allclose(_numbers(d.quantity("J").expression, subs), J, atol=1e-6)
    # a wrench at frame k's origin: τ = Jᵀ F, J of that origin (joints beyond k carry nothing)
    f = [sympy.Rational(rng.randint(-9, 9), 3) for _ in range(3)]
    n = [sympy.Rational(rng.randint(-9, 9), 3) for _ in range(3)]
    wrench = Wrench(k, sympy.ImmutableMatrix(f), sympy.ImmutableMatrix(n))
    tau = solve_statics(make_problem("t", "t.yaml", robot, "statics", wrench=wrench)).quantity("tau").expression
    R = numeric_frames(float_rows(rows), convention, q, scales)[k][:3, :3]
    F = np.r_[R @ np.array(f, float), R @ np.array(n, float)]
    J_k = numeric_jacobian(float_rows(rows), convention, q, frame=k, scales=scales)
    np.testing.assert_allclose(_numbers(tau, subs).ravel(), J_k.T @ F, atol=1e-6)


def test_a_half_rate_field_goes_through_the_general_simplifier():
    rows = [("revolute", 0, 0, 1, sympy.pi / 2), ("prismatic", 0, sympy.Rational(1, 2), 0, 0)]
    scales = [sympy.Rational(1, 2), sympy.Rational(-3, 2)]
    robot = robot_from(rows, "modified", scales=scales)
    d = solve_jacobian(make_problem("t", "t.yaml", robot, "jacobian", frame=0))
    assert not d.failures
    q = np.array([0.7, -0.4])
    np.testing.assert_allclose(_numbers(d.quantity("J").expression, dict(zip(robot.joint_variables, q))),
                               numeric_jacobian(float_rows(rows), "modified", q, scales=scales), atol=1e-6)


def test_the_step_formulas_carry_the_rate_scale():
    _, robot = _planar("standard", -1)
    velocity = solve_velocity(make_problem("t", "t.yaml", robot, "velocity"))
    assert formula(velocity.quantity("omega_1_2"), velocity).text == "¹ω₂ = ¹ω₁ - θ̇₂·¹ẑ₁"
    assert formula(velocity.quantity("omega_1_2"), velocity).latex.endswith(r"- \dot\theta_{2}\,{}^{1}\hat z_{1}")
    wrench = Wrench(2, sympy.ImmutableMatrix([1, 0, 0]), sympy.ImmutableMatrix([0, 0, 0]))
    statics = solve_statics(make_problem("t", "t.yaml", robot, "statics", wrench=wrench))
    assert formula(statics.quantity("tau_2"), statics).text == "τ₂ = -¹n₁ · ẑ"


# --- refused: anything not affine in the joint variable -------------------------------------------

PLANAR = """robot:
  convention: standard
  links:
    - {joint: revolute, theta: theta1, d: 0, a: a1, alpha: 0}
    - {joint: ROW2}
task: velocity
"""


@pytest.mark.parametrize("row, field, words", [
    ("revolute, theta: theta2^2, d: 0, a: a2, alpha: 0", "theta", "theta2**2 is not of the form k*theta2 + c"),
    ("revolute, theta: sin(theta2), d: 0, a: a2, alpha: 0", "theta", "sin(theta2) is not of the form"),
    ("revolute, theta: a2*theta2, d: 0, a: a2, alpha: 0", "theta", "the coefficient k of theta2 is a2"),
    ("revolute, theta: 0*theta2, d: 0, a: a2, alpha: 0", "theta", "must contain its joint variable theta2"),
    ("revolute, theta: theta2 - theta2, d: 0, a: a2, alpha: 0", "theta", "must contain its joint variable"),
    ("revolute, theta: theta2, d: 0, a: a2*theta2, alpha: 0", "a", "belongs in the theta field"),
    ("revolute, theta: theta2, d: 0, a: a2, alpha: theta2", "alpha", "belongs in the theta field"),
    ("revolute, theta: theta2 + theta1, d: 0, a: a2, alpha: 0", "theta", "another row's joint variable"),
    ("prismatic, theta: 0, d: d2*d2, a: a2, alpha: 0", "d", "d2**2 is not of the form k*d2 + c"),
])
def test_fields_not_affine_in_the_joint_variable_are_refused(tmp_path, row, field, words):
    (tmp_path / "p.yaml").write_text(PLANAR.replace("joint: ROW2", "joint: " + row))
    result = runner.invoke(app, ["velocity", str(tmp_path / "p.yaml")])
    assert result.exit_code == 2, result.output
    message = result.output
    assert "p.yaml:5" in message and f"links[2].{field}" in message and words in message
    assert "Traceback" not in message
    if "not of the form" in words or "coefficient" in words:
        assert "row 2" in message and "k*" in message      # which row, and what to write instead


def test_the_model_refuses_them_too():
    t1, t2 = sympy.symbols("theta1 theta2")
    for bad in ([DHRow("revolute", t1, 0, 1, 0), DHRow("revolute", t2 ** 2, 0, 1, 0)],
                [DHRow("revolute", t1, 0, 1, 0), DHRow("revolute", t2, t1, 1, 0)],
                [DHRow("revolute", t1, 0, t1, 0)]):
        with pytest.raises(JointFieldError, match="row"):
            Robot.from_rows("r", "standard", bad)


def test_a_scaled_field_solves_from_the_command_line(tmp_path):
    text = PLANAR.replace("joint: ROW2", "joint: revolute, theta: -theta2, d: 0, a: a2, alpha: 0") + "frame: 0\n"
    (tmp_path / "p.yaml").write_text(text + "expected:\n  omega: [0, 0, dtheta1 - dtheta2]\n")
    result = runner.invoke(app, ["velocity", str(tmp_path / "p.yaml"), "--no-color"])
    assert result.exit_code == 0, result.output
    assert "θ̇₁ - θ̇₂" in result.output and "MISMATCH" not in result.output


def test_follow_through_credit_reads_the_torque_with_its_rate_scale():
    """Each torque step, its own recursion re-applied with numbers, reproduces the expected torque
    with its rate scale k (a step that did not would be left out), so a scaled joint keeps its
    follow-through credit: τⱼ recomputed from a moment (force) a student gave is k times its z."""
    from kinsolve.checking.numeric import Values
    from kinsolve.checking.points import sample
    from kinsolve.grading.followthrough import OwnSteps, step_graph
    rows = [("revolute", 0, 0, 1, sympy.pi / 2), ("revolute", 0, 0, sympy.Rational(7, 10), 0),
            ("prismatic", 0, 0, sympy.Rational(1, 2), 0)]
    for convention in ("standard", "modified"):
        robot = robot_from(rows, convention, scales=[-1, 2, -3])
        wrench = Wrench(3, sympy.ImmutableMatrix([1, -2, 3]), sympy.ImmutableMatrix([0, 1, -1]))
        problem = make_problem("t", "t.yaml", robot, "statics", wrench=wrench)
        derivation = solve_statics(problem)
        points = sample(robot.joint_variables, {}, "seed")
        keys = ["tau", "tau_1", "tau_2", "tau_3"]
        graph = step_graph(derivation, keys, keys, points)
        computed = derivation.computed()
        assert all(graph.positions[key] in graph.nodes for key in keys), convention
        for link, k in zip(robot.joints, (-1, 2, -3)):
            source = f"{'n' if link.joint == 'revolute' else 'f'}_{link.axis_frame}"
            at = derivation.position(source)
            given = Values(np.full((3, 1, points.size), 5.0 + 0j), None)
            values, used = OwnSteps(graph, {at: given}).recomputed(graph.positions[f"tau_{link.index}"])
            assert used == (at,) and np.allclose(values.points, 5.0 * k), (convention, link.index)
            assert computed[at].name == source


def test_a_joint_field_error_is_a_kinsolve_error_that_the_command_line_reports(tmp_path, monkeypatch):
    """Bad input, exit status 2 and one line of message, also where the loader's own check of the
    row is bypassed and the model refuses the row itself."""
    from kinsolve.errors import KinsolveError
    import kinsolve.io.robots as robots
    assert issubclass(JointFieldError, KinsolveError) and JointFieldError("x").exit_code == 2
    monkeypatch.setattr(robots, "rate_scale", lambda expr, q: 1)          # the loader lets theta1^2 pass
    (tmp_path / "p.yaml").write_text("title: t\ntask: velocity\nrobot:\n  convention: standard\n  links:\n"
                                     "    - {joint: revolute, theta: theta1^2, d: 0, a: 1, alpha: 0}\n")
    result = runner.invoke(app, ["velocity", str(tmp_path / "p.yaml"), "--no-color"])
    assert result.exit_code == 2, result.output
    assert "error: " in result.output and "theta1**2 is not of the form k*theta1 + c" in result.output
    assert "Traceback" not in result.output
