"""Arms with ordinary measured numbers: generic twists, offsets and decimal lengths.

    python benchmarks/generic.py            # everything (a few minutes)
    python benchmarks/generic.py --quick    # fewer arms, no baseline

Figures, each beside a baseline measured in the same run:
* 24 seeded random arms of 2-7 joints (both conventions; revolute, prismatic and fixed rows;
  twists and offsets in degrees with three decimals, lengths with four): every task --
  fk, the Jacobian in frames 0, k and n with all three methods, statics, velocity,
  singularity at a configuration -- timed one by one; the baseline solves a subset with
  the constant angles kept as numbers (``atoms=False``, the behaviour before atoms), each
  task in a child process with a time limit;
* generic 7- and 8-joint arms: 0J with all three methods, and its printed size (``count_ops``
  of the entries plus the definitions of the intermediates u_k they use) beside the same arm
  with every twist set to 90 degrees, and beside the same arm with the lengths as named
  symbols;
* a generic 7-joint arm of 12 rows (modified DH, fixed rows between the joints, one generic
  twist, reversed and scaled joints): every task, beside the same arm with that twist at -30
  degrees (no atom) -- the target is every task under 3 s;
* the textbook arms (PUMA 560, Panda, sheet 03): their Jacobians' time and size with atoms
  on and off (no generic angle: the two must agree).

``--compare TREE`` adds the textbook arms, the 12-row arm's tasks and the generic 7R arm's 0J
with the kinsolve of another checkout, each in child processes.
"""
from __future__ import annotations

import argparse
import os
import random
import statistics
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

import sympy  # noqa: E402

from kinsolve.io.problems import load_problems  # noqa: E402
from kinsolve.io.robots import load_robots  # noqa: E402
from kinsolve.model.robot import DHRow, Robot, joint_variable  # noqa: E402
from kinsolve.model.problem import Problem, Wrench  # noqa: E402
from kinsolve.solvers.registry import make_problem, solve  # noqa: E402
try:                                                            # absent in versions before intermediates
    from kinsolve.symbolic.intermediates import intermediates_in  # noqa: E402
except ImportError:                                             # (--compare runs this file with them)
    def intermediates_in(exprs):
        return ()

BASELINE_LIMIT = 60      # seconds a baseline task may take in its child process
SPECIAL_TWISTS = (0, 90, -90, 180)


def _degrees(x: float):
    return sympy.Rational(str(x)) * sympy.pi / 180


def _length(rng) -> sympy.Rational:
    return sympy.Rational(str(round(rng.uniform(-0.8, 0.8), 4)))


def arm_rows(seed: int, n: int | None = None, *, all_generic: bool = False, kinds=None):
    """(rows, convention): a seeded random arm with generic constants."""
    rng = random.Random(seed)
    n = n or rng.randint(2, 7)
    convention = rng.choice(["standard", "modified"])
    rows = []
    for i in range(1, n + 1):
        joint = kinds[i - 1] if kinds else rng.choices(["revolute", "prismatic", "fixed"], [0.7, 0.2, 0.1])[0]
        if i == 1 and joint == "fixed":
            joint = "revolute"
        twist = round(rng.uniform(-180, 180), 3) if all_generic or rng.random() < 0.6 else rng.choice(SPECIAL_TWISTS)
        q = joint_variable(i, joint)
        offset = _degrees(round(rng.uniform(-30, 30), 3)) if rng.random() < 0.3 else 0
        if joint == "revolute":
            theta, d = q + offset, _length(rng)
        else:
            theta = _degrees(round(rng.uniform(-180, 180), 3))
            d = _length(rng) + (q if joint == "prismatic" else 0)
        rows.append(DHRow(joint, theta, d, _length(rng), _degrees(twist)))
    return rows, convention


