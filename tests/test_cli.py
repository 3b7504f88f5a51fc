"""The command line end to end: output, JSON, exit status, and every kind of bad input."""
import json
import subprocess
import sys
import textwrap
from io import StringIO

import pytest
import sympy
from rich.console import Console
from typer.testing import CliRunner

from kinsolve.cli.commands import app
from kinsolve.io.problems import load_problem
from kinsolve.present.terminal import render_terminal
from kinsolve.solvers.statics import solve_statics
from tests.conftest import LIBRARY, ROOT

runner = CliRunner()


def run(*args):
    return runner.invoke(app, [str(a) for a in args])


def test_statics_p01_prints_steps_torques_and_passes_its_key():
    result = run("statics", ROOT / "problems/p01.yaml", "--no-color")
    assert result.exit_code == 0, result.output
    for label in ("⁴f₄", "³n₃", "²f₂", "¹n₁", "τ₁", "⁵n₅"):
        assert label in result.output
    assert "18.7071" in result.output and "12.7071" in result.output and "16.4853" in result.output
    assert "MISMATCH" not in result.output


def test_json_output_reads_back_with_sympify():
    result = run("statics", ROOT / "problems/p01.yaml", "--json")
    assert result.exit_code == 0
    data = json.loads(result.output)
    assert data["task"] == "statics" and data["robot"] == "tum_4r" and data["convention"] == "modified"
    assert [s["name"] for s in data["steps"][:4]] == ["f_4", "n_4", "f_3", "n_3"]
    assert {"tau", "tool_force", "tool_moment"} <= set(data["result"])
    tau = data["result"]["tau"]
    assert tau["value"] == pytest.approx([18.7071, 12.7071, 16.4853, 8], abs=1e-4)
    t = sympy.symbols("theta1:5")
    at = dict(zip(t, [0, sympy.pi / 2, -sympy.pi / 2, 0]))
    for text, value in zip(tau["expression"], tau["value"]):
        assert float(sympy.sympify(text).subs({sympy.Symbol(s.name): v for s, v in at.items()})) \
            == pytest.approx(value)
    for step in data["steps"]:
        assert set(step) >= {"name", "latex", "frame", "expression", "value"}


def test_json_symbolic_values_are_null():
    result = run("statics", ROOT / "problems/planar_2r_statics.yaml", "--json")
    data = json.loads(result.output)
    assert data["result"]["tau"]["value"] == [None, None]


def test_fk_and_robots_commands():
    assert run("fk", ROOT / "problems/tum_3r_fk.yaml").exit_code == 0
    listing = run("robots", "--no-color")
    assert listing.exit_code == 0
    assert "tum_4r" in listing.output and "planar_2r" in listing.output and "45°" in listing.output
    assert run("robots", "nope").exit_code == 2


def test_text_from_files_is_never_read_as_rich_markup(tmp_path):
    robots = (LIBRARY).read_text().replace(
        "title: 4R arm with a force-torque sensor", 'title: "[/bold] 4R [red]arm" # ', 1)
    (tmp_path / "robots.yaml").write_text(robots)
    text = (ROOT / "problems/p01.yaml").read_text()
    (tmp_path / "p.yaml").write_text(text.replace("title: ", 'title: "[/] [link=x]', 1).replace("\nsource:", '"\nsource:', 1))
    for args in (("robots", "--robots", tmp_path / "robots.yaml", "--no-color"),
                 ("statics", tmp_path / "p.yaml", "--no-color")):
        result = run(*args)
        assert result.exit_code == 0, result.output
        assert "[/bold] 4R [red]arm" in result.output
    assert "[/] [link=x]" in result.output


def test_a_mismatching_answer_key_exits_1_and_names_the_item(tmp_path):
    text = (ROOT / "problems/p01.yaml").read_text().replace("tool_moment: [61, 0, 8]",
                                                            "tool_moment: [60, 0, 8]")
    (tmp_path / "robots.yaml").write_text((LIBRARY).read_text())
    (tmp_path / "p.yaml").write_text(text)
    result = run("statics", tmp_path / "p.yaml", "--no-color")
    assert result.exit_code == 1
    assert "tool_moment" in result.output and "MISMATCH" in result.output


def test_terminal_rendering_golden():
    """Layout of the result table at width 80 (content checked against the sheet elsewhere)."""
    d = solve_statics(load_problem(ROOT / "problems/planar_2r_statics.yaml"))
    out = StringIO()
    render_terminal(d, Console(file=out, width=80, color_system=None), steps=False)
    lines = [line.rstrip() for line in out.getvalue().splitlines()]
    assert lines[-3:] == [" τ   │", "   1 │ a1·f2x·s2 + a1·f2y·c2 + a2·f2y", "   2 │ a2·f2y"]


