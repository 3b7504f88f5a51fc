"""The arm picture's geometry against an independent numpy construction from the DH rows
(tests/conftest.py): the stick figure, the prismatic joints' boxes, the arrows and their labels, and
the captions' notation."""
from __future__ import annotations

import re

import numpy as np
import pytest
import sympy

from kinsolve.derivation import Derivation
from kinsolve.io.problems import load_problems
from kinsolve.io.robots import load_robots
from kinsolve.present.figures import draw_arm, pictures, plotted_stick
from kinsolve.present.scene import (ARROW_LONGEST, ARROW_SHORTEST, ARROW_SHOWN, SLEEVE_LENGTH, SLEEVE_WIDTH,
                                    arm_scene, drawing_values)
from kinsolve.solvers.registry import solve
from tests.conftest import LIBRARY, ROOT, numeric_frames, numeric_jacobian, numeric_stick, rows_at

ROBOTS = load_robots(LIBRARY)


def _at_rest(robot) -> Derivation:
    """A derivation of the robot with its parameters' values and no configuration (the picture picks one)."""
    return Derivation("fk", "t", robot, (), None, tuple(robot.parameter_values.items()))


def _reference(robot, values):
    """(0T_i, the stick figure) from the tests' own numpy DH at ``values``."""
    rows, q = rows_at(robot, values), [float(values[v]) for v in robot.joint_variables]
    return numeric_frames(rows, robot.convention.name, q), numeric_stick(rows, robot.convention.name, q)


def _extent(stick) -> float:
    return float(np.ptp(stick, axis=0).max())


@pytest.fixture(scope="module")
def rpr(arm_problems):
    return solve(load_problems(arm_problems[1])[0])


@pytest.fixture(scope="module")
def scara_velocity(arm_problems):
    return solve(load_problems(arm_problems[0])[0])


# --- the stick figure ---------------------------------------------------------------------------------

@pytest.mark.parametrize("name", sorted(ROBOTS))
def test_the_stick_figure_is_the_dh_construction(name):
    """Every library arm: origins and elbow points, in the scene and as drawn, are each row's d along
    z and a along x (standard: o_{i-1} + d·z_{i-1}, then + a·x_i; modified: o_{i-1} + a·x_{i-1}, then
    + d·z_i)."""
    robot = ROBOTS[name]
    d = _at_rest(robot)
    values, _ = drawing_values(d)
    scene = arm_scene(d)
    _, stick = _reference(robot, values)
    assert len(scene.stick) == 2 * robot.n + 1
    np.testing.assert_allclose(scene.stick, stick, atol=1e-9, err_msg=name)
    drawn = plotted_stick(draw_arm(scene))
    columns = 2 if scene.planar else 3
    np.testing.assert_allclose(drawn[:, :columns], stick[:, :columns], atol=1e-9, err_msg=name)


def test_the_scara_shows_its_column_and_the_rpr_arm_its_offset():
    """By hand: the SCARA's row 1 rises d1 = 0.387 along z0 before a1 = 0.325 along x1 (θ1 = 30°);
    the RPR arm (modified) goes l1 = 1 along x1 before d2 = 0.6 along z2 = Rz(30°)Rx(90°)z = (s30, -c30, 0)."""
    scara = ROBOTS["scara"]
    t1, t2, d3, t4 = scara.joint_variables
    d = Derivation("fk", "t", scara, (), None, ((t1, sympy.pi / 6), (t2, 0), (d3, sympy.Rational(1, 10)), (t4, 0)))
    stick = np.array(arm_scene(d).stick)
    np.testing.assert_allclose(stick[1], [0, 0, 0.387], atol=1e-12)
    np.testing.assert_allclose(stick[2], [0.325 * np.cos(np.pi / 6), 0.325 * np.sin(np.pi / 6), 0.387], atol=1e-12)
    assert len(arm_scene(d).elbows) == 1                           # the column's top; the other rows are straight


def test_the_rpr_arm_bends_at_its_offset(rpr):
    stick = np.array(arm_scene(rpr).stick)
    c, s = np.cos(np.pi / 6), np.sin(np.pi / 6)
    np.testing.assert_allclose(stick[3], [c, s, 0], atol=1e-12)                   # e2 = o1 + l1·x1
    np.testing.assert_allclose(stick[4], [c + 0.6 * s, s - 0.6 * c, 0], atol=1e-12)   # o2 = e2 + d2·z2


