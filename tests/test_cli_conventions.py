"""Command-line conventions: output that cannot encode the symbols, NO_COLOR/FORCE_COLOR, --version, -h,
shell completion, plain usage lines, one spelling per option, examples in every help, --set."""
from __future__ import annotations

import json
import os
import re
import subprocess
import sys

import pytest
from typer.testing import CliRunner

from kinsolve import __version__
from kinsolve.cli.commands import app
from kinsolve.io.problems import load_problem
from tests.conftest import ROOT

P01 = ROOT / "problems" / "p01.yaml"
COMMANDS = ("statics", "fk", "velocity", "jacobian", "singularity", "inverse", "solve", "report", "robots", "grade")
COLOUR = re.compile(r"\x1b\[[0-9;]*(3[0-9]|9[0-7]|38;)[0-9;]*m")      # a foreground colour escape


def run(*args, env=None):
    return CliRunner().invoke(app, [str(a) for a in args], env=env, prog_name="kinsolve")


def kinsolve(*args, **env):
    """kinsolve in a child process with ``env`` added to the environment (stdout and stderr as bytes)."""
    environment = {k: v for k, v in os.environ.items() if k not in ("NO_COLOR", "FORCE_COLOR", "PYTHONIOENCODING")}
    environment.update(env)
    return subprocess.run([sys.executable, "-m", "kinsolve", *map(str, args)], capture_output=True,
                          env=environment, timeout=120, cwd=ROOT)


# --- an output that cannot encode the lecture's symbols ------------------------------------------

@pytest.mark.parametrize("encoding", ["cp1252", "ascii"])
def test_statics_falls_back_to_ascii_notation_where_stdout_cannot_encode_it(encoding):
    proc = kinsolve("statics", P01, PYTHONIOENCODING=encoding)
    assert proc.returncode == 0, proc.stderr.decode(encoding, "replace")
    out = proc.stdout.decode(encoding)               # it is text of that encoding ...
    assert out.isascii()                             # ... and, in fact, ASCII
    for written in ("theta1 = 0, theta2 = 90 deg", "^3n_3 = ^3_4R*^4n_4 + ^3P_4 x ^3f_3", "tau1", "6*sqrt(2)*c4 + 8"):
        assert written in out, written
    assert b"Traceback" not in proc.stderr
    lines = [line for line in out.splitlines() if line.startswith(" ^3n_3 ")]
    assert lines and len({len(line.rstrip("\n")) for line in out.splitlines()[1:12]}) == 1   # aligned table


@pytest.mark.parametrize("encoding", ["cp1252", "ascii"])
def test_json_and_messages_fall_back_too(encoding):
    proc = kinsolve("statics", P01, "--json", PYTHONIOENCODING=encoding)
    assert proc.returncode == 0
    data = json.loads(proc.stdout.decode(encoding))
    assert data["title"].startswith("Sheet 03, problem 1 — joint")        # the same JSON, escaped
    bad = kinsolve("statics", ROOT / "problems" / "p01.yaml", "--set", "θ2=1", PYTHONIOENCODING=encoding)
    assert bad.returncode == 2 and b"Traceback" not in bad.stderr
    assert bad.stderr.decode(encoding).isascii()
    velocity = kinsolve("velocity", ROOT / "problems" / "planar_2r_velocity.yaml", PYTHONIOENCODING=encoding)
    assert velocity.returncode == 0 and b"dtheta1*^0zhat_0" in velocity.stdout


@pytest.mark.parametrize("encoding", ["cp1252", "ascii"])
def test_grading_falls_back_too(encoding):
    proc = kinsolve("grade", ROOT / "sheets/sheet03.yaml", ROOT / "examples/submissions/bob.yaml",
                    PYTHONIOENCODING=encoding)
    assert proc.returncode == 0, proc.stderr.decode(encoding, "replace")
    out = proc.stdout.decode(encoding)
    assert out.isascii() and "^3n_3: partly right" in out


def test_a_utf8_output_keeps_the_lecture_notation():
    proc = kinsolve("statics", P01, PYTHONIOENCODING="utf-8")
    assert "³n₃ = ³₄R·⁴n₄ + ³P₄ × ³f₃" in proc.stdout.decode("utf-8")


# --- colour ------------------------------------------------------------------------------------

def test_force_color_colours_a_pipe_and_no_color_takes_the_colour_away():
    coloured = kinsolve("statics", P01, "--no-steps", FORCE_COLOR="1")
    assert COLOUR.search(coloured.stdout.decode())
    plain = kinsolve("statics", P01, "--no-steps", FORCE_COLOR="1", NO_COLOR="1")
    assert plain.returncode == 0 and not COLOUR.search(plain.stdout.decode())
    flag = kinsolve("statics", P01, "--no-steps", "--no-color", FORCE_COLOR="1")
    assert b"\x1b[" not in flag.stdout


