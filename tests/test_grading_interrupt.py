"""A grading run that is killed or interrupted: no orphan workers, never a mix of two runs' outputs;
work done meanwhile in a child process comes back, or is done in the parent, and the child is gone.

Each case runs ``kinsolve grade`` in a child process. Where a kill must land at an exact
moment (in the middle of writing the outputs), the child replaces one function of the
standard library by one that kills the process on its n-th call -- the grading code itself
is unchanged.
"""
from __future__ import annotations

import os
import shutil
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import pytest

from tests.conftest import ROOT

EXAMPLES = ROOT / "examples" / "submissions"
SHEET = ROOT / "sheets" / "sheet03.yaml"
LINUX = sys.platform.startswith("linux")

KILL_ON_CALL = """
import os, signal, sys
target, module, name, nth = sys.argv[1:5]
del sys.argv[1:5]
import importlib
owner = importlib.import_module(module)
original = getattr(owner, name)
calls = [0]
def deadly(*args, **kwargs):
    if target in str(args[0]):
        calls[0] += 1
        if calls[0] == int(nth):
            os.kill(os.getpid(), signal.SIGKILL)
    return original(*args, **kwargs)
setattr(owner, name, deadly)
sys.argv[0] = "kinsolve"
from kinsolve.cli.commands import main
main()
"""


def _grade(out: Path, course: Path = EXAMPLES, *extra: str, prefix=()) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, *prefix, "grade", str(SHEET), str(course), "-o", str(out), *extra],
                          capture_output=True, text=True, timeout=300)


def _kinsolve(out: Path, course: Path = EXAMPLES, *extra: str) -> subprocess.CompletedProcess:
    return _grade(out, course, "--workers", "0", *extra, prefix=("-m", "kinsolve"))


def _killed_at(out: Path, target: str, module: str, name: str, nth: int) -> subprocess.CompletedProcess:
    return _grade(out, EXAMPLES, "--workers", "0", prefix=("-c", KILL_ON_CALL, target, module, name, str(nth)))


def _snapshot(folder: Path) -> dict[str, bytes]:
    return {p.relative_to(folder).as_posix(): p.read_bytes() for p in sorted(folder.rglob("*"))
            if p.is_file() and not any(part.startswith(".kinsolve") for part in p.relative_to(folder).parts)}


@pytest.fixture(scope="module")
def clean(tmp_path_factory) -> dict[str, bytes]:
    """The outputs of an uninterrupted run over the example course."""
    out = tmp_path_factory.mktemp("clean") / "out"
    assert _kinsolve(out).returncode == 0
    return _snapshot(out)


@pytest.fixture
def previous(tmp_path) -> tuple[Path, dict[str, bytes]]:
    """An output folder holding another course's complete outputs (alice alone)."""
    course, out = tmp_path / "other", tmp_path / "out"
    course.mkdir()
    shutil.copy(EXAMPLES / "alice.yaml", course / "alice.yaml")
    (course / "zed.yaml").write_text("student: zed\nanswers: {p1: {tool_force: [0, 6, 0]}}\n")
    assert _kinsolve(out, course).returncode == 0
    return out, _snapshot(out)


def test_a_kill_while_the_new_outputs_are_written_leaves_the_previous_ones(previous, clean):
    out, before = previous
    proc = _killed_at(out, ".kinsolve-staging", "builtins", "open", 6)
    assert proc.returncode == -signal.SIGKILL
    assert _snapshot(out) == before                            # untouched: not a single new file in place
    assert (out / ".kinsolve-staging").exists()                # the half-written set, out of the way
    assert _kinsolve(out).returncode == 0                      # the next run discards it
    assert _snapshot(out) == clean and not (out / ".kinsolve-staging").exists()


def test_a_kill_while_the_outputs_are_moved_into_place_is_completed_by_the_next_run(previous, clean):
    out, before = previous
    proc = _killed_at(out, ".kinsolve-staging", "os", "replace", 4)
    assert proc.returncode == -signal.SIGKILL
    mixed = _snapshot(out)
    assert mixed != before and mixed != clean                  # the moment of moving: some old, some new ...
    assert (out / ".kinsolve-staging" / ".complete").is_file()  # ... and marked as such
    again = _kinsolve(out)
    assert again.returncode == 0 and "was interrupted while it replaced its outputs" in again.stderr
    assert _snapshot(out) == clean
    assert "feedback/zed.md" not in _snapshot(out)              # the other course's student is gone


