"""What a report says before it solves: the problem file's description in the Problem section, and
which robot definition the Given section used."""
from __future__ import annotations

import re

import pytest
from typer.testing import CliRunner

from kinsolve.app.report import build_report
from kinsolve.cli.commands import app
from kinsolve.io.problems import load_problem
from tests.conftest import ROOT
from tests.test_report_html import math_errors

P01 = (ROOT / "problems/p01.yaml").read_text(encoding="utf-8")
AUDIENCES = ("student", "solution", "key")
DESCRIPTION = """description: |
  A screwdriver <script>alert(1)</script> is held *still* against a screw;
  see [the sheet](javascript:y), cost $5 & 1|2.

  The sensor sits in frame {4}.
"""


def _section(markdown: str, name: str) -> str:
    """The text of the first ``## name`` section."""
    return re.search(rf"^## {name}\n(.*?)(?=^## )", markdown, re.S | re.M).group(1)


@pytest.fixture
def described(tmp_path, monkeypatch):
    monkeypatch.delenv("KINSOLVE_ROBOTS", raising=False)
    path = tmp_path / "p01.yaml"
    path.write_text(P01.replace("robot: tum_4r\n", "robot: tum_4r\n" + DESCRIPTION), encoding="utf-8")
    return path


def test_the_description_is_loaded_into_the_problem(described):
    problem = load_problem(described)
    assert problem.description.startswith("A screwdriver <script>") and "frame {4}." in problem.description
    assert load_problem(ROOT / "problems/p01.yaml").description == ""


@pytest.mark.parametrize("audience", AUDIENCES)
def test_every_audience_shows_the_description_escaped_in_the_problem_section(described, audience):
    markdown = build_report(described, described.parent, pictures=False, audience=audience).markdown
    problem = _section(markdown, "Problem")
    first, second = [p for p in problem.strip().split("\n\n")][:2]
    assert first == (r"A screwdriver &lt;script&gt;alert(1)&lt;/script&gt; is held \*still\* against a screw; "
                     r"see \[the sheet\](javascript\:y), cost \$5 &amp; 1\|2.")
    assert second == r"The sensor sits in frame \{4\}."
    assert problem.index("The sensor") < problem.index("Find the joint torques")      # before the task
    page = build_report(described, described.parent, pictures=False, audience=audience, fmt="html").markdown
    assert "<script>" not in page and "&lt;script&gt;alert(1)" in page and 'href="javascript' not in page
    assert "<em>still</em>" not in page and not math_errors(page)


def test_a_sheet_states_a_shared_description_once_and_a_parts_own_where_it_is(tmp_path):
    sheet = tmp_path / "sheet.yaml"
    sheet.write_text("""title: Two parts
description: The arm of sheet 03.
robot: tum_3r
tasks:
  - task: fk
  - task: jacobian
  - task: singularity
    description: Now where it loses rank.
""", encoding="utf-8")
    markdown = build_report(sheet, tmp_path, pictures=False).markdown
    assert markdown.count("The arm of sheet 03.") == 1 and markdown.count("Now where it loses rank.") == 1
    preface, *parts = re.split(r"^## Part ", markdown, flags=re.M)
    assert preface.startswith("<!--") and "\n# Two parts\n" in preface        # the sheet's own title
    assert "The arm of sheet 03." in preface and "Now where it loses rank." in parts[2]
    assert [p.split("\n", 1)[0] for p in parts] == ["1 — fk", "2 — jacobian", "3 — singularity"]


def test_a_sheet_is_titled_by_its_title_and_its_parts_by_theirs(tmp_path):
    """A sheet's own title and preface lead the document; a part with its own title is headed by it as
    written, one without by its number and task."""
    sheet = tmp_path / "sheet05.yaml"
    sheet.write_text("""title: Exercise sheet 05
description: Three questions on one arm.
robot: tum_3r
tasks:
  - task: fk
    part: 1
    title: Problem 1 — where the end frame is
    description: Its own words.
  - task: jacobian
    part: 2a
""", encoding="utf-8")
    markdown = build_report(sheet, tmp_path, pictures=False).markdown
    assert markdown.split("\n")[1] == "# Exercise sheet 05"
    assert "## Problem 1 — where the end frame is\n" in markdown and "## Part 2a — jacobian\n" in markdown
    assert markdown.index("Three questions on one arm.") < markdown.index("## Problem 1")
    assert markdown.count("Three questions on one arm.") == 1 and markdown.count("Its own words.") == 1