def test_the_jacobian_command_loads_only_what_it_needs():
    """Start-up is most of a small exercise's run: no numpy, matplotlib or grading for ``jacobian``."""
    code = ("import runpy, sys; sys.argv = ['kinsolve', 'jacobian', sys.argv[1], '--no-color']\n"
            "try:\n    runpy.run_module('kinsolve', run_name='__main__')\n"
            "except SystemExit:\n    pass\n"
            "print(sorted(m for m in ('numpy', 'matplotlib', 'kinsolve.grading.grade', 'kinsolve.kinematics.batch', "
            "'kinsolve.app.report') if m in sys.modules), file=sys.stderr)")
    proc = subprocess.run([sys.executable, "-c", code, str(ROOT / "problems/p02.yaml")],
                          capture_output=True, text=True, timeout=120)
    assert "give the same Jacobian" in proc.stdout
    assert proc.stderr.strip().splitlines()[-1] == "[]"


def test_console_script_entry_point_runs():
    proc = subprocess.run([sys.executable, "-m", "kinsolve", "statics", str(ROOT / "missing.yaml")],
                          capture_output=True, text=True)
    assert proc.returncode == 2
    assert "missing.yaml" in proc.stderr and "Traceback" not in proc.stderr


# --- bad input: one clear message naming file and field, exit status 2 ------------------------

P01 = (ROOT / "problems/p01.yaml").read_text()
ROBOTS = (LIBRARY).read_text()


def _write(tmp_path, problem: str, robots: str = ROBOTS):
    (tmp_path / "robots.yaml").write_text(robots)
    path = tmp_path / "p.yaml"
    path.write_text(problem)
    return path


BAD_PROBLEMS = {
    "broken yaml": ("title: [unclosed\n", "invalid YAML"),
    "unknown robot": (P01.replace("robot: tum_4r", "robot: tum_9r"), "unknown robot 'tum_9r'"),
    "unknown field": (P01 + "colour: red\n", "unknown field 'colour'"),
    "missing field": (P01.replace("task: statics\n", ""), "missing field 'task'"),
    "unknown task": (P01.replace("task: statics", "task: dance"), "unknown task"),
    "missing wrench": (P01.replace("wrench: {frame: 4, force: [0, 6, 0], moment: [7, 0, 8]}", ""),
                       "needs the field 'wrench'"),
    "wrong shape": (P01.replace("force: [0, 6, 0]", "force: [0, 6]"), "vector of 3 entries"),
    "frame out of range": (P01.replace("wrench: {frame: 4", "wrench: {frame: 7"), "a frame number of the robot, 0..4, or 'tool'"),
    "frame not a number": (P01.replace("wrench: {frame: 4", "wrench: {frame: four"), "frame number"),
    "unknown configuration symbol": (P01.replace("theta4: 0}", "theta5: 0}"), "theta4"),
    "angle without unit": (P01.replace("theta2: 90 deg", "theta2: 1.5708"), "no unit"),
    "expression does not parse": (P01.replace("moment: [7, 0, 8]", "moment: [7, 0, '8 +* 2']"),
                                  "wrench.moment[3]"),
    "hostile expression": (P01.replace("moment: [7, 0, 8]",
                                       "moment: [7, 0, \"__import__('os').system('touch pwned')\"]"),
                           "wrench.moment[3]"),
    "unknown symbol in wrench": (P01.replace("force: [0, 6, 0]", "force: [0, fy, 0]"), "unknown name 'fy'"),
    "unknown expected key": (P01.replace("tool_force_z: 0", "tool_forse_z: 0"), "unknown result 'tool_forse_z'"),
    "expected of wrong shape": (P01.replace("tool_force: [0, 6, 0]", "tool_force: [0, 6]"), "shape"),
    "not a mapping": ("- just\n- a list\n", "expected a problem mapping"),
    "duplicate key": (P01 + "task: statics\n", "duplicate key 'task'"),
    "alias bomb": ("a: &x [1, 2]\nb: *x\n", "aliases"),
    "bad rotation": (P01.replace("tool: {frame: 4, position: [0, 0, 9]}",
                                 "tool: {frame: 4, position: [0, 0, 9], rotation: [[1, 0, 0], [0, 2, 0], [0, 0, 1]]}"),
                     "orthonormal"),
    "reflection as rotation": (P01.replace("tool: {frame: 4, position: [0, 0, 9]}",
                                           "tool: {frame: 4, position: [0, 0, 9], "
                                           "rotation: [[1, 0, 0], [0, 0, 1], [0, 1, 0]]}"),
                               "reflection (det R = -1, a rotation has det R = +1): swap the sign of one column"),
}


