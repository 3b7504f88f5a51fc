"""Grading many submissions: worker processes, a time limit per submission, and nothing lost.

The answer key is prepared once, in the parent, and handed to every worker.
Each worker reads and grades one submission at a time.  A submission that takes
longer than ``timeout`` seconds (a check that hangs in a way the in-process timer
cannot interrupt) has its worker killed and replaced; it is graded once more with
the numbers alone (no exact confirmations), and if that too runs out of time it
is reported as not graded.  A worker that dies is treated the same way.  Results
come back in the order of the files, whatever order the workers finish in.
"""
from __future__ import annotations

import multiprocessing
import os
import signal
import threading
import time
from collections import deque
from dataclasses import dataclass
from multiprocessing.connection import wait
from pathlib import Path
from typing import Callable, Sequence

from .checking import Budget
from .grade import grade_submission
from .key import AnswerKey
from .results import SubmissionResult
from .submission import read_submission

DEFAULT_TIMEOUT = 20.0


def default_workers() -> int:
    """The machine's cores available to this process."""
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except AttributeError:
        return max(1, os.cpu_count() or 1)


def grade_one(key: AnswerKey, path: Path, display: str, exact: bool = True) -> SubmissionResult:
    """Read and grade one file; an unexpected failure becomes that submission's error."""
    try:
        return grade_submission(key, read_submission(path, display), Budget(enabled=exact))
    except (RecursionError, MemoryError):
        return SubmissionResult(display, None, error="the submission is too large or too deeply nested to grade")
    except Exception as exc:  # a defect must not stop the batch; it is reported for that file
        return SubmissionResult(display, None, error=f"internal error while grading ({type(exc).__name__})")


@dataclass
class _Task:
    index: int
    path: Path
    display: str
    exact: bool = True


def _serve(conn, key: AnswerKey) -> None:
    """A worker: grade tasks from the pipe until told to stop."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    while True:
        task = conn.recv()
        if task is None:
            return
        conn.send((task.index, grade_one(key, task.path, task.display, task.exact)))


class _Worker:
    def __init__(self, context, key: AnswerKey) -> None:
        self.conn, child = context.Pipe()
        self.process = context.Process(target=_serve, args=(child, key), daemon=True)
        self.process.start()
        child.close()
        self.task: _Task | None = None
        self.started = 0.0

    def give(self, task: _Task) -> None:
        self.task, self.started = task, time.monotonic()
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


def _context():
    """fork where it is safe (no other threads), else spawn."""
    if "fork" in multiprocessing.get_all_start_methods() and threading.active_count() == 1:
        return multiprocessing.get_context("fork")
    return multiprocessing.get_context("spawn")


def grade_files(key: AnswerKey, files: Sequence[tuple[Path, str]], *, workers: int | None = None,
                timeout: float = DEFAULT_TIMEOUT,
                progress: Callable[[SubmissionResult], None] | None = None) -> list[SubmissionResult]:
    """Grade ``files`` ((path, name shown)) with ``workers`` processes (0: in this process)."""
    workers = default_workers() if workers is None else workers
    tell = progress or (lambda result: None)
    if workers == 0 or not files:
        results = []
        for path, display in files:
            results.append(grade_one(key, path, display))
            tell(results[-1])
        return results
    return _Pool(key, min(workers, len(files)), timeout, tell).run(
        [_Task(i, path, display) for i, (path, display) in enumerate(files)])


class _Pool:
    def __init__(self, key: AnswerKey, size: int, timeout: float, tell) -> None:
        self.key, self.size, self.timeout, self.tell = key, size, timeout, tell
        self.context = _context()

    def run(self, tasks: list[_Task]) -> list[SubmissionResult]:
        pending, results = deque(tasks), [None] * len(tasks)
        workers = [_Worker(self.context, self.key) for _ in range(self.size)]
        try:
            while any(r is None for r in results):
                for w in workers:
                    if w.task is None and pending:
                        w.give(pending.popleft())
                busy = {w.conn: w for w in workers if w.task is not None}
                for conn in wait(list(busy), timeout=0.05):
                    w = busy[conn]
                    try:
                        index, result = conn.recv()
                    except (EOFError, OSError):
                        workers[workers.index(w)] = self._fail(w, "the grading process stopped unexpectedly",
                                                               pending, results)
                        continue
                    results[index], w.task = result, None
                    self.tell(result)
                now = time.monotonic()
                for k, w in enumerate(workers):
                    if w.task is not None and now - w.started > self.timeout:
                        workers[k] = self._fail(w, f"grading took longer than {self.timeout:g} s and was stopped",
                                                pending, results)
        finally:
            for w in workers:
                w.stop(kill=w.task is not None)
        return results

    def _fail(self, worker: _Worker, why: str, pending: deque, results: list) -> _Worker:
        """Kill a worker; retry its task without exact checks once, else record ``why``."""
        task = worker.task
        worker.stop(kill=True)
        if task.exact:
            pending.appendleft(_Task(task.index, task.path, task.display, exact=False))
        else:
            results[task.index] = SubmissionResult(task.display, None, error=why)
            self.tell(results[task.index])
        return _Worker(self.context, self.key)
