"""Write tests/data/slow_tests.txt: the tests the fast tier (``pytest -m "not slow"``) leaves out.

Reads the timings of a run (``python -m pytest -n auto -m "not slow" --durations=0 > run.txt``) and
adds to the list every test whose setup and call took ``--seconds`` or more (default 0.3); the
tests listed before stay (that run does not run them), and those marked ``slow`` in their module
need no entry. ``tests/conftest.py`` marks the listed ones slow.
Usage: ``python tools/slow_tests.py run.txt [--seconds 0.3]``.
"""
from __future__ import annotations

import argparse
import collections
import re
from pathlib import Path

LIST = Path(__file__).resolve().parent.parent / "tests" / "data" / "slow_tests.txt"
LINE = re.compile(r"^([\d.]+)s (setup|call|teardown)\s+(\S.*?)\s*$")


def timings(log: str) -> dict[str, float]:
    """Seconds per test (setup, call and teardown together) from a ``--durations=0`` log."""
    total: dict[str, float] = collections.defaultdict(float)
    for line in log.splitlines():
        m = LINE.match(line)
        if m:
            total[m.group(3)] += float(m.group(1))
    return dict(total)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("log", type=Path)
    parser.add_argument("--seconds", type=float, default=0.3)
    args = parser.parse_args()
    listed = {line.strip() for line in LIST.read_text().splitlines() if line.strip() and line[0] != "#"}
    # a run of the fast tier does not run the listed tests: they stay listed
    slow = sorted(listed | {t for t, s in timings(args.log.read_text()).items() if s >= args.seconds})
    LIST.write_text("# tests the fast tier leaves out (tools/slow_tests.py): 0.3 s or more on a quiet 2-core machine, or a\n"
                    "# second or more on a loaded one\n"
                    + "".join(f"{t}\n" for t in slow))
    print(f"{len(slow)} tests listed in {LIST}")


if __name__ == "__main__":
    main()