def arm_12_rows():
    """(rows, convention): a 7-joint arm of 12 rows in the modified convention -- a fixed row between
    most joints, one generic twist (-29.195 degrees, near the base, so that the statics propagates
    through ten rows before it meets the atom), reversed and scaled joints (``-theta3``, ``2*theta4``)."""
    t = {i: joint_variable(i, "revolute") for i in range(1, 13)}
    L = sympy.Rational
    rows = [DHRow("revolute", t[1], L("0.333"), 0, 0),
            DHRow("fixed", _degrees(90), L("0.05"), L("0.1"), _degrees(-29.195)),
            DHRow("revolute", -t[3], 0, 0, _degrees(90)),
            DHRow("revolute", 2 * t[4], L("0.316"), L("0.0825"), _degrees(-90)),
            DHRow("fixed", 0, L("0.12"), 0, _degrees(90)),
            DHRow("revolute", t[6], L("0.384"), L("-0.0825"), _degrees(-90)),
            DHRow("fixed", _degrees(-90), 0, L("0.07"), 0),
            DHRow("revolute", t[8], 0, 0, _degrees(90)),
            DHRow("fixed", 0, L("0.2"), L("0.088"), _degrees(180)),
            DHRow("revolute", -t[10], L("0.107"), 0, _degrees(90)),
            DHRow("fixed", _degrees(45), L("0.05"), 0, 0),
            DHRow("revolute", t[12], L("0.103"), L("0.03"), _degrees(-90))]
    return rows, "modified"


def robot_of(rows, convention, atoms=True, name="arm") -> Robot:
    return Robot.from_rows(name, convention, rows, atoms=atoms)


def twists_90(rows):
    return [DHRow(r.joint, r.theta, r.d, r.a, sympy.pi / 2) for r in rows]


def lengths_named(rows):
    """The same rows with every non-zero constant length a named symbol, and their values."""
    out, values = [], {}
    for i, r in enumerate(rows, start=1):
        fields = {}
        for name in ("d", "a"):
            value = getattr(r, name)
            const, var = value.as_independent(*value.free_symbols, as_Add=True) if value.free_symbols else (value, 0)
            if const != 0:
                symbol = sympy.Symbol(f"{'l' if name == 'a' else 'h'}{i}")
                values[symbol] = const
                const = symbol
            fields[name] = var + const
        out.append(DHRow(r.joint, r.theta, fields["d"], fields["a"], r.alpha))
    return out, values


def configuration(robot: Robot, seed: int) -> tuple:
    rng = random.Random(seed + 1000)
    return tuple((q, _degrees(rng.randint(-170, 170)) if q.name.startswith("theta")
                  else sympy.Rational(rng.randint(-50, 50), 100)) for q in robot.joint_variables)


def tasks_of(robot: Robot, seed: int) -> list[tuple[str, Problem]]:
    """Every task the benchmark times on one arm."""
    config = configuration(robot, seed)
    n = robot.n
    k = max(1, n // 2)
    wrench = Wrench(n, sympy.ImmutableMatrix([1, -2, sympy.Rational(1, 2)]),
                    sympy.ImmutableMatrix([sympy.Rational(3, 10), 0, -1]))
    rates = tuple((r, sympy.Rational(i + 1, 4)) for i, r in enumerate(robot.joint_rates))
    out = [("fk", make_problem("b", "b", robot, "fk", configuration=config))]
    for frame in dict.fromkeys((0, k, n)):
        out.append((f"J frame {frame}", make_problem("b", "b", robot, "jacobian", configuration=config, frame=frame)))
    out.append(("statics", make_problem("b", "b", robot, "statics", configuration=config, wrench=wrench)))
    out.append(("velocity", make_problem("b", "b", robot, "velocity", configuration=config, joint_velocities=rates)))
    out.append(("singularity", make_problem("b", "b", robot, "singularity", configuration=config)))
    return out


def timed(problem: Problem) -> tuple[float, object]:
    start = time.perf_counter()
    d = solve(problem)
    return time.perf_counter() - start, d


def size(M) -> int:
    """The printed size of a result: its entries' ``count_ops`` plus that of the definitions of
    the intermediates u_k it uses (directly or through other definitions)."""
    return int(sum(sympy.count_ops(e) for e in M)) + sum(int(sympy.count_ops(u.definition))
                                                          for u in intermediates_in(list(M)))


BASELINE = r'''
import sys, time
sys.path.insert(0, {root!r}); sys.path.insert(0, {bench!r})
from generic import arm_rows, robot_of, tasks_of
from kinsolve.solvers.registry import solve
rows, convention = arm_rows({seed})
robot = robot_of(rows, convention, atoms=False)
problem = dict(tasks_of(robot, {seed}))[{task!r}]
start = time.perf_counter()
solve(problem)
print(time.perf_counter() - start)
'''


def baseline(seed: int, task: str) -> float | None:
    code = BASELINE.format(root=str(ROOT), bench=str(ROOT / "benchmarks"), seed=seed, task=task)
    try:
        out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=BASELINE_LIMIT)
        return float(out.stdout.split()[-1])
    except (subprocess.TimeoutExpired, IndexError, ValueError):
        return None


