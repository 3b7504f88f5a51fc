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
from kinsolve.present.figures import (DPI, FIGSIZE, PICTURE_KINDS, arm_picture, pictures, plotted_origins, png_bytes,
                                      singular_curves)
from kinsolve.present.scene import drawing_values, singularity_map
from kinsolve.solvers.registry import solve
from tests.conftest import LIBRARY, ROOT, numeric_frames, rows_at

PROBLEMS = sorted((ROOT / "problems").glob("*.yaml"))
ROBOT_PROBLEMS = [ROOT / "problems/robots" / name for name in ("scara_jacobian.yaml", "stanford_jacobian.yaml")]


def reference_frames(robot, values) -> list[np.ndarray]:
    """0T_i from the independent numpy DH of the tests, fed the table rows with the values put in."""
    return numeric_frames(rows_at(robot, values), robot.convention.name,
                          [float(sympy.sympify(q).xreplace(values)) for q in robot.joint_variables])


@pytest.fixture(scope="module")
def derivations():
    return [(path.name, solve(problem)) for path in PROBLEMS for problem in load_problems(path)]


@pytest.fixture(scope="module")
def arms(derivations, arm_problems):
    """The bundled problems' arms, and the SCARA, the Stanford arm and the RPR arm: (name, derivation)."""
    return derivations + [(path.name, solve(problem)) for path in ROBOT_PROBLEMS + arm_problems
                          for problem in load_problems(path)]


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
    assert "3D view" in caption and "$l_{1}$, $l_{2}$, $l_{3}$" in caption
    assert (r"No configuration given: drawn at $\theta_{1}$ = 30°, $\theta_{2}$ = 30°, $\theta_{3}$ = 30°, "
            "a configuration that is not singular") in caption
    planar = arm_picture(solve(load_problems(ROOT / "problems/planar_2r_statics.yaml")[0])).caption
    assert "top view" in planar and "$a_{1}$, $a_{2}$" in planar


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
    assert PICTURE_KINDS["singularity-map"](d)[0].caption.startswith("|det J| over $\\theta_{1}$ and $\\theta_{2}$")
    m = singularity_map(d)
    t1, t2 = np.meshgrid(np.radians(m.grid[0]), np.radians(m.grid[1]))
    np.testing.assert_allclose(m.values, 1 * 0.5 * np.sin(t2), atol=1e-12)       # independent numpy
    assert m.at == pytest.approx((30.0, 60.0))
    points = singular_curves(PICTURE_KINDS["singularity-map"](d)[0].draw())
    assert len(points) > 100
    assert np.abs(np.sin(np.radians(points[:, 1]))).max() < 0.02           # every marked point: sin θ2 = 0
    found = {round(y) for y in points[:, 1]}
    assert found == {-180, 0, 180}


def test_singularity_hook_without_values_and_for_other_tasks():
    d = _planar_singularity(values={})
    m = singularity_map(d)
    assert m.at is None and any("$a_{1}$, $a_{2}$" in n for n in m.assumptions)
    assert PICTURE_KINDS["singularity-map"](d)[0].caption.endswith("drawn as 1: $a_{1}$, $a_{2}$.")
    fk = Derivation("fk", "t", d.robot, (), None, ())
    assert [p.name for p in pictures(fk)] == ["arm"]
    no_measure = Derivation("singularity", "t", d.robot, (), None, ())
    assert [p.name for p in pictures(no_measure)] == ["arm"]


def test_singularity_map_of_a_measure_that_only_touches_zero_marks_near_zero():
    d = _planar_singularity(Recursion.DET_JJT)
    points = singular_curves(PICTURE_KINDS["singularity-map"](d)[0].draw())
    assert np.abs(np.sin(np.radians(points[:, 1]))).max() < 0.05


# --- the drawing configuration, the problem's picture field, the task arrows, the labels ----------------

def test_a_symbolic_problem_is_drawn_where_the_arm_is_not_singular():
    """planar_2r has det J = a1·a2·sin θ2 (the lecture): θ = 0, the old default, is singular; the
    drawing configuration is not, and its frames do not lie on one line."""
    d = solve(load_problems(ROOT / "problems/planar_2r_statics.yaml")[0])
    values, notes = drawing_values(d)
    t1, t2 = d.robot.joint_variables
    assert abs(np.sin(float(values[t2]))) > 0.1 and "not singular" in notes[0]
    origins = np.array([T[:3, 3] for T in reference_frames(d.robot, values)])
    assert abs(np.cross(origins[1] - origins[0], origins[2] - origins[0])[2]) > 0.1