# --- help, version, completion, spelling ----------------------------------------------------------

def test_version():
    result = run("--version")
    assert result.exit_code == 0 and result.output.strip() == f"kinsolve {__version__}"


@pytest.mark.parametrize("command", COMMANDS)
def test_every_command_has_short_help_an_example_and_a_plain_usage_line(command):
    short, long = run(command, "-h"), run(command, "--help")
    assert short.exit_code == 0 and short.output == long.output
    usage = short.output.splitlines()[0]
    assert usage.startswith(f"Usage: kinsolve {command} ") and "{" not in usage, usage
    examples = short.output[short.output.index("Examples:"):].splitlines()[1:]
    assert examples and all(line.strip().startswith(f"kinsolve {command}") for line in examples if line.strip())


def test_shell_completion_is_offered():
    out = run("-h").output
    assert "--install-completion" in out and "--show-completion" in out


def test_one_spelling_per_option():
    """-o is --output wherever it appears, and no short option means two things."""
    meanings: dict[str, set] = {}
    for command in COMMANDS:
        for line in run(command, "-h").output.splitlines():
            found = re.match(r"\s+(-\w), (--[\w-]+)", line)
            if found:
                meanings.setdefault(found.group(1), set()).add(found.group(2))
    assert meanings["-o"] == {"--output"}
    assert all(len(longs) == 1 for longs in meanings.values()), meanings


def test_grade_takes_output_and_still_the_old_out(tmp_path):
    for option in ("-o", "--output", "--out"):
        folder = tmp_path / option.strip("-")
        result = run("grade", ROOT / "sheets/sheet03.yaml", ROOT / "examples/submissions/", option, folder,
                     "--workers", "0")
        assert result.exit_code == 0, result.output
        assert (folder / "grades.csv").is_file()
    assert "--out " not in run("grade", "-h").output                    # hidden: the old spelling


# --- --set NAME=VALUE -----------------------------------------------------------------------------

def test_set_changes_the_configuration_as_the_file_would(tmp_path):
    """--set theta2=30 deg gives what a copy of the file with that configuration gives."""
    edited = tmp_path / "p01.yaml"
    edited.write_text(P01.read_text(encoding="utf-8").replace("theta2: 90 deg", "theta2: 30 deg"),
                      encoding="utf-8")
    by_file = json.loads(run("statics", edited, "--json").output)   # its key no longer holds: exit 1
    result = run("statics", P01, "--json", "--set", "theta2=30 deg")
    assert result.exit_code == 0, result.output
    by_set = json.loads(result.output)
    assert by_set["result"]["tau"]["value"] == by_file["result"]["tau"]["value"]
    unchanged = json.loads(run("statics", P01, "--json").output)
    assert by_set["result"]["tau"]["value"] != unchanged["result"]["tau"]["value"]
    assert "answer key not checked: --set changed the problem" in by_set["notes"]
    assert "checks" not in by_set


def test_set_parameters_and_joint_rates():
    fk = run("fk", ROOT / "problems/tum_3r_fk.yaml", "--json", "--set", "l1=1", "--set", "l2=2", "--set", "l3=0.5")
    assert fk.exit_code == 0, fk.output
    velocity = ROOT / "problems/planar_2r_velocity.yaml"
    base = json.loads(run("velocity", velocity, "--json").output)
    rates = [s.name for s in load_problem(velocity).robot.joint_rates]
    changed = run("velocity", velocity, "--json", "--set", f"{rates[0]}=2", "--set", f"{rates[1]}=0")
    assert changed.exit_code == 0, changed.output
    assert json.loads(changed.output)["result"] != base["result"]


BAD_SETTINGS = [
    ("thta2=30 deg", "unknown name 'thta2'; did you mean 'theta2'"),
    ("dtheta1=1", "this task has no joint rates"),
    ("theta2=30 degrees", "did you mean '30 deg'?"),
    ("theta2=__import__('os')", "unexpected character"),           # the whitelist parser, never sympify
    ("theta2=1.2", "has no unit"),
    ("theta2", "expected NAME=VALUE"),
]


@pytest.mark.parametrize("setting, words", BAD_SETTINGS)
def test_set_refuses_what_it_cannot_use_with_exit_2(setting, words):
    result = run("statics", P01, "--set", setting)
    assert result.exit_code == 2
    assert words in result.output and "--set" in result.output and "Traceback" not in result.output