# --- the prismatic joints' boxes ------------------------------------------------------------------------

@pytest.mark.parametrize("name", ["scara", "stanford", "rpr"])
def test_a_prismatic_joint_is_a_box_along_its_axis(name, rpr):
    """The box sits where the slide starts, on the link before the joint (standard: o_{i-1}, modified:
    e_i), along the joint's axis (z_{i-1}, z_i), SLEEVE_LENGTH × SLEEVE_WIDTH² of the arm's extent, and
    the drawing has it instead of a joint marker."""
    d = rpr if name == "rpr" else _at_rest(ROBOTS[name])
    robot = d.robot
    values, _ = drawing_values(d)
    frames, stick = _reference(robot, values)
    scene = arm_scene(d)
    extent = _extent(stick)
    standard = robot.convention.name == "standard"
    prismatic = [i for i, r in enumerate(robot.rows, start=1) if r.joint == "prismatic"]
    assert [s.joint for s in scene.sleeves] == prismatic
    for sleeve in scene.sleeves:
        i = sleeve.joint
        centre, z = (stick[2 * i - 2], frames[i - 1][:3, 2]) if standard else (stick[2 * i - 1], frames[i][:3, 2])
        np.testing.assert_allclose(sleeve.centre, centre, atol=1e-9)
        np.testing.assert_allclose(sleeve.axis, z, atol=1e-9)
        rod = stick[2 * i - 1] - centre if standard else stick[2 * i] - centre
        assert np.linalg.norm(np.cross(rod, z)) < 1e-9                             # the slide runs along it
        offsets = np.array(sleeve.corners) - centre
        np.testing.assert_allclose(np.abs(offsets @ z), SLEEVE_LENGTH * extent / 2, rtol=1e-9)
        across = np.linalg.norm(offsets - np.outer(offsets @ z, z), axis=1)
        np.testing.assert_allclose(across, np.sqrt(2) * SLEEVE_WIDTH * extent / 2, rtol=1e-9)
    figure = draw_arm(scene)
    lines = [line for ax in figure.axes for line in ax.get_lines()]
    assert sum(line.get_gid() == "sleeve" for line in lines) == len(prismatic)
    markers = [np.array(line.get_data_3d()).ravel() for line in lines if line.get_gid() == "joint"]
    assert len(markers) == len(robot.joint_variables) - len(prismatic)


# --- the arrows -------------------------------------------------------------------------------------------

def _shown(figure, tail, vector) -> tuple[float, float]:
    """(the part of its length an arrow shows, its length in pixels) in the figure's 3D view, from
    matplotlib's own projection: the screen map of unit steps along x, y, z, whose largest singular value
    is the scale of a line across the view."""
    from mpl_toolkits.mplot3d import proj3d
    ax = figure.axes[0]

    def pixel(p):
        x, y, _ = proj3d.proj_transform(*p, ax.get_proj())
        return ax.transData.transform((x, y))

    A = np.column_stack([pixel(tail + e) - pixel(tail) for e in np.eye(3)])
    scale = np.linalg.svd(A, compute_uv=False)[0]
    pixels = float(np.linalg.norm(A @ vector))
    return pixels / (scale * float(np.linalg.norm(vector))), pixels / scale


def _label_numbers(figure, prefix: str) -> list[float]:
    (text,) = [t.get_text() for t in figure.texts if t.get_text().startswith(prefix)]
    return [float(x) for x in re.findall(r"-?\d+(?:\.\d+)?", text.split("=", 1)[1])]


