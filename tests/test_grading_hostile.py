"""Hostile and broken submissions: nothing is executed or written, every case gets a message,
and each run stays within its limits while the rest of the batch is graded."""
from __future__ import annotations

import builtins
import json
import multiprocessing
import os
import signal
import subprocess
import sys
import time
from functools import lru_cache

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from kinsolve.grading import runner as runner_module
from kinsolve.checking.exact import Budget
from kinsolve.grading.grade import grade_submission
from kinsolve.grading.key import prepare
from kinsolve.grading.results import STATUSES, CourseResult
from kinsolve.grading.runner import grade_files
from kinsolve.grading.sheet import load_sheet
from kinsolve.grading.submission import Submission, find_submissions, parse_submission, read_submission
from tests.conftest import ROOT


@lru_cache(maxsize=1)
def key():
    return prepare(load_sheet(ROOT / "sheets" / "sheet03.yaml"))


def grade_answer(value, item: str = "n_3", problem: str = "p1", budget: Budget | None = None):
    submission = Submission("x.json", "x", answers={problem: {item: value}})
    return next(i for i in grade_submission(key(), submission, budget).items if i.item == item)


HOSTILE = [
    ("__import__('os').system('touch {pwned}')", "syntax"),
    ("__import__", "bad_name"),
    ("().__class__.__bases__[0].__subclasses__()", "syntax"),
    ("c4.__class__", "syntax"),
    ("s4[0]", "syntax"),
    ("'__gl' + 'obals__'", "syntax"),
    ("eval(s4)", "not_callable"),
    ("open(s4)", "not_callable"),
    ("globals()", "not_callable"),
    ("lambda: 1", "syntax"),
    ("[x for x in s4]", "syntax"),
    ("9**9**9**9", "too_large"),
    ("((9**9)**9999)**9999", "too_large"),
    ("exp(log(9)*10^10)", "too_large"),
    ("c4^100000", "too_large"),
    ("1e99999", "too_large"),
    ("(" * 60 + "1" + ")" * 60, "too_deep"),
    ("-" * 60 + "1", "too_deep"),
    ("sin(" * 60 + "1" + ")" * 60, "too_deep"),
    ("1+" * 700 + "1", "too_big"),
    ("s4*" * 1500 + "1", "too_long"),
    ("c4" * 600_000, "too_long"),
    ("1/0", "division_by_zero"),
    ("log(0)", "not_finite"),
    ("7\x00", "syntax"),
    ("\u200b7", "syntax"),
    ("s4 if c4 else 1", "syntax"),
]


@pytest.mark.parametrize("template, reason", HOSTILE, ids=[repr(t[:24]) for t, _ in HOSTILE])
def test_hostile_expressions_are_refused_with_a_message(template, reason, tmp_path, monkeypatch):
    pwned = tmp_path / "pwned"
    text = template.replace("{pwned}", str(pwned))
    grade_answer(["7*c4", "7*s4", "8"])      # every module loaded before the builtins are taken away
    start = time.perf_counter()
    with monkeypatch.context() as patch:
        for name in ("eval", "exec", "compile"):
            patch.setattr(builtins, name, _forbidden)
        item = grade_answer([text, "7*s4", "8 + 6*sqrt(2)*c4"])
    assert time.perf_counter() - start < 2.0
    assert item.status == "invalid" and item.points == 0
    assert item.code == reason, item.detail
    assert item.detail.startswith("x: ") and "\n" not in item.detail and len(item.detail) < 300
    assert list(tmp_path.iterdir()) == []


def _forbidden(*args, **kwargs):
    raise AssertionError("eval/exec/compile called while grading")


@pytest.mark.parametrize("value, fragment", [
    (None, "expected a number or a formula"), (True, "expected a number or a formula"),
    ({"a": 1}, "expected a number or a formula"), ([], "an empty list"), ([[1, 2], [3]], "different lengths"),
    ([1, [2]], "mixes entries and lists"), (list(range(101)), "more than 100 entries"),
    ([1, 2], "expected a vector of 3 entries, got a vector of 2 entries"),
    ([[1, 2, 3]] * 3, "expected a vector of 3 entries, got a 3x3 matrix"),
    ([float("inf"), 0, 0], "not finite"),
])
def test_values_of_the_wrong_kind_are_refused(value, fragment):
    item = grade_answer(value)
    assert item.status == "invalid" and fragment in item.detail


def _bomb(power: int) -> str:
    """Zero at every point, but the exact test would expand two powers of 8 terms."""
    x = "+".join(f"s{j} + c{j}" for j in (1, 2, 3, 4))
    y = x.replace("c1", "c1*(s1^2 + c1^2)")          # the same function, another expression
    return f"(({x})/8)^{power} - (({y})/8)^{power}"


