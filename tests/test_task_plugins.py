"""A task is one plug-in object: a task defined entirely in this module -- its spec with a field
of its own and the reader of that field, its solver, its result, its statement, its command --
and registered for the length of a test runs through the command line (terminal and JSON), a
report, an answer key and a graded sheet, without any module of kinsolve knowing its name.
Nothing else in kinsolve compares a task's name, and the solvers' independence contract names
exactly the registered solvers.

The toy task, ``reach``: where a pointer fixed to the end frame (``lever``, in the end frame)
has its tip, in the base frame -- ``⁰T_e = ⁰Tₙ ⁿT_e`` and its translation.  The expected tip
is worked out here by hand for a planar two-link arm, not by kinsolve.
"""
from __future__ import annotations

import ast
import json
import math
import tomllib
from dataclasses import dataclass
from pathlib import Path
from typing import ClassVar

import pytest
import sympy
from sympy import ImmutableMatrix
from typer.testing import CliRunner

from kinsolve.derivation import Derivation, Quantity, Recursion, Step, make_step
from kinsolve.derivation.results import Result
from kinsolve.io.fields import matrix
from kinsolve.tasks import TASKS, Cli, Task, registered
from tests.conftest import ROOT

runner = CliRunner()
L1, L2, LEVER = 1.0, 0.5, 0.25
THETA1, THETA2 = 30, 45          # degrees


@dataclass(frozen=True)
class ReachSpec:
    """The pointer's tip: ``lever`` in the end frame."""

    joint_order: ClassVar[int] = 0
    lever: ImmutableMatrix


@dataclass(frozen=True)
class ReachResult(Result):
    tip: Step


def _lever(node, robot, names, angles) -> ImmutableMatrix:
    return matrix(node, names, shape=(3, 1))


def solve_reach(problem, context=None) -> Derivation:
    robot, values, n = problem.robot, problem.values, problem.robot.n
    links = [make_step(f"T_{i - 1}_{i}", Quantity.T, link.T, values, frame=i - 1, of=(i - 1, i),
                       recursion=robot.convention.transform,
                       operands=tuple((k, getattr(row, k)) for k in ("theta", "d", "a", "alpha")))
             for i, (link, row) in enumerate(zip(robot.links, robot.rows), start=1)]
    pointer = ImmutableMatrix(sympy.eye(4)[:, :3].row_join(problem.spec.lever.col_join(ImmutableMatrix([1]))))
    given = make_step(f"T_{n}_{n + 1}", Quantity.T, pointer, values, frame=n, of=(n, n + 1))
    total = robot.transform(0, n) * pointer
    product = make_step(f"T_0_{n + 1}", Quantity.T, total, values, frame=0, of=(0, n + 1),
                        chain=tuple(range(n + 2)), recursion=Recursion.TRANSFORM_PRODUCT,
                        inputs=tuple(s.name for s in links) + (given.name,))
    tip = make_step("tip", Quantity.P, total[:3, 3], values, frame=0, of=n + 1, recursion=Recursion.TRANSLATION,
                    inputs=(product.name,))
    return Derivation("reach", problem.title, robot, (*links, given, product), ReachResult(tip), tuple(values.items()))


REACH = Task("reach", ReachSpec, solve_reach, ReachResult,
             lambda p: "Find where the tip of the pointer fixed to the end frame is, in the base frame.",
             Cli("Where a pointer's tip is, in the base frame.", ("kinsolve reach reach.yaml",)),
             readers=(("lever", _lever),))


def _tip() -> tuple[float, float]:
    """By hand: the tip is (l2 + lever) along link 2 beyond the elbow."""
    t1, t12 = math.radians(THETA1), math.radians(THETA1 + THETA2)
    return (L1 * math.cos(t1) + (L2 + LEVER) * math.cos(t12), L1 * math.sin(t1) + (L2 + LEVER) * math.sin(t12))


def _problem(tmp_path: Path, expected: str = "", lever: str = f"[{LEVER}, 0, 0]") -> Path:
    path = tmp_path / "reach.yaml"
    path.write_text(f"""title: A pointer on a planar arm
robot:
  convention: standard
  parameters: {{l1: {L1}, l2: {L2}}}
  links:
    - {{joint: revolute, theta: theta1, d: 0, a: l1, alpha: 0}}
    - {{joint: revolute, theta: theta2, d: 0, a: l2, alpha: 0}}
task: reach
configuration: {{theta1: {THETA1} deg, theta2: {THETA2} deg}}
lever: {lever}
{expected}""")
    return path


def _app():
    from kinsolve.cli.commands import build_app
    return build_app()


def test_the_registry_holds_the_task_only_while_it_is_registered():
    assert "reach" not in TASKS
    with registered(REACH):
        assert TASKS["reach"] is REACH and "lever" in REACH.fields and REACH.required == ("lever",)
    assert "reach" not in TASKS
    with pytest.raises(ValueError, match="registered already"), registered(TASKS["fk"]):
        pass


def test_its_command_prints_its_result_as_json_and_checks_its_answer_key(tmp_path):
    x, y = _tip()
    with registered(REACH):
        app = _app()
        out = runner.invoke(app, ["reach", str(_problem(tmp_path)), "--json"])
        assert out.exit_code == 0, out.output
        tip = json.loads(out.output)["result"]["tip"]["value"]
        assert tip == pytest.approx([x, y, 0.0], abs=1e-12)
        right = _problem(tmp_path, f"expected: {{tip: [{x}, {y}, 0]}}\n")
        assert runner.invoke(app, ["reach", str(right)]).exit_code == 0
        wrong = _problem(tmp_path, f"expected: {{tip: [{x}, {-y}, 0]}}\n")
        assert runner.invoke(app, ["reach", str(wrong)]).exit_code == 1
        assert "Where a pointer's tip is" in runner.invoke(app, ["--help"]).output
        assert "kinsolve reach reach.yaml" in runner.invoke(app, ["reach", "--help"]).output


