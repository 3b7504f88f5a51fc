"""Grading many submissions: worker processes, a time budget per submission, and nothing lost.

The answer key is prepared once, in the parent, and handed to every worker.
Each worker reads and grades one submission at a time, under a deadline of ``timeout``
seconds for the whole read-and-check (:mod:`kinsolve.symbolic.deadline`; the same deadline applies
with ``workers=0``, in the command's own process): a submission that overruns is reported
as not graded, under its student id when the file could be read. A worker whose
submission does not stop even then (stuck where a timer signal cannot interrupt it) is
killed ``GRACE`` seconds later and replaced; that submission is graded once more with the
numbers alone (no exact confirmations), and if that too runs out of time it is reported
as not graded. A worker that dies is treated the same way. Results come back in the order
of the files, whatever order the workers finish in.

Workers never outlive the command: each closes the pipe ends it inherited (so it sees the
end of its pipe when the parent is gone), asks the kernel to kill it when its parent dies
(``PR_SET_PDEATHSIG`` on Linux) and watches its parent's id as well (elsewhere), and writes
nothing to the command's standard output or error, so a program waiting for those to close
is not kept waiting.

:func:`in_background` runs one piece of work (the score histogram) in a forked child the
same way -- quiet, dying with its parent, killed when its block ends -- while the parent
does something else; where no child can be forked, or it fails, the parent does the work.
"""
from __future__ import annotations

import dataclasses
import gc
import multiprocessing
import os
import signal
import sys
import threading
import time
from collections import deque
from contextlib import contextmanager
from dataclasses import dataclass
from multiprocessing.connection import wait
from pathlib import Path
from typing import Callable, Sequence

from ..symbolic import deadline
from ..checking.exact import Budget
from .grade import grade_submission
from .key import AnswerKey
from .results import SubmissionResult
from .submission import Submission, read_submission

DEFAULT_TIMEOUT = 20.0
GRACE = 5.0          # seconds past the deadline before a worker that did not stop is killed
WATCH = 0.5          # seconds between a worker's checks that its parent is alive


def default_workers() -> int:
    """The machine's cores available to this process."""
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except AttributeError:
        return max(1, os.cpu_count() or 1)


class _OverTime(BaseException):
    """A submission's deadline; a BaseException, so that no ``except Exception`` swallows it."""


def _stopped(display: str, read: list[Submission], why: str) -> SubmissionResult:
    """The result of a submission that was stopped: its id, name and notes if it had been read."""
    if not read or read[0].student is None:
        return SubmissionResult(display, None, error=why)
    s = read[0]
    return SubmissionResult(display, s.student, s.name, s.email, s.lms_id, notes=s.notes, error=why)


def overtime(seconds: float) -> str:
    return f"grading took longer than {seconds:g} s and was stopped"


def grade_one(key: AnswerKey, path: Path, display: str, exact: bool = True, seconds: float | None = None,
              on_read: Callable[[Submission], None] | None = None) -> SubmissionResult:
    """Read and grade one file within ``seconds`` (None: no deadline); never raises.

    ``on_read`` is told the submission as soon as it has been read (the id for a result
    that a kill might cut short). An unexpected failure becomes that submission's error.
    """
    read: list[Submission] = []

    def work() -> SubmissionResult:
        read.append(read_submission(path, display))
        if on_read is not None:
            on_read(read[0])
        return grade_submission(key, read[0], Budget(enabled=exact))

    try:
        if seconds and deadline.available():
            try:
                with deadline.deadline(seconds, _OverTime):
                    return work()
            except _OverTime:
                return _stopped(display, read, overtime(seconds))
        return work()
    except (RecursionError, MemoryError):
        return _stopped(display, read, "the submission is too large or too deeply nested to grade")
    except Exception as exc:  # a defect must not stop the batch; it is reported for that file
        return _stopped(display, read, f"internal error while grading ({type(exc).__name__})")


@dataclass
class _Task:
    index: int
    path: Path
    display: str
    exact: bool = True


