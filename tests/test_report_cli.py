"""`kinsolve solve` and `kinsolve report` end to end: sheets, exit status, safe writes, plain output."""
from __future__ import annotations

import os
import re
import textwrap
from io import StringIO
from pathlib import Path

import pytest
from rich.console import Console
from typer.testing import CliRunner

import kinsolve.app.report
from kinsolve.cli.commands import app
from kinsolve.present.terminal import progress
from tests.conftest import LIBRARY, ROOT
from tests.needs import on_this_machine

runner = CliRunner()

# Sheet 03 in one file: problem 1 (statics, tum_4r) and the forward kinematics of problem 2 (tum_3r),
# with the sheet's answers: τ at θ = (0, 90°, -90°, 0), ⁵n₅, and ⁰T₄.
SHEET = textwrap.dedent("""\
    title: Sheet 03 in one file
    source: TUM IN2067 tutorial, exercise sheet 03
    tasks:
      - task: statics
        robot: tum_4r
        configuration: {theta1: 0, theta2: 90 deg, theta3: -90 deg, theta4: 0}
        wrench: {frame: 4, force: [0, 6, 0], moment: [7, 0, 8]}
        tool: {frame: 4, position: [0, 0, 9]}
        expected: {tau: [18.707, 12.707, 16.485, 8], tool_moment: [61, 0, 8]}
      - task: fk
        robot: tum_3r
        expected:
          T:
            - [c1*c23, -c1*s23,  s1, (l1 + l2*c2 + l3*c23)*c1]
            - [s1*c23, -s1*s23, -c1, (l1 + l2*c2 + l3*c23)*s1]
            - [s23,     c23,      0,  l2*s2 + l3*s23]
            - [0,       0,        0,  1]
    """)
WRONG = SHEET.replace("l2*s2 + l3*s23]", "l2*s2 + l3*c23]")


def run(*args, **kw):
    return runner.invoke(app, [str(a) for a in args], **kw)


@pytest.fixture
def here(tmp_path, monkeypatch) -> Path:
    """A folder with the robots and the sheet, as the working directory."""
    (tmp_path / "robots.yaml").write_text((LIBRARY).read_text())
    (tmp_path / "sheet.yaml").write_text(SHEET)
    monkeypatch.chdir(tmp_path)
    return tmp_path


# --- solve -------------------------------------------------------------------------------------------

def test_solve_a_sheet_solves_every_part_in_order(here):
    result = run("solve", "sheet.yaml", "--no-steps", env={"COLUMNS": "80"})
    assert result.exit_code == 0, result.output
    lines = result.stdout.splitlines()
    rules = [line for line in lines if line.startswith("sheet.yaml")]
    assert rules == ["sheet.yaml · part 1 · statics " + "─" * 50, "sheet.yaml · part 2 · fk " + "─" * 55]
    out = result.stdout
    assert out.index("part 1 · statics") < out.index("18.7071") < out.index("part 2 · fk") < out.index("⁰₄T")
    assert "\x1b[" not in out and "MISMATCH" not in out


def test_solve_exits_1_naming_the_mismatching_part_and_item(here):
    (here / "sheet.yaml").write_text(WRONG)
    result = run("solve", "sheet.yaml")
    assert result.exit_code == 1
    assert result.stderr.strip() == ("sheet.yaml, part 2 (fk): T: MISMATCH: row 3, column 4: formula differs: "
                                    "expected l2·s2 + l3·c23, got l2·s2 + l3·s23")
    assert "MISMATCH" in result.stdout and "part 1 · statics" in result.stdout   # every part was shown


def test_solve_dispatches_single_files_on_their_task(here):
    result = run("solve", ROOT / "problems/p01.yaml", ROOT / "problems/tum_3r_fk.yaml", "--no-steps")
    assert result.exit_code == 0, result.output
    assert "statics · robot tum_4r" in result.stdout and "fk · robot tum_3r" in result.stdout
    assert "· part" not in result.stdout                                 # single-task files get no part rule


def test_solve_json_lists_every_part(here):
    import json
    result = run("solve", "sheet.yaml", "--json", "--no-steps")
    data = json.loads(result.stdout)
    assert [(d["file"], d["part"], d["task"]) for d in data] == [("sheet.yaml", "1", "statics"), ("sheet.yaml", "2", "fk")]
    assert data[0]["result"]["tau"]["value"] == pytest.approx([18.7071, 12.7071, 16.4853, 8], abs=1e-4)