def test_one_run_at_a_time_writes_to_a_folder(tmp_path):
    fcntl = pytest.importorskip("fcntl")
    out = tmp_path / "out"
    out.mkdir()
    with open(out / ".kinsolve-lock", "a") as handle:
        fcntl.flock(handle, fcntl.LOCK_EX)                      # another run holds the folder
        proc = _kinsolve(out)
    assert proc.returncode == 2 and "another grading run is writing to" in proc.stderr
    assert not (out / "grades.csv").exists()


def _slow(student: str) -> bytes:
    """Valid, but every entry a different long formula that is slow to build: over any sane budget."""
    def formula(k):
        return "+".join(f"abs(s{1 + j % 4}-c{1 + (j + 1) % 4}*{j + k})" for j in range(1, 110))
    k = iter(range(100))
    p1 = "\n".join(f"    {n}: [{formula(next(k))}, {formula(next(k))}, {formula(next(k))}]"
                   for n in ("f_3", "n_3", "f_2", "n_2", "f_1", "n_1"))
    J = "[" + ", ".join("[" + ", ".join(formula(next(k)) for _ in range(3)) + "]" for _ in range(6)) + "]"
    return f"student: {student}\nanswers:\n  p1:\n{p1}\n  p2:\n    J: {J}\n".encode()


def _slow_course(folder: Path, slow: int = 2) -> Path:
    folder.mkdir()
    for name in ("alice.yaml", "bob.yaml"):
        shutil.copy(EXAMPLES / name, folder / name)
    for k in range(slow):
        (folder / f"slow{k}.yaml").write_bytes(_slow(f"slow{k}"))
    return folder


def _children(pid: int) -> list[int]:
    found = []
    for entry in os.listdir("/proc"):
        if entry.isdigit():
            try:
                stat = Path(f"/proc/{entry}/stat").read_text()
            except OSError:
                continue
            if int(stat.rsplit(")", 1)[1].split()[1]) == pid:
                found.append(int(entry))
    return found


def _alive(pid: int) -> bool:
    """Running (a zombie, dead but not yet reaped by whoever inherited it, does not count)."""
    try:
        state = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0]
    except OSError:
        return False
    return state != "Z"


def _workers_of(proc: subprocess.Popen, count: int) -> list[int]:
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline:
        workers = [p for p in _children(proc.pid) if _alive(p)]
        if len(workers) >= count:
            return workers
        time.sleep(0.1)
    pytest.fail("the workers did not start")