def test_a_slow_exact_check_of_an_ordinary_formula_is_interrupted_and_the_numbers_decide():
    """A trigonometric polynomial (powers up to 12) that the exact test has no time for: the numeric
    verdict stands, marked as not confirmed exactly."""
    start = time.perf_counter()
    item = grade_answer(["7*c4", "7*s4", f"8 + 6*sqrt(2)*c4 + {_bomb(12)}"], budget=Budget(per_check=0.05, total=1))
    assert time.perf_counter() - start < 5
    assert (item.status, item.code) == ("correct", "unconfirmed")


def test_a_power_above_twelve_that_the_exact_test_has_no_time_for_is_for_a_person():
    """Zero at every point too, but a 40th power is a way to make the exact test give up: not credit."""
    start = time.perf_counter()
    item = grade_answer(["7*c4", "7*s4", f"8 + 6*sqrt(2)*c4 + {_bomb(40)}"], budget=Budget(per_check=0.3, total=1))
    assert time.perf_counter() - start < 5
    assert (item.status, item.code) == ("review", "unsettled") and "a power above 12" in item.detail


# --- hostile and broken files -------------------------------------------------------------------

def _files(folder):
    good = {"student": "ok1", "answers": {"p1": {"tool_force": [0, 6, 0]}}}
    return {
        "ok1.yaml": json.dumps(good).encode(),
        "binary.yaml": os.urandom(64) + b"\x00\x01",
        "huge.yaml": b"student: big\nanswers: {}\n#" + b"x" * 300_000,
        "deep.yaml": b"student: d\nanswers: " + b"[" * 20_000 + b"]" * 20_000,
        "alias-bomb.yaml": b"a: &a [1, 1, 1]\nb: &b [*a, *a, *a]\nc: [*b, *b, *b]\nstudent: e\n",
        "python-tag.yml": b"student: !!python/object/apply:os.system ['touch " + str(folder / "pwned").encode() + b"']\n",
        "deep.json": b'{"student": "j", "answers": ' + b"[" * 100_000 + b"]" * 100_000 + b"}",
        "dupkey.json": b'{"student": "k", "student": "k2", "answers": {}}',
        "bignum.json": b'{"student": "n", "answers": {"p1": {"n_3": [' + b"9" * 5000 + b', 0, 0]}}}',
        "traversal.yaml": b"student: ../../etc/passwd\nanswers: {}\n",
        "long-id.yaml": b"student: " + b"a" * 100 + b"\nanswers: {}\n",
        "no-id.yaml": b"answers: {}\n",
        "list.yaml": b"- student: x\n",
        "answers-list.yaml": b"student: l\nanswers: [1, 2]\n",
        "whitespace.yaml": b"  \n\n\t\n",
        "bom.yaml": "\ufeffstudent: bom\nanswers: {p1: {tool_force: [0, 6, 0]}}\n".encode(),
        "octal-id.yaml": b"student: 0123\nanswers: {}\n",
    }


EXPECTED_ERRORS = {
    "binary.yaml": "binary", "huge.yaml": "larger than", "deep.yaml": "nested too deeply",
    "alias-bomb.yaml": "aliases", "python-tag.yml": "python/object/apply", "deep.json": "nested too deeply",
    "dupkey.json": "duplicate key 'student'", "traversal.yaml": "is not allowed",
    "long-id.yaml": "is not allowed", "no-id.yaml": "missing field 'student'", "list.yaml": "expected a mapping",
    "answers-list.yaml": "'answers' must be a mapping", "whitespace.yaml": "empty file",
    "link.yaml": "symbolic link", "fifo.yaml": "not a regular file",
}