def test_bad_input_exits_2_with_one_message_and_no_output(here):
    (here / "bad.yaml").write_text(SHEET.replace("moment: [7, 0, 8]", "moment: [7, 0]"))
    result = run("solve", "sheet.yaml", "bad.yaml")
    assert result.exit_code == 2 and result.stdout == ""
    assert result.stderr.startswith("error: bad.yaml:") and "wrench.moment" in result.stderr
    assert "Traceback" not in result.output
    assert run("report", "bad.yaml", "-o", "out").exit_code == 2 and not (here / "out").exists()


# --- report ------------------------------------------------------------------------------------------

def test_report_writes_one_file_per_sheet_with_pictures_and_an_index(here):
    result = run("report", "sheet.yaml", ROOT / "problems/p01.yaml", "-o", "deep/er/out", "--format", "md",
                 "--audience", "key")
    assert result.exit_code == 0, result.output
    out = here / "deep/er/out"
    assert sorted(p.relative_to(out).as_posix() for p in out.rglob("*") if p.is_file()) == [
        "index.md", "p01.md", "p01_files/arm.png", "sheet.md", "sheet_files/part-1-arm.png", "sheet_files/part-2-arm.png"]
    md = (out / "sheet.md").read_text()
    assert md.index("## Part 1 — statics") < md.index("## Part 2 — fk")
    assert "](sheet_files/part-1-arm.png)" in md and "](sheet_files/part-2-arm.png)" in md
    assert "[sheet.yaml](../../../sheet.yaml)" in md
    assert "as above" not in md and md.count("### Given") == 2 and md.count("## Answer key") == 2
    index = (out / "index.md").read_text()
    assert "[Sheet 03 in one file](sheet.md)" in index and "| statics, fk |" in index and "| 3/3 pass |" in index


def test_report_exits_1_after_writing_when_a_key_mismatches(here):
    (here / "sheet.yaml").write_text(WRONG)
    result = run("report", "sheet.yaml", "-o", "out", "--audience", "key")
    assert result.exit_code == 1
    assert "sheet.yaml, part 2 (fk): T: MISMATCH" in result.stderr
    assert "**MISMATCH**" in (here / "out/sheet.md").read_text()
    assert "2/3 pass, 1 MISMATCH" in (here / "out/index.md").read_text()
    # the solution shows no answer key, and still says on stderr that the key does not match
    result = run("report", "sheet.yaml", "-o", "solution")
    assert result.exit_code == 1 and "part 2 (fk): T: MISMATCH" in result.stderr
    assert "MISMATCH" not in (here / "solution/sheet.md").read_text()


def test_report_to_stdout_has_no_pictures(here):
    result = run("report", "sheet.yaml", "--format", "md", "--stdout")
    assert result.exit_code == 0, result.output
    assert result.stdout.startswith("<!-- kinsolve report ") and "# Sheet 03 in one file" in result.stdout
    assert "![" not in result.stdout and result.stdout.count("is not included in this output") == 2
    assert sorted(p.name for p in here.iterdir()) == ["robots.yaml", "sheet.yaml"]


@pytest.mark.parametrize("args, message", [
    ((), "name an output folder with -o DIR or print with --stdout"),
    (("-o", "out", "--stdout"), "one of them"),
    (("-o", "robots.yaml"), "robots.yaml: -o: the output is not a folder"),
    (("--format", "pdf", "--stdout"), "a PDF is written to a folder: use -o DIR"),
    (("--format", "docx", "-o", "out"), "docx"),
])
def test_report_needs_one_clear_destination(here, args, message):
    result = run("report", "sheet.yaml", *args)
    assert result.exit_code == 2 and message in result.output and "Traceback" not in result.output


def test_two_files_may_not_write_the_same_report(here):
    (here / "sub").mkdir()
    (here / "sub/sheet.yaml").write_text(SHEET)
    result = run("report", "sheet.yaml", "sub/sheet.yaml", "-o", "out")
    assert result.exit_code == 2 and "would both write sheet.md" in result.stderr
    (here / "index.yaml").write_text(SHEET)
    assert "overwrite the folder's index.md" in run("report", "index.yaml", "-o", "out").stderr


