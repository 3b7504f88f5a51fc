r"""Each joint's family of symbols -- $q_i$, $\dot q_i$, $\ddot q_i$ -- as the model creates them,
the files name them, the random points draw them and every output prints them.

The notation's expected forms come from the lecture's: a dot per time derivative above the
joint's letter, its number below (θ̇₁, θ̈₁, ḋ₃, d̈₃; LaTeX ``\dot{\theta}_{1}``,
``\ddot{d}_{3}``), and in ASCII the names files write (``ddtheta1``, ``ddd3``).  None of today's
tasks has joint accelerations; a task declares them with its spec's ``joint_order``, which the
tests that read them from files set, as a dynamics task will.
"""
from __future__ import annotations

import json
import pickle
from dataclasses import dataclass
from typing import ClassVar

import numpy as np
import pytest
import sympy
from typer.testing import CliRunner

from kinsolve.checking.points import ANGLES, LENGTHS, OTHERS, problem_points
from kinsolve.cli.commands import app
from kinsolve.errors import InputError
from kinsolve.io import yamlsource
from kinsolve.io.expressions import parse_expression
from kinsolve.io.problems import FIELD_READERS, load_problem
from kinsolve.io.settings import apply_settings
from kinsolve.model.joints import Joint, JointSymbol
from kinsolve.model.problem import Problem
from kinsolve.model.robot import DHRow, Robot
from kinsolve.model.tasks import StaticsSpec
from kinsolve.present.notation import ascii_notation, latex, text
from kinsolve.symbolic.constants import ConstantAngle

T1, T2 = sympy.symbols("theta1 theta2")
A1, A2, M = sympy.symbols("a1 a2 m")


def rrp() -> Robot:
    """Two revolute joints and a prismatic third (a SCARA without its wrist)."""
    return Robot.from_rows("rrp", "standard", [DHRow("revolute", T1, 0, A1, 0), DHRow("revolute", T2, 0, A2, 0),
                                               DHRow("prismatic", 0, sympy.Symbol("d3"), 0, 0)])


# -- the symbol type ------------------------------------------------------------------------------

def test_a_family_per_joint_named_as_files_name_it():
    robot = rrp()
    assert [q.name for q in robot.joint_variables] == ["theta1", "theta2", "d3"]
    assert [q.name for q in robot.joint_rates] == ["dtheta1", "dtheta2", "dd3"]
    assert [q.name for q in robot.joint_accelerations] == ["ddtheta1", "ddtheta2", "ddd3"]
    ddd3 = robot.joint_accelerations[2]
    assert (ddd3.joint, ddd3.joint_type, ddd3.order) == (3, Joint.PRISMATIC, 2)
    assert ddd3.variable is robot.joint_variables[2] and robot.joint_rates[0].derivative(2) is robot.joint_accelerations[0]


def test_a_plain_symbol_in_a_row_or_a_configuration_becomes_the_joint_variable():
    robot = rrp()
    q1 = robot.joint_variables[0]
    assert robot.rows[0].theta is q1 and robot.links[0].T.has(q1) and not robot.links[0].T.has(T1)
    problem = Problem("t", "t.yaml", robot, "fk", configuration=((T1, 0), (T2, 1), (sympy.Symbol("d3"), 2)))
    assert [q for q, _ in problem.configuration] == list(robot.joint_variables)
    assert problem.values[q1] == 0


def test_a_joint_symbol_never_equals_a_plain_symbol_of_its_name():
    rate = JointSymbol(1, Joint.REVOLUTE, 1)
    assert rate != sympy.Symbol("dtheta1") and sympy.Symbol("dtheta1") != rate
    assert rate == JointSymbol(1, "revolute", 1) and rate is JointSymbol(1, Joint.REVOLUTE, 1)
    assert (rate + sympy.Symbol("dtheta1")).free_symbols == {rate, sympy.Symbol("dtheta1")}


def test_sympy_orders_and_prints_joint_symbols_as_the_plain_symbols_of_their_names():
    """The same expression in joint symbols and in plain ones: the same text, the same order of
    terms, also beside a constant angle (an atom whose class sorts by its own name)."""
    robot = rrp()
    q1, q2, d3 = robot.joint_variables
    alpha = ConstantAngle("alpha1", sympy.pi / 7)
    x = sympy.Symbol("x")

    def built(t1, t2, d):
        return [sympy.cos(t1) * sympy.sin(alpha) + x * t2 - d * A2, (t1 + x) * sympy.cos(t2 + alpha) * d,
                sympy.expand((t1 + t2 + d + A1) ** 2)]

    plain = built(T1, T2, sympy.Symbol("d3"))
    for joint, same in zip(built(q1, q2, d3), plain):
        assert sympy.sstr(joint) == sympy.sstr(same)
        assert sympy.sstr(joint, order="none") == sympy.sstr(same, order="none")
        assert [sympy.sstr(a) for a in joint.args] == [sympy.sstr(a) for a in same.args]