def test_a_description_that_is_not_text_is_refused(tmp_path):
    path = tmp_path / "p.yaml"
    path.write_text(P01.replace("robot: tum_4r\n", "robot: tum_4r\ndescription: [a, b]\n"), encoding="utf-8")
    result = CliRunner().invoke(app, ["report", str(path), "--stdout"])
    assert result.exit_code == 2 and "description" in result.output and "expected a non-empty text" in result.output


# --- where the robot came from --------------------------------------------------------------------

OWN_TUM = (ROOT / "kinsolve/library/robots.yaml").read_text(encoding="utf-8").split("\ntum_3r:")[0]


def _report(*args, cwd, monkeypatch) -> str:
    monkeypatch.chdir(cwd)
    result = CliRunner().invoke(app, ["report", *map(str, args)])
    assert result.exit_code == 0, result.output
    return result.stdout


@pytest.mark.parametrize("audience", AUDIENCES)
def test_every_audience_names_the_robot_definition_in_the_given_section(audience, monkeypatch, tmp_path):
    monkeypatch.delenv("KINSOLVE_ROBOTS", raising=False)
    markdown = _report(ROOT / "problems/p01.yaml", "--stdout", "--audience", audience, cwd=tmp_path,
                       monkeypatch=monkeypatch)
    given = _section(markdown, "Given")
    assert r"Robot definition: tum\_4r from the bundled library." in given
    assert given.index("Robot definition") < given.index("| $i$ |")         # with the robot, before its table


def test_a_robot_file_is_named_by_its_path_from_the_report(monkeypatch, tmp_path):
    monkeypatch.delenv("KINSOLVE_ROBOTS", raising=False)
    course = tmp_path / "course" / "week3"
    course.mkdir(parents=True)
    (course / "p01.yaml").write_text(P01, encoding="utf-8")
    (tmp_path / "mine.yaml").write_text(OWN_TUM, encoding="utf-8")
    out = tmp_path / "out"

    def definition(*options, cwd=tmp_path):
        _report(course / "p01.yaml", "-o", out, *options, cwd=cwd, monkeypatch=monkeypatch)
        return re.search(r"^Robot definition: .*$", (out / "p01.md").read_text(encoding="utf-8"), re.M).group(0)

    assert definition("--robots", tmp_path / "mine.yaml") == r"Robot definition: tum\_4r from ../mine.yaml (--robots)."
    monkeypatch.setenv("KINSOLVE_ROBOTS", str(tmp_path / "mine.yaml"))
    assert definition() == r"Robot definition: tum\_4r from ../mine.yaml (KINSOLVE\_ROBOTS)."
    monkeypatch.delenv("KINSOLVE_ROBOTS")
    (tmp_path / "course" / "robots.yaml").write_text(OWN_TUM, encoding="utf-8")
    above = definition()
    assert above == r"Robot definition: tum\_4r from ../course/robots.yaml above the problem."
    assert definition(cwd=course) == above                      # the same report from any working folder
    (course / "robots.yaml").write_text(OWN_TUM, encoding="utf-8")
    assert definition() == r"Robot definition: tum\_4r from robots.yaml next to the problem."


def test_an_inline_robot_is_said_to_be_inline(tmp_path, monkeypatch):
    robot = "".join(f"  {line}\n" for line in OWN_TUM.split("tum_4r:\n", 1)[1].splitlines() if line.strip())
    inline = P01.replace("robot: tum_4r\n", "robot:\n" + robot)
    path = tmp_path / "inline.yaml"
    path.write_text(inline, encoding="utf-8")
    markdown = build_report(path, tmp_path, pictures=False).markdown
    assert "Robot definition: inline in the problem file." in _section(markdown, "Given")
