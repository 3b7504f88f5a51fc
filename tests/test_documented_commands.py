"""Every command shown in README.md and docs/*.md, and every example a task's ``--help`` shows, runs
with the exit status the text documents (an example: 0).

Commands are the lines of ``sh`` and ``console`` blocks (``$ `` lines of a console block) and inline
code spans that start with ``kinsolve`` and name their arguments (a span with a placeholder such as
``FILE`` is a synopsis, one without arguments a command's name). The exit status is the one written
on the line (``# ... exit status 1``), else the one the paragraph after the block states for all of
its lines, else 0. Each runs from a copy of the repository's problems, sheets and examples, so
commands that write files write there. A command that needs Chromium (``--format pdf``) is run on a
machine without it too: it must then end with the documented fallback, exit status 2 and the message
that names Chromium, and write nothing. Commands that are not kinsolve's are listed below with the
test that covers them.
"""
from __future__ import annotations

import glob
import re
import shlex
import shutil

import pytest
from typer.testing import CliRunner

from kinsolve.cli.commands import app
from kinsolve.tasks import TASKS
from tests.conftest import ROOT
from tests.needs import on_this_machine

DOCUMENTS = [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]
FENCE_RE = re.compile(r"```(\w*)\n(.*?)```\n?\n?((?!```)[^\n]*)", re.S)   # the line after: not a fence
INLINE_RE = re.compile(r"(?<!`)`(kinsolve [^`]+)`")
SENTENCE_END_RE = re.compile(r"\.\s|\n\n")
STATUS_RE = re.compile(r"exit status `?(\d)`?")
PLACEHOLDER_RE = re.compile(r"\b(?:FILE|DIR|N|SHEET|SUBMISSIONS|NAME)\b|…")

# commands shown in the documents that this module does not run, and what runs them instead
ELSEWHERE = {
    "python3 -m venv .venv && .venv/bin/pip install -e '.[test]' && .venv/bin/kinsolve statics problems/p01.yaml":
        "installs every dependency (minutes); tests/test_robot_library.py installs a wheel into a fresh "
        "virtual environment and runs kinsolve statics on a copy of p01.yaml",
    ".venv/bin/python -m pytest -n auto": "the suite itself (.ci/run runs it)",
    "lint-imports": "tests/test_architecture.py",
    "pdoc kinsolve -o site/api": "tests/test_python_docs.py (into a temporary folder)",
    "python3 -m venv /tmp/rtbvenv": "regenerating the reference data needs Robotics Toolbox from the network",
    "/tmp/rtbvenv/bin/pip install roboticstoolbox-python numpy pyyaml": "as above",
    "/tmp/rtbvenv/bin/python tools/make_reference.py": "as above; tests/test_reference.py checks its output",
    "python3 -m venv /tmp/dynvenv": "regenerating the dynamics reference needs Pinocchio and Robotics Toolbox "
                                    "from the network",
    "/tmp/dynvenv/bin/pip install pin roboticstoolbox-python numpy pyyaml": "as above",
    "/tmp/dynvenv/bin/python tools/make_dynamics_reference.py": "as above; tests/test_dynamics_reference.py "
                                                                "checks its output",
}


def _command(line: str) -> str:
    return line.split(" #")[0].strip()


def documented() -> list[tuple[str, str, int]]:
    """(document, command, exit status) for every command line of the documents, in order."""
    found = []
    for path in DOCUMENTS:
        text = path.read_text(encoding="utf-8")
        for lang, block, after in FENCE_RE.findall(text):
            if lang not in ("sh", "console"):
                continue
            shared = STATUS_RE.search(after)
            for line in block.splitlines():
                if lang == "console":
                    if not line.startswith("$ "):
                        continue
                    line = line[2:]
                command = _command(line)
                if not command:
                    continue
                own = STATUS_RE.search(line.partition(" #")[2])
                status = own or shared
                found.append((path.name, command, int(status.group(1)) if status else 0))
        prose = FENCE_RE.sub("", text)
        for span in INLINE_RE.finditer(prose):
            command = span.group(1)
            if len(command.split()) < 3 or PLACEHOLDER_RE.search(command):
                continue
            end = SENTENCE_END_RE.search(prose, span.end())
            status = STATUS_RE.search(prose, span.end(), end.start() if end else len(prose))
            found.append((path.name, command.strip(), int(status.group(1)) if status else 0))
    return found


DOCUMENTED = documented()
HELP_EXAMPLES = {(example, 0) for task in TASKS.values() for example in task.cli.examples}
KINSOLVE = sorted({(c, s) for _, c, s in DOCUMENTED if c.startswith("kinsolve ")} | HELP_EXAMPLES)


def test_the_documents_show_commands_and_each_is_run():
    assert len(KINSOLVE) >= 20
    others = {c for _, c, _ in DOCUMENTED if not c.startswith("kinsolve ")}
    assert others == set(ELSEWHERE), others ^ set(ELSEWHERE)
    statuses = {}
    for _, command, status in DOCUMENTED:
        assert statuses.setdefault(command, status) == status, f"two exit statuses documented for {command}"


@pytest.fixture
def copy_of_the_repository(tmp_path, monkeypatch):
    for name in ("problems", "sheets", "examples"):
        shutil.copytree(ROOT / name, tmp_path / name)
    monkeypatch.chdir(tmp_path)
    monkeypatch.delenv("KINSOLVE_ROBOTS", raising=False)
    return tmp_path


@pytest.mark.parametrize("command, status", KINSOLVE)
def test_a_documented_command_runs_with_its_documented_exit_status(command, status, copy_of_the_repository):
    args = []
    for word in shlex.split(command)[1:]:
        args.extend(sorted(glob.glob(word)) if any(c in word for c in "*?[") else [word])
    status, says = on_this_machine(args, status)
    result = CliRunner().invoke(app, args, prog_name="kinsolve")
    assert result.exit_code == status, (command, result.output[-2000:])
    if says:                                   # the documented fallback: a message, nothing written
        assert says in result.output and "apt-get install chromium" in result.output, result.output
        assert not (copy_of_the_repository / args[args.index("-o") + 1]).exists()
        return
    if args[0] == "grade" and "-o" in args:
        out = copy_of_the_repository / args[args.index("-o") + 1]
        assert {"grades.csv", "summary.md", "summary.csv", "score_distribution.svg",
                "score_distribution.png"} <= {p.name for p in out.iterdir()}
    if args[0] == "report" and "-o" in args:
        out = copy_of_the_repository / args[args.index("-o") + 1]
        fmt = args[args.index("--format") + 1] if "--format" in args else "md"
        if fmt == "pdf":                       # one printed page per problem file, no index
            assert any(out.glob("*.pdf")), sorted(p.name for p in out.iterdir())
        else:
            assert (out / f"index.{fmt}").is_file()


def test_the_sheet_shown_in_the_docs_loads_as_described(tmp_path):
    from fractions import Fraction

    from kinsolve.grading.sheet import load_sheet
    text = (ROOT / "docs" / "grading.md").read_text(encoding="utf-8")
    snippet = re.search(r"## The sheet file\n\n```yaml\n(.*?)```", text, re.S).group(1)
    shutil.copytree(ROOT / "problems", tmp_path / "problems")
    (tmp_path / "sheets").mkdir()
    (tmp_path / "sheets" / "sheet.yaml").write_text(snippet, encoding="utf-8")
    sheet = load_sheet(tmp_path / "sheets" / "sheet.yaml")
    shares = {i.name: i.follow_through for p in sheet.problems for i in p.items}
    assert shares == {"n_3": 1, "n_2": Fraction(1, 2), "tau_value": 1, "J": 1}
