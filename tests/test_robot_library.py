"""The robot library ships with the package: the lookup order (next to the problem and above it, then
``--robots FILE`` or ``KINSOLVE_ROBOTS``, then the bundled library), the line that says where a robot
came from, ``kinsolve robots``, and a wheel installed outside the clone."""
from __future__ import annotations

import json
import os
import re
import shutil
import subprocess
import sys
import sysconfig

import pytest
from typer.testing import CliRunner

from kinsolve.cli.commands import app
from tests.conftest import LIBRARY, ROOT

P01 = (ROOT / "problems" / "p01.yaml").read_text(encoding="utf-8")
OWN_TUM = """tum_4r:
  title: My own 4R arm
  convention: modified
  links:
    - {joint: revolute, alpha: 0,      a: 0,       d: 0,       theta: theta1}
    - {joint: revolute, alpha: 0,      a: 1,       d: 0,       theta: theta2}
    - {joint: revolute, alpha: 45 deg, a: 0,       d: sqrt(2), theta: theta3}
    - {joint: revolute, alpha: 0,      a: sqrt(2), d: 0,       theta: theta4}
"""


def run(*args, env=None):
    return CliRunner().invoke(app, [str(a) for a in args], env=env)


@pytest.fixture
def alone(tmp_path, monkeypatch):
    """A copy of p01.yaml in an empty folder, the working folder, no KINSOLVE_ROBOTS."""
    monkeypatch.delenv("KINSOLVE_ROBOTS", raising=False)
    (tmp_path / "work").mkdir()
    (tmp_path / "work" / "p01.yaml").write_text(P01, encoding="utf-8")
    monkeypatch.chdir(tmp_path / "work")
    return tmp_path / "work" / "p01.yaml"


def test_there_is_one_library_and_it_is_in_the_package():
    assert not (ROOT / "robots.yaml").exists()
    assert LIBRARY.is_file()
    assert re.search(r'^kinsolve = \[.*"library/robots.yaml"', (ROOT / "pyproject.toml").read_text(encoding="utf-8"),
                     re.M)


def test_a_problem_alone_in_a_folder_finds_its_robot_in_the_bundled_library(alone):
    result = run("statics", alone, "--no-color", "--no-steps")
    assert result.exit_code == 0, result.output
    assert result.output.splitlines()[0] == "robot tum_4r from the bundled library"
    data = json.loads(run("statics", alone, "--json").output)
    assert data["robot_from"]["kind"] == "bundled" and data["robot_from"]["text"] == "from the bundled library"


def test_solve_says_where_each_part_found_its_robot(alone):
    result = run("solve", alone, "--no-color", "--no-steps")
    assert result.exit_code == 0 and result.output.startswith("robot tum_4r from the bundled library")
    data = json.loads(run("solve", alone, "--json").output)
    assert [part["robot_from"]["kind"] for part in data] == ["bundled"]


def test_a_robots_yaml_next_to_the_problem_comes_first(alone):
    (alone.parent / "robots.yaml").write_text(OWN_TUM, encoding="utf-8")
    result = run("statics", alone, "--no-color", "--no-steps")
    assert result.exit_code == 0, result.output
    assert "robot tum_4r from robots.yaml next to the problem" in result.output
    assert "My own 4R arm" in result.output


def test_a_robots_yaml_above_the_problem_is_named_by_its_path(alone):
    (alone.parent.parent / "robots.yaml").write_text(OWN_TUM, encoding="utf-8")
    result = run("statics", alone, "--no-color", "--no-steps")
    assert result.exit_code == 0, result.output
    assert "robots.yaml above the problem" in result.output.splitlines()[0]


def test_robots_option_and_environment_come_before_the_bundled_library(alone, tmp_path):
    mine = tmp_path / "mine.yaml"
    mine.write_text(OWN_TUM, encoding="utf-8")
    other = tmp_path / "other.yaml"
    other.write_text(OWN_TUM.replace("My own 4R arm", "The environment's arm"), encoding="utf-8")
    by_option = run("statics", alone, "--robots", mine, "--no-color", "--no-steps")
    assert by_option.exit_code == 0, by_option.output
    assert "(--robots)" in by_option.output.splitlines()[0] and "My own 4R arm" in by_option.output
    by_env = run("statics", alone, "--no-color", "--no-steps", env={"KINSOLVE_ROBOTS": str(other)})
    assert "(KINSOLVE_ROBOTS)" in by_env.output.splitlines()[0] and "The environment's arm" in by_env.output
    both = run("statics", alone, "--robots", mine, "--no-color", "--no-steps", env={"KINSOLVE_ROBOTS": str(other)})
    assert "My own 4R arm" in both.output and "environment's" not in both.output
    data = json.loads(run("statics", alone, "--robots", mine, "--json").output)
    assert data["robot_from"]["kind"] == "option" and data["robot_from"]["file"] == str(mine)


