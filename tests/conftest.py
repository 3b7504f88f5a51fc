"""Independent references for the tests: a numpy DH implementation and random robots.

Nothing here calls kinsolve's kinematics: the transforms below are written
anew from the two conventions' definitions, and Jacobians come from central
finite differences of that forward kinematics.
"""
from __future__ import annotations

import random
import tempfile
from pathlib import Path

import numpy as np
import pytest
import sympy
from hypothesis import settings
from hypothesis.configuration import set_hypothesis_home_dir

# no example database, and hypothesis's other files (its cache of the source's constants) in
# the temporary folder: a property test writes nothing into the repository (a test's own
# @settings inherits this, unless it names a database itself)
settings.register_profile("kinsolve", database=None)
settings.load_profile("kinsolve")
set_hypothesis_home_dir(Path(tempfile.gettempdir()) / "kinsolve-hypothesis")

ROOT = Path(__file__).resolve().parent.parent
LIBRARY = ROOT / "kinsolve" / "library" / "robots.yaml"     # the robot library bundled with the package


def _rx(a):
    c, s = np.cos(a), np.sin(a)
    return np.array([[1, 0, 0, 0], [0, c, -s, 0], [0, s, c, 0], [0, 0, 0, 1.0]])


def _rz(a):
    c, s = np.cos(a), np.sin(a)
    return np.array([[c, -s, 0, 0], [s, c, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1.0]])


def _t(x=0.0, y=0.0, z=0.0):
    m = np.eye(4)
    m[:3, 3] = (x, y, z)
    return m


def numeric_frames(rows, convention, q, scales=None):
    """[0T0, 0T1, ..., 0Tn] for rows of floats (joint, theta, d, a, alpha); q fills the joint fields,
    each as scale * q + the row's value (``scales``: one per row, default 1)."""
    frames = [np.eye(4)]
    k = 0
    for i, (joint, theta, d, a, alpha) in enumerate(rows):
        scale = 1.0 if scales is None else float(scales[i])
        if joint == "revolute":
            theta = theta + scale * q[k]
        if joint == "prismatic":
            d = d + scale * q[k]
        k += joint != "fixed"
        if convention == "standard":
            link = _rz(theta) @ _t(z=d) @ _t(x=a) @ _rx(alpha)
        else:
            link = _rx(alpha) @ _t(x=a) @ _rz(theta) @ _t(z=d)
        frames.append(frames[-1] @ link)
    return frames


def numeric_stick(rows, convention, q, scales=None):
    """The DH stick figure o_0, e_1, o_1, ..., e_n, o_n for rows as ``numeric_frames`` takes them: each
    row's first translation, then its second -- standard: 0T_{i-1}·Rz(θ)·Tz(d) is the elbow e_i, then
    Tx(a)·Rx(α); modified: 0T_{i-1}·Rx(α)·Tx(a) is e_i, then Rz(θ)·Tz(d)."""
    frames = numeric_frames(rows, convention, q, scales)
    points, k = [frames[0][:3, 3]], 0
    for i, (joint, theta, d, a, alpha) in enumerate(rows):
        scale = 1.0 if scales is None else float(scales[i])
        theta = theta + scale * q[k] if joint == "revolute" else theta
        d = d + scale * q[k] if joint == "prismatic" else d
        k += joint != "fixed"
        first = _rz(theta) @ _t(z=d) if convention == "standard" else _rx(alpha) @ _t(x=a)
        points += [(frames[i] @ first)[:3, 3], frames[i + 1][:3, 3]]
    return np.array(points)


