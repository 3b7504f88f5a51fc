r"""Singularities: where the Jacobian loses rank, symbolically first, then at a configuration.

On the selected task-space rows (:mod:`kinsolve.solvers.taskspace`): square $J$ ->
$\det J$; tall $J$ -> $\det(J^TJ)$; wide $J$ -> $\det(JJ^T)$ (the rank drops exactly
where it vanishes). The measure is compacted and factored; every factor that
depends on the joints is solved over one turn ($\theta\in(-\pi,\pi]$) where a closed
form exists, else kept as a condition. Each singular configuration is classified
by the lost Cartesian direction $u$ ($J^Tu = 0$): a **boundary** singularity when
$u\cdot p(q)$ has a local extremum there (the end point cannot cross the surface:
arm stretched or folded), otherwise **interior**. Factors free of joint variables
(link lengths) are reported as parameter conditions, not as configurations.
"""
from __future__ import annotations

import dataclasses
import random
from dataclasses import dataclass
from typing import Callable

import numpy as np
import sympy

from ..derivation import Derivation, Formula, Step, make_step
from ..present.notation import latex, text
from ..model.problem import Problem
from ..symbolic import deadline
from ..symbolic.constants import has_atoms
from ..symbolic.simplify import compact_det, compact_matrix
from ..symbolic.sizes import count_ops
from .jacobian import by_velocity, end_transform
from .taskspace import ROW_LATEX, conditioning, numeric, select_rows

SINGULAR_SIGMA = 1e-9
TURN = sympy.Interval.Lopen(-sympy.pi, sympy.pi)


def rank_measure(J) -> tuple[sympy.Expr, Formula]:
    """det J (square), det(J^T J) (tall) or det(J J^T) (wide), compacted.

    Columns that are identically zero on the selected rows (joints that do not move
    them, like a wrist for the position rows) do not change the rank and are left out first.
    """
    J = sympy.Matrix(J)
    nonzero = [c for c in range(J.cols) if any(x != 0 for x in J.col(c))]
    if 0 < len(nonzero) < J.cols and len(nonzero) >= J.rows:
        J = J.extract(list(range(J.rows)), nonzero)
    rows, cols = J.shape
    if rows == cols:
        return compact_det(J), Formula(r"\det J", "det J")
    if rows > cols:
        return compact_det(compact_matrix(J.T * J)), Formula(r"\det(J^TJ)", "det(JᵀJ)")
    return compact_det(compact_matrix(J * J.T)), Formula(r"\det(JJ^T)", "det(JJᵀ)")


FACTOR_OPS = 400   # a measure of constant angles larger than this is split only where it is a product


def factor_measure(measure) -> tuple[sympy.Expr, list]:
    """(coefficient, [(factor, multiplicity)]) of the rank measure.

    ``factor_list`` factors over the rationals; on the large measures of arms with generic
    constant angles (polynomials in many more generators) it takes minutes, so those are split
    only into the product :func:`compact_det` found -- still exact factors, fewer of them.
    """
    if not has_atoms(measure) or count_ops(measure) <= FACTOR_OPS:
        return sympy.factor_list(measure)
    coeff, factors = sympy.Integer(1), {}
    for f in sympy.Mul.make_args(measure):
        base, exp = f.as_base_exp()
        if f.is_number:
            coeff *= f
        elif exp.is_Integer and exp > 0:
            factors[base] = factors.get(base, 0) + int(exp)
        else:
            factors[f] = factors.get(f, 0) + 1
    return coeff, list(factors.items())


def solve_factor(factor, variables) -> tuple[sympy.Symbol, list] | None:
    """(variable, values over one turn) when the factor depends on one joint and has a closed form."""
    involved = [q for q in variables if factor.has(q)]
    if len(involved) != 1:
        return None
    q = involved[0]
    domain = TURN if q.name.startswith("theta") else sympy.S.Reals
    found = None
    if not has_atoms(factor):          # solveset can run for minutes on sines of constant angles
        try:
            found = sympy.solveset(factor, q, domain)
        except (NotImplementedError, ValueError, TypeError):
            found = None
    if isinstance(found, sympy.FiniteSet) and found and all(v.is_number for v in found):
        return q, sorted(found, key=lambda v: float(sympy.N(v)))
    roots = harmonic_roots(factor, q) if domain is TURN else None
    return (q, roots) if roots else None


