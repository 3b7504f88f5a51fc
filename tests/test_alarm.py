"""Deadlines by timer signal: an expiry that Python discards is followed by another."""
import time

import pytest

from kinsolve.alarm import available, deadline


class Late(Exception):
    pass


class SlowFinalizer:
    def __del__(self):
        end = time.monotonic() + 0.2
        while time.monotonic() < end:     # the first expiry lands here, and Python discards it
            pass


@pytest.mark.filterwarnings("ignore::pytest.PytestUnraisableExceptionWarning")
def test_an_expiry_lost_in_a_finalizer_is_followed_by_another():
    start = time.monotonic()
    with pytest.raises(Late):
        with deadline(0.05, Late):
            SlowFinalizer()              # dropped at once: its __del__ runs now
            while time.monotonic() - start < 5:
                pass
    assert time.monotonic() - start < 1


def test_nothing_fires_after_the_block():
    with deadline(0.01, Late):
        pass
    time.sleep(0.15)                     # a stray expiry would raise Late here
    assert available()


def test_a_block_that_ends_in_time_is_not_interrupted_and_deadlines_do_not_nest():
    with deadline(1, Late):
        assert not available()           # a second deadline would cancel this one's timer
        total = sum(range(1000))
    assert total == 499500 and available()
