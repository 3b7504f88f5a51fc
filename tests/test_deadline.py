"""Deadlines by timer signal: an expiry that Python discards is followed by another; deadlines nest."""
import time

import pytest

from kinsolve.symbolic.deadline import available, deadline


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


def test_a_block_that_ends_in_time_is_not_interrupted():
    with deadline(1, Late):
        total = sum(range(1000))
    assert total == 499500 and available()


class Outer(Exception):
    pass


def _spin(seconds: float) -> None:
    end = time.monotonic() + seconds
    while time.monotonic() < end:
        pass


def test_deadlines_nest_and_the_inner_one_ends_first():
    with deadline(2, Outer):
        assert available()               # nesting is allowed inside our own deadline
        start = time.monotonic()
        with pytest.raises(Late):
            with deadline(0.05, Late):
                _spin(5)
        assert time.monotonic() - start < 1
        _spin(0.2)                       # the outer deadline is still armed, and not yet due
    assert available()


def test_an_outer_deadline_that_passes_inside_an_inner_block_wins():
    start = time.monotonic()
    with pytest.raises(Outer):
        with deadline(0.1, Outer):
            try:
                with deadline(30, Late):
                    _spin(5)
            except Late:                 # an inner handler cannot swallow the outer deadline
                pytest.fail("the inner deadline fired")
    assert time.monotonic() - start < 1
    time.sleep(0.15)                     # nothing left armed
    assert available()


def test_an_outer_deadline_caught_inside_fires_again():
    start = time.monotonic()
    with pytest.raises(Outer):
        with deadline(0.05, Outer):
            try:
                _spin(5)
            except Outer:                # swallowed once: the timer repeats every 50 ms
                _spin(5)
    assert time.monotonic() - start < 1


def test_someone_elses_timer_is_left_alone():
    import signal
    signal.setitimer(signal.ITIMER_REAL, 100)
    try:
        assert not available()
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
    assert available()


def test_an_allowance_gives_each_part_its_time_and_all_of_them_their_total():
    from kinsolve.symbolic.deadline import Allowance
    allowance = Allowance.starting(0.3, per_call=0.2)
    start = time.monotonic()
    assert allowance.attempt(_spin, 5) == (False, None)           # stopped after its 0.2 s
    assert 0.15 < time.monotonic() - start < 0.5
    assert allowance.attempt(_spin, 5) == (False, None)           # the 0.1 s that were left
    assert allowance.attempt(sum, (1, 2)) == (False, None)        # none left: not even tried
    assert time.monotonic() - start < 0.6 and available()


def test_an_allowance_leaves_half_of_an_enclosing_deadline_to_what_follows():
    from kinsolve.symbolic.deadline import Allowance, remaining
    with deadline(1.0, Outer):
        left = remaining()
        assert 0.9 < left <= 1.0
        start = time.monotonic()
        assert Allowance.starting(10, per_call=10).attempt(_spin, 5) == (False, None)
        assert time.monotonic() - start < 0.6                    # half of the second left, not ten
        _spin(0.2)                                               # the enclosing deadline still holds
    assert remaining() is None


def test_a_deadline_never_fires_inside_the_garbage_collector_and_fires_right_after():
    """A callback of the garbage collector (a profiler's, a test framework's) that runs past the deadline
    is not interrupted -- an exception there would be unraisable, or surface from a place no block
    expects -- and the block is stopped as soon as the collection is over."""
    import gc
    import time as _time
    from kinsolve.symbolic.deadline import deadline as _deadline

    class Late(Exception):
        pass

    finished = []

    def slow_callback(phase, info):
        if phase == "start":
            _time.sleep(0.15)
            finished.append(True)

    gc.callbacks.append(slow_callback)
    try:
        start = _time.monotonic()
        try:
            with _deadline(0.02, Late):
                gc.collect()
                while True:
                    _time.sleep(0.005)
        except Late:
            pass
        assert finished == [True] and _time.monotonic() - start < 1.0
    finally:
        gc.callbacks.remove(slow_callback)
