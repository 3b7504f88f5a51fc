"""A deadline for a computation: a timer signal that raises an exception in the main thread.

Used by the simplifier's time budget and by grading's exact checks. Python discards an
exception raised by a signal handler while a finalizer runs (``__del__``, a generator's
``close``, a weakref callback -- the garbage collector can start one anywhere), so a single
timer expiry can be lost and the computation run on without limit. The timer therefore
fires again every 50 ms until the block ends.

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

import signal
import threading
from contextlib import contextmanager

REPEAT = 0.05   # seconds between expiries once the deadline has passed


def available() -> bool:
    """Whether :func:`deadline` can work here: ``setitimer``, the main thread, no deadline running."""
    return (hasattr(signal, "setitimer") and threading.current_thread() is threading.main_thread()
            and signal.getitimer(signal.ITIMER_REAL)[0] == 0)


@contextmanager
def deadline(seconds: float, error: type[BaseException]):
    """Raise ``error`` inside this block once ``seconds`` have passed (check :func:`available` first)."""
    armed = [True]

    def interrupt(signum, frame):
        if armed[0]:
            raise error()

    previous = signal.signal(signal.SIGALRM, interrupt)
    try:                                 # an expiry right after arming still finds the finally below
        signal.setitimer(signal.ITIMER_REAL, max(seconds, 1e-6), REPEAT)   # 0 would mean no timer
        yield
    finally:
        armed[0] = False                 # first, so that a late expiry raises nothing
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, previous)