def harmonic_roots(factor, q) -> list | None:
    r"""The two roots per turn of $A\sin q + B\cos q = 0$ ($A$, $B$ free of $q$, neither zero):
    $q = \operatorname{atan2}(-B, A)$ and $q = \operatorname{atan2}(B, -A)$, half a turn apart.

    >>> a3, d4, t3 = sympy.symbols("a3 d4 theta3")
    >>> harmonic_roots(a3*sympy.sin(t3) + d4*sympy.cos(t3), t3)
    [atan2(-d4, a3), atan2(d4, -a3)]
    """
    e = sympy.expand(sympy.expand_trig(factor))
    A, B = e.coeff(sympy.sin(q)), e.coeff(sympy.cos(q))
    if A == 0 or B == 0 or A.has(q) or B.has(q) or sympy.expand(e - A * sympy.sin(q) - B * sympy.cos(q)) != 0:
        return None
    return [sympy.atan2(-B, A), sympy.atan2(B, -A)]


def sample_values(problem: Problem, seed: int = 0) -> dict:
    """Numbers for every symbol: the problem's, else seeded random lengths in [0.5, 1.5] and angles."""
    rng = random.Random(seed)
    values = {s: v for s, v in problem.values.items() if not sympy.sympify(v).free_symbols}
    for s in problem.robot.symbols:
        values.setdefault(s, sympy.Rational(rng.randint(50, 150), 100))
    return values


@dataclass(frozen=True)
class NumericArm:
    r"""What the analysis evaluates at many configurations, compiled once (parameters fixed):
    ``J`` the selected rows of ${}^mJ$, ``p`` the end point (the tool point when there is a
    tool) in the base, ``dp`` its derivative $\partial p/\partial q$ and ``R`` ${}^0_mR$, the
    axes of the frame $m$ that $J$ is expressed in."""

    J: Callable
    p: Callable
    dp: Callable
    R: Callable


def numeric_arm(problem: Problem, J, frame: int, values) -> NumericArm:
    q = problem.robot.joint_variables
    fixed = {k: v for k, v in values.items() if k not in q}
    p = sympy.Matrix(end_transform(problem.robot, problem.tool)[:3, 3])
    compiled = [sympy.lambdify([q], sympy.Matrix(M).xreplace(fixed), "numpy") for M in
                (J, p, p.jacobian(q), problem.robot.rotation(0, frame))]
    return NumericArm(*compiled)


