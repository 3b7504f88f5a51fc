"""``kinsolve dynamics FILE --samples N``: the derived τ compiled and evaluated at random states.

The survey's peak and RMS per joint are checked against the numeric Newton–Euler recursion
(``inverse_dynamics``) run here on the states drawn anew from their definition (q as for the
Jacobian's survey, then q̇ and q̈ uniform in [-1, 1), seed 0); the command's terminal table and
JSON, its refusals (a symbol without a value, a closed form that disagrees with the recursion),
and the Jacobian's survey, whose JSON stays as it was.
"""
from __future__ import annotations

import json

import numpy as np
import pytest
from typer.testing import CliRunner

from kinsolve.cli.commands import app
from kinsolve.io.problems import load_problem
from kinsolve.kinematics.batch import TorqueSurvey, dynamics_samples, random_configurations
from kinsolve.kinematics.dynamics import inverse_dynamics
from kinsolve.solvers.registry import solve
from kinsolve.tasks import TASKS
from tests.conftest import ROOT

runner = CliRunner()
SAMPLES = 400

# a revolute, a prismatic and a revolute joint, with a motor, viscous and Coulomb friction (one of
# them asymmetric), gravity along -y0 with the symbol g and an end wrench: every term of τ
ARM = """title: An R-P-R arm with drives, friction and an end wrench
robot:
  convention: modified
  links:
    - {joint: revolute, alpha: 0, a: 0, d: 0, theta: theta1, mass: 2, com: [0.1, 0, 0.05],
       inertia: {xx: 0.02, yy: 0.03, zz: 0.04}, motor_inertia: 1e-4, gear_ratio: 30,
       friction: {viscous: 0.2, coulomb: [0.3, -0.25]}}
    - {joint: prismatic, alpha: -90 deg, a: 0.2, d: d2, theta: 0, mass: 1.5, com: [0, 0, -0.1],
       inertia: {xx: 0.01, yy: 0.01, zz: 0.005}, friction: {viscous: 1.0, coulomb: 2.0}}
    - {joint: revolute, alpha: 90 deg, a: 0, d: 0.1, theta: theta3, mass: 0.5, com: [0.05, 0, 0],
       inertia: {xx: 0.001, yy: 0.002, zz: 0.002}}
task: dynamics
gravity: [0, -g, 0]
wrench: {frame: 3, force: [1, 0, -2], moment: [0, 0.5, 0]}
"""


@pytest.fixture
def arm(tmp_path):
    path = tmp_path / "rpr_dynamics.yaml"
    path.write_text(ARM)
    return path


def _states(n: int):
    """The survey's states from their definition: revolute q in [-π, π), prismatic in [-1, 1), then
    q̇ and q̈ in [-1, 1), all from one generator seeded 0."""
    rng = np.random.default_rng(0)
    span = np.array([np.pi, 1.0, np.pi])
    return ((rng.random((n, 3)) * 2 - 1) * span, rng.random((n, 3)) * 2 - 1, rng.random((n, 3)) * 2 - 1)


def test_the_survey_is_the_numeric_newton_euler_at_the_same_states(arm):
    problem = load_problem(arm)
    survey = dynamics_samples(problem, solve(problem), SAMPLES)
    q, qd, qdd = _states(SAMPLES)
    np.testing.assert_array_equal(q, random_configurations(problem.robot.joints, SAMPLES, 0))
    tau = inverse_dynamics(problem.robot, q, qd, qdd, gravity=[0, -9.81, 0],
                           wrench=([1, 0, -2], [0, 0.5, 0]), values=problem.values)
    assert isinstance(survey, TorqueSurvey) and survey.samples == SAMPLES and survey.checked == SAMPLES
    np.testing.assert_allclose(survey.peak, np.abs(tau).max(axis=0), rtol=1e-9)
    np.testing.assert_allclose(survey.rms, np.sqrt((tau ** 2).mean(axis=0)), rtol=1e-9)
    assert survey.max_relative_difference <= 1e-12
    assert survey.seconds > 0 and survey.compile_seconds > 0
    # the friction is in both: without q̇ the Coulomb terms would not be there to agree on
    assert np.all(np.abs(qd) > 0)