@pytest.mark.parametrize("case", sorted(BAD_PROBLEMS))
def test_bad_problem_files_exit_2_with_a_clear_message(tmp_path, case):
    text, message = BAD_PROBLEMS[case]
    path = _write(tmp_path, text)
    result = run("statics", path)
    assert result.exit_code == 2, result.output
    assert message in result.output
    assert "p.yaml" in result.output
    assert "Traceback" not in result.output
    assert not (tmp_path / "pwned").exists()


BAD_ROBOTS = {
    "unknown convention": (ROBOTS.replace("convention: standard", "convention: dh"), "convention"),
    "unknown joint type": (ROBOTS.replace("{joint: revolute, theta: theta1", "{joint: hinge, theta: theta1"),
                           "joint"),
    "revolute without variable": (ROBOTS.replace("theta: theta1, d: 0, a: a1", "theta: 0, d: 0, a: a1"),
                                  "must contain its joint variable theta1"),
    "alpha without unit": (ROBOTS.replace("a: a1, alpha: 0}", "a: a1, alpha: 45}"), "no unit"),
    "missing row field": (ROBOTS.replace("{joint: revolute, theta: theta2, d: 0, a: a2, alpha: 0}",
                                         "{joint: revolute, theta: theta2, d: 0, a: a2}"), "missing field 'alpha'"),
    "another row's variable": (ROBOTS.replace("a: a2, alpha: 0}", "a: theta1, alpha: 0}"), "theta1"),
}


@pytest.mark.parametrize("case", sorted(BAD_ROBOTS))
def test_bad_robot_files_exit_2_naming_robots_yaml(tmp_path, case):
    robots, message = BAD_ROBOTS[case]
    path = _write(tmp_path, (ROOT / "problems/planar_2r_statics.yaml").read_text(), robots)
    result = run("statics", path)
    assert result.exit_code == 2, result.output
    assert message in result.output and "robots.yaml" in result.output
    assert "Traceback" not in result.output


def test_error_names_the_yaml_line(tmp_path):
    path = _write(tmp_path, P01.replace("force: [0, 6, 0]", "force: [0, 6]"))
    result = run("statics", path)
    line = next(i for i, l in enumerate(P01.splitlines(), start=1) if l.startswith("wrench:"))
    assert f"p.yaml:{line}:" in result.output


def test_not_utf8_and_directory_and_empty(tmp_path):
    (tmp_path / "bin.yaml").write_bytes(b"\xff\xfe\x00garbage")
    assert "UTF-8" in run("statics", tmp_path / "bin.yaml").output
    assert run("statics", tmp_path).exit_code == 2
    (tmp_path / "empty.yaml").write_text("")
    result = run("statics", tmp_path / "empty.yaml")
    assert result.exit_code == 2 and "expected a problem mapping" in result.output


def test_every_task_command_reads_a_file_of_any_task_that_gives_what_it_needs(tmp_path):
    result = run("fk", ROOT / "problems/p01.yaml")              # a statics file: robot and configuration
    assert result.exit_code == 0, result.output
    assert "⁰₄T" in result.output and "θ₁ = 0, θ₂ = 90°" in result.output
    result = run("velocity", ROOT / "problems/p01.yaml")
    assert result.exit_code == 0, result.output
    result = run("statics", ROOT / "problems/tum_3r_fk.yaml")   # no wrench to propagate
    assert result.exit_code == 2 and "task 'statics' needs the field 'wrench'" in result.output


def test_inline_robot(tmp_path):
    path = tmp_path / "p.yaml"
    path.write_text(textwrap.dedent("""
        robot:
          convention: modified
          links:
            - {joint: prismatic, alpha: 0, a: 0, d: d1, theta: 0}
        task: statics
        wrench: {frame: 1, force: [0, 0, 5], moment: [0, 0, 0]}
        expected: {tau: [5]}
    """))
    result = run("statics", path)
    assert result.exit_code == 0, result.output


def test_d_parameters_of_revolute_rows_and_foreign_variables(tmp_path):
    """A revolute arm may call its offsets d3, d4 (as the PUMA's table does); a prismatic
    joint's variable used in another row is refused."""
    arm = textwrap.dedent("""
        arm:
          convention: modified
          links:
            - {joint: revolute, alpha: 0, a: 0, d: d1, theta: theta1}
            - {joint: revolute, alpha: -90 deg, a: a2, d: d2, theta: theta2}
    """)
    slider = arm.replace("{joint: revolute, alpha: 0, a: 0, d: d1, theta: theta1}",
                         "{joint: prismatic, alpha: 0, a: 0, d: d1, theta: 0}").replace("a: a2", "a: d1")
    problem = "robot: arm\ntask: fk\n"
    path = _write(tmp_path, problem, arm)
    assert run("fk", path).exit_code == 0
    path = _write(tmp_path, problem, slider)
    result = run("fk", path)
    assert result.exit_code == 2 and "another row's joint variable" in result.output
