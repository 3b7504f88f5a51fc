"""Pictures: frames drawn where the forward kinematics puts them, real PNGs, the singularity-map hook."""
from __future__ import annotations

import io

import matplotlib.image
import numpy as np
import pytest
import sympy

from kinsolve.derivation import Derivation, Product, Quantity, Recursion, make_step
from kinsolve.derivation.results import SingularityResult
from kinsolve.io.problems import load_problems
from kinsolve.io.robots import load_robots
from kinsolve.present.figures import (DPI, FIGSIZE, PICTURE_HOOKS, arm_picture, pictures, plotted_origins, png_bytes,
                                      singular_curves)
from kinsolve.present.scene import drawing_values, singularity_map
from kinsolve.solvers.registry import solve
from tests.conftest import LIBRARY, ROOT, numeric_frames

PROBLEMS = sorted((ROOT / "problems").glob("*.yaml"))


def _float(x, values) -> float:
    return float(sympy.sympify(x).xreplace(values))


def reference_frames(robot, values) -> list[np.ndarray]:
    """0T_i from the independent numpy DH of the tests, fed the table rows with the values put in."""
    rows = [(r.joint, _float(r.theta.xreplace({q: 0 for q in robot.joint_variables}), values),
             _float(r.d.xreplace({q: 0 for q in robot.joint_variables}), values),
             _float(r.a, values), _float(r.alpha, values)) for r in robot.rows]
    return numeric_frames(rows, robot.convention.name, [_float(q, values) for q in robot.joint_variables])


@pytest.fixture(scope="module")
def derivations():
    return [(path.name, solve(problem)) for path in PROBLEMS for problem in load_problems(path)]


def test_plotted_frame_origins_are_the_forward_kinematics(derivations):
    for name, d in derivations:
        values, _ = drawing_values(d)
        drawn = plotted_origins(arm_picture(d).draw())
        model = [np.array(d.robot.transform(0, i).xreplace(values).evalf(), dtype=float)[:3, 3]
                 for i in range(d.robot.n + 1)]
        reference = [T[:3, 3] for T in reference_frames(d.robot, values)]
        assert drawn.shape == (d.robot.n + 1, 3), name
        columns = 2 if np.isnan(drawn[:, 2]).all() else 3      # a top view has no z
        np.testing.assert_allclose(drawn[:, :columns], np.array(model)[:, :columns], atol=1e-12, err_msg=name)
        np.testing.assert_allclose(drawn[:, :columns], np.array(reference)[:, :columns], atol=1e-9, err_msg=name)
        if columns == 2:
            assert np.ptp(np.array(reference)[:, 2]) < 1e-12, f"{name}: a top view of an arm that is not planar"


def test_p01_arm_at_the_sheets_configuration():
    """Sheet 03, problem 1 at θ = (0, 90°, -90°, 0), by hand from the DH table (modified convention).

    Frame 2 sits at a1 = 1 on x0, turned by θ2 = 90° (x2 = y0, y2 = -x0). Row 3 moves d3 = √2 along
    z3 = Rx(45°)·z = (0, -√2/2, √2/2) in frame 2, i.e. (0, -1, 1) there = (1, 0, 1) in the base;
    row 4 moves a3 = √2 along x3 = (√2/2, 0, -√2/2).
    """
    problem = load_problems(ROOT / "problems/p01.yaml")[0]
    origins = plotted_origins(arm_picture(solve(problem)).draw())
    np.testing.assert_allclose(origins, [[0, 0, 0], [0, 0, 0], [1, 0, 0], [2, 0, 1], [3, 0, 0]], atol=1e-12)


