"""Intermediate quantities $u_k$ in every output: the terminal (at 60, 80 and 120 columns), the
ASCII fallback, JSON and the reports, for a generic five-joint arm whose twists are measured
numbers.  The values are checked against the definitions evaluated here, independently: the
definitions inlined by hand (``xreplace``, the last $u$ first) and evaluated with ``sympy.N``."""
from __future__ import annotations

import functools
import json
import re
from io import StringIO

import pytest
import sympy
from rich.cells import cell_len
from rich.console import Console
from typer.testing import CliRunner

from kinsolve.app.pipeline import solve_file
from kinsolve.present.breaking import joined
from kinsolve.cli.commands import app
from kinsolve.present.ascii import AsciiConsole
from kinsolve.present.json import derivation_json
from kinsolve.present.terminal import render_terminal
from tests.conftest import ROOT

FILE = ROOT / "tests/data/generic_5r_jacobian.yaml"
DEG = sympy.pi / 180
# the configuration and the twists as the file writes them, in exact degrees
AT = {sympy.Symbol(f"theta{i}"): v * DEG for i, v in enumerate((30, -45, 60, 20, -10), start=1)}
AT |= {sympy.Symbol(f"alpha{i}"): sympy.Rational(v) * DEG
       for i, v in enumerate(("-29.195", "-98.488", "71.3", "-47.61", "33.9"), start=1)}
INLINED = 15          # the first u's written out in full (later ones grow to minutes of sympy)
U_TEXT = re.compile(r"(?<![⁰¹²³⁴⁵⁶⁷⁸⁹\w])u([₀₁₂₃₄₅₆₇₈₉]+)")
SUBSCRIPTS = str.maketrans("₀₁₂₃₄₅₆₇₈₉", "0123456789")


@functools.cache
def solutions():
    return tuple(solve_file(FILE))


def render(width: int, console_class=Console) -> str:
    out = StringIO()
    console = console_class(file=out, width=width, color_system=None)
    for s in solutions():
        render_terminal(s.derivation, console, s.checks)
    return out.getvalue()


@functools.cache
def as_json() -> dict:
    """The JSON of the derivation, as ``--json`` writes it (each solve of this arm costs seconds)."""
    (solution,) = solutions()
    return json.loads(json.dumps(derivation_json(solution.derivation, solution.checks)))


def test_the_arm_has_intermediates_and_textbook_arms_have_none():
    (solution,) = solutions()
    named = solution.derivation.intermediates
    assert len(named) > 10 and [u.symbol.number for u in named] == list(range(1, len(named) + 1))
    (textbook,) = solve_file(ROOT / "problems/robots/puma560_jacobian.yaml")
    assert textbook.derivation.intermediates == ()


@pytest.mark.parametrize("width", (60, 80, 120))
def test_the_terminal_defines_each_u_before_the_steps_and_fits_the_width(width):
    out = render(width)
    lines = out.splitlines()
    assert all(cell_len(line) <= width for line in lines), max(lines, key=cell_len)
    assert "…" not in out
    start, steps = out.index("intermediate quantities"), out.index("velocity propagation")
    assert out.index("constant angles") < start < steps
    section = out[start:steps].splitlines()
    defined = [U_TEXT.match(line[1:]).group(1).translate(SUBSCRIPTS) for line in section
               if U_TEXT.match(line[1:])]
    n = len(solutions()[0].derivation.intermediates)
    assert defined == [str(k) for k in range(1, n + 1)]               # each once, in order
    used = {m.group(1).translate(SUBSCRIPTS) for m in U_TEXT.finditer(out[steps:])}
    assert used and used <= set(defined)
    numbers = {u.symbol.number: f"{u.value:.6g}" for u in solutions()[0].derivation.intermediates}
    head = next(line for line in section if line.startswith(" u₁ "))
    assert head.split("│")[-1].strip() == numbers[1]


def test_the_ascii_fallback_names_u_as_json_does():
    out = render(80, AsciiConsole)
    assert re.sub("[\u2500-\u257f]", "", out).isascii()          # the text (rich draws the rules)
    assert re.search(r"^ u12 ", out, re.MULTILINE) and "dtheta1*u1 " in out
    assert not re.search(r"(?<![\^\w])u_\d", out)            # an intermediate never as u_12
    assert "^1u_2" in out                                     # an offset keeps its frames


def test_textbook_output_has_no_intermediate_section():
    out = StringIO()
    for s in solve_file(ROOT / "problems/tum_3r_fk.yaml"):
        render_terminal(s.derivation, Console(file=out, width=80, color_system=None), s.checks)
    assert "intermediate" not in out.getvalue()
    assert "intermediates" not in as_json_of(ROOT / "problems/p01.yaml")


def as_json_of(path) -> dict:
    result = CliRunner().invoke(app, ["statics", str(path), "--json"])
    assert result.exit_code == 0, result.output
    return json.loads(result.stdout)


def _definitions() -> list[tuple[sympy.Symbol, sympy.Expr]]:
    return [(sympy.Symbol(u["name"]), sympy.sympify(u["expression"])) for u in as_json()["intermediates"]]