TWO_PARTS = """title: Planar 2R in two parts
robot: planar_2r
configuration: {theta1: 0, theta2: 90 deg}
parameters: {a1: 1, a2: 1}
tasks:
  - task: statics
    wrench: {frame: 2, force: [1, 0, 0], moment: [0, 0, 0]}
    expected: {tau: [1, 0]}
  - task: velocity
    frame: 2
    joint_velocities: {dtheta1: 1, dtheta2: 0}
    expected: {v_0: [-1, 1, 0]}
"""


def _values(data, part, name):
    return [round(float(x[0] if isinstance(x, list) else x), 9) for x in data[part]["result"][name]["value"]]


def test_solve_sets_values_as_the_task_commands_do(tmp_path):
    edited = tmp_path / "p01.yaml"
    edited.write_text(P01.read_text(encoding="utf-8").replace("theta2: 90 deg", "theta2: 30 deg"),
                      encoding="utf-8")
    by_file = json.loads(run("statics", edited, "--json").output)
    result = run("solve", P01, "--json", "--set", "theta2=30 deg")
    assert result.exit_code == 0, result.output
    (by_set,) = json.loads(result.output)
    assert by_set["result"]["tau"]["value"] == by_file["result"]["tau"]["value"]
    assert "answer key not checked: --set changed the problem" in by_set["notes"] and "checks" not in by_set
    text = run("solve", P01, "--no-steps", "--no-color", "--set", "theta2=30 deg")
    assert text.exit_code == 0 and "note: answer key not checked: --set changed the problem" in text.output


def test_solve_sets_a_name_in_every_part_that_has_it(tmp_path):
    sheet = tmp_path / "two.yaml"
    sheet.write_text(TWO_PARTS, encoding="utf-8")
    plain = json.loads(run("solve", sheet, "--json").output)
    assert [len(p["checks"]) for p in plain] == [1, 1]
    # a joint rate: only the velocity part has it; v_0 = (-a1 s1 - 2 a2 s12, a1 c1 + 2 a2 c12) at (0, 90°)
    rate = run("solve", sheet, "--json", "--set", "dtheta2=1")
    assert rate.exit_code == 0, rate.output
    data = json.loads(rate.output)
    assert _values(data, 1, "v_0") == [-2, 1, 0]
    assert data[0]["checks"][0]["passed"]                   # the statics part is the file's question still
    assert "answer key not checked: --set changed the problem" not in data[0].get("notes", [])
    assert "answer key not checked: --set changed the problem" in data[1]["notes"]
    # a joint variable: both parts; τ = (a1 s2 f, 0) and v_0 = (0, a1 + a2, 0) at θ2 = 0
    angle = json.loads(run("solve", sheet, "--json", "--set", "theta2=0 deg").output)
    assert _values(angle, 0, "tau") == [0, 0] and _values(angle, 1, "v_0") == [0, 2, 0]
    assert all("answer key not checked: --set changed the problem" in p["notes"] for p in angle)
    bad = run("solve", sheet, "--set", "dtheta3=1")
    assert bad.exit_code == 2 and "unknown name 'dtheta3'" in bad.output and "Traceback" not in bad.output


def test_report_sets_values_and_says_so(tmp_path):
    result = run("report", P01, "--stdout", "--audience", "key", "--set", "theta2=30 deg")
    assert result.exit_code == 0, result.output
    report = result.stdout
    assert r"$\theta_{2} = 30^\circ$" in report.split("## Notation")[0]
    assert "Set on the command line in place of the problem file's values" in report
    assert "## Answer key\n\nNot checked: values set on the command line" in report
    assert "| pass |" not in report
    assert "answer key not checked: --set changed the problem" in result.stderr
    unchanged = run("report", P01, "--stdout", "--audience", "key").stdout
    assert "Set on the command line" not in unchanged and "| pass |" in unchanged
    folder = run("report", P01, "-o", tmp_path / "out", "--set", "theta2=30 deg")
    assert folder.exit_code == 0 and "Set on the command line" in (tmp_path / "out" / "p01.md").read_text()
    bad = run("report", P01, "--stdout", "--set", "thta2=30 deg")
    assert bad.exit_code == 2 and "did you mean 'theta2'" in bad.output


def test_grade_offers_no_set_option():
    """A sheet's problems are the questions the students answered: grade has no --set."""
    assert "--set" not in run("grade", "-h").output
    result = run("grade", ROOT / "sheets/sheet03.yaml", ROOT / "examples/submissions/bob.yaml", "--set", "theta2=0")
    assert result.exit_code == 2 and "No such option: --set" in result.output