@pytest.mark.skipif(not LINUX, reason="finds the worker processes in /proc")
def test_no_worker_survives_its_parent_killed_and_the_callers_pipe_closes(tmp_path):
    course = _slow_course(tmp_path / "course")
    proc = subprocess.Popen([sys.executable, "-m", "kinsolve", "grade", str(SHEET), str(course), "-o",
                             str(tmp_path / "out"), "--workers", "2", "--timeout", "60"],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    workers = _workers_of(proc, 2)
    time.sleep(1)                                               # busy with the slow submissions now
    os.kill(proc.pid, signal.SIGKILL)
    killed = time.monotonic()
    proc.wait()
    closed = threading.Event()
    threading.Thread(target=lambda: (proc.stdout.read(), proc.stderr.read(), closed.set()), daemon=True).start()
    assert closed.wait(5), "a worker holds the caller's stdout or stderr open"
    while any(_alive(w) for w in workers) and time.monotonic() - killed < 5:
        time.sleep(0.05)
    assert not any(_alive(w) for w in workers), "a worker outlived its parent by 5 s"
    assert not (tmp_path / "out").exists() or not list((tmp_path / "out").glob("grades.csv"))


@pytest.mark.skipif(not LINUX, reason="finds the worker processes in /proc")
@pytest.mark.parametrize("stop", [signal.SIGTERM, signal.SIGHUP], ids=["SIGTERM", "SIGHUP"])
def test_sigterm_or_a_hangup_stops_the_run_its_workers_and_writes_nothing(previous, stop):
    out, before = previous
    course = _slow_course(out.parent / "course", slow=2)
    proc = subprocess.Popen([sys.executable, "-m", "kinsolve", "grade", str(SHEET), str(course), "-o", str(out),
                             "--workers", "2", "--timeout", "60"], stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    workers = _workers_of(proc, 2)
    time.sleep(1)
    proc.send_signal(stop)
    _, stderr = proc.communicate(timeout=10)
    assert proc.returncode == 130 and b"Traceback" not in stderr
    time.sleep(0.2)
    assert not any(_alive(w) for w in workers)
    assert _snapshot(out) == before and not (out / ".kinsolve-staging").exists()


# --- the output folder is held from the start --------------------------------------------------------

SLOW_SECONDS = 8        # --timeout of a slow course's runs, each of whose slow files takes seconds to grade


def _slow_run(course: Path, out: Path, prefix=()) -> list[str]:
    return [*prefix, sys.executable, "-m", "kinsolve", "grade", str(SHEET), str(course), "-o", str(out),
            "--workers", "1", "--timeout", str(SLOW_SECONDS)]


@pytest.mark.skipif(not LINUX, reason="finds the worker processes in /proc")
def test_a_second_run_into_the_same_folder_stops_at_once_and_the_first_writes_its_set(tmp_path):
    pytest.importorskip("fcntl")
    course, out = _slow_course(tmp_path / "course", slow=1), tmp_path / "out"
    slower = _slow_course(tmp_path / "slower", slow=3)           # graded, it would take three times as long
    first = subprocess.Popen(_slow_run(course, out), stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    _workers_of(first, 1)                                        # grading: its answer key is prepared
    start = time.monotonic()
    second = subprocess.run(_slow_run(slower, out), capture_output=True, text=True, timeout=300)
    seconds = time.monotonic() - start
    assert second.returncode == 2 and "another grading run is writing to" in second.stderr
    assert seconds < SLOW_SECONDS - 2, seconds                   # stopped before grading anything
    assert first.poll() is None                                  # and the first is still at work
    first.communicate(timeout=120)
    assert first.returncode == 0
    assert sorted(p.name for p in (out / "feedback").iterdir()) == ["alice.md", "bob.md", "slow0.md"]


def _read_only(folder: Path) -> tuple[str, ...]:
    """What to run a command with so that ``folder`` cannot be written: a mode without write
    permission, or -- for root, whom a mode does not stop -- a read-only bind mount of it in a
    mount namespace of the command's own."""
    if os.geteuid() != 0:
        folder.chmod(0o555)
        return ()
    script = 'mount --bind "$0" "$0" && mount -o remount,bind,ro "$0" "$0" && exec "$@"'
    usable = shutil.which("unshare") is not None and subprocess.run(
        ["unshare", "-m", "sh", "-c", script, str(folder), "true"], capture_output=True).returncode == 0
    if not usable:
        pytest.skip("running as root without a way to make a folder read-only (unshare and mount)")
    return ("unshare", "-m", "sh", "-c", script, str(folder))


@pytest.mark.skipif(not LINUX, reason="makes a read-only folder the Linux way")
def test_a_folder_that_cannot_be_written_is_reported_before_grading(previous):
    out, before = previous
    course = _slow_course(out.parent / "course", slow=3)
    try:
        prefix = _read_only(out)
        start = time.monotonic()
        proc = subprocess.run(_slow_run(course, out, prefix), capture_output=True, text=True, timeout=300)
        seconds = time.monotonic() - start
    finally:
        out.chmod(0o755)
    assert proc.returncode == 2 and f"cannot write the results to {out}" in proc.stderr, proc.stderr
    assert "Traceback" not in proc.stderr and seconds < SLOW_SECONDS - 2, seconds
    assert _snapshot(out) == before


def test_a_run_that_stops_after_taking_a_new_folder_leaves_no_folder(tmp_path):
    proc = _kinsolve(tmp_path / "out", EXAMPLES, "--key-timeout", "0.001")    # the answer key takes longer
    assert proc.returncode == 2 and "stopped after" in proc.stderr
    assert not (tmp_path / "out").exists()


# --- work done meanwhile in a child process (the histogram) ----------------------------------------------

def _in_child_only(parent: int, pid_file: str, sleep: float) -> str:
    if os.getpid() == parent:
        return "here"
    with open(pid_file, "w") as f:
        f.write(str(os.getpid()))
    time.sleep(sleep)
    if sleep == 0:
        raise RuntimeError("a failure in the child")
    return "child"


def test_work_in_a_child_comes_back_and_else_is_done_here(tmp_path):
    from kinsolve.grading.runner import fork_context, in_background
    if fork_context() is None:
        pytest.skip("no fork here: the work is done in this process")
    pid_file = tmp_path / "pid"
    with in_background(_in_child_only, os.getpid(), str(pid_file), 0.01) as result:
        assert result() == "child"
    with in_background(_in_child_only, os.getpid(), str(pid_file), 0) as result:   # it fails there
        assert result() == "here"
    with in_background(_in_child_only, os.getpid(), str(pid_file), 30, seconds=0.5) as result:
        assert result() == "here"                                # it takes too long there
    child = int(pid_file.read_text())
    with pytest.raises(ProcessLookupError):                      # and it is gone, not left running
        os.kill(child, 0)
