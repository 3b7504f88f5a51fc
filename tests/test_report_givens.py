r"""Reports state what they use: every quantity in a formula is given or defined before it is used.

A reader of a report meets each symbol either in the Given section (the DH table, the
configuration, the wrench, the tool's offset and rotation, the joint rates), in the Notation
section (the kinds of symbol: ${}^i_jR$, $s_{ij}$ ...), or as the left-hand side of an
earlier step or of an earlier definition of an intermediate quantity ($u_k = \dots$, whose
right-hand side may use only the $u$'s before it).  The check below reads the Markdown only --
it knows nothing of the derivation.
"""
from __future__ import annotations

import re

import pytest

from kinsolve.app.pipeline import solve_file
from kinsolve.app.report import build_report
from kinsolve.present.markdown import Audience
from tests.conftest import ROOT

PROBLEMS = sorted((ROOT / "problems").glob("*.yaml")) + [ROOT / "tests/data/generic_5r_jacobian.yaml"]

# a quantity with a frame: {}^{i}X_{j}, {}^{i}_{j}R, {}^{i}\hat z_{i}, {}^{m}\mathcal{F}, {}^{0}J_\omega
FRAMED = re.compile(r"\{\}\^\{([^{}]+)\}(?:_\{([^{}]+)\})?(\\hat [a-z]|\\mathcal\{F\}|\\omega|[A-Za-z])"
                    r"(?:_\{([^{}]+)\}|_(\\omega|v))?")
TAU = re.compile(r"(?<![\w}])\\tau(?:_\{([^{}]+)\}|_([a-z]))?")
ABBREVIATION = re.compile(r"(?<![A-Za-z\\{}])([sc])_\{(\d+|[ij]+)\}")
INTERMEDIATE = re.compile(r"(?<![A-Za-z\\{}^_])u_\{(\d+)\}")       # u_{12}, not an offset {}^{0}u_{1}
NUMERIC = re.compile(r"\d+z?")


def tokens(tex: str) -> list[tuple[tuple, bool]]:
    """(kind, indices) of every quantity symbol in ``tex``, and whether its indices are numbers
    (a specific quantity) rather than letters (a kind of quantity: ${}^i_jR$)."""
    found = []
    for m in FRAMED.finditer(tex):
        sup, pair, letter, sub, sub2 = m.groups()
        indices = [x for x in (sup, pair, sub) if x is not None]
        kind = ("framed", letter, pair is not None, sub2 or "")
        found.append(((kind, tuple(indices)), all(NUMERIC.fullmatch(x) for x in indices)))
    for m in TAU.finditer(tex):
        index = m.group(1) or m.group(2) or ""
        found.append(((("tau", bool(index)), (index,)), not index or bool(NUMERIC.fullmatch(index))))
    for m in ABBREVIATION.finditer(tex):
        found.append(((("trig", m.group(1)), (m.group(2),)), m.group(2).isdigit()))
    for m in INTERMEDIATE.finditer(tex):
        found.append(((("intermediate",), (m.group(1),)), True))
    return found


def math_of(line: str) -> list[str]:
    return re.findall(r"(?<!\\)\$([^$]+)(?<!\\)\$", line)


def undefined_symbols(markdown: str) -> list[str]:
    """Every quantity used in a formula before the report gives or defines it."""
    defined_tokens, seen_kinds, generic_kinds, problems = set(), set(), set(), []

    def define(tex: str) -> None:
        for (kind, indices), specific in tokens(tex):
            seen_kinds.add(kind)
            (defined_tokens.add((kind, indices)) if specific else generic_kinds.add(kind))

    def check(tex: str, where: str) -> None:
        for (kind, indices), specific in tokens(tex):
            # a quantity is given or defined itself, or its kind is (the notation's {}^{i}_{j}R);
            # a formula's letters ({}^{j}n_{j}) need only the kind to be known
            ok = (kind, indices) in defined_tokens or kind in generic_kinds if specific else kind in seen_kinds
            if not ok:
                problems.append(f"{where}: {tex[:90]!r} uses {kind} {indices} undefined")

    lines, section, k = markdown.split("\n"), "", 0
    while k < len(lines):
        line = lines[k]
        if line.startswith("#"):
            section = line.lstrip("#").strip()
        elif line == "$$":
            tex = lines[k + 1]
            k += 2
            head, _, rest = tex.partition("=")
            if section in ("Given", "Notation"):
                define(tex)
            else:
                check(rest, section)
                define(head)
        elif section in ("Given", "Notation"):
            for tex in math_of(line):
                define(tex)       # the notation defines kinds: {}^{i}_{j}R, s_{ij} = sin(θi + θj)
        else:
            for tex in math_of(line):
                # a step's head (**3.** label) and a result's (label: what it is) name what follows
                head = re.match(r"\*\*\d+\.\*\*|\$[^$]+\$: ", line)
                (define if head else lambda t: check(t, section))(tex)
        k += 1
    return problems