def test_the_scara_velocity_arrow_is_readable_and_labelled_with_its_value(scara_velocity):
    """⁴v₄ at θ = (30°, -45°, 0.1, 60°), θ̇ = (0.5, -0.2, 0.05, 0.1): the tests' numeric Jacobian gives ⁰v₄,
    ⁴v₄ = ⁰R₄ᵀ ⁰v₄ is the label's value; the arrow is the documented fraction of the arm's extent and
    shows at least ARROW_SHOWN of it in the view (it used to point at the eye, a few pixels long)."""
    d = scara_velocity
    values, _ = drawing_values(d)
    rows, q = rows_at(d.robot, values), [np.radians(30), np.radians(-45), 0.1, np.radians(60)]
    v0 = numeric_jacobian(rows, "standard", q)[:3] @ [0.5, -0.2, 0.05, 0.1]
    v4 = numeric_frames(rows, "standard", q)[4][:3, :3].T @ v0
    scene = arm_scene(d)
    (arrow,) = scene.arrows
    np.testing.assert_allclose(arrow.vector, v0, atol=1e-8)
    _, stick = _reference(d.robot, values)
    assert np.linalg.norm(arrow.drawn) == pytest.approx(ARROW_LONGEST * _extent(stick))
    figure = draw_arm(scene)
    np.testing.assert_allclose(_label_numbers(figure, "${}^{4}v_{4}"), v4, atol=0.0005 + 1e-9)
    shown, length = _shown(figure, np.array(arrow.origin), np.array(arrow.drawn))
    assert shown >= ARROW_SHOWN and length >= ARROW_SHOWN * ARROW_LONGEST * _extent(stick)


def test_the_wrench_arrows_are_labelled_with_the_given_values():
    """p01: f = (0, 6, 0), n = (7, 0, 8) in frame 4 (the sheet); each arrow at least ARROW_SHORTEST of the
    extent long and at least ARROW_SHOWN of it shown."""
    d = solve(load_problems(ROOT / "problems/p01.yaml")[0])
    values, _ = drawing_values(d)
    _, stick = _reference(d.robot, values)
    scene = arm_scene(d)
    figure = draw_arm(scene)
    assert _label_numbers(figure, "${}^{4}f_{4}") == [0, 6, 0]
    assert _label_numbers(figure, "${}^{4}n_{4}") == [7, 0, 8]
    for arrow in scene.arrows:
        assert np.linalg.norm(arrow.drawn) >= ARROW_SHORTEST * _extent(stick) - 1e-12
        shown, _ = _shown(figure, np.array(arrow.origin), np.array(arrow.drawn))
        assert shown >= ARROW_SHOWN


def test_arrows_of_one_kind_keep_their_proportions_down_to_the_shortest():
    from kinsolve.present.scene import Arrow, _scaled
    arrows = _scaled((Arrow((0, 0, 0), (4, 0, 0), "a", "force"), Arrow((0, 0, 0), (0, 2, 0), "b", "force"),
                      Arrow((0, 0, 0), (0, 0, 0.1), "c", "force"), Arrow((0, 0, 0), (0, 0, 9), "m", "moment")), 2.0)
    lengths = [np.linalg.norm(a.drawn) for a in arrows]
    assert lengths == pytest.approx([ARROW_LONGEST * 2, ARROW_LONGEST, ARROW_SHORTEST * 2, ARROW_LONGEST * 2])


# --- the captions' notation ----------------------------------------------------------------------------------

def _plain(caption: str) -> str:
    """A caption without its inline math."""
    return re.sub(r"\$[^$]+\$", "", caption)


def test_captions_write_symbols_in_the_lectures_notation(arm_problems):
    """No symbol's raw name (d3, theta1, a1, dtheta1) and no LaTeX (x_{0,1}) outside inline math, in any
    picture's caption or title; the symbols as LaTeX inside it."""
    paths = sorted((ROOT / "problems").glob("*.yaml")) + list(arm_problems)
    for path in paths:
        for problem in load_problems(path):
            d = solve(problem)
            robot = d.robot
            names = [s.name for s in (*robot.joint_variables, *robot.symbols, *robot.joint_rates)]
            for picture in pictures(d, problem.picture):
                plain = _plain(picture.caption)
                assert "_{" not in plain and "\\" not in plain, (path.name, plain)
                for name in names:
                    assert not re.search(rf"(?<![\w\\]){name}(?!\w)", plain), (path.name, name, plain)
    scara = pictures(solve(load_problems(arm_problems[0])[0]))[0]
    assert r"$\theta_{1}$ = 30°" in scara.caption and "$d_{3}$ = 0.1" in scara.caption
    assert "$x_{0,1}$" in scara.caption
    title = scara.draw()._suptitle.get_text()
    assert "$d_{3}$ = 0.1" in title and "d3" not in _plain(title)