def classify(arm: NumericArm, q0: np.ndarray, lost: np.ndarray, rows: tuple[str, ...]) -> str:
    r"""'boundary' (a fold: the end point stays on one side) or 'interior'.

    With $u$ the lost direction and $K$ a basis of the joint motions that do not move the
    end point to first order ($JK = 0$), the singularity is a fold of the workspace --
    its boundary, arm stretched or folded -- when the Hessian of $u\cdot p(q)$ restricted
    to $K$ is semi-definite and not zero; otherwise (indefinite or zero, e.g. the end point
    on a joint axis) the arm is singular inside its workspace. $u$ is found in the frame
    of $J$ and turned into the base, where $p$ is: ${}^0u = {}^0_mR(q_0)\,{}^mu$. The
    Hessian along $K$ is the central difference of the exact gradient $(\partial p/\partial q)^Tu$,
    so that a shallow fold (the PUMA's folded elbow) is told from a flat one.
    """
    translational = [i for i, r in enumerate(rows) if r.startswith("v")]
    if not translational or np.linalg.norm(lost[translational]) < 1e-6:
        return "interior"
    axes = {"vx": 0, "vy": 1, "vz": 2}
    u_m = np.zeros(3)
    for i in translational:
        u_m[axes[rows[i]]] = lost[i]
    u = np.array(arm.R(q0), dtype=float) @ u_m
    n = len(q0)
    _, sigma, vt = np.linalg.svd(np.array(arm.J(q0), dtype=float))
    sigma = np.concatenate([sigma, np.zeros(n - len(sigma))])
    K = vt.T[:, sigma < 1e-6 * max(1.0, sigma.max())]
    if K.shape[1] == 0:
        return "interior"
    gradient = lambda x: np.array(arm.dp(x), dtype=float).T @ u  # noqa: E731  the gradient of u·p
    h = 1e-5
    HK = np.column_stack([(gradient(q0 + h * d) - gradient(q0 - h * d)) / (2 * h) for d in K.T])
    M = K.T @ HK
    eig = np.linalg.eigvalsh((M + M.T) / 2)
    tol = 1e-8 * max(1.0, float(np.abs(np.array(arm.dp(q0), dtype=float)).max()))
    # semi-definite and not zero: joints that never move the end point (a wrist, when only
    # the position rows are analysed) add zero eigenvalues, not a second side
    one_sided = (eig.min() > -tol and eig.max() > tol) or (eig.max() < tol and eig.min() < -tol)
    return "boundary" if one_sided else "interior"


def _shape(robot, p_of, values, fixed: dict, x: np.ndarray) -> str:
    """'stretched' or 'folded': the end's distance from the previous joint's axis is a local max or min."""
    if len(fixed) != 1:
        return ""
    (q, _), = fixed.items()
    joints = robot.joints
    k = next(i for i, link in enumerate(joints) if link.q == q)
    if k == 0 or not q.name.startswith("theta"):
        return ""
    origin = robot.transform(0, joints[k - 1].axis_frame)[:3, 3]
    o_of = sympy.lambdify([robot.joint_variables], origin.xreplace(
        {s: v for s, v in values.items() if s not in robot.joint_variables}), "numpy")
    def distance(y):
        return float(np.linalg.norm(np.ravel(p_of(y)) - np.ravel(o_of(y))))
    d0, h = distance(x), 1e-3
    dx = np.eye(len(x))[k] * h
    up, down = distance(x + dx) - d0, distance(x - dx) - d0
    if up < 0 and down < 0:
        return "stretched"
    if up > 0 and down > 0:
        return "folded"
    return ""


def _lost_direction(Jn: np.ndarray) -> np.ndarray:
    u, _, _ = np.linalg.svd(Jn)
    d = u[:, -1]
    k = int(np.argmax(np.abs(d)))
    return d / np.sign(d[k]) if d[k] else d


def _configurations(problem, factor) -> list[tuple[dict, str]]:
    """The singular sets of one factor: ({joint: value}, condition) per closed-form value, else the condition."""
    closed = solve_factor(factor, problem.robot.joint_variables)
    if closed:
        q, vals = closed
        return [({q: v}, f"{q.name} = {sympy.sstr(v)}") for v in vals]
    return [({}, f"{sympy.sstr(factor)} = 0")]


def _point_on(problem, factor, fixed: dict, values, rng) -> np.ndarray | None:
    """A numeric configuration on the factor's zero set: the fixed joints, others random, one root-found."""
    q = problem.robot.joint_variables
    parameters = {k: v for k, v in values.items() if k not in q}
    f = sympy.lambdify([q], factor.xreplace(parameters), "numpy")
    at = {v: float(sympy.N(sympy.sympify(value).xreplace(parameters))) for v, value in fixed.items()}
    free = [i for i, v in enumerate(q) if v not in fixed]
    grid = np.linspace(-np.pi, np.pi, 721)
    for _ in range(20):
        x = np.array([at[v] if v in at else rng.uniform(-np.pi, np.pi) for v in q])
        if abs(f(x)) < 1e-12:
            return x
        for k in free:
            def g(t, x=x, k=k):
                y = x.copy()
                y[k] = t
                return float(f(y))
            line = np.repeat(x[:, None], len(grid), axis=1)    # the whole grid in one call
            line[k] = grid
            ys = np.broadcast_to(np.asarray(f(line), dtype=float), grid.shape)
            change = np.where(np.sign(ys[:-1]) * np.sign(ys[1:]) < 0)[0]
            if len(change):
                a, b = grid[change[0]], grid[change[0] + 1]
                ga = g(a)
                for _ in range(100):
                    m = (a + b) / 2
                    if np.sign(g(m)) == np.sign(ga):
                        a, ga = m, g(m)
                    else:
                        b = m
                x[k] = (a + b) / 2
                return x
    return None