# --- safe writes -----------------------------------------------------------------------------------

def test_an_existing_report_is_replaced_only_by_a_complete_one(here, monkeypatch):
    assert run("report", "sheet.yaml", "-o", "out").exit_code == 0
    before = {p: p.read_bytes() for p in (here / "out").rglob("*") if p.is_file()}
    (here / "sheet.yaml").write_text(SHEET.replace("Sheet 03 in one file", "Sheet 03, retitled"))

    def broken_replace(src, dst):
        raise OSError(28, "No space left on device", str(dst))
    monkeypatch.setattr(kinsolve.app.report.os, "replace", broken_replace)
    result = run("report", "sheet.yaml", "-o", "out")
    assert result.exit_code == 2 and "No space left on device" in result.stderr
    after = {p: p.read_bytes() for p in (here / "out").rglob("*") if p.is_file()}
    assert after == before                                  # old files intact, no temporary files left


def test_unchanged_files_are_not_rewritten_and_stale_pictures_go(here):
    assert run("report", "sheet.yaml", "-o", "out").exit_code == 0
    md = here / "out/sheet.md"
    stamp = md.stat().st_mtime_ns, md.stat().st_ino
    assert run("report", "sheet.yaml", "-o", "out").exit_code == 0
    assert (md.stat().st_mtime_ns, md.stat().st_ino) == stamp
    single = re.sub(r"  - task: fk.*", "", SHEET, flags=re.S)
    (here / "sheet.yaml").write_text(single)
    assert run("report", "sheet.yaml", "-o", "out").exit_code == 0
    assert sorted(p.name for p in (here / "out/sheet_files").iterdir()) == ["arm.png"]


def test_the_index_keeps_reports_of_earlier_runs(here):
    assert run("report", "sheet.yaml", "-o", "out").exit_code == 0
    assert run("report", ROOT / "problems/tum_3r_fk.yaml", "-o", "out").exit_code == 0
    index = (here / "out/index.md").read_text()
    assert "(sheet.md)" in index and "(tum_3r_fk.md)" in index
    (here / "out/notes.md").write_text("# my notes\n")           # not a report: not listed
    assert run("report", "sheet.yaml", "-o", "out").exit_code == 0
    assert "notes" not in (here / "out/index.md").read_text()


def test_new_files_follow_the_umask(here):
    old = os.umask(0o027)
    try:
        assert run("report", "sheet.yaml", "-o", "out").exit_code == 0
    finally:
        os.umask(old)
    assert (here / "out/sheet.md").stat().st_mode & 0o777 == 0o640


# --- plain output, colour, progress --------------------------------------------------------------------

def test_no_color_means_no_escape_codes_even_on_a_terminal(here):
    coloured = run("solve", "sheet.yaml", "--no-steps", env={"FORCE_COLOR": "1"})
    plain = run("solve", "sheet.yaml", "--no-steps", "--no-color", env={"FORCE_COLOR": "1"})
    assert "\x1b[" in coloured.stdout
    assert "\x1b[" not in plain.stdout and "18.7071" in plain.stdout


def test_progress_is_silent_unless_on_a_terminal():
    out = StringIO()
    assert list(progress(["a.yaml", "b.yaml"], "solving", Console(file=out, width=80, color_system=None))) \
        == ["a.yaml", "b.yaml"]
    assert out.getvalue() == ""
    shown = StringIO()
    terminal = Console(file=shown, width=80, color_system=None, force_terminal=True)
    assert list(progress(["a.yaml", "b.yaml"], "solving", terminal)) == ["a.yaml", "b.yaml"]
    assert "solving" in shown.getvalue()


def _commands(text: str, heading: str) -> list[str]:
    """The `kinsolve report` lines of the first sh block after ``heading``, comments cut."""
    block = text.split(heading, 1)[1].split("```sh\n", 1)[1].split("```", 1)[0]
    return [line.split("#")[0].strip() for line in block.splitlines() if line.startswith("kinsolve report")]


