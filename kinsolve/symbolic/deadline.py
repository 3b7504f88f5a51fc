"""Deadlines for a computation: a timer signal that raises an exception in the main thread.

Used by the command-line time limit, the simplifier's time budget, grading's budget per
submission and its exact checks, and the singularity analysis's symbolic parts, which give way
to the numbers when their :class:`Allowance` runs out. Deadlines nest: an inner block (one simplification) may
have its own, shorter or longer, deadline inside an outer one (the whole command); the
timer is always set for the soonest, and when several have passed the outermost one's
exception is raised, so that an inner handler (``except`` of the simplifier) cannot
swallow the end of the outer block.

Python discards an exception raised by a signal handler while a finalizer runs (``__del__``,
a generator's ``close``, a weakref callback -- the garbage collector can start one anywhere),
so a single timer expiry can be lost and the computation run on without limit. The timer
therefore fires again every 50 ms until the block ends. The handler never raises while this
module's own bookkeeping runs (entering or leaving a block), nor while the garbage collector
runs (its callbacks -- a profiler's, a test framework's -- would report the exception as
unraisable, or pass it on from a place no block expects); it tries again 1 ms later.

>>> class Late(Exception): pass
>>> import time
>>> try:
...     with deadline(0.05, Late):
...         while True:
...             time.sleep(0.01)
... except Late:
...     print("interrupted")
interrupted
"""
from __future__ import annotations

import gc
import signal
import threading
import time
from dataclasses import dataclass

REPEAT = 0.05   # seconds between expiries once the deadline has passed


class _Entry:
    __slots__ = ("end", "error", "open")

    def __init__(self, end: float, error: type[BaseException]) -> None:
        self.end, self.error, self.open = end, error, True


_active: list[_Entry] = []     # the deadlines of the blocks being run, outermost first (main thread)
_previous: list = []           # the SIGALRM handler to restore when the outermost block ends


def available() -> bool:
    """Whether :func:`deadline` can work here: ``setitimer``, the main thread, and the timer
    free or already ours (someone else's running timer is never overridden)."""
    return (hasattr(signal, "setitimer") and threading.current_thread() is threading.main_thread()
            and (bool(_active) or signal.getitimer(signal.ITIMER_REAL)[0] == 0))


def _arm() -> None:
    """Set the timer for the soonest open deadline."""
    ends = [e.end for e in _active if e.open]
    if ends:
        signal.setitimer(signal.ITIMER_REAL, max(min(ends) - time.monotonic(), 1e-6), REPEAT)


_collecting = [False]           # the garbage collector is running (its callbacks with it)


def _gc_start(phase: str, info) -> None:
    if phase == "start":
        _collecting[0] = True


def _gc_stop(phase: str, info) -> None:
    if phase == "stop":
        _collecting[0] = False


def _interrupt(signum, frame) -> None:
    now = time.monotonic()
    due = next((e for e in _active if e.open and now >= e.end), None)   # outermost first: it wins
    if due is None:
        _arm()                           # early (timer and clock differ slightly): wait for the rest
    elif _collecting[0] or frame is not None and frame.f_code.co_filename == __file__:
        signal.setitimer(signal.ITIMER_REAL, 0.001, REPEAT)   # inside enter/exit or a collection: in 1 ms
    else:
        raise due.error()


class deadline:
    """Raise ``error`` inside this block once ``seconds`` have passed (check :func:`available` first)."""

    def __init__(self, seconds: float, error: type[BaseException]) -> None:
        self.seconds, self.error = seconds, error
        self.entry: _Entry | None = None

    def __enter__(self) -> "deadline":
        if _gc_start not in gc.callbacks:       # around every other callback: the first at the start,
            gc.callbacks.insert(0, _gc_start)   # the last at the stop
        if gc.callbacks[-1] is not _gc_stop:
            if _gc_stop in gc.callbacks:
                gc.callbacks.remove(_gc_stop)
            gc.callbacks.append(_gc_stop)
        if not _active:
            _previous.append(signal.signal(signal.SIGALRM, _interrupt))
        self.entry = _Entry(time.monotonic() + max(self.seconds, 0.0), self.error)
        _active.append(self.entry)
        _arm()
        now = time.monotonic()
        due = next((e for e in _active if now >= e.end), None)
        if due is not None:              # already over (a zero budget, or an outer one ran out)
            self.__exit__()
            raise due.error()
        return self

    def __exit__(self, *exc) -> bool:
        self.entry.open = False          # first, so that a late expiry raises nothing for it
        _active.remove(self.entry)
        if _active:
            _arm()
        else:
            signal.setitimer(signal.ITIMER_REAL, 0)
            signal.signal(signal.SIGALRM, _previous.pop())
        return False


class _TooLong(Exception):
    """Raised by :func:`attempt`'s deadline; never leaves it."""


def remaining() -> float | None:
    """Seconds until the soonest open deadline passes (0 when one has), None outside every block."""
    ends = [e.end for e in _active if e.open]
    return max(min(ends) - time.monotonic(), 0.0) if ends else None


def attempt(seconds: float, function, *args):
    """``function(*args)``, or None when it does not finish within ``seconds``; where no timer
    can be set (:func:`available` is false) it runs to the end.

    >>> attempt(5.0, sum, (1, 2))
    3
    """
    return _within(seconds, function, *args)[1]


def _within(seconds: float, function, *args) -> tuple[bool, object]:
    """(True, ``function(*args)``), or (False, None) when it does not finish within ``seconds``
    (where no timer can be set it runs to the end)."""
    if not available():
        return True, function(*args)
    try:
        with deadline(seconds, _TooLong):
            return True, function(*args)
    except _TooLong:
        return False, None


@dataclass(frozen=True)
class Allowance:
    """Time for the parts of a computation that may be given up: each :meth:`attempt` may take
    ``per_call`` seconds, all of them together last until ``end`` (a :func:`time.monotonic`
    time), and none more than ``SHARE`` of what an enclosing deadline (the command's time
    limit) leaves, so that what is done instead still has time to run.

    >>> a = Allowance.starting(5.0, per_call=1.0)
    >>> a.attempt(sum, (1, 2))
    (True, 3)
    >>> Allowance.starting(0.0, per_call=1.0).attempt(sum, (1, 2))
    (False, None)
    """

    end: float
    per_call: float

    SHARE = 0.5

    @classmethod
    def starting(cls, total: float, per_call: float) -> "Allowance":
        return cls(time.monotonic() + total, per_call)

    def seconds(self) -> float:
        """The time the next attempt may take (0: none left)."""
        left = min(self.per_call, self.end - time.monotonic())
        outer = remaining()
        return max(0.0, left if outer is None else min(left, self.SHARE * outer))

    def attempt(self, function, *args) -> tuple[bool, object]:
        """(True, ``function(*args)``), or (False, None) when it did not finish in time or no
        time was left. Where no timer can be set (:func:`available` is false) it runs to the end."""
        budget = self.seconds()
        if budget <= 0 and available():
            return False, None
        return _within(budget, function, *args)