def test_png_is_a_real_deterministic_image(derivations):
    name, d = derivations[0]
    picture = arm_picture(d)
    data = png_bytes(picture)
    assert data[:8] == b"\x89PNG\r\n\x1a\n" and data == png_bytes(picture)
    assert b"tEXt" not in data or b"Software" not in data          # no tool name, no date
    image = matplotlib.image.imread(io.BytesIO(data))
    assert image.shape[:2] == (round(FIGSIZE[1] * DPI), round(FIGSIZE[0] * DPI))
    rgb = image[..., :3]
    assert rgb.std() > 0.05
    for colour in ((0.84, 0.15, 0.16), (0.17, 0.63, 0.17), (0.12, 0.47, 0.71)):   # the x, y, z axes
        assert (np.abs(rgb - colour).max(axis=-1) < 0.08).sum() > 30


def test_captions_name_what_the_picture_assumes():
    problem = load_problems(ROOT / "problems/tum_3r_fk.yaml")[0]
    caption = arm_picture(solve(problem)).caption
    assert "3D view" in caption and "zero configuration" in caption and "l1, l2, l3" in caption
    planar = arm_picture(solve(load_problems(ROOT / "problems/planar_2r_statics.yaml")[0])).caption
    assert "top view" in planar and "a1, a2" in planar


# --- the singularity hook, on a synthetic derivation with the lecture's det J --------------------------

def _planar_singularity(measure=Recursion.DET, values=None):
    """A singularity derivation whose rank measure is the lecture's det J = a1·a2·sin θ2 (singular at
    θ2 = 0 and θ2 = π); ``measure`` DET_JJT: the same numbers as a measure that only touches zero."""
    robot = load_robots(LIBRARY)["planar_2r"]
    t1, t2 = robot.joint_variables
    a1, a2 = sympy.symbols("a1 a2")
    values = {t1: sympy.pi / 6, t2: sympy.pi / 3, a1: 1, a2: sympy.Rational(1, 2)} if values is None else values
    step = make_step("det", Quantity.DET, a1 * a2 * sympy.sin(t2), values, recursion=measure)
    result = SingularityResult(step, (), 0, 0, ("vx", "vy"), Product(sympy.Integer(1), ()), ())
    return Derivation("singularity", "planar 2R singularities", robot, (), result, tuple(values.items()))


def test_singularity_hook_maps_det_j_and_marks_the_lectures_singular_curves():
    d = _planar_singularity()
    assert [p.name for p in pictures(d)] == ["arm", "singularity-map"]
    assert PICTURE_HOOKS["singularity"](d)[0].caption.startswith("|det J| over $\\theta_{1}$ and $\\theta_{2}$")
    m = singularity_map(d)
    t1, t2 = np.meshgrid(np.radians(m.grid[0]), np.radians(m.grid[1]))
    np.testing.assert_allclose(m.values, 1 * 0.5 * np.sin(t2), atol=1e-12)       # independent numpy
    assert m.at == pytest.approx((30.0, 60.0))
    points = singular_curves(PICTURE_HOOKS["singularity"](d)[0].draw())
    assert len(points) > 100
    assert np.abs(np.sin(np.radians(points[:, 1]))).max() < 0.02           # every marked point: sin θ2 = 0
    found = {round(y) for y in points[:, 1]}
    assert found == {-180, 0, 180}


def test_singularity_hook_without_values_and_for_other_tasks():
    d = _planar_singularity(values={})
    m = singularity_map(d)
    assert m.at is None and any("a1, a2" in n for n in m.assumptions)
    assert PICTURE_HOOKS["singularity"](d)[0].caption.endswith("drawn as 1: a1, a2.")
    fk = Derivation("fk", "t", d.robot, (), None, ())
    assert [p.name for p in pictures(fk)] == ["arm"]
    no_measure = Derivation("singularity", "t", d.robot, (), None, ())
    assert [p.name for p in pictures(no_measure)] == ["arm"]


def test_singularity_map_of_a_measure_that_only_touches_zero_marks_near_zero():
    d = _planar_singularity(Recursion.DET_JJT)
    points = singular_curves(PICTURE_HOOKS["singularity"](d)[0].draw())
    assert np.abs(np.sin(np.radians(points[:, 1]))).max() < 0.05
