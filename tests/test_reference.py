"""The robot library against an established toolbox: forward kinematics, Jacobians in the base
and end frames, and joint torques for a wrench, at seeded random configurations.

The reference values in ``tests/data/reference.json`` come from Peter Corke's Robotics Toolbox
for Python (``tools/make_reference.py``; the toolbox's version is recorded in the file), never
from kinsolve: this test needs no toolbox. kinsolve derives each quantity symbolically from
the tables in ``robots.yaml``; the test substitutes the numbers and compares to 1e-9.
"""
from __future__ import annotations

import dataclasses
import json
from functools import cache

import numpy as np
import pytest
import sympy
from sympy import ImmutableMatrix

from kinsolve.checking.answer_key import check_answers
from kinsolve.io.problems import load_problem
from kinsolve.io.robots import load_robots
from kinsolve.model.problem import Tool, Wrench
from kinsolve.model.tasks import Method
from kinsolve.solvers.jacobian import by_force, by_geometry, by_velocity, solve_jacobian
from kinsolve.solvers.singularity import solve_singularity
from kinsolve.solvers.statics import solve_statics
from kinsolve.solvers.registry import make_problem
from tests.conftest import LIBRARY as LIBRARY_FILE, ROOT, result_json

REFERENCE = json.loads((ROOT / "tests/data/reference.json").read_text(encoding="utf-8"))
LIBRARY = tuple(REFERENCE["robots"])
TOLERANCE = 1e-9
WRENCH = sympy.symbols("w_fx w_fy w_fz w_nx w_ny w_nz")


@cache
def robots():
    return load_robots(LIBRARY_FILE)


def _parameters(name: str) -> dict:
    """The reference's parameter values as exact numbers, keyed by the robot's symbols."""
    robot = robots()[name]
    symbols = {s.name: s for s in robot.symbols}
    return {symbols[k]: sympy.Rational(v) for k, v in REFERENCE["robots"][name]["parameters"].items()}


@cache
def _function(name: str, what: str):
    """A numeric function of (q, wrench) for one of kinsolve's symbolic results, parameters substituted."""
    robot = robots()[name]
    n = robot.n
    if what == "fkine":
        M = robot.transform(0, n)
    elif what == "jacob0":
        M, _ = by_geometry(robot, 0, None, {})
    elif what == "jacobe velocity":
        M, _ = by_velocity(robot, n, None, {})
    elif what == "jacobe force":
        M, _ = by_force(robot, n, None, {})
    elif what == "tau":
        force, moment = ImmutableMatrix(WRENCH[:3]), ImmutableMatrix(WRENCH[3:])
        problem = make_problem("reference", "reference.yaml", robot, "statics", wrench=Wrench(n, force, moment),
                          symbols=WRENCH)
        M = solve_statics(problem).quantity("tau").expression
    else:
        raise ValueError(what)
    M = ImmutableMatrix(M).xreplace(_parameters(name))
    assert M.free_symbols <= set(robot.joint_variables) | set(WRENCH), M.free_symbols
    f = sympy.lambdify([robot.joint_variables, WRENCH], M, "numpy")
    return lambda q, w=(0,) * 6: np.array(f(q, w), dtype=float)


def _cases(name: str):
    return REFERENCE["robots"][name]["cases"]


def _close(actual, expected, what: str, name: str, q) -> None:
    np.testing.assert_allclose(actual, np.array(expected, dtype=float), rtol=0, atol=TOLERANCE,
                               err_msg=f"{name}: {what} at q = {q}")


# --- the reference file itself --------------------------------------------------------------

def test_reference_file_records_the_toolbox_and_covers_the_library():
    versions = REFERENCE["versions"]
    assert versions["roboticstoolbox-python"] and versions["numpy"]
    assert REFERENCE["conventions"]["jacobian_rows"] == ["vx", "vy", "vz", "wx", "wy", "wz"]
    assert set(LIBRARY) == {"puma560", "stanford", "scara", "ur5", "iiwa14", "panda", "planar_3r"}
    for name in LIBRARY:
        robot, entry = robots()[name], REFERENCE["robots"][name]
        assert robot.source and robot.title != name, name
        assert entry["convention"] == robot.convention.name
        assert entry["end_frame"] == robot.n
        assert entry["joints"] == [q.name for q in robot.joint_variables]
        assert len(entry["cases"]) >= 5
        # the reference was made with the robot's own numbers, where robots.yaml gives them
        given = robot.parameter_values
        assert all(_parameters(name)[s] == v for s, v in given.items()), name
        assert set(_parameters(name)) == set(robot.symbols), name
        # the table was checked against the toolbox's own model of the robot
        check = entry["stock_model"]
        assert check.get("max_difference", check.get("max_rotation_difference")) < 1e-12, name


# --- kinsolve against the toolbox ----------------------------------------------------------

@pytest.mark.parametrize("name", LIBRARY)
def test_forward_kinematics(name):
    fk = _function(name, "fkine")
    for case in _cases(name):
        _close(fk(case["q"]), case["fkine"], "0T_n (fkine)", name, case["q"])


@pytest.mark.parametrize("name", LIBRARY)
def test_jacobian_in_the_base_frame(name):
    J = _function(name, "jacob0")
    for case in _cases(name):
        _close(J(case["q"]), case["jacob0"], "0J by geometry (jacob0)", name, case["q"])


@pytest.mark.parametrize("method", ["velocity", "force"])
@pytest.mark.parametrize("name", LIBRARY)
def test_jacobian_in_the_end_frame(name, method):
    J = _function(name, f"jacobe {method}")
    for case in _cases(name):
        _close(J(case["q"]), case["jacobe"], f"nJ by {method} propagation (jacobe)", name, case["q"])