@pytest.fixture(scope="module")
def reports(tmp_path_factory) -> dict[tuple[str, str], str]:
    folder = tmp_path_factory.mktemp("reports")
    out = {}
    for path in PROBLEMS:
        solutions = solve_file(path)
        for audience in Audience:
            out[path.stem, audience.value] = build_report(path, folder, pictures=False, audience=audience,
                                                          solutions=solutions).markdown
    return out


def test_the_check_finds_an_undefined_symbol():
    given = "## Given\n\n- $\\theta_{1} = 0$.\n\n## Solution step by step\n\n**1.** ${}^{1}f_{1}$\n\n"
    assert undefined_symbols(given + "$$\n{}^{1}f_{1} = {}^{1}_{2}R\\,{}^{2}f_{2}\n$$\n")   # R and f2 undefined
    assert undefined_symbols(given + "$$\n{}^{1}f_{1} = s_{1}\n$$\n")                      # s1 undefined
    assert undefined_symbols(given + "$$\n\\tau_{1} = {}^{1}n_{1}\\cdot\\hat z_{a}\n$$\n")  # n1 undefined
    head = "## Given\n\n- $\\theta_{1} = 0$, $s_{i}$.\n\n## Intermediate quantities\n\n$$\nu_{1} = s_{1}\n$$\n\n"
    steps = "## Solution step by step\n\n**1.** ${}^{1}f_{1}$\n\n$$\n{}^{1}f_{1} = u_{2} + u_{1}\n$$\n"
    assert not undefined_symbols(head + "$$\nu_{2} = 2 u_{1}\n$$\n\n" + steps)
    assert undefined_symbols(head + steps)                                    # u2 undefined
    assert undefined_symbols(head.replace("u_{1} = s_{1}", "u_{1} = u_{2}") + "$$\nu_{2} = 1\n$$\n\n"
                             + steps)                                         # u2 used before its definition
    defined = given.replace("- $\\theta", "- ${}^{2}f_{2} = 0$, ${}^{i}_{j}R$, $\\theta")
    assert not undefined_symbols(defined + "$$\n{}^{1}f_{1} = {}^{1}_{2}R\\,{}^{2}f_{2}\n$$\n")


@pytest.mark.parametrize("audience", [a.value for a in Audience])
def test_every_symbol_of_every_report_is_given_or_defined_before_use(reports, audience):
    problems = [f"{stem}: {p}" for (stem, a), md in reports.items() if a == audience for p in undefined_symbols(md)]
    assert not problems, "\n".join(problems)


def test_the_given_section_states_every_input_of_p01(reports):
    md = reports["p01", "solution"]
    given = md[md.index("## Given"):md.index("## Notation")]
    for tex in (r"{}^{4}f_{4} = \begin{pmatrix}0\\6\\0\end{pmatrix}", r"{}^{4}n_{4} = \begin{pmatrix}7\\0\\8\end{pmatrix}",
                r"{}^{4}P_{5} = \begin{pmatrix}0\\0\\9\end{pmatrix}", r"{}^{4}_{5}R = I",
                r"\theta_{2} = 90^\circ"):
        assert tex in given, tex
    steps = md[md.index("## Solution step by step"):]
    assert "{}^{4}P_{5}" in steps                       # the tool offset the steps use is the one given


def test_the_notation_lists_only_what_the_report_uses(reports):
    fk, statics = reports["tum_3r_fk", "solution"], reports["p01", "solution"]
    assert r"\hat z" not in fk and "The load of joint j" not in fk
    notation = statics[statics.index("## Notation"):statics.index("## Link transforms")]
    assert r"\tau_{1} = {}^{1}n_{1}\cdot{}^{1}\hat z_{1}" in notation      # each torque's axis frame named
    assert r"{}^{i}_{j}R" in notation and r"{}^{i}u_{j}" not in notation