def test_json_lists_each_u_with_its_definition_latex_and_value():
    data = as_json()
    entries = data["intermediates"]
    assert [u["name"] for u in entries] == [f"u{k}" for k in range(1, len(entries) + 1)]
    assert all(u["latex"] == f"u_{{{u['name'][1:]}}}" for u in entries)
    assert all(isinstance(u["value"], float) for u in entries)
    assert "u_{1}" in entries[-1]["definition_latex"] or any("u_{" in u["definition_latex"] for u in entries)
    assert {"task", "steps", "result", "constants"} <= set(data)          # the other fields as before
    used = {s.name for row in data["result"]["J"]["expression"] for e in row
            for s in sympy.sympify(e).free_symbols if s.name.startswith("u")}
    assert used and used <= {u["name"] for u in entries}


def test_json_values_are_the_definitions_inlined_by_hand():
    definitions, values = _definitions(), [u["value"] for u in as_json()["intermediates"]]
    for k in range(INLINED):
        e = definitions[k][1]
        for u, definition in reversed(definitions[:k]):       # the last u first: it may use earlier ones
            e = e.xreplace({u: definition})
        assert not any(s.name.startswith("u") for s in e.free_symbols)
        assert float(sympy.N(e.xreplace(AT), 30)) == pytest.approx(values[k], rel=1e-9, abs=1e-12)


def test_json_values_follow_from_the_definitions_one_after_another():
    """Every u (and the Jacobian) from the definitions, each u evaluated here from the values
    computed here for the earlier ones."""
    data, known = as_json(), dict(AT)
    for (u, definition), entry in zip(_definitions(), data["intermediates"]):
        known[u] = sympy.N(definition.xreplace(known), 30)
        assert float(known[u]) == pytest.approx(entry["value"], rel=1e-9, abs=1e-12), u
    J = data["result"]["J"]
    for row, numbers in zip(J["expression"], J["value"]):
        for e, x in zip(row, numbers):
            assert float(sympy.N(sympy.sympify(e).xreplace(known), 30)) == pytest.approx(x, rel=1e-9, abs=1e-12)


@pytest.mark.parametrize("audience", ("solution", "key", "student"))
def test_reports_define_the_intermediates_before_the_steps(audience, tmp_path):
    from kinsolve.app.report import build_report
    report = build_report(FILE, tmp_path, pictures=False, audience=audience, solutions=list(solutions()))
    md = report.markdown
    if audience == "student":
        assert "Intermediate quantities" not in md and "u_{1}" not in md
        return
    start = md.index("## Intermediate quantities")
    assert md.index("## Notation") < start < md.index("## Solution step by step")
    n = len(solutions()[0].derivation.intermediates)
    displays = [joined(tex) for tex in re.findall(r"^\$\$\n(.*?)\n\$\$$", md[start:], re.M | re.S)]  # lines joined
    heads = [m.group(1) for tex in displays if (m := re.match(r"u_\{(\d+)\} = ", tex))]
    assert heads == [str(k) for k in range(1, n + 1)]
    assert "$u_{1} = " in md[start:md.index("## Solution step by step")]     # its value at the configuration
    if audience == "solution":
        page = build_report(FILE, tmp_path, pictures=False, audience=audience, fmt="html",
                            solutions=list(solutions())).markdown
        section = page[page.index("<h2>Intermediate quantities</h2>"):page.index("<h2>Link transforms</h2>")]
        assert section.count('display="block"') == n and 'class="tex"' not in section     # each as MathML


def test_without_a_configuration_the_intermediates_have_no_values(tmp_path):
    file = tmp_path / "symbolic.yaml"
    file.write_text("".join(line for line in FILE.read_text().splitlines(keepends=True)
                            if not line.startswith("configuration:")))
    (solution,) = solve_file(file)
    out = StringIO()
    render_terminal(solution.derivation, Console(file=out, width=80, color_system=None), steps=False)
    out = out.getvalue()
    section = out[out.index("intermediate quantities"):out.index("\nresult")]
    header = section.splitlines()[1]
    assert "definition" in header and "numeric" not in header and "—" not in section
    data = json.loads(json.dumps(derivation_json(solution.derivation)))
    assert data["intermediates"] and all(u["value"] is None for u in data["intermediates"])


def test_without_the_steps_the_table_lists_what_the_result_uses():
    (solution,) = solutions()
    out = StringIO()
    render_terminal(solution.derivation, Console(file=out, width=80, color_system=None), steps=False)
    text = out.getvalue()
    table, result = text.split("intermediate quantities", 1)[1].split("\nresult", 1)
    listed = {int(m.translate(SUBSCRIPTS)) for m in re.findall(r"^ u([₀₁₂₃₄₅₆₇₈₉]+)", table, re.M)}
    # what the shown J uses, found here by following the definitions from the entries of the result
    J = solution.derivation.result.J.expression
    todo, used = [s for e in J for s in e.free_symbols if s.name.startswith("u")], set()
    while todo:
        u = todo.pop()
        if u.number not in used:
            used.add(u.number)
            todo += [s for s in u.definition.free_symbols if s.name.startswith("u") and s is not u]
    assert listed == used and 0 < len(used) < len(solution.derivation.intermediates)
    assert {int(m.translate(SUBSCRIPTS)) for m in U_TEXT.findall(result)} <= listed
