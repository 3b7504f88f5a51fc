"""Messages that say what to do: a close name suggested, misplaced fields named as such, YAML slips in
words, positions counted from 1; each one message naming the file and the field, exit status 2."""
from __future__ import annotations

import re

import pytest
from typer.testing import CliRunner

from kinsolve.cli.commands import app
from kinsolve.io.yamlsource import did_you_mean, unknown
from tests.conftest import ROOT

P01 = (ROOT / "problems" / "p01.yaml").read_text(encoding="utf-8")
PRISMATIC = """title: t
robot:
  convention: standard
  links:
    - {joint: revolute, theta: theta1, d: 0, a: 1, alpha: 0}
    - {joint: revolute, theta: theta2, d: 0, a: 1, alpha: 0}
    - {joint: prismatic, theta: 0, d: 0.5, a: 0, alpha: 0}
task: fk
configuration: [0, 0, 0.1]
"""
UNDER_INDENTED = P01.replace("wrench: {frame: 4, force: [0, 6, 0], moment: [7, 0, 8]}",
                             "wrench:\nframe: 4\nforce: [0, 6, 0]\nmoment: [7, 0, 8]")
CASES = {
    "misspelt field": (P01.replace("\nwrench:", "\nwrnech:"), "statics",
                       ["p.yaml:7: wrnech: unknown field 'wrnech'; did you mean 'wrench'?"]),
    "misspelt task": (P01.replace("task: statics", "task: static"), "statics",
                      ["p.yaml:4: task: unknown task 'static'; did you mean 'statics'?"]),
    "undeclared name in a wrench": (P01.replace("force: [0, 6, 0]", "force: [F, 0, 0]"), "statics",
                                    ["wrench.force[1]: unknown name 'F'", "declare it under 'symbols:'",
                                     "symbols: [F]"]),
    "a misspelt unit": (P01.replace("theta2: 90 deg", "theta2: 90 degrees"), "statics",
                        ["configuration.theta2:", "did you mean '90 deg'?"]),
    "a misspelt symbol": (P01.replace("force: [0, 6, 0]", "force: [0, 6*s44, 0]"), "statics",
                          ["unknown name 's44'"]),
    "wrench fields not indented": (UNDER_INDENTED, "statics",
                                   ["p.yaml:8: frame: 'frame' looks like a field of 'wrench:'",
                                    "indent it under wrench"]),
    "wrench field at the top without wrench": (P01.replace("wrench: {frame: 4, force: [0, 6, 0], moment: [7, 0, 8]}",
                                                           "force: [0, 6, 0]"), "statics",
                                               ["'force' looks like a field of 'wrench:'",
                                                "write it indented under wrench"]),
    "a field of another task": (P01 + "joint_velocities: [1, 1, 1, 1]\n", "statics",
                                ["joint_velocities: field 'joint_velocities' is not read by task 'statics'",
                                 "it belongs to velocity"]),
    "a tab": (P01.replace("tool: {frame: 4, position: [0, 0, 9]}", "tool:\n\tframe: 4"), "statics",
              ["p.yaml:10: invalid YAML: a tab character in column 1: YAML indents with spaces only"]),
    "an indentation that does not match": (P01.replace("tool: {frame: 4, position: [0, 0, 9]}",
                                                       "tool:\n    frame: 4\n  position: [0, 0, 9]"), "statics",
                                           ["p.yaml:11: invalid YAML: the indentation of line 11 does not match"]),
    "a line indented too deep": (P01.replace("tool: {frame: 4, position: [0, 0, 9]}",
                                             "tool:\n  frame: 4\n    position: [0, 0, 9]"), "statics",
                                 ["p.yaml:11: invalid YAML: a ':' where line 11 cannot start a field",
                                  "it is indented deeper"]),
    "prismatic row without its variable": (PRISMATIC, "fk",
                                           ["p.yaml:7: robot.links[3].d: row 3 is prismatic",
                                            "e.g. 'd3 - 0.1'"]),
}


@pytest.mark.parametrize("case", sorted(CASES))
def test_a_bad_file_gets_one_message_that_says_what_to_do(tmp_path, case):
    text, command, words = CASES[case]
    (tmp_path / "p.yaml").write_text(text, encoding="utf-8")
    result = CliRunner().invoke(app, [command, str(tmp_path / "p.yaml")])
    assert result.exit_code == 2, result.output
    lines = result.output.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("error: ") and str(tmp_path / "p.yaml") in lines[0]
    for word in words:
        assert word in lines[0], (word, lines[0])
    assert "Traceback" not in result.output


def test_the_prismatic_hint_offsets_by_a_length_not_an_angle(tmp_path):
    (tmp_path / "p.yaml").write_text(PRISMATIC.replace("d: 0.5", "d: d3^2"), encoding="utf-8")
    out = CliRunner().invoke(app, ["fk", str(tmp_path / "p.yaml")]).output
    assert "row 3 is prismatic" in out and "deg" not in out and "'2*d3 + 0.1'" in out


def test_valid_fields_are_listed_once_and_only_those_of_the_task(tmp_path):
    (tmp_path / "p.yaml").write_text(P01 + "colour: red\n", encoding="utf-8")
    out = CliRunner().invoke(app, ["statics", str(tmp_path / "p.yaml")]).output
    listed = re.search(r"[Kk]nown fields: (.*)$", out.strip()).group(1).split(", ")
    assert len(listed) == len(set(listed))
    assert {"wrench", "tool", "robot", "task", "configuration"} <= set(listed)
    assert not {"joint_velocities", "cartesian_velocity", "method", "rows", "damping"} & set(listed)


def test_names_valid_for_statics_do_not_include_joint_rates(tmp_path):
    (tmp_path / "p.yaml").write_text(P01.replace("force: [0, 6, 0]", "force: [dtheta1, 0, 0]"), encoding="utf-8")
    out = CliRunner().invoke(app, ["statics", str(tmp_path / "p.yaml")]).output
    known = re.search(r"\(known: ([^)]*)\)", out).group(1)
    assert "theta1" in known and "dtheta" not in known


def test_a_joint_rate_cannot_be_declared_as_a_symbol_of_statics(tmp_path):
    text = P01.replace("force: [0, 6, 0]", "force: [dtheta1, 6, 0]").replace("task: statics",
                                                                            "task: statics\nsymbols: [dtheta1]")
    (tmp_path / "p.yaml").write_text(text, encoding="utf-8")
    result = CliRunner().invoke(app, ["statics", str(tmp_path / "p.yaml")])
    assert result.exit_code == 2 and "symbols[1]: 'dtheta1' is the robot's joint rate" in result.output


def test_did_you_mean_uses_close_names_only():
    assert did_you_mean("wrnech", ["wrench", "tool", "task"]) == "; did you mean 'wrench'?"
    assert did_you_mean("xyz", ["wrench", "tool"]) == ""
    assert unknown("task", "static", ["statics", "fk"]) == \
        "unknown task 'static'; did you mean 'statics'? Known tasks: statics, fk"
    assert unknown("robot", "zzz", ["a_b", "a_b"]) == "unknown robot 'zzz'; known robots: a_b"