def _watch_parent(parent: int) -> None:
    while True:
        time.sleep(WATCH)
        if os.getppid() != parent:
            os._exit(1)


def die_with_parent(parent: int) -> None:
    """Be killed when the parent dies: by the kernel where it can, by a watching thread anyway."""
    if sys.platform.startswith("linux"):
        try:
            import ctypes
            ctypes.CDLL(None, use_errno=True).prctl(1, signal.SIGKILL)   # PR_SET_PDEATHSIG
        except (OSError, AttributeError):
            pass
    if os.getppid() != parent:           # it died before the line above took effect
        os._exit(1)
    threading.Thread(target=_watch_parent, args=(parent,), daemon=True).start()


def quiet() -> None:
    """Standard input, output and error to the null device: nothing of the caller's is held open."""
    null = os.open(os.devnull, os.O_RDWR)
    for fd in (0, 1, 2):
        os.dup2(null, fd)
    os.close(null)


def child_signals() -> None:
    """A child's signals: Ctrl-C and a closed terminal (SIGINT, SIGHUP, which reach the whole process
    group) are the parent's to handle -- it stops its children --, SIGTERM ends the child."""
    for name in ("SIGINT", "SIGHUP"):
        if hasattr(signal, name):
            signal.signal(getattr(signal, name), signal.SIG_IGN)
    signal.signal(signal.SIGTERM, signal.SIG_DFL)


def _serve(conn, key: AnswerKey, parent: int, inherited: tuple, seconds: float) -> None:
    """A worker: grade tasks from the pipe until told to stop, or until the pipe ends."""
    for other in inherited:              # the parent's ends of pipes, inherited through fork
        other.close()
    die_with_parent(parent)
    quiet()
    child_signals()
    while True:
        try:
            task = conn.recv()
        except (EOFError, OSError):
            return
        if task is None:
            return

        def tell(submission: Submission, index=task.index) -> None:
            conn.send(("read", index, dataclasses.replace(submission, answers={})))
        result = grade_one(key, task.path, task.display, task.exact, seconds, on_read=tell)
        conn.send(("done", task.index, result))


class _Worker:
    def __init__(self, context, key: AnswerKey, seconds: float, others: Sequence["_Worker"]) -> None:
        self.conn, child = context.Pipe()
        forked = context.get_start_method() == "fork"
        inherited = tuple(w.conn for w in others) + (self.conn,) if forked else ()
        self.process = context.Process(target=_serve, args=(child, key, os.getpid(), inherited, seconds),
                                       daemon=True)
        self.process.start()
        child.close()
        self.task: _Task | None = None
        self.read: Submission | None = None
        self.started = 0.0

    def give(self, task: _Task) -> None:
        self.task, self.read, self.started = task, None, time.monotonic()
        self.conn.send(task)

    def stop(self, kill: bool = False) -> None:
        if kill:
            self.process.kill()
        else:
            try:
                self.conn.send(None)
            except OSError:
                pass
        self.process.join(timeout=2)
        if self.process.is_alive():
            self.process.kill()
            self.process.join()
        self.conn.close()


def fork_context():
    """multiprocessing's fork context where forking is safe (no other threads), else None."""
    if "fork" in multiprocessing.get_all_start_methods() and threading.active_count() == 1:
        return multiprocessing.get_context("fork")
    return None


def _context():
    """fork where it is safe, else spawn."""
    return fork_context() or multiprocessing.get_context("spawn")


def _background(conn, other, function: Callable, args: tuple, parent: int) -> None:
    """A forked child: compute ``function(*args)``, send it, and end (quietly, never after its parent).
    What it inherited is left out of its garbage collection, which would otherwise touch -- and so
    copy -- every page of the parent's memory."""
    gc.freeze()
    other.close()                        # the parent's end of the pipe
    die_with_parent(parent)
    quiet()
    child_signals()
    try:
        message = ("done", function(*args))
    except BaseException:                # the parent computes it itself
        message = ("failed", None)
    conn.send(message)
    conn.close()