def test_the_problem_file_may_choose_the_pictures_configuration(tmp_path):
    (tmp_path / "robots.yaml").write_text((LIBRARY).read_text())
    text = (ROOT / "problems/planar_2r_statics.yaml").read_text()
    (tmp_path / "p.yaml").write_text(text + "picture: {configuration: {theta1: 10 deg, theta2: 80 deg}}\n")
    problem = load_problems(tmp_path / "p.yaml")[0]
    d = solve(problem)
    picture = arm_picture(d, problem.picture)
    assert r"$\theta_{1}$ = 10°, $\theta_{2}$ = 80°" in picture.caption and "No configuration given" not in picture.caption
    values, _ = drawing_values(d, problem.picture)
    reference = [T[:3, 3] for T in reference_frames(d.robot, values)]
    np.testing.assert_allclose(plotted_origins(picture.draw())[:, :2], np.array(reference)[:, :2], atol=1e-9)
    (tmp_path / "bad.yaml").write_text(text + "picture: {configuration: {theta1: 10 deg}}\n")
    from kinsolve.errors import InputError
    with pytest.raises(InputError, match="theta2"):
        load_problems(tmp_path / "bad.yaml")


def test_statics_pictures_draw_the_applied_wrench_at_its_frame():
    """p01: f = (0, 6, 0) and n = (7, 0, 8) in frame 4, drawn from frame 4's origin along 0R4 f and 0R4 n
    (0R4 from the tests' own numpy DH)."""
    from kinsolve.present.scene import arm_scene
    problem = load_problems(ROOT / "problems/p01.yaml")[0]
    d = solve(problem)
    scene = arm_scene(d)
    values, _ = drawing_values(d)
    T04 = reference_frames(d.robot, values)[4]
    arrows = {a.what: a for a in scene.arrows}
    assert set(arrows) == {"force", "moment"}
    for what, given in (("force", [0, 6, 0]), ("moment", [7, 0, 8])):
        np.testing.assert_allclose(arrows[what].origin, T04[:3, 3], atol=1e-9)
        np.testing.assert_allclose(arrows[what].vector, T04[:3, :3] @ given, atol=1e-9)
    assert "applied force (orange)" in arm_picture(d).caption


def test_velocity_pictures_draw_the_end_points_velocity():
    """planar_2r_velocity, drawn with joint rates 1: v of the tip is the lecture's
    (-a1 s1 - a2 s12 (θ̇1 + θ̇2), a1 c1 + a2 c12 (θ̇1 + θ̇2)) in the base."""
    from kinsolve.present.scene import arm_scene
    d = solve(load_problems(ROOT / "problems/planar_2r_velocity.yaml")[0])
    scene = arm_scene(d)
    (arrow,) = scene.arrows
    values, _ = drawing_values(d)
    t1, t2 = (float(values[q]) for q in d.robot.joint_variables)
    expected = [-np.sin(t1) - 2 * np.sin(t1 + t2), np.cos(t1) + 2 * np.cos(t1 + t2), 0]   # a = 1, rates 1
    np.testing.assert_allclose(arrow.vector, expected, atol=1e-9)
    assert r"$\dot{\theta}_{1}$, $\dot{\theta}_{2}$" in arm_picture(d).caption    # the rates it filled in are named


def _renderer(figure, fmt: str):
    """Lay the figure out as the PNG (Agg) or the SVG renderer does; that renderer."""
    if fmt == "png":
        from matplotlib.backends.backend_agg import FigureCanvasAgg
        canvas = FigureCanvasAgg(figure)
        canvas.draw()
        return canvas.get_renderer()
    from matplotlib.backends.backend_svg import RendererSVG
    figure.set_dpi(72)                                       # the SVG backend lays out at 72 dpi
    width, height = figure.get_size_inches() * 72
    renderer = RendererSVG(width, height, io.StringIO())
    figure.draw(renderer)
    return renderer


def _boxes(figure, fmt: str):
    """The label boxes as the PNG (Agg) or the SVG renderer lays them out."""
    from kinsolve.present.placement import label_boxes
    return label_boxes(figure, _renderer(figure, fmt))


