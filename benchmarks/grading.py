"""Grade a generated course of sheet 03 and print the time per submission, then write its outputs.

    python benchmarks/grading.py [--students 1000] [--workers N] [--no-compare]

Writes ``--students`` submissions into a temporary folder -- from the shipped
example students' answers, with varied spellings: equivalent forms, wrong
coefficients, numbers rounded to 1-4 decimals or off, answers left out and about
one file in a hundred malformed -- grades them with ``--workers`` processes
(default: the machine's cores) and, unless ``--no-compare``, once more with one
worker, and prints the times.  The answer key is prepared once and not timed
with the grading (it is printed apart).  Then it renders and writes the outputs
(gradebook, summary with the item analysis, histogram, feedback) into the folder,
prints how long that took, how many lines ``summary.md`` has, and what it names as
the hardest item and its most common wrong answer.
"""
from __future__ import annotations

import argparse
import json
import random
import sys
import tempfile
import time
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from kinsolve.grading.key import prepare# noqa: E402
from kinsolve.grading.output import write_outputs# noqa: E402
from kinsolve.grading.results import CourseResult# noqa: E402
from kinsolve.grading.run import outputs# noqa: E402
from kinsolve.grading.runner import default_workers, grade_files# noqa: E402
from kinsolve.grading.sheet import load_sheet# noqa: E402
from kinsolve.grading.submission import find_submissions# noqa: E402

EXAMPLES = ROOT / "examples" / "submissions"
MALFORMED = ["student: x\nanswers: [unclosed\n", "", "\xff\xfe garbage", "- a list\n"]


def _variants() -> dict[str, dict[str, list]]:
    """problem -> item -> the answers the example students gave (right and wrong)."""
    found: dict[str, dict[str, list]] = {}
    for name in ("alice.yaml", "bob.yaml", "carol.json", "dave.yaml"):
        data = (json.loads if name.endswith(".json") else yaml.safe_load)((EXAMPLES / name).read_text())
        for pid, items in data["answers"].items():
            for item, value in items.items():
                found.setdefault(pid, {}).setdefault(item, []).append(value)
    return found


def _mutate(value, rng: random.Random):
    """A slip: one digit of one entry changed, or a number rounded or off."""
    if isinstance(value, list):
        out = list(value)
        k = rng.randrange(len(out))
        out[k] = _mutate(out[k], rng)
        return out
    if isinstance(value, (int, float)):
        return round(value * rng.choice([1, 1, 1.0004, 0.9, -1]), rng.randint(1, 4))
    digits = [i for i, ch in enumerate(value) if ch.isdigit()]
    if not digits:
        return value + " + 1"
    i = rng.choice(digits)
    return value[:i] + str(rng.randint(0, 9)) + value[i + 1:]


def make_course(folder: Path, students: int, seed: int = 1) -> None:
    rng = random.Random(seed)
    variants = _variants()
    for k in range(students):
        path = folder / f"s{k:05d}.yaml"
        if rng.random() < 0.01:
            path.write_bytes(rng.choice(MALFORMED).encode("latin-1"))
            continue
        answers = {}
        for pid, items in variants.items():
            answers[pid] = {}
            for item, options in items.items():
                roll = rng.random()
                if roll < 0.08:
                    continue
                value = rng.choice(options)
                answers[pid][item] = _mutate(value, rng) if roll > 0.7 else value
        path.write_text(yaml.safe_dump({"student": f"s{k:05d}", "name": f"Student {k}", "answers": answers},
                                       sort_keys=False, allow_unicode=True))


def timed(key, files, workers: int) -> tuple[float, CourseResult]:
    start = time.perf_counter()
    results = grade_files(key, files, workers=workers)
    return time.perf_counter() - start, CourseResult(tuple(results))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--students", type=int, default=1000)
    parser.add_argument("--workers", type=int, default=default_workers())
    parser.add_argument("--no-compare", action="store_true", help="skip the run with one worker")
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        make_course(folder, args.students)
        start = time.perf_counter()
        key = prepare(load_sheet(ROOT / "sheets" / "sheet03.yaml"))
        print(f"answer key prepared once: {time.perf_counter() - start:.2f} s")
        files, _ = find_submissions(folder)
        seconds, course = timed(key, files, args.workers)
        graded = sum(1 for r in course.results if r.error is None)
        print(f"{len(files)} submissions ({graded} graded, {len(files) - graded} malformed), "
              f"{args.workers} workers: {seconds:.2f} s, {1000 * seconds / len(files):.1f} ms per submission")
        if not args.no_compare and args.workers != 1:
            one, _ = timed(key, files, 1)
            print(f"1 worker: {one:.2f} s, {1000 * one / len(files):.1f} ms per submission; "
                  f"speed-up with {args.workers} workers: {one / seconds:.2f}x")
        report(key, course, folder / "out")


def report(key, course: CourseResult, out: Path) -> None:
    """Write the run's outputs, time it, and say what the summary leads with."""
    start = time.perf_counter()
    write_outputs(out, outputs(key, course, "moodle"))
    seconds = time.perf_counter() - start
    summary = (out / "summary.md").read_text(encoding="utf-8").splitlines()
    hardest = next((line for line in summary if line.startswith("**Hardest item:**")), "(none)")
    print(f"outputs written (grades.csv, summary.md and .csv, histogram, feedback): {seconds:.2f} s; "
          f"summary.md: {len(summary)} lines")
    print(hardest if len(hardest) <= 300 else hardest[:299] + "…")


if __name__ == "__main__":
    main()