def analyse(problem: Problem, selection, frame: int, factors, values, measured=None, seed: int = 0):
    """Every singular configuration: condition, kind, lost direction, and the check sigma_min < 1e-9.

    ``selection`` holds the rows of $J$ in ``frame``, the frame the lost directions are given in;
    ``measured`` (frame, selection) the same rows in the frame of the rank measure, where a
    symbolic lost direction is cheapest to find (it is then turned into ``frame``).
    """
    robot = problem.robot
    measured = measured or (frame, selection)
    turn = robot.rotation(frame, measured[0]) if measured[0] != frame else None
    arm = numeric_arm(problem, selection.J, frame, values)
    rng = random.Random(seed)
    found, parameter_notes = [], []
    for factor, _ in factors:
        if not factor.has(*robot.joint_variables):
            parameter_notes.append(f"J is singular for every configuration when {text(factor)} = 0")
            continue
        for fixed, condition in _configurations(problem, factor):
            x = _point_on(problem, factor, fixed, values, rng)
            if x is None:
                found.append({"condition": condition, "kind": "unknown", "shape": "", "lost_direction": [],
                              "verified": False, "factor": factor, "fixed": fixed})
                continue
            Jn = np.array(arm.J(x), dtype=float)
            sigma = np.linalg.svd(Jn, compute_uv=False)
            lost = _lost_direction(Jn)
            kind = classify(arm, x, lost, selection.rows)
            shape = _shape(robot, arm.p, values, fixed, x) if kind == "boundary" else ""
            found.append({"condition": condition, "kind": kind, "shape": shape,
                          "lost_direction": _symbolic_direction(measured[1], turn, fixed, lost),
                          "verified": bool(sigma.min() < SINGULAR_SIGMA), "factor": factor, "fixed": fixed})
    return found, parameter_notes


def _symbolic_direction(selection, turn, fixed: dict, lost: np.ndarray) -> list:
    """The lost direction: a symbolic null vector of J^T with the singular value put in, when small,
    turned by ``turn`` (a rotation, or None) into the frame of ``lost``; else ``lost``, the numeric
    one (entries near whole numbers shown as such)."""
    if fixed and selection.J.rows <= 3 and not has_atoms(selection.J):    # (simplify=True: slow with atoms)
        M = compact_matrix(sympy.Matrix(selection.J).xreplace(fixed).T)
        try:
            null = M.nullspace(simplify=True)
        except (NotImplementedError, ValueError):
            null = []
        if len(null) == 1:
            entries = [sympy.together(x) for x in null[0]]
            denominator = sympy.lcm([sympy.fraction(x)[1] for x in entries])
            v = compact_matrix(sympy.Matrix(entries) * denominator)
            if turn is not None:
                v = _turn_rows(v, selection.rows, sympy.Matrix(turn).xreplace(fixed))
            if sum(sympy.count_ops(x) for x in v) <= 40:
                return list(v)
    return [sympy.Integer(round(x)) if abs(x - round(x)) < 1e-9 else sympy.Float(x, 4) for x in lost]


def _turn_rows(v, rows, R) -> sympy.ImmutableMatrix:
    """A direction on whole-block rows (in any order, such as vz, vx, vy) rotated by R."""
    block = rows[0][0]                       # v or w: one block of three rows
    turned = R * sympy.Matrix([v[rows.index(block + axis)] for axis in "xyz"])
    return compact_matrix([turned["xyz".index(r[1])] for r in rows])