def random_arms(count: int, with_baseline: bool) -> None:
    print(f"\n## {count} random arms of 2-7 joints: every task, seconds (baseline: constant angles as numbers, "
          f"limit {BASELINE_LIMIT} s)")
    times, slow = [], []
    base_pairs = []
    for seed in range(count):
        rows, convention = arm_rows(seed)
        robot = robot_of(rows, convention)
        line = []
        for name, problem in tasks_of(robot, seed):
            seconds, d = timed(problem)
            times.append(seconds)
            if seconds > 3:
                slow.append((seed, name, seconds))
            if d.failures:
                print(f"  arm {seed} {name}: FAILED {d.failures}")
            shown = f"{name} {seconds:.2f}"
            if with_baseline and seed < 6 and name in ("fk", "J frame 0"):
                base = baseline(seed, name)
                base_pairs.append((seconds, base))
                shown += f" (baseline {base:.2f})" if base is not None else f" (baseline >{BASELINE_LIMIT})"
            line.append(shown)
        kinds = "".join({"revolute": "R", "prismatic": "P", "fixed": "F"}[r.joint] for r in rows)
        print(f"arm {seed:2d} {kinds:8} {convention:9} {len(robot.constants)} atoms: " + ", ".join(line))
    print(f"tasks: {len(times)}; median {statistics.median(times):.2f} s, max {max(times):.2f} s; "
          f"over 3 s: {len(slow)} (target 0, median under 1 s)")
    for seed, name, seconds in slow:
        print(f"  over 3 s: arm {seed} {name}: {seconds:.2f} s")
    if base_pairs:
        done = [(a, b) for a, b in base_pairs if b is not None]
        print(f"baseline subset: {len(base_pairs)} tasks, {len(base_pairs) - len(done)} over {BASELINE_LIMIT} s; "
              f"kinsolve {sum(a for a, _ in base_pairs):.1f} s in all, baseline "
              f"{'>' if len(done) < len(base_pairs) else ''}{sum(b for _, b in done) + BASELINE_LIMIT * (len(base_pairs) - len(done)):.1f} s")


def big_arms() -> None:
    print("\n## Generic 7- and 8-joint arms: 0J, all three methods")
    cases = [("7R, every twist generic", 70, 7, ["revolute"] * 7),
             ("6R + 2P, offsets, every twist generic", 80, 8,
              ["revolute", "revolute", "prismatic", "revolute", "revolute", "prismatic", "revolute", "revolute"])]
    for title, seed, n, kinds in cases:
        rows, convention = arm_rows(seed, n, all_generic=True, kinds=kinds)
        results = {}
        for label, variant, atoms in (("generic", rows, True), ("twists 90°", twists_90(rows), True),
                                      ("lengths named", lengths_named(rows)[0], True)):
            robot = robot_of(variant, convention, atoms=atoms)
            seconds, d = timed(make_problem("b", "b", robot, "jacobian", frame=0))
            J = d.quantity("J").expression
            results[label] = (seconds, size(J), bool(d.failures), len(intermediates_in(list(J))))
        g, r, named = results["generic"], results["twists 90°"], results["lengths named"]
        print(f"{title} ({convention}): {g[0]:.2f} s, {g[1]} ops ({g[3]} intermediates); twists 90°: "
              f"{r[0]:.2f} s, {r[1]} ops ({r[3]} intermediates; ratio {g[1] / r[1]:.1f}); "
              f"lengths as named symbols: {named[0]:.2f} s, {named[1]} ops" + ("; FAILED" if g[2] else ""))


