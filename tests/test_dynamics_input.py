"""Bad inertial input and dynamics fields: one clear message naming the file, the line, the row's field
and what to do, exit status 2; a tensor no body can have is derived with a note."""
from __future__ import annotations

import pytest
from typer.testing import CliRunner

from kinsolve.cli.commands import app
from kinsolve.io.problems import load_problem
from kinsolve.solvers.registry import solve
from tests.conftest import note_texts

CRAIG = """title: t
robot:
  convention: modified
  links:
    - {joint: revolute, alpha: 0, a: 0, d: 0, theta: theta1, mass: m1, com: [l1, 0, 0]}
    - {joint: revolute, alpha: 0, a: l1, d: 0, theta: theta2, mass: m2, com: [l2, 0, 0]}
task: dynamics
"""
ROW2 = "- {joint: revolute, alpha: 0, a: l1, d: 0, theta: theta2, mass: m2, com: [l2, 0, 0]}"


def _row2(extra: str) -> str:
    return CRAIG.replace(ROW2, ROW2[:-1] + ", " + extra + "}")


CASES = {
    "negative mass": (CRAIG.replace("mass: m2", "mass: -2"), ["p.yaml:6: robot.links[2].mass", "must not be negative"]),
    "com of two entries": (CRAIG.replace("com: [l2, 0, 0]", "com: [l2, 0]"),
                           ["robot.links[2].com", "the centre of mass [x, y, z]", "of 3 entries"]),
    "asymmetric tensor": (_row2("inertia: [[1, 2, 0], [0, 1, 0], [0, 0, 1]]"),
                          ["robot.links[2].inertia", "must be symmetric", "entry (1, 2) is 2 but (2, 1) is 0"]),
    "a tensor mapping without zz": (_row2("inertia: {xx: 1, yy: 1}"), ["robot.links[2].inertia", "zz"]),
    "a misspelt tensor entry": (_row2("inertia: {xx: 1, yy: 1, zz: 1, xyy: 0}"),
                                ["robot.links[2].inertia.xyy", "did you mean", "Known fields: xx, yy, zz, xy, yz, xz"]),
    "a joint's name in an inertia": (CRAIG.replace("mass: m2", "mass: theta1"),
                                     ["robot.links[2].mass", "'theta1' is a joint's name", "constants"]),
    "a zero gear ratio": (_row2("gear_ratio: 0"), ["robot.links[2].gear_ratio", "must not be 0"]),
    "friction on a fixed row": (CRAIG + "", None),
    "a misspelt friction": (_row2("friction: {visc: 1}"), ["robot.links[2].friction.visc", "did you mean 'viscous'?"]),
    "no inertial parameters": (CRAIG.replace(", mass: m1, com: [l1, 0, 0]", "").replace(", mass: m2, com: [l2, 0, 0]", ""),
                               ["robot: robot 'inline' has no inertial parameters", "mass, com and inertia"]),
    "a wrench at another frame": (CRAIG + "wrench: {frame: 1, force: [0, 0, 0], moment: [0, 0, 0]}\n",
                                  ["wrench.frame", "the last frame, 2", "give wrench.frame: 2"]),
    "a misspelt acceleration": (CRAIG + "joint_accelerations: {ddtheta1: 1, dtheta2: 0}\n",
                                ["joint_accelerations", "ddtheta2"]),
}
CASES["friction on a fixed row"] = (
    CRAIG.replace("task: dynamics", "").rstrip() + "\n    - {joint: fixed, alpha: 0, a: l2, d: 0, theta: 0, "
    "friction: {viscous: 1}}\ntask: dynamics\n", ["robot.links[3].friction", "row 3 is fixed", "no friction"])


@pytest.mark.parametrize("case", sorted(CASES))
def test_a_bad_dynamics_file_gets_one_message(tmp_path, case):
    text, words = CASES[case]
    (tmp_path / "p.yaml").write_text(text, encoding="utf-8")
    result = CliRunner().invoke(app, ["dynamics", str(tmp_path / "p.yaml")])
    assert result.exit_code == 2, result.output
    lines = result.output.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("error: ") and "p.yaml" in lines[0], result.output
    for word in words:
        assert word in lines[0], (word, lines[0])