def test_joint_symbols_survive_pickling_as_the_same_objects():
    robot = rrp()
    expr = robot.joint_accelerations[1] * sympy.cos(robot.joint_variables[0]) + robot.joint_rates[2]
    back = pickle.loads(pickle.dumps((robot.joint_symbols(2), expr)))
    assert back[0] == robot.joint_accelerations and all(a is b for a, b in zip(back[0], robot.joint_accelerations))
    assert back[1] == expr and back[1].free_symbols == expr.free_symbols


def _read_in_another_process(expr):
    """In a fresh interpreter: the expression as received, and whether it holds the symbols that
    process's parser would name (a grading worker's view of the answer key)."""
    names = {q.name: q for q in (JointSymbol(2, Joint.REVOLUTE, 2), JointSymbol(3, Joint.PRISMATIC, 1))}
    return expr, expr == parse_expression("ddtheta2*a1 + dd3", {**names, "a1": sympy.Symbol("a1")})


def test_joint_symbols_cross_to_a_spawned_worker_equal_to_its_own():
    import multiprocessing
    robot = rrp()
    expr = robot.joint_accelerations[1] * A1 + robot.joint_rates[2]
    with multiprocessing.get_context("spawn").Pool(1) as pool:
        back, equal = pool.apply(_read_in_another_process, (expr,))
    assert equal and back == expr and {type(s).__qualname__ for s in back.free_symbols} == {"JointSymbol", "Symbol"}


def test_a_fixed_row_has_no_joint_symbol_and_orders_stop_at_two():
    with pytest.raises(ValueError):
        JointSymbol(1, Joint.FIXED)
    with pytest.raises(ValueError):
        JointSymbol(1, Joint.REVOLUTE, 3)


# -- the notation ---------------------------------------------------------------------------------

def test_every_order_prints_with_its_dots_in_unicode_latex_and_ascii():
    robot = rrp()
    (q1, _, d3), (dq1, _, dd3), (ddq1, _, ddd3) = robot.joint_variables, robot.joint_rates, robot.joint_accelerations
    cases = {q1: ("θ₁", r"\theta_{1}", "theta1"), d3: ("d₃", "d_{3}", "d3"),
             dq1: ("θ\u0307₁", r"\dot{\theta}_{1}", "dtheta1"), dd3: ("d\u0307₃", r"\dot{d}_{3}", "dd3"),
             ddq1: ("θ\u0308₁", r"\ddot{\theta}_{1}", "ddtheta1"), ddd3: ("d\u0308₃", r"\ddot{d}_{3}", "ddd3")}
    for q, (unicode, tex, ascii) in cases.items():
        assert text(q) == text(q, robot) == unicode
        assert latex(q) == tex
        assert ascii_notation(text(q)) == ascii
    assert text(A2 * ddq1 + ddd3, robot) == "a2·θ\u0308₁ + d\u0308₃"
    assert ascii_notation(text(A2 * ddq1 + ddd3, robot)) == "a2*ddtheta1 + ddd3"


def test_a_symbol_named_like_a_rate_that_is_not_a_joints_is_printed_as_named():
    for name in ("dx1", "dtheta1", "ddd3", "dd3"):
        plain = sympy.Symbol(name)
        assert text(plain, rrp()) == name and ascii_notation(text(plain)) == name
        assert "dot" not in latex(plain)
    assert latex(sympy.Symbol("dx1")) == "dx_{1}" and text(sympy.Symbol("alpha2")) == "α₂"


# -- the random points ----------------------------------------------------------------------------

@dataclass(frozen=True)
class AccelerationSpec:
    """A task whose expressions name the joint accelerations and whose problems give them values."""

    joint_order: ClassVar[int] = 2

    joint_velocities: tuple = ()
    joint_accelerations: tuple = ()


def test_points_draw_each_symbol_by_what_it_is():
    robot = rrp()
    problem = Problem("t", "t.yaml", robot, "dynamics", AccelerationSpec())
    points = problem_points(problem, "seed")
    q1, q2, d3 = robot.joint_variables
    for q in robot.joint_rates + robot.joint_accelerations + (d3,):
        assert OTHERS[0] <= points.env[q].real.min() and points.env[q].real.max() <= OTHERS[1]
    for q in (q1, q2):
        assert ANGLES[0] <= points.env[q].real.min() and points.env[q].real.max() <= ANGLES[1]
    for a in (A1, A2):
        assert LENGTHS[0] <= points.env[a].real.min() and points.env[a].real.max() <= LENGTHS[1]
    # the accelerations come last: every other symbol is drawn as for a task without them
    without = problem_points(Problem("t", "t.yaml", robot, "velocity"), "seed")
    assert robot.joint_accelerations[0] not in without.env
    assert all(np.array_equal(without.env[s], points.env[s]) for s in without.env)