@pytest.mark.parametrize("name", LIBRARY)
def test_joint_torques_for_a_wrench_in_the_end_frame(name):
    """kinsolve's statics (tau = J^T F for the wrench the robot exerts) against jacobe(q).T @ w."""
    tau = _function(name, "tau")
    for case in _cases(name):
        _close(tau(case["q"], case["wrench"]).ravel(), case["tau"], "tau (statics)", name, case["q"])


def test_panda_hand_as_a_tool():
    """The toolbox's Panda with its hand equals kinsolve's Panda with the hand as a tool of frame 8."""
    robot, hand = robots()["panda"], REFERENCE["robots"]["panda"]["hand"]
    A = sympy.Matrix(hand["tool_in_frame_8"])
    # the toolbox's hand: 0.103 m along z8, turned by -45 degrees about z8
    c = sympy.sqrt(2) / 2
    R = ImmutableMatrix([[c, c, 0], [-c, c, 0], [0, 0, 1]])
    P = ImmutableMatrix([0, 0, sympy.Rational("0.103")])
    assert np.allclose(np.array(A[:3, :3], dtype=float), np.array(R, dtype=float), atol=1e-15)
    assert np.allclose(np.array(A[:3, 3], dtype=float).ravel(), [0, 0, 0.103], atol=1e-15)
    tool = Tool(robot.n, P, R)
    J, _ = by_geometry(robot, 0, tool, {})
    f = sympy.lambdify([robot.joint_variables], ImmutableMatrix(J), "numpy")
    T = sympy.lambdify([robot.joint_variables], robot.transform(0, robot.n) * tool.T, "numpy")
    for case in hand["cases"]:
        _close(np.array(T(case["q"]), dtype=float), case["fkine"], "0T_hand", "panda", case["q"])
        _close(np.array(f(case["q"]), dtype=float), case["jacob0"], "0J of the hand", "panda", case["q"])


# --- the problems of the library ------------------------------------------------------------

JACOBIAN_PROBLEMS = sorted(REFERENCE["problems"])


def test_every_library_robot_has_jacobian_problems_in_both_frames_with_toolbox_keys():
    on_disk = sorted(p.name for p in (ROOT / "problems/robots").glob("*_jacobian*.yaml"))
    assert on_disk == JACOBIAN_PROBLEMS
    for name in LIBRARY:
        frames = {REFERENCE["problems"][p]["frame"] for p in on_disk if REFERENCE["problems"][p]["robot"] == name}
        assert frames == {0, robots()[name].n}, name


@pytest.mark.parametrize("file", JACOBIAN_PROBLEMS)
def test_jacobian_problem_keys_are_the_toolbox_values(file):
    """The answer key is the toolbox's jacob0 (frame 0) or jacobe (end frame) at the problem's
    configuration, to 6 decimals, and kinsolve's Jacobian passes it."""
    key = REFERENCE["problems"][file]
    problem = load_problem(ROOT / "problems/robots" / file)
    assert problem.robot.name == key["robot"] and problem.spec.frame == key["frame"]
    assert key["toolbox"] == ("jacob0" if key["frame"] == 0 else "jacobe")
    q = [float(v) for _, v in problem.configuration]
    np.testing.assert_allclose(q, key["q"], rtol=0, atol=1e-15)
    (item,) = problem.expected
    np.testing.assert_allclose(np.array(item.value, dtype=float), np.array(key["J"]), rtol=0, atol=5.1e-7)
    # one method here (the cheaper one for the frame); the command runs all three
    method = Method.GEOMETRIC if problem.spec.frame == 0 else Method.VELOCITY
    derivation = solve_jacobian(dataclasses.replace(problem, spec=dataclasses.replace(problem.spec, method=method)))
    checks = check_answers(problem, derivation)
    assert checks and all(c.passed for c in checks), checks


SINGULARITY_PROBLEMS = {"planar_3r_singularity.yaml": "planar_3r", "puma560_singularity.yaml": "puma560"}
# singular sets found and confirmed: theta2 = 0, pi; theta5 = 0, pi, the elbow (two angles) and the shoulder
SINGULAR_SETS = {"planar_3r_singularity.yaml": 2, "puma560_singularity.yaml": 4}
ROWS = ("vx", "vy", "vz", "wx", "wy", "wz")


@pytest.mark.parametrize("file", sorted(SINGULARITY_PROBLEMS))
def test_singularity_keys_are_the_toolbox_determinants(file):
    """The published det J of the key, sign included, equals det of the toolbox's jacob0 rows."""
    name = SINGULARITY_PROBLEMS[file]
    problem = load_problem(ROOT / "problems/robots" / file)
    (item,) = problem.expected
    rows = [ROWS.index(r) for r in (problem.spec.rows or ROWS)]
    det = item.value[0, 0].xreplace(_parameters(name))
    f = sympy.lambdify([problem.robot.joint_variables], det, "numpy")
    for case in _cases(name):
        J = np.array(case["jacob0"])[rows]
        assert J.shape[0] == J.shape[1]
        assert abs(f(case["q"]) - np.linalg.det(J)) < TOLERANCE, (file, case["q"])


@pytest.mark.parametrize("file", sorted(SINGULARITY_PROBLEMS))
def test_singularity_problems_pass_their_keys(file):
    problem = load_problem(ROOT / "problems/robots" / file)
    derivation = solve_singularity(problem)
    checks = check_answers(problem, derivation)
    assert checks and all(c.passed for c in checks), checks
    found = [s for s in result_json(derivation)["singularities"] if s["verified"]]
    assert len(found) >= SINGULAR_SETS[file], found