def test_the_dynamics_command_prints_the_survey_and_writes_it_as_json(arm):
    out = runner.invoke(app, ["dynamics", str(arm), "--samples", "300", "--no-steps", "--no-color"],
                        env={"COLUMNS": "60"})
    assert out.exit_code == 0, out.output
    table = out.output[out.output.index("τ at 300 random states"):].splitlines()
    assert max(len(line) for line in table) <= 60
    assert all(f"joint {j}" in out.output for j in (1, 2, 3)) and "µs each" in out.output
    assert "Newton–Euler, 300 states" in out.output and "relative" in out.output
    out = runner.invoke(app, ["dynamics", str(arm), "--samples", "300", "--no-steps", "--json"])
    assert out.exit_code == 0, out.output
    survey = json.loads(out.output)["survey"]
    assert list(survey) == ["samples", "peak", "rms", "seconds", "compile_seconds", "checked",
                            "max_relative_difference"]
    assert survey["samples"] == 300 and len(survey["peak"]) == len(survey["rms"]) == 3
    assert survey["checked"] == 300 and survey["max_relative_difference"] <= 1e-9
    assert all(p >= r > 0 for p, r in zip(survey["peak"], survey["rms"]))


def test_a_symbol_without_a_value_is_refused_naming_samples():
    out = runner.invoke(app, ["dynamics", str(ROOT / "problems/three_link_dynamics.yaml"), "--samples", "10",
                              "--no-steps"])
    assert out.exit_code == 2, out.output
    assert "--samples" in out.output and "I1, l2, l3, m1, m2, m3" in out.output and "Traceback" not in out.output


def test_a_symbol_only_the_recursion_needs_is_asked_for_too():
    # m1 sits on joint 1's axis: τ does not hold it, the numeric Newton–Euler it is checked by does
    values = ["--set", "l2=1", "--set", "l3=0.5", "--set", "m2=2", "--set", "m3=1", "--set", "I1=0.1"]
    out = runner.invoke(app, ["dynamics", str(ROOT / "problems/three_link_dynamics.yaml"), "--samples", "10",
                              "--no-steps", *values])
    assert out.exit_code == 2 and "--samples" in out.output and "for m1 " in out.output, out.output
    out = runner.invoke(app, ["dynamics", str(ROOT / "problems/three_link_dynamics.yaml"), "--samples", "10",
                              "--no-steps", "--json", *values, "--set", "m1=3"])
    assert out.exit_code == 0, out.output
    assert json.loads(out.output)["survey"]["samples"] == 10


def test_a_closed_form_that_disagrees_with_the_recursion_gives_no_survey(arm, monkeypatch):
    import kinsolve.kinematics.dynamics as dynamics
    recursion = dynamics.inverse_dynamics
    monkeypatch.setattr(dynamics, "inverse_dynamics", lambda *args, **kwargs: recursion(*args, **kwargs) * (1 + 1e-6))
    out = runner.invoke(app, ["dynamics", str(arm), "--samples", "50", "--no-steps", "--json"])
    assert out.exit_code == 2, out.output
    assert "differ by" in out.output and "no survey" in out.output and '"survey"' not in out.output


def test_the_tasks_name_their_surveys():
    from kinsolve.kinematics.batch import jacobian_samples
    assert TASKS["dynamics"].load_survey() is dynamics_samples and "samples" in TASKS["dynamics"].cli.options
    assert TASKS["jacobian"].load_survey() is jacobian_samples
    assert TASKS["fk"].load_survey() is None


def test_the_jacobian_survey_json_is_as_before():
    out = runner.invoke(app, ["jacobian", str(ROOT / "problems/planar_2r_inverse.yaml"), "--samples", "1000",
                              "--json"])
    assert out.exit_code == 0, out.output
    survey = json.loads(out.output)["survey"]
    assert list(survey) == ["rows", "samples", "manipulability", "sigma_min", "near_singular_share", "threshold",
                            "seconds"]
    # the values this command printed before the survey became the task's
    assert survey["rows"] == ["vx", "vy"] and survey["samples"] == 1000 and survey["threshold"] == 0.01
    assert survey["manipulability"] == pytest.approx([0.00013902635618163087, 0.7087480580616402,
                                                      0.9999989976698735], rel=1e-9)
    assert survey["sigma_min"] == pytest.approx([6.217447676145238e-05, 0.4577817450748922, 0.7071036662177401],
                                                rel=1e-9)
    assert survey["near_singular_share"] == 0.012