def test_a_file_of_the_environment_that_is_missing_is_named(alone):
    result = run("statics", alone, "--no-color", env={"KINSOLVE_ROBOTS": "/nonexistent/robots.yaml"})
    # tum_4r is found only after the environment's file, which cannot be read
    assert result.exit_code == 2 and "/nonexistent/robots.yaml" in result.output


def test_an_unknown_robot_suggests_the_close_name(alone):
    alone.write_text(P01.replace("robot: tum_4r", "robot: tum4r"), encoding="utf-8")
    result = run("statics", alone, "--no-color")
    assert result.exit_code == 2
    assert "unknown robot 'tum4r'; did you mean 'tum_4r'" in result.output
    assert "bundled library" in result.output


def test_kinsolve_robots_lists_every_library_with_sources_and_values(alone):
    (alone.parent / "robots.yaml").write_text(OWN_TUM.replace("tum_4r:", "my_4r:"), encoding="utf-8")
    result = run("robots", "--no-color", env={"COLUMNS": "80"})
    assert result.exit_code == 0, result.output
    out = result.output
    assert out.index("robots from ") < out.index("my_4r") < out.index("robots from the bundled library")
    assert "parameters: a2 = 0.4318, a3 = 0.0203, d3 = 0.15005, d4 = 0.4318" in out
    assert "source: J. J. Craig" in out
    assert max(len(line) for line in out.splitlines()) <= 80
    words = {w for line in out.splitlines() for w in line.split()}
    for title in ("Unimation PUMA 560 (Craig's modified DH table)",
                  "4R arm with a force-torque sensor in frame 4 (sheet 03, problem 1)",
                  "KUKA LBR iiwa 14 R820 (7 joints)"):
        assert set(title.split()) <= words, title        # no word of a title is broken


def test_a_robot_next_to_the_problem_hides_the_bundled_one_of_that_name(alone):
    (alone.parent / "robots.yaml").write_text(OWN_TUM, encoding="utf-8")
    out = run("robots", "tum_4r", "--no-color").output
    assert "My own 4R arm" in out and "tum_4r — hidden by the robot of that name in" in out


def test_robots_names_no_robot_twice_and_one_robot_by_name():
    out = run("robots", "puma560", "--no-color").output
    assert "puma560 — Unimation PUMA 560" in out and "tum_4r" not in out
    bad = run("robots", "puma650", "--no-color")
    assert bad.exit_code == 2 and "did you mean 'puma560'" in bad.output


@pytest.mark.slow
def test_an_installed_wheel_solves_a_problem_outside_the_clone(tmp_path):
    """Build the wheel from a copy of the sources, install it into a fresh virtual environment (its
    dependencies from this one's site-packages, no network), run it in an empty folder."""
    source = tmp_path / "source"
    shutil.copytree(ROOT / "kinsolve", source / "kinsolve", ignore=shutil.ignore_patterns("__pycache__"))
    for name in ("pyproject.toml", "README.md"):
        shutil.copy(ROOT / name, source / name)
    pip = [sys.executable, "-m", "pip", "--disable-pip-version-check", "-q"]
    subprocess.run([*pip, "wheel", "--no-deps", "-w", str(tmp_path / "dist"), str(source)], check=True,
                   capture_output=True, timeout=120)
    wheel = next((tmp_path / "dist").glob("kinsolve-*.whl"))
    venv = tmp_path / "venv"
    subprocess.run([sys.executable, "-m", "venv", "--without-pip", str(venv)], check=True, timeout=60)
    python = venv / ("Scripts/python.exe" if os.name == "nt" else "bin/python")
    subprocess.run([*pip, "--python", str(python), "install", "--no-deps", "--no-index", str(wheel)], check=True,
                   capture_output=True, timeout=120)
    site = subprocess.run([str(python), "-c", "import sysconfig; print(sysconfig.get_paths()['purelib'])"],
                          capture_output=True, text=True, check=True).stdout.strip()
    (tmp_path / "venv" / site).joinpath("dependencies.pth").write_text(sysconfig.get_paths()["purelib"] + "\n")
    folder = tmp_path / "empty"
    folder.mkdir()
    shutil.copy(ROOT / "problems" / "p01.yaml", folder / "p01.yaml")
    kinsolve = venv / ("Scripts/kinsolve.exe" if os.name == "nt" else "bin/kinsolve")
    env = {k: v for k, v in os.environ.items() if k not in ("KINSOLVE_ROBOTS", "PYTHONPATH")}
    where = subprocess.run([str(python), "-c", "import kinsolve; print(kinsolve.__file__)"], cwd=folder, env=env,
                           capture_output=True, text=True, check=True).stdout
    assert where.startswith(str(venv)), where                # the installed copy, not the clone
    typed = subprocess.run([str(python), "-c", "import importlib.resources as r; "
                            "print(r.files('kinsolve').joinpath('py.typed').is_file())"], cwd=folder, env=env,
                           capture_output=True, text=True, check=True).stdout
    assert typed.strip() == "True"                           # its annotations are its types (PEP 561)
    api = subprocess.run([str(python), "-c", "import kinsolve as ks; d = ks.load('p01.yaml').solve(); "
                          "print(d.result.tau)"], cwd=folder, env=env, capture_output=True, text=True, timeout=120)
    assert api.returncode == 0, api.stderr                   # the Python API of the installed copy
    assert api.stdout.startswith("Matrix([[") and "sin(theta2)" in api.stdout and "[8]])" in api.stdout
    solved = subprocess.run([str(kinsolve), "statics", "p01.yaml", "--no-steps"], cwd=folder, env=env,
                            capture_output=True, text=True, timeout=120)
    assert solved.returncode == 0, solved.stderr             # exit status 0: the answer key holds
    assert solved.stdout.startswith("robot tum_4r from the bundled library")
    assert "18.7071" in solved.stdout
    listed = subprocess.run([str(kinsolve), "robots"], cwd=folder, env=env, capture_output=True, text=True,
                            timeout=60)
    assert listed.returncode == 0, listed.stderr
    assert "robots from the bundled library" in listed.stdout
    assert all(name in listed.stdout for name in ("puma560", "panda", "iiwa14", "tum_4r"))