MARKS = ("joint", "elbow", "sleeve", "z-mark")     # joints, elbow points, prismatic joints' boxes, a top view's ⊙/⊗


def _marks(figure, renderer) -> list:
    return [line.get_window_extent(renderer) for ax in figure.axes for line in ax.get_lines()
            if line.get_gid() in MARKS]


@pytest.mark.parametrize("fmt", ["png", "svg"])
def test_no_label_overlaps_another_or_a_drawn_mark(arms, fmt):
    """Frame labels and the arrows' labels (with their values) overlap neither each other nor a joint
    marker, an elbow point or a prismatic joint's box -- in every bundled problem's picture and in the
    SCARA's, the Stanford arm's and the RPR arm's."""
    import matplotlib.style
    from kinsolve.present.placement import label_boxes
    for name, d in arms:
        with matplotlib.style.context("default"):
            figure = arm_picture(d).draw()
            renderer = _renderer(figure, fmt)
            boxes, marks = label_boxes(figure, renderer), _marks(figure, renderer)
        assert len(boxes) >= 3 and marks, name
        for i, a in enumerate(boxes):
            for b in boxes[i + 1:]:
                assert not a.overlaps(b), f"{name} ({fmt}): labels at {a.bounds} and {b.bounds} overlap"
            for m in marks:
                assert not a.overlaps(m), f"{name} ({fmt}): the label at {a.bounds} covers a mark at {m.bounds}"


def test_the_overlap_check_has_teeth(monkeypatch):
    """With every label at the head of its arrow (no placement), labels of p01 overlap, and the check says so."""
    import kinsolve.present.placement as placement
    monkeypatch.setattr(placement, "candidates", lambda tail, head, size: [head])
    d = solve(load_problems(ROOT / "problems/p01.yaml")[0])
    boxes = _boxes(arm_picture(d).draw(), "png")
    assert any(a.overlaps(b) for i, a in enumerate(boxes) for b in boxes[i + 1:])


def test_the_marks_check_has_teeth(monkeypatch, arms):
    """Placed without regard to the drawn marks, some label covers one, and the check says so."""
    import kinsolve.present.placement as placement
    monkeypatch.setattr(placement, "OBSTACLE_GIDS", ())
    covered = []
    for name, d in arms:
        figure = arm_picture(d).draw()
        renderer = _renderer(figure, "png")
        covered += [name for a in placement.label_boxes(figure, renderer) for m in _marks(figure, renderer)
                    if a.overlaps(m)]
    assert covered


def _screen(ax, point) -> np.ndarray:
    if hasattr(ax, "get_proj"):
        from mpl_toolkits.mplot3d import proj3d
        x, y, _ = proj3d.proj_transform(*point, ax.get_proj())
        return ax.transData.transform((x, y))
    return ax.transData.transform(np.asarray(point)[:2])


def _to_segment(p, a, b) -> float:
    ab = b - a
    t = 0.0 if ab @ ab < 1e-12 else float(np.clip((p - a) @ ab / (ab @ ab), 0, 1))
    return float(np.linalg.norm(p - a - t * ab))


def _strays(d) -> list[str]:
    """The labels of a picture that lie nearer to another frame's origin (the tests' numpy DH) than to
    their own arrow."""
    from kinsolve.present.placement import LABEL_GID
    from kinsolve.present.scene import arm_scene
    from kinsolve.present.figures import draw_arm
    scene = arm_scene(d)
    values, _ = drawing_values(d)
    figure = draw_arm(scene)
    renderer = _renderer(figure, "png")
    ax = figure.axes[0]
    arrows = {f"${'xyz'[m.axis]}_{{{m.frames}}}$": (m.origin, np.add(m.origin, np.multiply(m.length, m.direction)))
              for m in scene.axes}
    arrows.update({f"${a.label} = {a.value}$": (a.origin, np.add(a.origin, a.drawn)) for a in scene.arrows})
    origins = [T[:3, 3] for T in reference_frames(d.robot, values)]
    strays = []
    for t in (t for t in figure.texts if t.get_gid() == LABEL_GID):
        tail, head = arrows[t.get_text().removesuffix(" ⊙").removesuffix(" ⊗")]
        tail_px, head_px = _screen(ax, tail), _screen(ax, head)
        box = t.get_window_extent(renderer)
        centre = np.array([(box.x0 + box.x1) / 2, (box.y0 + box.y1) / 2])
        others = [p for p in (_screen(ax, o) for o in origins) if np.linalg.norm(p - tail_px) > 1.0]
        if any(np.linalg.norm(centre - p) <= _to_segment(centre, tail_px, head_px) for p in others):
            strays.append(t.get_text())
    return strays