def test_a_folder_of_broken_files_is_graded_and_each_one_reported(tmp_path):
    folder = tmp_path / "subs"
    folder.mkdir()
    for name, data in _files(tmp_path).items():
        (folder / name).write_bytes(data)
    (folder / "link.yaml").symlink_to(folder / "ok1.yaml")
    os.mkfifo(folder / "fifo.yaml")                    # reading it would block: it must not be opened
    (folder / "dir.yaml").mkdir()
    (folder / ".hidden.yaml").write_text("student: hidden\nanswers: {}\n")
    files, skipped = find_submissions(folder)
    names = [display for _, display in files]
    assert "dir.yaml" not in names and ".hidden.yaml" not in names
    start = time.perf_counter()
    results = {r.file: r for r in grade_files(key(), files, workers=0)}
    assert time.perf_counter() - start < 20
    assert results["ok1.yaml"].total == 1
    assert results["bom.yaml"].total == 1
    assert results["octal-id.yaml"].student == "0123"
    n_3 = next(i for i in results["bignum.json"].items if i.item == "n_3")   # only that answer is lost
    assert (n_3.status, n_3.detail) == ("invalid", "x: an integer of 5,000 digits: numbers of at most 60 digits are read")
    for name, fragment in EXPECTED_ERRORS.items():
        if fragment is not None:
            assert results[name].error and fragment in results[name].error, (name, results[name].error)
            assert "\n" not in results[name].error and "Traceback" not in results[name].error
    assert not (tmp_path / "pwned").exists()
    exported = [r.student for r in CourseResult(tuple(results.values())).exported()]
    assert exported == ["0123", "bom", "n", "ok1"]     # "l" (answers not a mapping) is known but not graded
    assert results["answers-list.yaml"].student == "l"


TAGGED_FILES = {
    "set.yaml": "student: setty\nanswers:\n  p1:\n    f_3: !!set {a, b, c, d, e, f, g, h}\n",
    "set-of-answers.yaml": "student: sets\nanswers: !!set {p1, p2, p3, p4, p5, p6}\n",
    "omap.yaml": "student: om\nanswers:\n  p1: !!omap [{f_3: [0, 1, 2]}, {n_3: 1}]\n",
    "pairs.yaml": "student: pa\nanswers:\n  p1: !!pairs [{f_3: 1}, {f_3: 2}]\n",
    "binary.yaml": "student: bi\nanswers:\n  p1:\n    f_3: !!binary aGVsbG8=\n",
    "date.yaml": "student: da\nanswers:\n  p1:\n    f_3: [2024-01-01, 6, 0]\n",
    "own-tag.yaml": "student: ow\nanswers:\n  p1:\n    f_3: !vec [1, 2, 3]\n",
}


def test_a_course_with_yaml_tags_gives_the_same_bytes_whatever_the_hash_seed(tmp_path):
    """Sets and other YAML kinds would be shown in an order that changes from run to run: they are
    refused, so two runs with different hash seeds write the same bytes, file for file."""
    course = tmp_path / "course"
    course.mkdir()
    for name in ("alice.yaml", "bob.yaml", "carol.json"):
        (course / name).write_bytes((ROOT / "examples" / "submissions" / name).read_bytes())
    for name, text in TAGGED_FILES.items():
        (course / name).write_text(text)
    outputs = []
    for seed in ("1", "2"):
        out = tmp_path / f"out{seed}"
        proc = subprocess.run([sys.executable, "-m", "kinsolve", "grade", str(ROOT / "sheets" / "sheet03.yaml"),
                               str(course), "-o", str(out), "--workers", "0"], capture_output=True, text=True,
                              timeout=300, env={**os.environ, "PYTHONHASHSEED": seed})
        assert proc.returncode == 0, proc.stderr
        outputs.append({p.relative_to(out).as_posix(): p.read_bytes() for p in sorted(out.rglob("*"))
                        if p.is_file() and not p.name.startswith(".kinsolve")})
    assert outputs[0] == outputs[1]
    feedback = {name: data.decode() for name, data in outputs[0].items() if name.startswith("feedback/")}
    for name in TAGGED_FILES:                               # each refused whole, saying why, none graded
        text = next(t for f, t in feedback.items() if name in t)
        assert "could not be graded" in text, name
        assert "not supported" in text or "a date or time" in text, name
    assert outputs[0]["feedback/alice.md"] == (tmp_path / "out1" / "feedback" / "alice.md").read_bytes()


# --- the process pool ---------------------------------------------------------------------------

def _slow_for_some(key, submission, budget=None):
    """Grading that hangs for the files named hang*: in Python (a timer can stop it), or with the
    timer signal blocked, as in C code that a signal cannot interrupt."""
    if "hang" in submission.file:
        if "blocked" in submission.file:
            signal.pthread_sigmask(signal.SIG_BLOCK, {signal.SIGALRM})
        time.sleep(60)
    return ORIGINAL_GRADE(key, submission, budget)


ORIGINAL_GRADE = runner_module.grade_submission


def _hanging_course(tmp_path, monkeypatch, *names):
    for name in names:
        (tmp_path / name).write_text(f"student: {name[:-5]}\nanswers: {{p1: {{tool_force: [0, 6, 0]}}}}\n")
    monkeypatch.setattr(runner_module, "grade_submission", _slow_for_some)
    monkeypatch.setattr(runner_module, "_context", lambda: multiprocessing.get_context("fork"))
    return find_submissions(tmp_path)[0]