def test_no_notation_leaks(reports):
    for (stem, audience), md in reports.items():
        assert r"\text{translation of" not in md and r"\text{singularity" not in md, stem
        assert "{}^{a}" not in md and r"\hat z_{a}" not in md, stem
    assert r"{}^{4}\hat u_{1} = \begin{pmatrix}1\\0\\0\end{pmatrix}" in reports["p02_singularity", "solution"]
    assert r"{}^{0}p = {}^{0}P_{4} = " in reports["p02", "solution"]


def test_a_result_shown_as_a_step_is_not_repeated(reports):
    md = reports["planar_2r_singularity", "solution"]
    assert md.count(r"\det J = a_{1} a_{2} s_{2}") == 1 and r"Shown above: $\det J$ (step 2)" in md
    p01 = reports["p01", "solution"]
    assert p01.count(r"{}^{5}n_{5} = ") == 1
    assert r"\tau = \begin{pmatrix} \tau_{1} \\ \tau_{2} \\ \tau_{3} \\ \tau_{4} \end{pmatrix}" in p01


def test_audiences(reports):
    student, solution, key = (reports["p01", a] for a in ("student", "solution", "key"))
    for md in (student, solution, key):
        assert "## Problem" in md and "## Given" in md and "{}^{4}P_{5}" in md
    assert "## Solution step by step" not in student and "## Result" not in student
    assert "18.7071" not in student and "61" not in student.split("## Given")[1]
    assert "## Solution step by step" in solution and "## Answer key" not in solution and "| pass |" not in solution
    assert key.startswith(solution.split("\n")[0].replace('"solution"', '"key"').split('"checks"')[0])
    assert "## Answer key" in key and key.count("| pass |") == 14


# --- a student's sheet gives away nothing ------------------------------------------------------------

BUNDLED = sorted((ROOT / "problems").glob("*.yaml")) + sorted((ROOT / "problems/robots").glob("*_end.yaml"))[:2]
VELOCITY_WITH_RATES = """title: SCARA — velocities at given joint rates
robot: scara
task: velocity
configuration: {theta1: 30 deg, theta2: 45 deg, d3: 0.1, theta4: 20 deg}
joint_velocities: {dtheta1: 0.5, dtheta2: -0.2, dd3: 0.05, dtheta4: 0.1}
"""


@pytest.mark.parametrize("path", BUNDLED, ids=lambda p: p.name)
def test_a_students_sheet_links_no_problem_file_and_draws_no_result(path, tmp_path):
    """The problem file holds the answer key: a student's sheet (and its index) does not link to it; its
    pictures show the givens' arrows only, no result (the end point's velocity, a singularity map)."""
    from kinsolve.app.report import write_reports
    from kinsolve.present.figures import pictures
    from kinsolve.present.scene import arm_scene
    report = build_report(path, tmp_path, audience=Audience.STUDENT, pictures=False)
    write_reports([report], tmp_path)
    for text in (report.markdown, (tmp_path / "index.md").read_text(encoding="utf-8")):
        assert not re.search(r"\]\([^)]*\.ya?ml\)", text), path
    for solution in report.solutions:
        given = {(s.quantity, s.frame) for s in solution.derivation.steps if s.recursion is None}
        scene = arm_scene(solution.derivation, answers=False)
        assert all(a.what in ("force", "moment", "gravity") for a in scene.arrows)   # givens only
        assert len(scene.arrows) <= len(given)
        assert [p.name for p in pictures(solution.derivation, answers=False)] == ["arm"]


def test_each_given_is_stated_once(tmp_path):
    """The joint rates of a velocity problem are given in one line, not again among the values."""
    path = tmp_path / "scara_velocity.yaml"
    path.write_text(VELOCITY_WITH_RATES, encoding="utf-8")
    markdown = build_report(path, tmp_path, audience=Audience.STUDENT, pictures=False).markdown
    given = markdown.split("## Given", 1)[1].split("## Notation", 1)[0]
    for rate in (r"\dot{\theta}_{1} =", r"\dot{d}_{3} ="):
        assert given.count(rate) == 1, rate