def numeric_jacobian(rows, convention, q, frame=None, h=1e-6, scales=None, point=None):
    """6xn base-frame Jacobian of the origin of ``frame`` (default: the last), rows (v, ω);
    with ``point`` (coordinates in that frame), of that point fixed to the frame instead."""
    q = np.asarray(q, dtype=float)
    frame = len(rows) if frame is None else frame
    local = np.r_[np.zeros(3) if point is None else np.asarray(point, dtype=float).ravel(), 1.0]
    J = np.zeros((6, len(q)))
    R = numeric_frames(rows, convention, q, scales)[frame][:3, :3]
    for j in range(len(q)):
        dq = np.zeros(len(q))
        dq[j] = h
        Tp = numeric_frames(rows, convention, q + dq, scales)[frame]
        Tm = numeric_frames(rows, convention, q - dq, scales)[frame]
        J[:3, j] = ((Tp @ local)[:3] - (Tm @ local)[:3]) / (2 * h)
        W = (Tp[:3, :3] - Tm[:3, :3]) / (2 * h) @ R.T
        J[3:, j] = (W[2, 1] - W[1, 2]) / 2, (W[0, 2] - W[2, 0]) / 2, (W[1, 0] - W[0, 1]) / 2
    return J


def random_rows(rng: random.Random, n: int, *, prismatic=True, fixed=False):
    """Random DH rows as exact sympy numbers: (joint, theta, d, a, alpha) with offsets 0."""
    rows = []
    for i in range(n):
        kinds = ["revolute", "revolute"] + (["prismatic"] if prismatic else [])
        joint = "fixed" if fixed and i == n - 1 else rng.choice(kinds)
        alpha = sympy.pi * rng.choice([-1, 0, 1, 2, 3, -3]) / 6 if rng.random() < 0.6 \
            else sympy.Rational(rng.randint(-15, 15), 10)
        a = sympy.Rational(rng.randint(-10, 10), 10)
        d = sympy.Rational(rng.randint(-10, 10), 10)
        theta = sympy.Rational(rng.randint(-10, 10), 10) if joint != "revolute" else 0
        rows.append((joint, theta, d, a, alpha))
    return rows


def robot_from(rows, convention, name="random", scales=None):
    """A kinsolve Robot from random_rows (joint variables added to their fields, times ``scales``:
    one number per row, default 1)."""
    from kinsolve.model.robot import DHRow, Robot, joint_variable
    dh = []
    for i, (joint, theta, d, a, alpha) in enumerate(rows, start=1):
        q = joint_variable(i, joint)
        kq = q * (1 if scales is None else scales[i - 1]) if q is not None else 0
        dh.append(DHRow(joint, theta + kq if joint == "revolute" else theta,
                        d + kq if joint == "prismatic" else d, a, alpha))
    return Robot.from_rows(name, convention, dh)


def float_rows(rows):
    return [(j, float(t), float(d), float(a), float(al)) for j, t, d, a, al in rows]


def float_table(robot):
    """A robot's DH table as float rows for the functions above: the numbers of its table (joint
    variables at 0, its parameter values) -- data only, none of kinsolve's kinematics."""
    zero = {**{q: 0 for q in robot.joint_variables}, **robot.parameter_values}
    return [(r.joint, *(float(getattr(r, f).xreplace(zero)) for f in ("theta", "d", "a", "alpha"))) for r in robot.rows]


def rows_at(robot, values):
    """A robot's DH table as float rows for the functions above, at ``values`` (its parameters and any
    other symbol; the joint variables at 0) -- data only, none of kinsolve's kinematics."""
    zero = {q: sympy.Integer(0) for q in robot.joint_variables}
    return [(r.joint, *(float(sympy.sympify(getattr(r, f)).xreplace(zero).xreplace(values))
                        for f in ("theta", "d", "a", "alpha"))) for r in robot.rows]


# arms whose pictures the tests look at besides the bundled problems: a SCARA velocity problem with
# joint rates, and an RPR arm in the modified convention (a robots.yaml beside its problem)
SCARA_VELOCITY = """title: SCARA velocity
robot: scara
task: velocity
frame: 4
configuration: {theta1: 30 deg, theta2: -45 deg, d3: 0.1, theta4: 60 deg}
joint_velocities: {dtheta1: 0.5, dtheta2: -0.2, dd3: 0.05, dtheta4: 0.1}
"""
RPR_ROBOT = """rpr:
  convention: modified
  links:
    - {joint: revolute,  alpha: 0,       a: 0,  d: 0,  theta: theta1}
    - {joint: prismatic, alpha: 90 deg,  a: l1, d: d2, theta: 0}
    - {joint: revolute,  alpha: -90 deg, a: 0,  d: 0,  theta: theta3}
    - {joint: fixed,     alpha: 0,       a: l3, d: 0,  theta: 0}
"""
RPR_VELOCITY = """title: RPR velocity
robot: rpr
task: velocity
frame: 4
configuration: {theta1: 30 deg, d2: 0.6, theta3: 45 deg}
"""


