"""Draw every student's variant of sheet 03 and build each one's answer key; print the time beside
that of the same keys from fresh derivations, measured in the same run.

    python benchmarks/variants.py [--students 300]

What is timed: the sheet's keys prepared (the templates derived once), then per student the draw
with its constraints (J's conditioning at the configuration), the variant's problem file as text,
the template's derivation with the student's values substituted, and the student's answer key
(random points, expected values, the follow-through graph) -- what ``kinsolve grade`` builds for
each submission and ``kinsolve variants --no-reports`` writes.  The baseline reads each variant's
problem file afresh, solves it and builds its key from that derivation.  Reports are not timed.
"""
from __future__ import annotations

import argparse
import dataclasses
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from kinsolve.grading.key import problem_key  # noqa: E402
from kinsolve.grading.sheet import load_sheet  # noqa: E402
from kinsolve.grading.variants import prepare_keys  # noqa: E402
from kinsolve.io.problems import problems_from_text  # noqa: E402
from kinsolve.solvers.registry import solve  # noqa: E402

SHEET = ROOT / "sheets" / "sheet03-variants.yaml"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--students", type=int, default=300)
    n = parser.parse_args().students
    students = [f"s{i:04d}" for i in range(n)]
    sheet = load_sheet(SHEET)
    start = time.perf_counter()
    keys = prepare_keys(sheet)
    variants = [keys.variant(s) for s in students]
    for s in students:
        keys.key_for(s)
    substituted = time.perf_counter() - start
    start = time.perf_counter()
    for v in variants:
        for pv in v.problems:
            problem = problems_from_text(pv.text, pv.problem.path)[0]
            sp = dataclasses.replace(next(p for p in sheet.problems if p.id == pv.pid), problem=problem)
            problem_key(sheet, sp, solve(problem))
    fresh = time.perf_counter() - start
    print(f"{n} students, {len(sheet.problems)} problems: variants and keys, derived once and substituted: "
          f"{substituted:.1f} s; the same keys from {n * len(variants[0].problems)} fresh derivations: {fresh:.1f} s "
          f"(ratio {fresh / substituted:.1f})")


if __name__ == "__main__":
    main()