def test_its_own_field_is_read_by_its_own_reader_with_the_loaders_messages(tmp_path):
    with registered(REACH):
        app = _app()
        bad = runner.invoke(app, ["reach", str(_problem(tmp_path, lever="[1, 2]"))])
        assert bad.exit_code == 2 and "lever" in bad.output and "Traceback" not in bad.output
        missing = tmp_path / "missing.yaml"
        missing.write_text(_problem(tmp_path).read_text().replace(f"lever: [{LEVER}, 0, 0]\n", ""))
        out = runner.invoke(app, ["reach", str(missing)])
        assert out.exit_code == 2 and "needs the field 'lever'" in out.output
    # unregistered, the task and its field are unknown, with the loader's message
    out = runner.invoke(_app(), ["solve", str(_problem(tmp_path))])
    assert out.exit_code == 2 and "task" in out.output and "reach" in out.output


def test_its_report_states_it_and_shows_its_steps(tmp_path):
    from kinsolve.app.report import build_report
    x, _ = _tip()
    with registered(REACH):
        report = build_report(_problem(tmp_path), tmp_path, pictures=False)
    assert "Find where the tip of the pointer fixed to the end frame is, in the base frame." in report.markdown
    assert "{}^{0}_{3}T" in report.markdown and f"{x:.4f}"[:5] in report.markdown


def test_another_tasks_command_runs_on_its_file_and_it_on_theirs(tmp_path):
    with registered(REACH):
        app = _app()
        out = runner.invoke(app, ["fk", str(_problem(tmp_path)), "--json"])
        assert out.exit_code == 0, out.output
        assert json.loads(out.output)["task"] == "fk"


def test_a_sheet_of_it_is_graded_against_the_tip_worked_out_by_hand(tmp_path):
    from kinsolve.grading.key import prepare
    from kinsolve.grading.runner import grade_files
    from kinsolve.grading.sheet import load_sheet
    x, y = _tip()
    _problem(tmp_path)
    sheet = tmp_path / "sheet.yaml"
    sheet.write_text("title: Pointers\nproblems:\n  p1:\n    file: reach.yaml\n    items:\n"
                     "      tip: {points: 2, accept: number}\n")
    # entry-by-entry credit (docs/grading.md): the mirrored tip has two of its three entries right
    answers = {"right": f"[{x:.5f}, {y:.5f}, 0]", "mirrored": f"[{x:.5f}, {-y:.5f}, 0]",
               "elbow": f"[{L1 * math.cos(math.radians(THETA1)):.5f}, {L1 * math.sin(math.radians(THETA1)):.5f}, 1]"}
    files = []
    for student, tip in answers.items():
        files.append((tmp_path / f"{student}.yaml", student))
        files[-1][0].write_text(f"student: {student}\nanswers:\n  p1:\n    tip: {tip}\n")
    with registered(REACH):
        results = grade_files(prepare(load_sheet(sheet)), files, workers=0)
    points = {r.student: float(r.total) for r in results}
    assert points == pytest.approx({"right": 2.0, "mirrored": 2 * 2 / 3, "elbow": 0.0})


# --- nothing else knows a task's name -------------------------------------------------------------

def _refers_to_a_task(node: ast.AST) -> bool:
    """``task``, ``problem.task``, ``derivation.task`` ...: an expression that names a task."""
    return any(isinstance(n, ast.Name) and "task" in n.id or isinstance(n, ast.Attribute) and "task" in n.attr
               for n in ast.walk(node))


def _compared_task_names(path: Path, names: set[str]) -> list[str]:
    """Where a module switches on a task: a task compared with a task's name (``problem.task ==
    "statics"``, ``task not in ("velocity", "jacobian")``), and a table keyed by task names (a
    mapping with two of them or more -- one alone is a word such as a velocity arrow's kind)."""
    found = []
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.Compare) and _refers_to_a_task(node):
            for side in (node.left, *node.comparators):
                items = side.elts if isinstance(side, (ast.Tuple, ast.List, ast.Set)) else [side]
                found += [f"{path.name}:{node.lineno}" for c in items
                          if isinstance(c, ast.Constant) and c.value in names]
        if isinstance(node, ast.Dict):
            if sum(isinstance(k, ast.Constant) and k.value in names for k in node.keys) >= 2:
                found.append(f"{path.name}:{node.lineno}")
    return found


def test_no_module_switches_on_a_tasks_name():
    names = set(TASKS)
    package = ROOT / "kinsolve"
    found = [hit for path in sorted(package.rglob("*.py")) if path.parent.name != "tasks"
             for hit in _compared_task_names(path, names)]
    assert not found, f"task names compared outside kinsolve/tasks: {found}"


def test_the_finder_of_task_name_switches_finds_one(tmp_path):
    module = tmp_path / "m.py"
    module.write_text('def f(d, task):\n    return d.task == "velocity" or task in ("fk",) or {"fk": 1, "statics": 2}\n'
                      'ARROWS = {"force": 1, "velocity": 2}\n')
    assert len(_compared_task_names(module, set(TASKS))) == 3


def test_the_solvers_independence_contract_names_every_registered_solver():
    contracts = tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["importlinter"]["contracts"]
    independent = next(c for c in contracts if c["id"] == "solvers")["modules"]
    solvers = {t.solver.partition(":")[0] for t in TASKS.values() if isinstance(t.solver, str)}
    assert set(independent) == solvers