def test_points_refuse_a_plain_symbol_named_like_a_joints():
    problem = Problem("t", "t.yaml", rrp(), "velocity")
    with pytest.raises(ValueError, match="ddtheta1, theta1: plain symbols named like the robot's joint symbols"):
        problem_points(problem, "seed", extra={sympy.Symbol("theta1"), sympy.Symbol("ddtheta1")})
    problem_points(problem, "seed", extra={sympy.Symbol("dx1")})          # a symbol of its own


# -- files and --set ------------------------------------------------------------------------------

ROBOT = """robot:
  convention: standard
  links:
    - {joint: revolute, theta: theta1, d: 0, a: a1, alpha: 0}
    - {joint: revolute, theta: theta2, d: 0, a: a2, alpha: 0}
"""
# the lecture's two-link arm with a force F along y of the tip frame: tau = (F*(a2 + a1*c2), F*a2)
# (README's example has F = -10); here F = m*a2*ddtheta2, a load that grows with the acceleration
LOADED = f"""title: Two-link arm, a load growing with the second joint's acceleration
{ROBOT}task: statics
symbols: [m]
configuration: {{theta1: 0, theta2: 90 deg}}
parameters: {{a1: 1, a2: 2}}
wrench: {{frame: 2, force: [0, m*a2*ddtheta2, 0], moment: [0, 0, 0]}}
expected:
  tau: [m*a2*ddtheta2*(a2 + a1*c2), m*a2^2*ddtheta2]
  tau_1: m*a2*ddtheta2*(a2 + a1*c2) + ddtheta1
"""


@pytest.fixture
def accelerations(monkeypatch):
    """Statics as a task with joint accelerations (an inertial load), as a dynamics task will be."""
    monkeypatch.setattr(StaticsSpec, "joint_order", 2)


def test_a_task_without_accelerations_does_not_read_them(tmp_path):
    (tmp_path / "p.yaml").write_text(LOADED, encoding="utf-8")
    with pytest.raises(InputError, match="unknown name 'ddtheta2'"):
        load_problem(tmp_path / "p.yaml")
    velocity = f"{ROBOT}task: velocity\nsymbols: [ddtheta1]\n"
    (tmp_path / "v.yaml").write_text(velocity, encoding="utf-8")
    with pytest.raises(InputError, match="'ddtheta1' is the robot's joint acceleration; this task's expressions "
                                         "have no joint accelerations"):
        load_problem(tmp_path / "v.yaml")


def test_a_declared_symbol_named_like_a_rate_of_no_joint_is_a_symbol_of_its_own(tmp_path):
    (tmp_path / "v.yaml").write_text(f"{ROBOT}task: velocity\nsymbols: [dx1]\n"
                                     "base_velocity: {omega: [0, 0, 0], v: [dx1, 0, 0]}\n", encoding="utf-8")
    problem = load_problem(tmp_path / "v.yaml")
    dx1, = problem.symbols
    assert type(dx1) is sympy.Symbol and dx1.name == "dx1"
    out = CliRunner().invoke(app, ["velocity", str(tmp_path / "v.yaml")]).output
    assert "dx1" in out and "ẋ" not in out and "x\u0307" not in out


def test_a_parameter_may_not_take_a_joints_rate_or_acceleration_name(tmp_path):
    for name in ("dtheta1", "ddd3"):
        text_ = ROBOT.replace("a: a2", f"a: {name}") + "    - {joint: prismatic, theta: 0, d: d3, a: 0, alpha: 0}\n"
        (tmp_path / "p.yaml").write_text(text_ + "task: fk\n", encoding="utf-8")
        with pytest.raises(InputError, match=f"'{name}' is the name of joint (1's rate|3's acceleration)"):
            load_problem(tmp_path / "p.yaml")


def test_a_task_with_accelerations_reads_them_into_the_robots_symbols(tmp_path, accelerations):
    (tmp_path / "p.yaml").write_text(LOADED, encoding="utf-8")
    problem = load_problem(tmp_path / "p.yaml")
    ddq1, ddq2 = problem.robot.joint_accelerations
    assert problem.spec.wrench.force[1] == M * A2 * ddq2 and problem.spec.wrench.force[1].has(ddq2)
    assert problem.expected[1].value[0].has(ddq1) and problem.symbols == (M,)
    assert parse_expression("ddtheta2 + 1", {q.name: q for q in problem.robot.joint_accelerations}) == ddq2 + 1


