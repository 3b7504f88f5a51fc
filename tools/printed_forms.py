"""Dump what kinsolve prints for a set of problems, to compare two versions byte for byte.

For every problem file given (default: ``problems/*.yaml`` and ``problems/robots/*.yaml``) it
writes the ``srepr`` of every step's expression, factored form and operands, of every result
and of every intermediate's definition, the numbers at the configuration, then the output of
``kinsolve solve FILE --json`` and of ``kinsolve solve FILE`` (plain, 100 columns).  With
``--generic N`` it adds the first N seeded random arms of ``benchmarks/generic.py`` (every task
the benchmark times) and its 12-row arm (every task).

The kinsolve it dumps is whichever one Python imports; to dump another checkout, run this
file from outside both trees with that checkout on ``PYTHONPATH``:

    cd /tmp && PYTHONPATH=/path/to/other python /path/to/tools/printed_forms.py other.txt
    cd /tmp && python /path/to/tools/printed_forms.py this.txt
    cmp other.txt this.txt

Each problem's section starts with a line ``== name``; ``diff`` then shows which differs.
"""
from __future__ import annotations

import argparse
import importlib.util
import os
import subprocess
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent.parent      # this file's tree: the problems and benchmarks read


def _forms(derivation) -> list[str]:
    import sympy
    lines = []
    for step in derivation.computed():
        lines.append(f"step {step.name} {step.quantity.name} frame={step.frame} of={step.of} "
                     f"recursion={step.recursion} inputs={step.inputs} method={step.method}")
        lines.append("  expression " + sympy.srepr(step.expression))
        lines.append("  value " + repr(step.value))
        for name, M in step.operands:
            lines.append(f"  operand {name} " + sympy.srepr(M))
        if step.factored is not None:
            lines.append("  factored " + repr(step.factored))
    for named in derivation.intermediates:
        lines.append(f"u {named.symbol} = {sympy.srepr(named.definition)} value {named.value!r}")
    lines.append(f"notes {derivation.notes!r}")
    lines.append(f"failures {derivation.failures!r}")
    lines.append(f"result {derivation.result!r}")
    return lines


def _command(args: list[str]) -> str:
    env = {**os.environ, "COLUMNS": "100", "NO_COLOR": "1"}
    out = subprocess.run([sys.executable, "-m", "kinsolve", *args], capture_output=True, text=True, env=env,
                         cwd="/")
    return f"exit {out.returncode}\n{out.stdout}{out.stderr}"


def dump_file(path: Path) -> list[str]:
    from kinsolve.io.problems import load_problems
    from kinsolve.solvers.registry import solve
    lines = [f"== {path.relative_to(HERE)}"]
    for problem in load_problems(path):
        lines.append(f"-- {problem.title} ({problem.task})")
        lines += _forms(solve(problem))
    lines.append("-- json")
    lines.append(_command(["solve", str(path), "--json"]))
    lines.append("-- terminal")
    lines.append(_command(["solve", str(path), "--no-color"]))
    return lines


def _generic():
    spec = importlib.util.spec_from_file_location("generic_benchmark", HERE / "benchmarks" / "generic.py")
    module = importlib.util.module_from_spec(spec)
    path = list(sys.path)
    spec.loader.exec_module(module)                  # it puts its tree first: the kinsolve is imported already
    sys.path[:] = path
    return module


def dump_generic(count: int) -> list[str]:
    from kinsolve.solvers.registry import solve
    generic = _generic()
    lines = []
    arms = []
    for seed in range(count):
        rows, convention = generic.arm_rows(seed)
        arms.append((f"arm {seed}", generic.tasks_of(generic.robot_of(rows, convention), seed)))
    arms.append(("12-row arm", generic.arm_12_tasks()))
    for title, tasks in arms:
        for name, problem in tasks:
            lines.append(f"== {title} {name}")
            lines += _forms(solve(problem))
    return lines


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("out", help="the file to write")
    parser.add_argument("files", nargs="*", help="problem files (default: problems/ and problems/robots/)")
    parser.add_argument("--generic", type=int, default=0, metavar="N", help="also the first N random arms")
    parser.add_argument("--no-files", action="store_true", help="only the random arms")
    args = parser.parse_args()
    import kinsolve
    print(f"kinsolve from {Path(kinsolve.__file__).parent}", file=sys.stderr)
    files = [Path(f).resolve() for f in args.files] or sorted((HERE / "problems").glob("*.yaml")) + sorted(
        (HERE / "problems" / "robots").glob("*.yaml"))
    lines = []
    if not args.no_files:
        for path in files:
            lines += dump_file(path)
    if args.generic:
        lines += dump_generic(args.generic)
    Path(args.out).write_text("\n".join(lines) + "\n", encoding="utf-8")


if __name__ == "__main__":
    main()