def arm_12_tasks(twist=None) -> list[tuple[str, Problem]]:
    """The 12-row arm's tasks (those of :func:`tasks_of`, and the joint rates for a tip velocity);
    ``twist`` (degrees) replaces its generic twist."""
    rows, convention = arm_12_rows()
    if twist is not None:
        rows[1] = DHRow(rows[1].joint, rows[1].theta, rows[1].d, rows[1].a, _degrees(twist))
    robot = robot_of(rows, convention, name="arm12")
    tasks = tasks_of(robot, 12)
    tasks.append(("inverse", make_problem("b", "b", robot, "inverse", configuration=configuration(robot, 12),
                                          cartesian_velocity=[1, 0, 0, 0, 0, 0])))
    return tasks


def twelve_rows() -> None:
    print("\n## Generic 12-row arm: 7 joints, modified DH, fixed rows, one twist -29.195°, -theta3, 2*theta4 "
          "(beside: that twist at -30°, no atom)")
    line, slowest = [], 0.0
    for (name, problem), (_, special) in zip(arm_12_tasks(), arm_12_tasks(twist=-30)):
        seconds, d = timed(problem)
        base, _ = timed(special)
        slowest = max(slowest, seconds)
        line.append(f"{name} {seconds:.2f} s ({len(d.intermediates)} u; -30°: {base:.2f} s)"
                    + (" FAILED" if d.failures else ""))
    print(", ".join(line))
    print(f"slowest task {slowest:.2f} s (target: every task under 3 s)")


def textbook() -> None:
    print("\n## Textbook arms (no generic angle): atoms on and off")
    robots = load_robots(ROOT / "kinsolve" / "library" / "robots.yaml")
    cases = [("PUMA 560 6J velocity", "puma560", dict(frame=6, method="velocity")),
             ("PUMA 560 0J geometric", "puma560", dict(frame=0, method="geometric")),
             ("PUMA 560 0J all", "puma560", dict(frame=0)),
             ("Panda 0J geometric", "panda", dict(frame=0, method="geometric"))]
    for title, name, options in cases:
        row = []
        for atoms in (True, False):
            r = robots[name]
            robot = Robot.from_rows(name, r.convention.name, r.rows, parameters=dict(r.parameters), atoms=atoms)
            seconds, d = timed(make_problem("b", "b", robot, "jacobian", **options))
            row.append(f"{seconds:.2f} s, {size(d.quantity('J').expression)} ops")
        print(f"{title}: atoms {row[0]}; without {row[1]}")
    start = time.perf_counter()
    for problem in load_problems(ROOT / "problems/p02.yaml") + load_problems(ROOT / "problems/p01.yaml"):
        solve(problem)
    print(f"sheet 03 P01 + P02 solved: {time.perf_counter() - start:.2f} s")


TEXTBOOK = r'''
import sys, time
sys.path.insert(0, {tree!r})
import sympy
from kinsolve.io.problems import load_problems
from kinsolve.io.robots import load_robots
from kinsolve.solvers.registry import make_problem
from kinsolve.solvers.registry import solve
robots = load_robots({robots!r})
out = []
for title, name, options in [("PUMA 6J velocity", "puma560", dict(frame=6, method="velocity")),
                             ("PUMA 0J geometric", "puma560", dict(frame=0, method="geometric")),
                             ("PUMA 0J all", "puma560", dict(frame=0)),
                             ("Panda 0J geometric", "panda", dict(frame=0, method="geometric"))]:
    start = time.perf_counter()
    d = solve(make_problem("b", "b", robots[name], "jacobian", **options))
    seconds = time.perf_counter() - start
    out.append(f"{{title}} {{seconds:.2f}} s {{sum(sympy.count_ops(e) for e in d.quantity('J').expression)}} ops")
start = time.perf_counter()
for name in ("p01", "p02"):
    for problem in load_problems({problems!r} + f"/{{name}}.yaml"):
        solve(problem)
out.append(f"sheet 03 P01+P02 {{time.perf_counter() - start:.2f}} s")
print("; ".join(out))
'''


