"""One grading run from the command line: sheet -> key -> graded submissions -> files and terminal.

The data flows one way: the sheet and its problems are loaded and solved once
(:func:`.key.prepare`), the submissions are graded in worker processes
(:mod:`.runner`), and the results are rendered (:mod:`.export`, :mod:`.feedback`,
:mod:`.summary`, :mod:`.terminal`) and written by :mod:`.output` alone.
"""
from __future__ import annotations

import signal
import threading
from contextlib import ExitStack, contextmanager
from pathlib import Path

from rich.console import Console
from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn, TimeRemainingColumn

from ..errors import InputError, KinsolveError
from ..io.classlist import read_class_list
from ..present.ascii import console as output_console
from ..present.escape import terminal_text
from ..solvers.timelimit import DEFAULT_SECONDS
from .analytics import analyse
from .export import LMS, gradebook, grades_csv
from .feedback import feedback_files
from .histogram import score_pictures
from .key import AnswerKey
from .copies import with_copies
from .variants import VariantKeys, prepare_keys
from .output import claimed
from .results import CourseResult
from .roster import with_class_list
from .runner import grade_files, in_background
from .sheet import load_sheet
from .submission import find_submissions
from .summary import summary_csv, summary_markdown
from .terminal import course_overview, student_view


FEEDBACK = ("with-key", "without-key")


def outputs(key: AnswerKey | VariantKeys, course: CourseResult, lms: str, with_key: bool = True) -> dict[str, str | bytes]:
    """Every file of a run: relative path -> text (or bytes, for the PNG picture).  The histogram is
    drawn in a child process meanwhile, where one can be forked (matplotlib's import is most of it)."""
    sheet = key.sheet
    key = key.base if isinstance(key, VariantKeys) else key     # the items, aggregated across the variants
    with in_background(score_pictures, sheet, course) as pictures:
        analysis = analyse(key, course)
        files: dict[str, str | bytes] = {
            "grades.csv": grades_csv(sheet, course, lms),
            "summary.md": summary_markdown(sheet, course, analysis, gradebook(sheet, course, lms)),
            "summary.csv": summary_csv(analysis)}
        files.update({f"feedback/{name}": text for name, text in feedback_files(sheet, course, with_key).items()})
        files.update(pictures())
    return files


def collect(submissions: Path) -> tuple[list[tuple[Path, str]], list[str]]:
    """The submission files to grade ((path, name shown)) and the other files of the folder."""
    if submissions.is_dir():
        return find_submissions(submissions)
    if submissions.exists() or submissions.is_symlink():
        return [(submissions, submissions.name)], []
    raise InputError("no such file or folder", file=str(submissions))


def _grade(key, files, workers, timeout, console: Console, show_progress: bool):
    if not show_progress:
        return grade_files(key, files, workers=workers, timeout=timeout)
    columns = (TextColumn("grading"), BarColumn(), MofNCompleteColumn(), TimeElapsedColumn(), TextColumn("eta"),
               TimeRemainingColumn())
    with Progress(*columns, console=console, auto_refresh=False, transient=True) as progress:
        task = progress.add_task("grading", total=len(files))

        def advance(result) -> None:
            progress.advance(task)
            progress.refresh()
        return grade_files(key, files, workers=workers, timeout=timeout, progress=advance)


def _interrupt(signum, frame) -> None:
    raise KeyboardInterrupt


STOPPING = tuple(getattr(signal, name) for name in ("SIGTERM", "SIGHUP") if hasattr(signal, name))


@contextmanager
def _terminate_as_interrupt():
    """SIGTERM and SIGHUP (the terminal closed) stop a run the way Ctrl-C does: workers stopped,
    nothing half written, exit status 130."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    previous = {number: signal.signal(number, _interrupt) for number in STOPPING}
    try:
        yield
    finally:
        for number, handler in previous.items():
            signal.signal(number, handler)


def run(sheet_path: Path, submissions: Path, out: Path | None, *, lms: str = "moodle", workers: int | None = None,
        timeout: float = 20.0, key_timeout: float = DEFAULT_SECONDS, no_color: bool = False,
        robots: Path | None = None, class_list: Path | None = None, feedback: str = "with-key") -> int:
    """The whole run; returns the exit status (messages for bad input go to stderr); ``robots``: the
    file of ``--robots``; ``class_list``: the file of ``--class-list``; ``feedback``: ``with-key`` or
    ``without-key`` (what the students read names no expected value)."""
    console = output_console(no_color)          # NO_COLOR, FORCE_COLOR; ASCII where stdout cannot encode symbols
    errors = output_console(no_color, stderr=True, soft_wrap=True)
    finished_earlier = False
    try:
        with _terminate_as_interrupt(), ExitStack() as held:
            if lms not in LMS:
                raise InputError(f"expected one of {', '.join(LMS)}, got {lms!r}", field="--lms")
            if feedback not in FEEDBACK:
                raise InputError(f"expected one of {', '.join(FEEDBACK)}, got {feedback!r}", field="--feedback")
            with_key = feedback == "with-key"
            files, skipped = collect(submissions)
            sheet = load_sheet(sheet_path, robots)
            roster = None if class_list is None else read_class_list(
                class_list, moodle_identifier=sheet.export.moodle_identifier,
                canvas_identifier=sheet.export.canvas_identifier)
            claim = held.enter_context(claimed(out)) if out is not None else None   # until it is written
            key = prepare_keys(sheet, key_timeout)
            single = not submissions.is_dir()
            results = _grade(key, files, workers, timeout, errors,
                             show_progress=errors.is_terminal and not single and len(files) > 1)
            course = CourseResult(tuple(results), tuple(skipped))
            if roster is not None:
                course = with_class_list(course, roster)
            if isinstance(key, VariantKeys):
                course = with_copies(key, course, roster)
            if claim is not None:
                finished_earlier = claim.write(outputs(key, course, lms, with_key))
    except KinsolveError as exc:
        errors.print(f"error: {terminal_text(exc.message())}", markup=False)
        return exc.exit_code
    if finished_earlier:
        errors.print(terminal_text(f"note: an earlier run into {out} was interrupted while it replaced its "
                                   "outputs; that was completed before this run's outputs were written"),
                     markup=False)
    if single:
        console.print(student_view(sheet, course.results[0], with_key))
        return 2 if course.results[0].error is not None else 0
    if not files:
        errors.print(terminal_text(f"note: no .yaml, .yml or .json files in {submissions}"), markup=False)
    console.print(course_overview(sheet, course, gradebook(sheet, course, lms).left_out))
    for file, student, other in course.copies:
        console.print(terminal_text(f"note: {file} ({student}) matches the variant of student {other}: a hint to "
                                    "look at, the points are unchanged"), markup=False)
    if out is not None:
        console.print(terminal_text(f"wrote {out / 'grades.csv'} ({lms}), {out / 'summary.md'}, "
                                    f"{out / 'summary.csv'}, the score histogram and "
                                    f"{len(feedback_files(sheet, course))} feedback file(s) in {out / 'feedback'}"),
                      markup=False)
    else:
        console.print("(no -o/--output folder given: nothing was written)", markup=False)
    return 0