@pytest.mark.skipif("fork" not in multiprocessing.get_all_start_methods(), reason="needs fork")
def test_a_hanging_submission_is_stopped_in_its_worker_and_the_batch_goes_on(tmp_path, monkeypatch):
    files = _hanging_course(tmp_path, monkeypatch, "a.yaml", "hang.yaml", "b.yaml")
    start = time.perf_counter()
    results = grade_files(key(), files, workers=2, timeout=1.0)
    assert time.perf_counter() - start < 5                 # stopped at 1 s, not retried
    assert [r.file for r in results] == ["a.yaml", "b.yaml", "hang.yaml"]
    assert results[0].total == 1 and results[1].total == 1
    assert "took longer than 1 s" in results[2].error and results[2].student == "hang"


@pytest.mark.skipif("fork" not in multiprocessing.get_all_start_methods() or not hasattr(signal, "pthread_sigmask"),
                    reason="needs fork and pthread_sigmask")
def test_a_submission_a_timer_cannot_stop_has_its_worker_killed_and_keeps_its_id(tmp_path, monkeypatch):
    monkeypatch.setattr(runner_module, "GRACE", 0.5)
    files = _hanging_course(tmp_path, monkeypatch, "a.yaml", "hang-blocked.yaml", "b.yaml")
    start = time.perf_counter()
    results = grade_files(key(), files, workers=2, timeout=1.0)
    assert time.perf_counter() - start < 10                # killed after 1.5 s, retried once, killed again
    assert [r.total for r in results[:2]] == [1, 1]
    assert "took longer than 1 s" in results[2].error and results[2].student == "hang-blocked"


@pytest.mark.skipif(not hasattr(signal, "setitimer"), reason="needs setitimer")
def test_without_workers_a_submission_still_has_its_time_budget(tmp_path, monkeypatch):
    files = _hanging_course(tmp_path, monkeypatch, "a.yaml", "hang.yaml")
    start = time.perf_counter()
    results = grade_files(key(), files, workers=0, timeout=0.5)
    assert time.perf_counter() - start < 3
    assert results[0].total == 1 and "took longer than 0.5 s" in results[1].error
    assert results[1].student == "hang"


def test_workers_started_fresh_give_the_same_results(tmp_path, monkeypatch):
    """spawn: the answer key travels to the workers by pickling."""
    for k in range(3):
        (tmp_path / f"s{k}.yaml").write_text(f"student: s{k}\nanswers: {{p1: {{n_3: [7*c4, 7*s4, 8 + {k}*c4]}}}}\n")
    files, _ = find_submissions(tmp_path)
    monkeypatch.setattr(runner_module, "_context", lambda: multiprocessing.get_context("spawn"))
    pooled = grade_files(key(), files, workers=2)
    here = grade_files(key(), files, workers=0)
    assert pooled == here
    assert [r.total for r in here] == [pytest.approx(2 / 3), pytest.approx(2 / 3), pytest.approx(2 / 3)]


# --- property: whatever the values, grading returns verdicts and never raises ----------------------

scalars = st.one_of(st.none(), st.booleans(), st.integers(-10 ** 80, 10 ** 80), st.floats(allow_nan=True),
                    st.text(max_size=40),
                    st.sampled_from(["s4", "c34*7", "8 + 6*sqrt(2)*c4", "9^9^9", "x.y", "(", "l1", "dtheta1"]))
values = st.recursive(scalars, lambda inner: st.lists(inner, max_size=5), max_leaves=12)


@settings(max_examples=120, deadline=None, database=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.dictionaries(st.sampled_from(["f_3", "n_3", "tau", "tau_value", "tool_moment_z", "J", "zz"]), values,
                       max_size=4))
def test_any_answers_give_verdicts_and_never_raise(answers):
    submission = Submission("x.yaml", "x", answers={"p1": answers, "p2": answers})
    result = grade_submission(key(), submission, Budget(per_check=0.2, total=1))
    assert {i.status for i in result.items} <= set(STATUSES)
    for item in result.items:
        assert 0 <= item.points <= item.max_points


@settings(max_examples=150, deadline=None, database=None)
@given(st.text(max_size=300))
def test_any_file_text_gives_a_submission(text):
    submission = parse_submission(text, "x.yaml")
    assert submission.error is None or "\n" not in submission.error


def test_reading_a_file_that_vanished(tmp_path):
    assert read_submission(tmp_path / "gone.yaml").error == "no such file"