def test_an_impossible_tensor_is_derived_with_a_note(tmp_path):
    """The published PUMA 560 link 1, diag(0, 0.35, 0), breaks the triangle inequality: a note, no refusal."""
    (tmp_path / "p.yaml").write_text(_row2("inertia: {xx: 0, yy: 0.35, zz: 0}"), encoding="utf-8")
    d = solve(load_problem(tmp_path / "p.yaml"))
    assert any("link 2 is not a body's" in t and "triangle inequality" in t for t in note_texts(d))
    result = CliRunner().invoke(app, ["dynamics", str(tmp_path / "p.yaml"), "--no-steps"])
    assert result.exit_code == 0 and "triangle inequality" in result.output


def test_g_takes_the_problem_parameter(tmp_path):
    (tmp_path / "p.yaml").write_text(CRAIG + "configuration: [0, 0]\njoint_velocities: [0, 0]\n"
                                     "joint_accelerations: [0, 0]\nparameters: {g: 10, m1: 1, m2: 1, l1: 1, l2: 1}\n",
                                     encoding="utf-8")
    d = solve(load_problem(tmp_path / "p.yaml"))
    # at rest, stretched along x₀, gravity along −z₀ (the default): τ₁ is about z₀, so no load; the
    # joint axes are vertical and the weights act along them
    assert [round(v[0], 9) for v in d.result.tau.value] == [0.0, 0.0]
    (tmp_path / "q.yaml").write_text(CRAIG + "gravity: [0, -g, 0]\nconfiguration: [0, 0]\njoint_velocities: [0, 0]\n"
                                     "joint_accelerations: [0, 0]\nparameters: {g: 10, m1: 1, m2: 1, l1: 1, l2: 1}\n",
                                     encoding="utf-8")
    d = solve(load_problem(tmp_path / "q.yaml"))
    assert [round(v[0], 9) for v in d.result.tau.value] == [30.0, 10.0]      # (m1 + m2) g l1 + m2 g (l1 + l2)… at l=1


def test_a_wrong_key_on_a_dynamics_step_fails(tmp_path):
    """An answer key on an inner step (²ω̇₂ without θ̈₁): the check fails, exit status 1."""
    (tmp_path / "p.yaml").write_text(CRAIG + "expected:\n  domega_2: [0, 0, ddtheta2]\n", encoding="utf-8")
    result = CliRunner().invoke(app, ["dynamics", str(tmp_path / "p.yaml"), "--no-steps"])
    assert result.exit_code == 1 and "domega_2" in result.output
    (tmp_path / "q.yaml").write_text(CRAIG + "expected:\n  domega_2: [0, 0, ddtheta1 + ddtheta2]\n", encoding="utf-8")
    assert CliRunner().invoke(app, ["dynamics", str(tmp_path / "q.yaml"), "--no-steps"]).exit_code == 0


def test_g_can_be_set_on_the_command_line(tmp_path):
    """Stretched along x₀ at rest, gravity along −y₀: τ₁ = g (m₁l₁ + m₂(l₁ + l₂)), τ₂ = g m₂ l₂ -- by hand."""
    (tmp_path / "p.yaml").write_text(CRAIG + "gravity: [0, -g, 0]\n", encoding="utf-8")
    values = ["g=10", "theta1=0", "theta2=0", "dtheta1=0", "dtheta2=0", "ddtheta1=0", "ddtheta2=0",
              "m1=2", "m2=1", "l1=1", "l2=0.5"]
    result = CliRunner().invoke(app, ["dynamics", str(tmp_path / "p.yaml"), "--no-steps", "--json",
                                      *(x for v in values for x in ("--set", v))])
    assert result.exit_code == 0, result.output
    import json
    assert json.loads(result.output)["result"]["tau"]["value"] == [35.0, 5.0]
