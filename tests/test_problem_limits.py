"""Problem, robot and sheet files have budgets too: size checked before reading, links not
followed, a time limit per derivation that says where it stopped, and messages that never
echo the content of a file that could not be read."""
from __future__ import annotations

import os
import re
import subprocess
import sys
import time

import pytest
from typer.testing import CliRunner

from kinsolve.cli.commands import app
from kinsolve.solvers.timelimit import DEFAULT_SECONDS
from tests.conftest import LIBRARY, ROOT

# A deadline that expires inside a finalizer (here: hypothesis's garbage-collector callback) is
# dropped by Python with a warning and fires again 50 ms later (kinsolve/symbolic/deadline.py); not a failure.
pytestmark = pytest.mark.filterwarnings("ignore::pytest.PytestUnraisableExceptionWarning")
runner = CliRunner()
SECRET = "SECRET-TOKEN-8f3a hunter2"


def run(*args):
    return runner.invoke(app, [str(a) for a in args])


def big_arm(path, joints: int = 12):
    rows = "\n".join(f"    - {{joint: revolute, alpha: {'90 deg' if i % 2 else '-90 deg'}, a: a{i}, d: d{i}, "
                     f"theta: theta{i}}}" for i in range(1, joints + 1))
    path.write_text(f"title: {joints} joints\ntask: jacobian\nrobot:\n  convention: modified\n  links:\n{rows}\n")
    return path


def test_a_runaway_derivation_is_stopped_with_a_message_that_says_where(tmp_path, monkeypatch):
    """The commands of docs/formats.md, Limits."""
    monkeypatch.chdir(tmp_path)
    big_arm(tmp_path / "big_arm.yaml")
    assert run("jacobian", ROOT / "problems/p02.yaml", "--timeout", "30").exit_code == 0
    start = time.perf_counter()
    result = run("jacobian", "big_arm.yaml", "--timeout", "2")
    assert time.perf_counter() - start < 8
    assert result.exit_code == 2 and "Traceback" not in result.output
    message = " ".join(result.output.split())
    assert "big_arm.yaml: stopped after 2 s while computing the Jacobian by velocity propagation" in message
    assert "at link" in message and "of 12" in message and "--timeout" in message


def test_the_time_limit_covers_every_problem_command_and_defaults_to_a_minute(tmp_path):
    assert DEFAULT_SECONDS == 60
    path = big_arm(tmp_path / "j8.yaml", 8)
    for command in ("jacobian", "velocity", "singularity", "solve"):
        result = run(command, path, "--timeout", "0.3")
        assert result.exit_code == 2 and "stopped after 0.3 s" in result.output, (command, result.output)
    help_text = run("statics", "--help").output
    assert "--timeout" in help_text and "60" in help_text
    assert run("statics", ROOT / "problems/p01.yaml", "--timeout", "0").exit_code == 0   # 0: no limit


def test_a_huge_sparse_file_is_refused_before_it_is_read(tmp_path):
    path = tmp_path / "huge.yaml"
    with open(path, "wb") as handle:
        handle.truncate(10 ** 12)                                      # 1 TB, nothing on disk
    start = time.perf_counter()
    result = run("statics", path)
    assert time.perf_counter() - start < 2
    assert result.exit_code == 2 and "larger than the limit of 2000 kB" in result.output
    assert "MemoryError" not in result.output


@pytest.mark.skipif(not hasattr(os, "mkfifo"), reason="needs named pipes")
def test_a_pipe_is_refused_without_being_opened_for_reading(tmp_path):
    os.mkfifo(tmp_path / "pipe.yaml")                                 # reading it would block for ever
    proc = subprocess.run([sys.executable, "-m", "kinsolve", "statics", str(tmp_path / "pipe.yaml")],
                          capture_output=True, text=True, timeout=30)
    assert proc.returncode == 2 and "not a regular file" in proc.stderr


def test_a_problem_file_the_user_names_may_be_a_link(tmp_path):
    (tmp_path / "robots.yaml").write_text((LIBRARY).read_text())
    (tmp_path / "real.yaml").write_text((ROOT / "problems/p01.yaml").read_text())
    (tmp_path / "link.yaml").symlink_to(tmp_path / "real.yaml")
    assert run("statics", tmp_path / "real.yaml").exit_code == 0
    result = run("statics", tmp_path / "link.yaml")
    assert result.exit_code == 0 and "18.7071" in result.output


def test_a_link_to_something_that_is_not_a_file_is_refused(tmp_path):
    (tmp_path / "folder").mkdir()
    (tmp_path / "link.yaml").symlink_to(tmp_path / "folder")
    result = run("statics", tmp_path / "link.yaml")
    assert result.exit_code == 2 and "not a file" in result.output


@pytest.mark.parametrize("content", [
    f"{SECRET}\nsecond line\n",                                        # a text file: YAML reads one string
    f"- {SECRET}\n",                                                   # a list
    f"password: {SECRET}\n",                                           # a mapping with an unknown field
    f"title: [unclosed {SECRET}\n",                                    # broken YAML
    f"title: x\nrobot: tum_4r\ntask: {'x' * 40} {SECRET}\n",            # a bad value: a short excerpt only
])
def test_messages_do_not_echo_the_content_of_a_file(tmp_path, content):
    (tmp_path / "p.yaml").write_text(content)
    result = run("statics", tmp_path / "p.yaml")
    assert result.exit_code == 2
    assert "hunter2" not in result.output and "Traceback" not in result.output


def test_control_characters_from_files_and_names_never_reach_the_terminal(tmp_path):
    (tmp_path / "robots.yaml").write_text((LIBRARY).read_text())
    text = (ROOT / "problems/p01.yaml").read_text()
    (tmp_path / "p.yaml").write_text(re.sub(r"(?m)^title: .*$", r'title: "\\e]0;pwned\\a\\e[2J"', text, count=1))
    result = run("statics", tmp_path / "p.yaml", "--no-color")
    assert result.exit_code == 0 and "\x1b" not in result.output and "\x07" not in result.output
    assert "\\x1b]0;pwned\\x07\\x1b[2J" in result.output
    missing = run("statics", tmp_path / "gone\x1b[2J\u202e.yaml")
    assert missing.exit_code == 2 and "\x1b" not in missing.output and "\u202e" not in missing.output
    assert "gone\\x1b[2J\\u202e.yaml" in missing.output


def test_a_name_no_file_can_have_is_a_message():
    from kinsolve.errors import InputError
    from kinsolve.io.yamlsource import load
    with pytest.raises(InputError, match="NUL character"):
        load("a\x00b.yaml")