def solve_singularity(problem: Problem) -> Derivation:
    """Singularities of the problem's arm on the selected rows, and, at a configuration, how close it is."""
    robot = problem.robot
    frame = problem.frame if problem.frame is not None else 0    # lost directions are given here
    values = problem.values
    J6, _ = by_velocity(robot, frame, problem.tool, {}, with_steps=False)
    selection = select_rows(J6, problem.rows)
    generic = has_atoms(selection.J)
    # with constant angles every frame's J costs as much as this one: no search for the simplest
    shown, measured = (frame, selection) if generic else _simplest_frame(problem, frame, selection)
    rows_tex = ", ".join(ROW_LATEX[r] for r in measured.rows)
    steps = [make_step("J", Formula(rf"{{}}^{{{shown}}}J_{{{rows_tex}}}", f"J ({', '.join(measured.rows)})"),
                       measured.J, values, frame=shown, note=measured.note,
                       formula=Formula(rf"\text{{rows }} {rows_tex} \text{{ of }} {{}}^{{{shown}}}J",
                                       f"rows {', '.join(measured.rows)} of {shown}J"))]
    symbolic = _symbolic_measure(measured.J, generic)
    if symbolic is None:
        return _numeric_only(problem, frame, selection, steps)
    (measure, label), (coeff, factors) = symbolic
    factored = sympy.Mul(coeff, *(f ** m for f, m in factors), evaluate=False) if factors else measure
    steps.append(make_step("det", label, measure, values, formula=Formula(
        label.latex + " = " + sympy.latex(factored), label.text + " = " + text(factored, robot.joint_variables))))
    found, parameter_notes = analyse(problem, selection, frame, factors, sample_values(problem), (shown, measured))
    singular = [_singular_step(i, item, robot, selection.rows, frame) for i, item in enumerate(found, start=1)]
    meta = [("frame", frame), ("measure_frame", shown), ("rows", list(selection.rows)),
            ("factors", [sympy.sstr(f) for f, _ in factors]),
            ("singularities", [{"condition": item["condition"], "kind": item["kind"], "shape": item["shape"],
                                "lost_direction": [sympy.sstr(x) if x.free_symbols else round(float(x), 6)
                                                   for x in item["lost_direction"]],
                                "verified": item["verified"]} for item in found])]
    notes = [n for n in (measured.note,) if n] + parameter_notes
    if not found:
        notes.append("no configuration makes the selected rows lose rank")
    meta += _at_configuration(problem, selection, notes)
    result = [make_step("det", label, measure, values), *singular]
    return Derivation("singularity", problem.title, robot, tuple(steps), tuple(result), tuple(values.items()),
                      notes=tuple(notes), meta=tuple(meta))


MEASURE_SECONDS = 1.5   # the symbolic rank measure (or J^-1) of an arm with constant angles may take this long


class _TooLarge(Exception):
    pass


def attempt(seconds: float, function, *args):
    """``function(*args)``, or None when it does not finish within ``seconds`` (where no timer
    can be set, :func:`kinsolve.symbolic.deadline.available`, it runs to the end)."""
    if not deadline.available():
        return function(*args)
    try:
        with deadline.deadline(seconds, _TooLarge):
            return function(*args)
    except _TooLarge:
        return None


def _measure_and_factors(J):
    measure, label = rank_measure(J)
    return (measure, label), factor_measure(measure)


def _symbolic_measure(J, generic: bool):
    """((measure, label), (coefficient, factors)), or None when an arm with generic constant
    angles gives a measure too large to derive within :data:`MEASURE_SECONDS`."""
    return attempt(MEASURE_SECONDS, _measure_and_factors, J) if generic else _measure_and_factors(J)