GENERIC_7R = r'''
import sys, time
sys.path.insert(0, {tree!r}); sys.path.insert(0, {bench!r})
import sympy
from kinsolve.solvers.registry import make_problem, solve     # the tree's kinsolve, before generic's path
from generic import arm_rows, robot_of, size
rows, convention = arm_rows(70, 7, all_generic=True, kinds=["revolute"] * 7)
problem = make_problem("b", "b", robot_of(rows, convention), "jacobian", frame=0)
start, cpu = time.perf_counter(), time.process_time()
d = solve(problem)
seconds, cpu = time.perf_counter() - start, time.process_time() - cpu
J = d.quantity("J").expression
print(f"generic 7R 0J all three {{seconds:.1f}} s (CPU {{cpu:.1f}} s), {{size(J)}} ops, "
      f"srepr hash {{hash(sympy.srepr(J)) & 0xffffffff:08x}}")
'''


TWELVE = r'''
import sys, time
sys.path.insert(0, {tree!r}); sys.path.insert(0, {bench!r})
from kinsolve.solvers.registry import solve     # the tree's kinsolve, before generic's path
from generic import arm_12_tasks
out = []
for name, problem in arm_12_tasks():
    start = time.perf_counter()
    solve(problem)
    out.append(f"{{name}} {{time.perf_counter() - start:.2f}} s")
print(", ".join(out))
'''


def compare(tree: str, rounds: int = 2) -> None:
    """The textbook arms and the 12-row arm's tasks with this tree's kinsolve and another checkout's
    (say, the main branch), in alternating child processes; then the generic 7R arm's 0J once with each."""
    print(f"\n## Textbook arms: this tree against {tree} (alternating, {rounds} rounds)")
    trees = (("this tree", str(ROOT)), ("other", tree))
    for _ in range(rounds):
        for label, path in trees:
            code = TEXTBOOK.format(tree=path, robots=str(ROOT / "kinsolve" / "library" / "robots.yaml"), problems=str(ROOT / "problems"))
            out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
            print(f"{label}: {out.stdout.strip() or out.stderr.strip()[-200:]}")
    print(f"\n## Generic 12-row arm: this tree against {tree} (every task, alternating, {rounds} rounds)")
    for _ in range(rounds):
        for label, path in trees:
            code = TWELVE.format(tree=path, bench=str(ROOT / "benchmarks"))
            out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
            print(f"{label}: {out.stdout.strip() or out.stderr.strip()[-200:]}")
    print(f"\n## Generic 7R arm: this tree against {tree} (the same arm and the benchmark's code)")
    for label, path in trees:
        code = GENERIC_7R.format(tree=path, bench=str(ROOT / "benchmarks"))
        out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                             env={**os.environ, "PYTHONHASHSEED": "0"})
        print(f"{label}: {out.stdout.strip() or out.stderr.strip()[-200:]}")


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--quick", action="store_true")
    parser.add_argument("--arms", type=int, default=24)
    parser.add_argument("--compare", metavar="TREE", help="also time the textbook arms with the kinsolve in TREE "
                        "(e.g. a checkout of the main branch: git archive main | tar -x -C TREE)")
    args = parser.parse_args()
    import gc
    gc.freeze()
    random_arms(6 if args.quick else args.arms, not args.quick)
    big_arms()
    twelve_rows()
    textbook()
    if args.compare:
        compare(args.compare)


if __name__ == "__main__":
    main()
