"""Writing a grading run's files: the whole set replaces the previous one, or nothing does.

A run's outputs (``grades.csv``, ``summary.md``, ``summary.csv``, the pictures, ``feedback/``) belong
together: new feedback beside an old gradebook would look current and be wrong. So the
new set is first written in full into ``.kinsolve-staging/`` inside the output folder;
only then is a marker written there (the set is complete) and the files are moved into
place, each by an atomic ``os.replace``, with SIGINT, SIGTERM and SIGHUP held back until
the last one is in place. An interruption while the set is being written leaves the
previous outputs as they were (the next run removes the half-written staging folder);
a kill in the moment of moving (only SIGKILL or a power cut can do that) leaves the
marker, and the next run into the folder completes the move before anything else.
``feedback/`` belongs to the run: Markdown files there that this run did not write
(students no longer in the folder) are removed, so re-running over the same submissions
gives the same files; so are temporary files an older, interrupted write left behind.
One run at a time writes to a folder: :func:`claimed` takes the folder -- created if need be,
locked (``flock``, where the system has it) and checked to be writable -- before the answer
key is prepared, and holds it until the set is in place, so that a second run into it, or
a folder that cannot be written, stops at once rather than after grading the course.
"""
from __future__ import annotations

import os
import shutil
import signal
from contextlib import contextmanager, suppress
from dataclasses import dataclass
from pathlib import Path
from typing import IO, Iterator, Mapping

from ..errors import GradingError
from ..io.files import TEMPORARY_RE, new_file_mode, probe_writable, write_atomic

STAGING = ".kinsolve-staging"
COMPLETE = ".complete"           # in the staging folder: the list of the set's files
LOCK = ".kinsolve-lock"
HELD = tuple(getattr(signal, name) for name in ("SIGINT", "SIGTERM", "SIGHUP") if hasattr(signal, name))


def _cannot(folder: Path, exc: OSError) -> GradingError:
    return GradingError(f"cannot write the results to {folder}: {exc.strerror or exc}")


@contextmanager
def _locked(handle: IO, folder: Path) -> Iterator[None]:
    """The folder's lock (``handle``: its lock file, open), released when the block ends -- also for the
    processes forked meanwhile, which share the open file."""
    try:
        import fcntl
    except ImportError:                  # no flock here: runs into one folder are not kept apart
        yield
        return
    try:
        fcntl.flock(handle, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except OSError:
        raise GradingError(f"another grading run is writing to {folder}; wait for it to finish") from None
    try:
        yield
    finally:
        fcntl.flock(handle, fcntl.LOCK_UN)


@contextmanager
def _signals_held():
    """SIGINT, SIGTERM and SIGHUP wait until the block ends (then they act as usual)."""
    if not hasattr(signal, "pthread_sigmask"):
        yield
        return
    previous = signal.pthread_sigmask(signal.SIG_BLOCK, HELD)
    try:
        yield
    finally:
        signal.pthread_sigmask(signal.SIG_SETMASK, previous)


def _stage(staging: Path, files: Mapping[str, str | bytes]) -> None:
    """The whole new set in the staging folder, then the marker that says it is complete."""
    mode = new_file_mode()
    for relative, data in sorted(files.items()):
        path = staging / relative
        path.parent.mkdir(parents=True, exist_ok=True)
        with open(path, "wb") as out:
            out.write(data.encode("utf-8") if isinstance(data, str) else data)
        os.chmod(path, mode)
    write_atomic(staging / COMPLETE, "".join(f"{relative}\n" for relative in sorted(files)))


def _order(relative: str) -> tuple:
    """Feedback first, the summary next, the gradebook last (what is imported changes last)."""
    return (relative == "grades.csv", not relative.startswith("feedback/"), relative)


def _commit(folder: Path, staging: Path, owned: str) -> None:
    """Move a complete staged set into place, prune stale feedback, remove the staging folder."""
    names = (staging / COMPLETE).read_text(encoding="utf-8").splitlines()
    with _signals_held():
        for relative in sorted(names, key=_order):
            source = staging / relative
            if source.exists():          # not yet moved (a completed move is not repeated)
                (folder / relative).parent.mkdir(parents=True, exist_ok=True)
                os.replace(source, folder / relative)
        mine, keep = folder / owned, {folder / r for r in names}
        if mine.is_dir():
            for stale in sorted(mine.rglob("*.md")):
                if stale not in keep and stale.is_file() and not stale.is_symlink():
                    stale.unlink()
        shutil.rmtree(staging)


def _clean(folder: Path, owned: str) -> bool:
    """Finish or discard what an interrupted run left; True if it had to finish a move."""
    staging, finished = folder / STAGING, False
    if staging.is_dir() and not staging.is_symlink():
        if (staging / COMPLETE).is_file():
            _commit(folder, staging, owned)
            finished = True
        else:
            shutil.rmtree(staging)
    mine = folder / owned
    for place in (folder, *((mine, *mine.rglob("*")) if mine.is_dir() and not mine.is_symlink() else ())):
        if place.is_dir() and not place.is_symlink():
            for leftover in place.iterdir():
                if TEMPORARY_RE.fullmatch(leftover.name) and leftover.is_file() and not leftover.is_symlink():
                    leftover.unlink()
    return finished


@dataclass(frozen=True)
class Claim:
    """An output folder this run holds (:func:`claimed`)."""

    folder: Path
    owned: str = "feedback"

    def write(self, files: Mapping[str, str | bytes]) -> bool:
        """Replace the outputs in the folder by ``files`` (relative path -> text, written as UTF-8, or
        bytes), as one set.

        Returns True when an earlier run had been interrupted while moving its outputs into
        place and this call completed that first.
        """
        folder, owned = self.folder, self.owned
        try:
            finished = _clean(folder, owned)
            staging = folder / STAGING
            try:
                _stage(staging, files)
            except BaseException:
                shutil.rmtree(staging, ignore_errors=True)
                raise
            _commit(folder, staging, owned)
            return finished
        except OSError as exc:
            raise _cannot(folder, exc) from None


def _probe(folder: Path, owned: str) -> None:
    """A file created and removed in the folder (where the staging folder goes) and in every folder of
    ``owned`` that files will be moved into."""
    mine = folder / owned
    inner = [mine, *(p for p in mine.rglob("*") if p.is_dir())] if mine.is_dir() and not mine.is_symlink() else []
    for place in (folder, *inner):
        probe_writable(place)


@contextmanager
def claimed(folder: Path, owned: str = "feedback") -> Iterator[Claim]:
    """The output folder, held for one run: created if need be, locked and checked writable
    (:func:`_probe`) at once -- a GradingError if another run holds it or it cannot be written --
    and held until the block ends. A folder this run created and left empty is removed again."""
    created = not os.path.lexists(folder)
    try:
        folder.mkdir(parents=True, exist_ok=True)
        handle = open(folder / LOCK, "a")
    except OSError as exc:
        raise _cannot(folder, exc) from None
    with handle, _locked(handle, folder):
        try:
            _probe(folder, owned)
        except OSError as exc:
            raise _cannot(folder, exc) from None
        try:
            yield Claim(folder, owned)
        finally:
            with suppress(OSError):
                if created and [p.name for p in folder.iterdir()] == [LOCK]:
                    os.unlink(folder / LOCK)        # while the lock is still held
                    folder.rmdir()


def write_outputs(folder: Path, files: Mapping[str, str | bytes], owned: str = "feedback") -> bool:
    """:meth:`Claim.write` into a folder claimed for just this (:func:`claimed`)."""
    with claimed(folder, owned) as claim:
        return claim.write(files)