def _numeric_only(problem: Problem, frame: int, selection, steps: list) -> Derivation:
    """The analysis at the configuration alone, saying why the symbolic part is missing."""
    rows, cols = selection.J.shape
    measure = "det J" if rows == cols else "det(JᵀJ)" if rows > cols else "det(JJᵀ)"
    notes = [n for n in (selection.note,) if n]
    notes.append(f"the symbolic {measure} of this arm (generic constant angles, {cols} joints) is too large "
                 f"to derive within {MEASURE_SECONDS:g} s: singular configurations are not derived; "
                 "the configuration is analysed numerically")
    meta = [("frame", frame), ("measure_frame", frame), ("rows", list(selection.rows)), ("factors", None),
            ("singularities", None)]
    meta += _at_configuration(problem, selection, notes)
    return Derivation("singularity", problem.title, problem.robot, tuple(steps), tuple(steps[:1]),
                      tuple(problem.values.items()), notes=tuple(notes), meta=tuple(meta))


def _simplest_frame(problem: Problem, frame: int, selection):
    r"""(frame, selection) to compute the rank measure in. When the rows are whole blocks
    ($v$ and/or $\omega$), the measure does not depend on the frame
    ($\det\operatorname{diag}(R, R) = 1$): the frame whose J has the most zeros, where the
    determinant falls apart into its factors; otherwise ``frame`` itself."""
    blocks = {r[0] for r in selection.rows}
    whole = all(sum(r[0] == b for r in selection.rows) == 3 for b in blocks)
    if not whole or problem.rows is None and len(selection.rows) < 3:
        return frame, selection
    best = (sum(1 for x in selection.J if x == 0), frame, selection)
    for candidate in range(problem.robot.n + 1):
        if candidate == frame:
            continue
        J, _ = by_velocity(problem.robot, candidate, problem.tool, {}, with_steps=False)
        sel = select_rows(J, selection.rows)
        zeros = sum(1 for x in sel.J if x == 0)
        if zeros > best[0]:
            best = (zeros, candidate, sel)
    _, chosen_frame, chosen = best
    if chosen is not selection:
        note = "; ".join(n for n in (selection.note, f"J in frame {chosen_frame}, where it has the most "
                                     "zeros (the rank measure does not depend on the frame); the lost "
                                     f"directions are given in frame {frame}") if n)
        chosen = dataclasses.replace(chosen, note=note)
    return chosen_frame, chosen


def _singular_step(i: int, item: dict, robot, rows, frame: int) -> Step:
    kind = {"boundary": "workspace boundary", "interior": "inside the workspace",
            "unknown": "no point found to classify"}[item["kind"]]
    if item.get("shape"):
        kind += f" (arm {item['shape']})"
    check = "rank drops there (σ_min < 1e-9)" if item["verified"] else "not confirmed numerically"
    shown = sympy.Matrix(item["lost_direction"]) if item["lost_direction"] else sympy.Matrix([0])
    joints = robot.joint_variables
    if item["fixed"]:
        (q, v), = item["fixed"].items()
        condition = Formula(f"{latex(q)} = {latex(v)}", f"{text(q)} = {text(v)}")
    else:
        condition = Formula(f"{latex(item['factor'], joints)} = 0", f"{text(item['factor'], joints)} = 0")
    return make_step(f"singularity_{i}", Formula(rf"\text{{singularity {i}}}", f"singular {i}"), shown, {},
                     formula=condition, components=rows if len(rows) == len(shown) else (),
                     frame=frame, note=f"{kind}; {check}; below: the lost direction in frame {frame}")


def _at_configuration(problem: Problem, selection, notes: list) -> list:
    if not problem.has_configuration:
        return []
    Jn = numeric(selection.J, problem.values)
    if Jn is None:
        notes.append("the configuration leaves symbols in J: give numeric parameters for the numbers")
        return []
    c = conditioning(Jn, problem.threshold)
    if c.near_singular:
        notes.append(f"near a singularity: σ_min = {c.sigma_min:.3g} ≤ {problem.threshold:g}·σ_max")
    return [("rank", c.rank), ("sigma_min", c.sigma_min), ("sigma_max", c.sigma_max),
            ("condition_number", c.condition_number), ("manipulability", c.manipulability),
            ("det_value", c.det), ("near_singular", c.near_singular)]