def test_the_readmes_report_commands_run(tmp_path, monkeypatch):
    import shlex
    import shutil
    shutil.copytree(ROOT / "problems", tmp_path / "problems")
    shutil.copy(LIBRARY, tmp_path / "robots.yaml")
    monkeypatch.chdir(tmp_path)
    commands = _commands((ROOT / "README.md").read_text(encoding="utf-8"), "## Reports")
    assert len(commands) == 9
    for command in commands:
        args = [str(p) for a in shlex.split(command)[1:]
                for p in (sorted(tmp_path.glob(a)) if "*" in a else [a])]
        expected, says = on_this_machine(args, 0)          # no Chromium: a message, status 2
        result = run(*args)
        assert result.exit_code == expected and says in result.output, (command, result.output)
    assert (tmp_path / "out/p01.html").is_file() and (tmp_path / "sheet/p01.md").is_file()
    assert "## Answer key" in (tmp_path / "key/p01.md").read_text()


def test_the_documented_regeneration_is_what_the_stale_check_regenerates():
    from tests.test_report import REGENERATE
    documented = _commands((ROOT / "docs/reports.md").read_text(encoding="utf-8"), "## Reproducible output")
    assert documented == REGENERATE.split("\n  ")


SAME_ARM = textwrap.dedent("""\
    title: The 3R arm three ways
    robot: tum_3r
    tasks:
      - task: fk
      - task: jacobian
        frame: 4
      - task: singularity
        rows: [vx, vy, vz]
    """)


def test_a_sheet_draws_its_arm_once_when_the_parts_show_the_same(here):
    (here / "same.yaml").write_text(SAME_ARM)
    result = run("report", "same.yaml", "-o", "out")
    assert result.exit_code == 0, result.output
    md = (here / "out/same.md").read_text()
    assert md.count("](same_files/part-1-arm.png)") == 1 and "part-2-arm" not in md and "part-3-arm" not in md
    assert md.count("see Figure 1.") == 2                          # parts 2 and 3 refer to the first arm
    assert "](same_files/part-3-singularity-map.png)" in md and "*Figure 2.*" in md   # the map is new
    assert sorted(p.name for p in (here / "out/same_files").iterdir()) == ["part-1-arm.png",
                                                                          "part-3-singularity-map.png"]


def test_notes_abbreviate_as_the_formulas_do():
    """A note that prints an expression of joint angles uses s3, c2 as the formulas beside it do."""
    import sympy
    from kinsolve.derivation import Note, NoteCode
    from kinsolve.io.robots import load_robots
    from kinsolve.present.labels import note_text
    robot = load_robots(LIBRARY)["tum_3r"]
    l2 = sympy.Symbol("l2")
    _, t2, t3 = robot.joint_variables
    note = Note.of(NoteCode.PARAMETER_SINGULAR, factor=l2 * sympy.cos(t2) + sympy.sin(t3))
    assert note_text(note, robot) == "J is singular for every configuration when l2·c2 + s3 = 0"


def test_links_survive_spaces_and_parentheses_in_folder_and_file_names(tmp_path, monkeypatch):
    """A folder or file name with a space or a parenthesis would end a Markdown link early: the
    links are percent-encoded, and each still leads to its file (the problem, the picture)."""
    from urllib.parse import unquote
    import re
    folder = tmp_path / "my sheet (v2)"
    folder.mkdir()
    (folder / "p 1 [a].yaml").write_text((ROOT / "problems" / "p01.yaml").read_text(encoding="utf-8"),
                                         encoding="utf-8")
    monkeypatch.chdir(tmp_path)
    for fmt in ("md", "html"):
        result = CliRunner().invoke(app, ["report", "my sheet (v2)/p 1 [a].yaml", "-o", f"out {fmt}",
                                          "--format", fmt])
        assert result.exit_code == 0, result.output
    page = (tmp_path / "out md" / "p 1 [a].md").read_text(encoding="utf-8")
    targets = re.findall(r"\]\(([^)\s]+)\)", page)
    assert "../my%20sheet%20%28v2%29/p%201%20%5Ba%5D.yaml" in targets
    for target in targets:                                   # every link leads to a file that exists
        assert (tmp_path / "out md" / unquote(target)).exists(), target
    index = (tmp_path / "out md" / "index.md").read_text(encoding="utf-8")
    assert "](p%201%20%5Ba%5D.md)" in index
    html = (tmp_path / "out html" / "p 1 [a].html").read_text(encoding="utf-8")
    assert "<svg" in html and "missing)" not in html        # the picture found and put inline