def test_joint_accelerations_as_given_values_and_with_set():
    robot = Robot.from_rows("rr", "standard", [DHRow("revolute", T1, 0, A1, 0), DHRow("revolute", T2, 0, A2, 0)])
    ddq1, ddq2 = robot.joint_accelerations
    node = yamlsource.loads("{ddtheta1: 2, ddtheta2: 0.5}", "a.yaml").node()
    assert FIELD_READERS["joint_accelerations"](node, robot, {}, {}) == ((ddq1, 2), (ddq2, sympy.Rational(1, 2)))
    problem = Problem("t", "t.yaml", robot, "dynamics", AccelerationSpec())
    set_ = apply_settings(problem, ["ddtheta1=2", "ddtheta2=-1", "dtheta1=0", "dtheta2=0"])
    assert set_.spec.joint_accelerations == ((ddq1, 2), (ddq2, -1))
    assert set_.spec.joint_velocities == tuple((q, 0) for q in robot.joint_rates)
    with pytest.raises(InputError, match=r"no joint accelerations: set all of them \(ddtheta2 missing\)"):
        apply_settings(problem, ["ddtheta1=2"])
    with pytest.raises(InputError, match="a joint variable, a robot parameter, a joint rate or a joint acceleration"):
        apply_settings(problem, ["ddx=1"])


# -- every output ---------------------------------------------------------------------------------

def test_an_acceleration_prints_as_the_lecture_writes_it_in_every_output(tmp_path, accelerations):
    (tmp_path / "p.yaml").write_text(LOADED, encoding="utf-8")
    path = str(tmp_path / "p.yaml")
    terminal = CliRunner().invoke(app, ["statics", path], env={"COLUMNS": "120"})
    assert terminal.exit_code == 1, terminal.output                 # tau_1 of the key has a + ddtheta1 too many
    out = terminal.output
    assert "θ\u0308₂" in out and "θ\u0308₁" in out and "ddtheta" not in out
    assert "pass" in out and "MISMATCH" in out

    ascii_run = CliRunner(charset="ascii").invoke(app, ["statics", path], env={"COLUMNS": "120"})
    assert ascii_run.output.isascii() and "ddtheta2" in ascii_run.output and "ddtheta1" in ascii_run.output

    data = json.loads(CliRunner().invoke(app, ["statics", path, "--json"]).output)
    force = next(s for s in data["steps"] if s["name"] == "f_2")
    assert sympy.sympify(force["expression"][1]) == sympy.Symbol("m") * A2 * sympy.Symbol("ddtheta2")
    tau = data["result"]["tau"]["expression"]
    ddq2 = sympy.Symbol("ddtheta2")
    assert sympy.simplify(sympy.sympify(tau[1]) - M * A2 ** 2 * ddq2) == 0
    assert sympy.simplify(sympy.sympify(tau[0]) - M * A2 * ddq2 * (A2 + A1 * sympy.cos(T2))) == 0
    wrong = next(c for c in data["checks"] if c["name"] == "tau_1")
    assert not wrong["passed"] and "θ\u0308₁" in wrong["detail"] and "ddtheta1" in wrong["entries"][0]["expected"]

    report = CliRunner().invoke(app, ["report", path, "--stdout", "--audience", "key"])
    assert r"a_{2} \ddot{\theta}_{2} m" in report.output                 # the given wrench and every step
    assert "+ θ\u0308₁, got" in report.output                          # the check of the key
    assert "the acceleration of joint i" in report.output and "ddtheta" not in report.output

    page = CliRunner().invoke(app, ["report", path, "-o", str(tmp_path / "html"), "--format", "html"])
    assert page.exit_code == 1, page.output
    mathml = (tmp_path / "html" / "p.html").read_text(encoding="utf-8")
    assert "<mover><mrow><mi>&#x003B8;</mi></mrow><mo>&#x000A8;</mo></mover>" in mathml     # θ with two dots


def test_grading_reads_a_students_accelerations_and_its_feedback_prints_them(tmp_path, accelerations):
    (tmp_path / "p.yaml").write_text(LOADED[:LOADED.index("  tau_1:")], encoding="utf-8")
    (tmp_path / "sheet.yaml").write_text("title: Accelerations\nproblems:\n  p1:\n    file: p.yaml\n"
                                         "    items:\n      tau: {points: 2, accept: formula}\n", encoding="utf-8")
    (tmp_path / "ada.yaml").write_text("student: ada\nanswers:\n  p1:\n"
                                       "    tau: [m*a2*ddtheta2*(a2 + a1*c2), m*a2^2*ddtheta1]\n", encoding="utf-8")
    run = CliRunner().invoke(app, ["grade", str(tmp_path / "sheet.yaml"), str(tmp_path / "ada.yaml"),
                                   "--workers", "0"], env={"COLUMNS": "100"})
    assert run.exit_code == 0, run.output
    assert "2: formula differs" in run.output and "1 / 2" in run.output       # θ̈₁ is not θ̈₂
    assert "expected: (a2·θ\u0308₂·m·(a1·c2 + a2), θ\u0308₂·m·a2^2)" in run.output