def test_each_label_is_nearer_to_its_own_arrow_than_to_another_frames_origin(arms):
    """A label is read as the frame's whose origin it is nearest: each lies nearer to its own arrow than
    to any other frame's origin (frames that share an origin share it)."""
    for name, d in arms:
        assert not _strays(d), name


def test_the_nearness_check_has_teeth(monkeypatch):
    """Placed without regard to which origin is near, p01's labels of x_{0,1} and frame 2 (whose
    arrows point at the next origin) stray, and the check says so."""
    import kinsolve.present.placement as placement
    monkeypatch.setattr(placement, "owned", lambda *args: True)
    assert _strays(solve(load_problems(ROOT / "problems/p01.yaml")[0]))


def test_tick_labels_do_not_collide(arms):
    """The tick labels of each axis, as drawn, overlap no other of that axis (round ticks, a few per axis)."""
    _check_ticks(arms)


def test_the_ticks_check_has_teeth(monkeypatch, arms):
    """With matplotlib's default ticks, the long tick labels of generic_3r's 3D view collide, and the check says so."""
    import kinsolve.present.figures as figures
    monkeypatch.setattr(figures, "_ticks", lambda *args, **kwargs: None)
    with pytest.raises(AssertionError, match="tick labels overlap"):
        _check_ticks([a for a in arms if a[0] == "generic_3r.yaml"])


def _check_ticks(arms) -> None:
    import matplotlib.style
    for name, d in arms:
        with matplotlib.style.context("default"):
            figure = arm_picture(d).draw()
            renderer = _renderer(figure, "png")
        for ax in figure.axes:
            for axis in (getattr(ax, a, None) for a in ("xaxis", "yaxis", "zaxis")):
                if axis is None:
                    continue
                low, high = sorted(axis.get_view_interval())
                boxes = [t.label1.get_window_extent(renderer) for t in axis.get_major_ticks()
                         if low <= t.get_loc() <= high and t.label1.get_text()]
                assert len(boxes) >= 2, name
                for i, a in enumerate(boxes):
                    assert not any(a.overlaps(b) for b in boxes[i + 1:]), f"{name}: tick labels overlap"


def test_coincident_frames_share_one_label():
    problem = load_problems(ROOT / "problems/p01.yaml")[0]
    figure = arm_picture(solve(problem)).draw()
    texts = [t.get_text() for t in figure.texts if t.get_gid() == "frame-label"]
    assert "$x_{0,1}$" in texts and "$z_{0,1}$" in texts and "$x_{0}$" not in texts and "$x_{1}$" not in texts


def test_a_velocity_problem_with_a_tool_is_drawn_without_the_tool_arrow(tmp_path):
    """The tool frame is not among the drawn frames 0..n: the report is written, the picture says
    the tool point's velocity is not drawn (it used to stop with an IndexError)."""
    from typer.testing import CliRunner

    from kinsolve.cli.commands import app
    from kinsolve.present.scene import arm_scene
    problem = tmp_path / "v.yaml"
    problem.write_text("title: tool velocity\nrobot: planar_2r\ntask: velocity\nframe: 0\n"
                       "tool: {frame: 2, position: [0.1, 0, 0]}\n"
                       "configuration: {theta1: 30 deg, theta2: 45 deg}\njoint_velocities: [1, 2]\n")
    result = CliRunner().invoke(app, ["report", str(problem), "-o", str(tmp_path / "out"), "--robots", str(LIBRARY)])
    assert result.exit_code == 0, result.output
    scene = arm_scene(solve(load_problems(problem, robots=LIBRARY)[0]))
    assert not [a for a in scene.arrows if a.what == "velocity"]
    assert any("tool point is not drawn" in n for n in scene.assumptions)
    assert "tool point is not drawn" in (tmp_path / "out" / "v.md").read_text()
