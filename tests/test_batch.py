"""Batch evaluation of derived closed forms against substitution and finite differences."""
import random

import numpy as np
import sympy
from typer.testing import CliRunner

from kinsolve.kinematics.batch import compile_matrix, random_configurations, survey
from kinsolve.cli.commands import app
from kinsolve.solvers.jacobian import solve_jacobian
from kinsolve.solvers.registry import make_problem
from tests.conftest import ROOT, float_rows, numeric_jacobian, robot_from


def test_batch_equals_substitution_and_finite_differences():
    rng = random.Random(4)
    rows = [("revolute", 0, sympy.Rational(1, 3), sympy.Rational(1, 2), sympy.pi / 2),
            ("prismatic", 0, 0, sympy.Rational(2, 5), -sympy.pi / 2), ("revolute", 0, 0, 1, sympy.pi / 4)]
    robot = robot_from(rows, "modified")
    J = solve_jacobian(make_problem("t", "t.yaml", robot, "jacobian", frame=0, method="geometric")).quantity("J").expression
    f = compile_matrix(J, robot.joint_variables)
    Q = random_configurations(robot.joints, 50, seed=1)
    batch = f(Q)
    assert batch.shape == (50, 6, 3)
    for k in rng.sample(range(50), 5):
        subs = np.array(J.xreplace(dict(zip(robot.joint_variables, Q[k]))).evalf(), dtype=float)
        np.testing.assert_allclose(batch[k], subs, atol=1e-12)
        np.testing.assert_allclose(batch[k], numeric_jacobian(float_rows(rows), "modified", Q[k]), atol=1e-6)
    assert np.all(np.abs(Q[:, 0]) <= np.pi) and np.all(np.abs(Q[:, 1]) <= 1)


def test_survey_statistics():
    batch = np.array([np.diag([2.0, 1.0]), np.diag([1.0, 1e-4]), np.diag([3.0, 0.5])])
    s = survey(batch, threshold=1e-2)
    assert s.samples == 3
    assert s.manipulability == (1e-4, 1.5, 2.0)
    assert s.sigma_min == (1e-4, 0.5, 1.0)
    assert s.near_singular_share == 1 / 3


def test_samples_option(tmp_path):
    runner = CliRunner()
    result = runner.invoke(app, ["jacobian", str(ROOT / "problems/planar_2r_inverse.yaml"), "--samples", "2000",
                                 "--no-steps", "--no-color"])
    assert result.exit_code == 0, result.output
    assert "survey of 2000 random configurations" in result.output
    result = runner.invoke(app, ["jacobian", str(ROOT / "problems/planar_2r_jacobian.yaml"), "--samples", "10"])
    assert result.exit_code == 2 and "a1, a2" in result.output