@pytest.fixture(scope="module")
def arm_problems(tmp_path_factory) -> list[Path]:
    """The SCARA velocity and the RPR problem files above, written to a folder of their own."""
    folder = tmp_path_factory.mktemp("arms")
    for name, text in (("robots.yaml", RPR_ROBOT), ("scara_velocity.yaml", SCARA_VELOCITY),
                       ("rpr_velocity.yaml", RPR_VELOCITY)):
        (folder / name).write_text(text, encoding="utf-8")
    return [folder / "scara_velocity.yaml", folder / "rpr_velocity.yaml"]


def result_json(derivation) -> dict:
    """A derivation's result as ``--json`` writes it: its quantities and its data (frame, rows, ...)."""
    from kinsolve.present.json import derivation_json
    return derivation_json(derivation, steps=False)["result"]


def note_texts(derivation) -> list[str]:
    """A derivation's notes in words, as every renderer shows them."""
    from kinsolve.present.labels import note_text
    return [note_text(n, derivation.robot) for n in derivation.notes]


@pytest.fixture
def root() -> Path:
    return ROOT


def fold_kind(rows, convention, q0, selected, frame=None, point=None, eps=1e-3, tol=1e-5):
    """'boundary' or 'interior' of a singular configuration ``q0``, from the FK above alone.

    ``selected`` are row indices 0..5 of the base-frame Jacobian (v, ω) of ``point`` on ``frame``.
    $u$: the lost direction (left null vector of the selected rows), its translational part in
    base axes; $K$: the joint motions the selected rows do not see. A fold (the boundary) when
    $u\\cdot p$ curves to one side only along $K$ (second differences of the position), else interior.
    """
    q0 = np.asarray(q0, dtype=float)
    J = numeric_jacobian(rows, convention, q0, frame=frame, point=point)[list(selected)]
    U, S, Vt = np.linalg.svd(J)
    u = U[:, -1]
    u_v = np.zeros(3)
    for index, row in enumerate(selected):
        if row < 3:
            u_v[row] = u[index]
    if np.linalg.norm(u_v) < 1e-6:
        return "interior"
    S = np.concatenate([S, np.zeros(len(q0) - len(S))])
    K = Vt.T[:, S < 1e-6 * S.max()]
    local = np.r_[np.zeros(3) if point is None else np.asarray(point, dtype=float), 1.0]

    def phi(x):
        return u_v @ (numeric_frames(rows, convention, x)[len(rows) if frame is None else frame] @ local)[:3]

    H = np.array([[(phi(q0 + eps * (a + b)) - phi(q0 + eps * (a - b)) - phi(q0 - eps * (a - b))
                    + phi(q0 - eps * (a + b))) / (4 * eps * eps) for b in K.T] for a in K.T])
    eig = np.linalg.eigvalsh((H + H.T) / 2)
    one_sided = (eig.min() > -tol and eig.max() > tol) or (eig.max() < tol and eig.min() < -tol)
    return "boundary" if one_sided else "interior"


# the fast tier (-m "not slow") also leaves out the tests listed here: those that take 0.3 s or more
# (tools/slow_tests.py adds to the list from a timed run); they still run by default
SLOW_TESTS = ROOT / "tests" / "data" / "slow_tests.txt"


def pytest_collection_modifyitems(config, items):
    listed = {line.strip() for line in SLOW_TESTS.read_text().splitlines() if line.strip() and line[0] != "#"}
    for item in items:
        if item.nodeid in listed:
            item.add_marker(pytest.mark.slow)