SHEET = """title: My sheet
problems:
  p1:
    file: p.yaml
    items:
      tau_value: {key: tau, points: 2, accept: number}
  p2:
    problem:
      robot: my_4r
      task: statics
      configuration: {theta1: 0, theta2: 90 deg, theta3: -90 deg, theta4: 0}
      wrench: {frame: 4, force: [0, 6, 0], moment: [7, 0, 8]}
    items:
      tau: {points: 2, accept: number}
"""
# the sheet's printed values at theta = (0, 90°, -90°, 0)
ANSWERS = """student: s1
answers:
  p1: {tau_value: [18.707, 12.707, 16.485, 8]}
  p2: {tau: [18.707, 12.707, 16.485, 8]}
"""


@pytest.fixture
def own_sheet(tmp_path, monkeypatch):
    """A sheet whose problems (a file and one inline) name a robot that only --robots FILE has."""
    monkeypatch.delenv("KINSOLVE_ROBOTS", raising=False)
    course = tmp_path / "course"
    course.mkdir()
    (course / "p.yaml").write_text(P01.replace("robot: tum_4r", "robot: my_4r"), encoding="utf-8")
    (course / "sheet.yaml").write_text(SHEET, encoding="utf-8")
    (course / "s1.yaml").write_text(ANSWERS, encoding="utf-8")
    (tmp_path / "mine.yaml").write_text(OWN_TUM.replace("tum_4r:", "my_4r:"), encoding="utf-8")
    monkeypatch.chdir(tmp_path)
    return course


def test_grade_looks_robots_up_in_the_file_of_the_robots_option(own_sheet, tmp_path):
    args = ("grade", own_sheet / "sheet.yaml", own_sheet / "s1.yaml", "--workers", "0", "--no-color")
    without = run(*args)
    assert without.exit_code == 2 and "unknown robot 'my_4r'" in without.output
    result = run(*args, "--robots", tmp_path / "mine.yaml", env={"COLUMNS": "80"})
    assert result.exit_code == 0, result.output
    assert "total 4 / 4" in result.output, result.output


def test_grade_prefers_the_robots_option_to_the_environment(own_sheet, tmp_path):
    broken = tmp_path / "broken.yaml"
    broken.write_text("my_4r: {convention: sideways, links: []}\n", encoding="utf-8")
    args = ("grade", own_sheet / "sheet.yaml", own_sheet / "s1.yaml", "--workers", "0", "--no-color")
    by_env = run(*args, env={"KINSOLVE_ROBOTS": str(broken)})
    assert by_env.exit_code == 2 and "broken.yaml" in by_env.output and "sideways" in by_env.output
    both = run(*args, "--robots", tmp_path / "mine.yaml", env={"KINSOLVE_ROBOTS": str(broken)})
    assert both.exit_code == 0, both.output
