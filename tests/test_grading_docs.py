"""Every grading command shown in docs/grading.md and in the README's Grading section runs, from a copy
of the repository's files, with the exit status the text after it documents."""
from __future__ import annotations

import re
import shlex
import shutil

import pytest
from typer.testing import CliRunner

from kinsolve.cli.commands import app
from tests.conftest import LIBRARY, ROOT

BLOCK_RE = re.compile(r"```sh\n(.*?)```\n\n([^\n]*)", re.S)


def _commands(text: str) -> list[tuple[str, int]]:
    """(command, documented exit status) for each ``kinsolve grade`` line of each sh block."""
    found = []
    for block, after in BLOCK_RE.findall(text):
        status = re.search(r"exit status `?(\d)`?", after)
        for line in block.splitlines():
            command = line.split("#")[0].strip()
            if command.startswith("kinsolve grade"):
                assert status, f"no exit status documented after: {command}"
                found.append((command, int(status.group(1))))
    return found


def _readme_grading() -> str:
    text = (ROOT / "README.md").read_text(encoding="utf-8")
    return text[text.index("## Grading"):]


DOCUMENTED = _commands((ROOT / "docs" / "grading.md").read_text(encoding="utf-8")) + _commands(_readme_grading())


def test_the_documents_show_grading_commands():
    assert len(DOCUMENTED) >= 6


@pytest.mark.parametrize("command, status", DOCUMENTED)
def test_a_documented_command_runs_with_its_documented_exit_status(command, status, tmp_path, monkeypatch):
    for name in ("sheets", "problems"):
        shutil.copytree(ROOT / name, tmp_path / name)
    shutil.copytree(ROOT / "examples" / "submissions", tmp_path / "examples" / "submissions")
    shutil.copy(LIBRARY, tmp_path / "robots.yaml")
    monkeypatch.chdir(tmp_path)
    args = shlex.split(command)[1:]
    result = CliRunner().invoke(app, args)
    assert result.exit_code == status, (command, result.output[-2000:])
    if "-o" in args:
        out = tmp_path / args[args.index("-o") + 1]
        assert {"grades.csv", "summary.md", "summary.csv", "score_distribution.svg",
                "score_distribution.png"} <= {p.name for p in out.iterdir()}


def test_the_sheet_shown_in_the_docs_loads_as_described(tmp_path):
    from fractions import Fraction

    from kinsolve.grading.sheet import load_sheet
    text = (ROOT / "docs" / "grading.md").read_text(encoding="utf-8")
    snippet = re.search(r"## The sheet file\n\n```yaml\n(.*?)```", text, re.S).group(1)
    shutil.copytree(ROOT / "problems", tmp_path / "problems")
    shutil.copy(LIBRARY, tmp_path / "robots.yaml")
    (tmp_path / "sheets").mkdir()
    (tmp_path / "sheets" / "sheet.yaml").write_text(snippet, encoding="utf-8")
    sheet = load_sheet(tmp_path / "sheets" / "sheet.yaml")
    shares = {i.name: i.follow_through for p in sheet.problems for i in p.items}
    assert shares == {"n_3": 1, "n_2": Fraction(1, 2), "tau_value": 1, "J": 1}
