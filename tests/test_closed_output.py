"""A reader that closes kinsolve's stdout early (a pipe into ``head``) ends kinsolve as it ends ``cat``:
killed by SIGPIPE (exit status 141 in a shell), nothing on stderr -- not exit status 1, which means
an answer-key mismatch, and no traceback or "Exception ignored ... BrokenPipeError" line.

Each command runs in a child process whose stdout is a real pipe: one whose reader is closed before
kinsolve starts (its first write fails, whatever the command prints), and one closed after a few
bytes while kinsolve is still writing a long output.
"""
from __future__ import annotations

import os
import signal
import subprocess
import sys

import pytest

from tests.conftest import ROOT

try:
    import fcntl
except ImportError:                   # not POSIX: every test here is skipped
    fcntl = None

pytestmark = pytest.mark.skipif(not hasattr(signal, "SIGPIPE"), reason="needs POSIX pipes and SIGPIPE")

KILLED_BY_SIGPIPE = -getattr(signal, "SIGPIPE", 13)      # subprocess's return code of a writer killed so

COMMANDS = [
    ("statics", "problems/p01.yaml"),
    ("statics", "problems/p01.yaml", "--json"),
    ("fk", "problems/tum_3r_fk.yaml", "--no-steps"),
    ("jacobian", "problems/p02.yaml"),
    ("solve", "problems/p01.yaml", "problems/p02.yaml", "--json"),
    ("report", "problems/p02.yaml", "--stdout"),
    ("report", "problems/p02.yaml", "--stdout", "--format", "html"),
    ("robots",),
    ("robots", "tum_4r"),
    ("grade", "sheets/sheet03.yaml", "examples/submissions/bob.yaml"),
    ("--help",),
    ("statics", "--help"),
    ("--version",),
]
# outputs longer than the small pipe of the test that closes it after a few bytes
LONG = [("jacobian", "problems/p02.yaml"), ("jacobian", "problems/p02.yaml", "--json"),
        ("statics", "problems/p01.yaml"), ("report", "problems/p02.yaml", "--stdout")]
PIPE_SIZE, FIRST = 4096, 64


def kinsolve(*args) -> list[str]:
    return [sys.executable, "-m", "kinsolve", *map(str, args)]


def spawn(argv, stdout, unbuffered: bool = False, **options) -> subprocess.Popen:
    """``argv`` from the repository root; ``unbuffered``: with PYTHONUNBUFFERED set (``python -u``)."""
    environment = {k: v for k, v in os.environ.items()
                   if k not in ("NO_COLOR", "FORCE_COLOR", "PYTHONIOENCODING", "PYTHONUNBUFFERED")}
    environment.update({"PYTHONUNBUFFERED": "1"} if unbuffered else {})
    return subprocess.Popen(argv, stdout=stdout, stderr=subprocess.PIPE, cwd=ROOT, env=environment, **options)


def closed_from_the_start(argv, **options) -> tuple[int, bytes]:
    """(return code, stderr) of ``argv`` writing into a pipe whose reader was closed before it started."""
    read, write = os.pipe()
    os.close(read)
    proc = spawn(argv, write, **options)
    os.close(write)
    _, err = proc.communicate(timeout=120)
    return proc.returncode, err


@pytest.mark.parametrize("args", LONG, ids=" ".join)
def test_an_open_pipe_is_read_to_the_end(args):
    """Read to the end, the commands closed early below exit 0; their output is longer than that pipe."""
    proc = spawn(kinsolve(*args), subprocess.PIPE)
    out, err = proc.communicate(timeout=120)
    assert (proc.returncode, err) == (0, b"") and len(out) > PIPE_SIZE + FIRST


@pytest.mark.parametrize("args", COMMANDS, ids=" ".join)
def test_a_closed_stdout_ends_kinsolve_quietly_as_sigpipe_does(args):
    status, err = closed_from_the_start(kinsolve(*args))
    assert (status, err.decode(errors="replace")) == (KILLED_BY_SIGPIPE, "")


def test_what_was_to_be_written_is_written_before_the_closed_stdout_ends_it(tmp_path):
    """A report into a folder and a graded course are on disk before the line that says so fails."""
    status, err = closed_from_the_start(kinsolve("report", "problems/p01.yaml", "-o", tmp_path / "out"))
    assert (status, err) == (KILLED_BY_SIGPIPE, b"") and (tmp_path / "out" / "p01.md").is_file()
    status, err = closed_from_the_start(kinsolve("grade", "sheets/sheet03.yaml", "examples/submissions", "-o",
                                                 tmp_path / "grades", "--workers", "0"))
    assert (status, err) == (KILLED_BY_SIGPIPE, b"") and (tmp_path / "grades" / "grades.csv").is_file()


def test_bad_input_keeps_its_message_and_status_2():
    """Only stdout is closed: a message on stderr is still shown, with its own exit status."""
    status, err = closed_from_the_start(kinsolve("statics", "problems/missing.yaml"))
    assert status == 2 and b"no such file" in err and b"Traceback" not in err


def test_a_shell_sees_exit_status_141():
    """sh runs kinsolve with the closed stdout and reports its status on stderr (sh itself writes no
    word about the broken pipe)."""
    status, err = closed_from_the_start(["/bin/sh", "-c", '"$@"; echo "status $?" >&2', "sh",
                                         *kinsolve("statics", "problems/p01.yaml")])
    assert (status, err) == (0, b"status 141\n")


def test_where_sigpipe_is_blocked_the_status_is_141_all_the_same():
    """The signal cannot end the process then; it exits with the status a shell would show."""
    def block():
        signal.pthread_sigmask(signal.SIG_BLOCK, {signal.SIGPIPE})
    status, err = closed_from_the_start(kinsolve("jacobian", "problems/p02.yaml"), preexec_fn=block)
    assert (status, err) == (141, b"")


@pytest.mark.skipif(not hasattr(fcntl, "F_SETPIPE_SZ"),
                    reason="needs a pipe of a set size (Linux's F_SETPIPE_SZ) to close it while kinsolve still writes")
@pytest.mark.parametrize("unbuffered", [False, True], ids=["buffered", "PYTHONUNBUFFERED"])
@pytest.mark.parametrize("args", LONG, ids=" ".join)
def test_a_pipe_closed_after_a_few_bytes_of_a_long_output(args, unbuffered):
    """The pipe holds 4 KiB, the output is longer: kinsolve is still writing when the reader, having read
    the first bytes, closes it.  Unbuffered, Python's stdout would drop the rest of a write cut short
    so, and end with status 0, as if all had been read."""
    read, write = os.pipe()
    fcntl.fcntl(write, fcntl.F_SETPIPE_SZ, PIPE_SIZE)
    proc = spawn(kinsolve(*args), write, unbuffered)
    os.close(write)
    with os.fdopen(read, "rb") as reader:
        first = reader.read(FIRST)
    _, err = proc.communicate(timeout=120)
    assert len(first) == FIRST and (proc.returncode, err.decode(errors="replace")) == (KILLED_BY_SIGPIPE, "")
