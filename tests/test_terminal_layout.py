"""The terminal layout at 60, 80 and 120 columns: every bundled problem, a 6-joint and a 7-joint
Jacobian; no line wider than the console, no column squeezed below its minimum, nothing cut."""
from __future__ import annotations

import dataclasses
import functools
import re
from io import StringIO

import pytest
from rich.cells import cell_len
from rich.console import Console
from typer.testing import CliRunner

from kinsolve.app.pipeline import solve_file, solve_problem
from kinsolve.cli.commands import app
from kinsolve.derivation import Factored
from kinsolve.grading.sheet import load_sheet
from kinsolve.io.problems import load_problems
from kinsolve.model.tasks import Method
from kinsolve.present import layout
from kinsolve.present.notation import number
from kinsolve.present.terminal import render_terminal
from tests.conftest import ROOT

# the Panda's two files and the iiwa's end-frame file take 10-20 s each to derive on a shared
# machine; the iiwa's base-frame file stands for the 7-joint arms (the same shapes of steps)
SLOW = {"problems/robots/panda_jacobian.yaml", "problems/robots/panda_jacobian_end.yaml",
        "problems/robots/iiwa14_jacobian_end.yaml"}
PROBLEMS = sorted(set(p.relative_to(ROOT).as_posix() for p in (ROOT / "problems").rglob("*.yaml")) - SLOW)
SHEET_PROBLEMS = sorted({sp.problem.path for sp in load_sheet(ROOT / "sheets/sheet03.yaml").problems})
# with every step of all three methods: the 6-joint PUMA 560 (the 7-joint iiwa 14 by one method)
FULL = {"problems/robots/puma560_jacobian.yaml"}
WIDTHS = (60, 80, 120)


@functools.cache
def solved(file: str):
    """The bundled problem solved (a library robot's Jacobian by one method, except those in FULL:
    the other methods' steps have the same shapes, and all three cost seconds per robot)."""
    out = []
    for problem in load_problems(ROOT / file):
        if file.startswith("problems/robots/") and problem.task == "jacobian" and file not in FULL:
            method = Method.GEOMETRIC if not problem.spec.frame else Method.VELOCITY
            problem = dataclasses.replace(problem, spec=dataclasses.replace(problem.spec, method=method))
        out.append(solve_problem(problem, strict=False))
    return out


@pytest.fixture(autouse=True, scope="module")
def printed_once():
    """Each step's entries printed once for the module (printing is most of a render's time); the
    cache holds each step it has seen, so no id is reused by another step while it lives."""
    texts = {}
    original = layout.cells

    def cells(step, robot):
        if id(step) not in texts:
            texts[id(step)] = (step, original(step, robot))
        return texts[id(step)][1]
    with pytest.MonkeyPatch.context() as patch:
        patch.setattr(layout, "cells", cells)
        yield


def render(file: str, width: int, steps: bool = True, console_width: int | None = None) -> str:
    """The terminal output laid out for ``width`` columns, on a console of ``console_width``."""
    out = StringIO()
    console = Console(file=out, width=console_width or width, color_system=None)
    for solution in solved(file):
        render_terminal(solution.derivation, console, solution.checks, steps=steps, width=width)
    return out.getvalue()


def symbolic_columns(output: str) -> list[int]:
    """The width of each step table's symbolic column, read off its header line."""
    widths = []
    for line in output.splitlines():
        if "┃ symbolic" in line:
            cells = line.split("┃")
            widths.append(cell_len(cells[1]) - 2)
    return widths


def _numbers(file: str) -> set[str]:
    """Every number of every step -- where there is a configuration: without one, none is shown."""
    found = set()
    for solution in solved(file):
        joints = set(solution.derivation.robot.joint_variables)
        if not any(s in joints for s, _ in solution.derivation.values):
            continue
        for step in solution.derivation.steps:
            factored = step.factored if isinstance(step.factored, Factored) else None
            for row in (factored.matrix_value if factored else step.value) or ():
                found.update(number(v) for v in row)
    return found


@pytest.mark.parametrize("width", WIDTHS)
@pytest.mark.parametrize("file", sorted(set(PROBLEMS) | {str(p) for p in SHEET_PROBLEMS}))
def test_every_problem_is_readable_at_every_width(file, width):
    file = str(ROOT / file) if not file.startswith(str(ROOT)) else file
    out = render(file, width)
    lines = out.splitlines()
    assert all(cell_len(line) <= width for line in lines), max(lines, key=cell_len)
    assert "…" not in out                        # rich's mark of a cut cell
    assert "┃┃" not in out and "││" not in out   # no column of zero width
    wide = symbolic_columns(render(file, width, console_width=1000))   # the same layout, nothing squeezed
    here = symbolic_columns(out)
    assert len(here) == len(wide)
    for got, natural in zip(here, wide):
        assert got >= min(layout.MIN_SYMBOLIC, natural), (got, natural)
    # every number of every step is printed whole, on one line
    tokens = set(re.split(r"[\s,\[\]│┃]+", out))
    missing = {n for n in _numbers(file) if n not in tokens}
    assert not missing, missing


