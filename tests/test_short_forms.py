"""Short forms: a tutor's page of answers, a report without its steps, feedback without the key."""
from __future__ import annotations

import re

from typer.testing import CliRunner

from kinsolve.cli.commands import app
from tests.conftest import ROOT

P01, P02 = str(ROOT / "problems/p01.yaml"), str(ROOT / "problems/p02.yaml")


def _invoke(*args: str):
    result = CliRunner().invoke(app, list(args), env={"COLUMNS": "100"})
    assert result.exit_code == 0, result.output
    return result.output


def test_the_answers_audience_is_each_parts_task_and_results():
    """For tutors: the task in words and the results with their numbers -- no Given section, no steps,
    no picture; the sheet's worked results (τ = (18.707, 12.707, 16.485, 8), ⁵n₅ = (61, 0, 8))."""
    page = _invoke("report", P01, "--stdout", "--audience", "answers")
    assert "## Given" not in page and "**1.**" not in page and "Figure" not in page
    assert "## Result" in page and "18.7071" in page and r"\begin{pmatrix}61\\0\\8\end{pmatrix}" in page
    assert len(page.splitlines()) < len(_invoke("report", P01, "--stdout").splitlines()) / 3


def test_a_report_without_steps_keeps_the_givens_and_the_results():
    full, short = _invoke("report", P02, "--stdout"), _invoke("report", P02, "--stdout", "--no-steps")
    assert "## Given" in short and "## Result" in short
    assert re.search(r"^\*\*\d+\.\*\*", full, re.M) and not re.search(r"^\*\*\d+\.\*\*", short, re.M)
    assert "Shown above" not in short                    # a result is written out, not referred to a step


def test_feedback_without_the_key_names_what_is_wrong_and_no_expected_value(tmp_path):
    """Bob's ³n₃ forgets √2 (the key: 8 + 6·√2·c4): with the key his feedback shows it; without, it says
    which entry is wrong and how, and nowhere shows the expected formula or a correct value."""
    sheet, bob = str(ROOT / "sheets/sheet03.yaml"), str(ROOT / "examples/submissions/bob.yaml")
    with_key = _invoke("grade", sheet, bob)
    without = _invoke("grade", sheet, bob, "--feedback", "without-key")
    assert "6·√2·c4" in with_key and "expected:" in with_key and "correct:" in with_key
    assert "6·√2·c4" not in without and "expected:" not in without and "correct:" not in without
    assert "z: not the expected value" in without
    out = tmp_path / "grades"
    _invoke("grade", sheet, str(ROOT / "examples/submissions"), "-o", str(out), "--feedback", "without-key",
            "--workers", "0")
    page = (out / "feedback/bob.md").read_text(encoding="utf-8")
    assert "| item | given | verdict | points |" in page and "expected" not in page.replace("not the expected", "")
    assert "6·√2·c4" not in page and "correct:" not in page
    refused = CliRunner().invoke(app, ["grade", sheet, bob, "--feedback", "later"])
    assert refused.exit_code == 2 and "with-key, without-key" in refused.output