@contextmanager
def in_background(function: Callable, *args, seconds: float = 60.0):
    """``function(*args)`` computed in a forked child while the block runs (a second core does it while
    this one does something else); the block gets a callable that returns the result.  Where no child
    can be forked safely, or the child fails or takes longer than ``seconds``, the callable computes
    it here instead.  The child is gone when the block ends, however it ends."""
    context, process, receive = fork_context(), None, None
    if context is not None:
        receive, send = context.Pipe(duplex=False)
        process = context.Process(target=_background, args=(send, receive, function, args, os.getpid()),
                                  daemon=True)
        try:
            process.start()
        except OSError:
            process = None
        send.close()

    def result():
        if process is not None:
            try:
                if receive.poll(seconds):
                    kind, value = receive.recv()
                    if kind == "done":
                        return value
            except (EOFError, OSError):
                pass
        return function(*args)
    try:
        yield result
    finally:
        if process is not None:
            process.kill()
            process.join()
        if receive is not None:
            receive.close()


def grade_files(key: AnswerKey, files: Sequence[tuple[Path, str]], *, workers: int | None = None,
                timeout: float = DEFAULT_TIMEOUT,
                progress: Callable[[SubmissionResult], None] | None = None) -> list[SubmissionResult]:
    """Grade ``files`` ((path, name shown)) with ``workers`` processes (0: in this process)."""
    workers = default_workers() if workers is None else workers
    tell = progress or (lambda result: None)
    if workers == 0 or not files:
        results = []
        for path, display in files:
            results.append(grade_one(key, path, display, seconds=timeout))
            tell(results[-1])
        return results
    return _Pool(key, min(workers, len(files)), timeout, tell).run(
        [_Task(i, path, display) for i, (path, display) in enumerate(files)])


class _Pool:
    def __init__(self, key: AnswerKey, size: int, timeout: float, tell) -> None:
        self.key, self.size, self.timeout, self.tell = key, size, timeout, tell
        self.context = _context()
        self.workers: list[_Worker] = []

    def _new_worker(self, instead: _Worker | None = None) -> _Worker:
        """A new worker (it closes the pipe ends of the others that fork hands it)."""
        return _Worker(self.context, self.key, self.timeout, [w for w in self.workers if w is not instead])

    def run(self, tasks: list[_Task]) -> list[SubmissionResult]:
        pending, results = deque(tasks), [None] * len(tasks)
        try:
            for _ in range(self.size):
                self.workers.append(self._new_worker())
            while any(r is None for r in results):
                self._step(pending, results)
        finally:
            for w in self.workers:
                w.stop(kill=w.task is not None)
        return results

    def _step(self, pending: deque, results: list) -> None:
        workers = self.workers
        for w in workers:
            if w.task is None and pending:
                w.give(pending.popleft())
        busy = {w.conn: w for w in workers if w.task is not None}
        for conn in wait(list(busy), timeout=0.05):
            w = busy[conn]
            try:
                kind, index, payload = conn.recv()
            except (EOFError, OSError):
                self._fail(w, "the grading process stopped unexpectedly", pending, results)
                continue
            if kind == "read":
                w.read = payload
                continue
            results[index], w.task = payload, None
            self.tell(payload)
        now = time.monotonic()
        for w in list(workers):
            if w.task is not None and now - w.started > self.timeout + GRACE:
                self._fail(w, overtime(self.timeout), pending, results)

    def _fail(self, worker: _Worker, why: str, pending: deque, results: list) -> None:
        """Kill and replace a worker; retry its task without exact checks once, else record ``why``."""
        task, read = worker.task, worker.read
        worker.stop(kill=True)
        if task.exact:
            pending.appendleft(_Task(task.index, task.path, task.display, exact=False))
        else:
            results[task.index] = _stopped(task.display, [read] if read else [], why)
            self.tell(results[task.index])
        self.workers[self.workers.index(worker)] = self._new_worker(instead=worker)