def test_a_six_joint_jacobian_at_80_columns_shows_every_entry_with_its_number():
    out = render(str(ROOT / "problems/robots/puma560_jacobian.yaml"), 80)
    result = out[out.index("\nresult"):]
    # J entry by entry, 1-based: row 4, column 6 of the PUMA's ⁰J and its value at the configuration
    line = next(l for l in result.splitlines() if "[4,6]" in l)
    assert "-(s1·s4·s5 + s5·c1·c4·c23 + s23·c1·c5)" in line and "-0.953004" in line
    assert sum("[6,6]" in l for l in result.splitlines()) == 1


def test_matrices_that_fit_keep_their_rows_and_numbers_go_below_when_they_do_not_fit_beside():
    inverse = str(ROOT / "problems/planar_2r_inverse.yaml")
    wide = [l for l in render(inverse, 120).splitlines() if "row 1" in l]
    assert any("[ -(a1·s1 + a2·s12),  -a2·s12 ]" in l and "[ -1.5,  -1 ]" in l for l in wide), wide
    narrow = render(inverse, 60).splitlines()
    rows = [i for i, l in enumerate(narrow) if "[ -(a1·s1 + a2·s12),  -a2·s12 ]" in l]
    assert rows and "-1.5" not in narrow[rows[0]]
    assert "value" in narrow[rows[0] + 2] and "[ -1.5,  -1 ]" in narrow[rows[0] + 2]
    assert "[ 0,  l2·c3 + l3,  l3 ]" in render(str(ROOT / "problems/p02.yaml"), 60)   # ⁴J's rows fit


def test_fk_runs_on_a_statics_file_and_does_not_wrap_matrix_rows_at_80_columns():
    """A transform's rows either fit whole on their line, with the numbers beside or below, or the
    matrix goes entry by entry; fk reads any problem file with a robot and a configuration."""
    result = CliRunner().invoke(app, ["fk", str(ROOT / "problems/p01.yaml")], env={"COLUMNS": "80"})
    assert result.exit_code == 0, result.output
    lines = result.output.splitlines()
    assert all(cell_len(l) <= 80 for l in lines)
    assert any("[ √2/2·s3,  √2/2·c3,  -√2/2,  -1 ]" in l for l in lines)        # ²₃T, row 2
    assert any("[ -0.707107,  0,  -0.707107,  -1 ]" in l for l in lines)       # its numbers
    for line in lines:
        if "[" in line and "│" in line:
            assert line.count("[") == line.count("]"), line
    assert "answer key (14 items): not checked: the key answers the file's task (statics)" in result.output


def test_the_jacobian_without_steps_shows_each_quantity_once():
    out = render(str(ROOT / "problems/p02.yaml"), 80, steps=False)
    assert out.count("[ 0,  l2·s3,  0 ]") == 1
    assert "(velocities)" not in out and "(geometric)" not in out


GOLDEN = ("p01", "planar_2r_statics", "tum_3r_fk", "planar_2r_inverse")


@pytest.mark.parametrize("name", GOLDEN)
def test_small_problems_at_80_columns_match_their_golden_files(name):
    """Byte for byte. The files were read and checked by hand against the sheets and the lecture:
    p01's τ = (18.7071, 12.7071, 16.4853, 8) and ⁵n₅ = (61, 0, 8); the planar arm's
    τ₁ = a1·s2·fx + (a2 + a1·c2)·fy, τ₂ = a2·fy; the 3R arm's ¹₂T (α₁ = 90°, a₁ = l1) and ⁰P₄;
    J⁻¹ = 1/(a1·a2·s2)·adj J at θ = (30°, 60°) and q̇ = (0, -1). Regenerate one only after reading
    the new output as carefully."""
    golden = (ROOT / "tests/data/golden" / f"{name}_80.txt").read_text()
    out = StringIO()
    console = Console(file=out, width=80, color_system=None)
    for solution in solve_file(ROOT / "problems" / f"{name}.yaml"):
        render_terminal(solution.derivation, console, solution.checks)
    assert out.getvalue() == golden
