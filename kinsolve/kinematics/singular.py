r"""Singularities: where the Jacobian loses rank, symbolically first, then numerically.

On the selected task-space rows (:mod:`kinsolve.kinematics.taskspace`): square $J$ ->
$\det J$; tall $J$ -> $\det(J^TJ)$; wide $J$ -> $\det(JJ^T)$ (the rank drops exactly
where it vanishes). The measure is compacted and factored; every factor that
depends on the joints is solved over one turn ($\theta\in(-\pi,\pi]$) where a closed
form exists, else kept as a condition. Each singular configuration is classified
by the lost Cartesian direction $u$ ($J^Tu = 0$): a **boundary** singularity when
$u\cdot p(q)$ has a local extremum there (the end point cannot cross the surface:
arm stretched or folded), otherwise **interior**. Factors free of joint variables
(link lengths) are reported as parameter conditions, not as configurations; a factor
that no configuration makes zero (:mod:`kinsolve.kinematics.zeros`) is no singular set.

Every symbolic step that can run away -- the measure, its factorisation, ``solveset``, a null
vector with ``simplify=True`` -- has a time of its own (:class:`~kinsolve.symbolic.deadline.Allowance`):
one that does not finish gives way to the numbers, and the result says which.
"""
from __future__ import annotations

import random
from dataclasses import dataclass
from typing import Callable

import numpy as np
import sympy

from ..derivation.ids import Unfinished
from ..derivation.results import NoZero, SingularKind, Singularity
from ..model.formulas import Recursion
from ..model.problem import Tool
from ..model.robot import Robot
from ..model.tasks import TASK_ROWS
from ..symbolic.calculus import jacobian
from ..symbolic.constants import has_atoms
from ..symbolic.context import SolveContext
from ..symbolic.deadline import Allowance
from ..symbolic.floats import exact_float
from ..symbolic.intermediates import lambdify
from ..symbolic.simplify import compact_det, compact_matrix
from ..symbolic.sizes import count_ops
from .jacobian import end_transform
from .zeros import Outcome, Zeros, point_on, search, trig_form

SINGULAR_SIGMA = 1e-9
TURN = sympy.Interval.Lopen(-sympy.pi, sympy.pi)
MEASURE_SECONDS = 1.5   # the symbolic rank measure (or J^-1) of an arm with constant angles may take this long
EXACT_MEASURE_SECONDS = 5.0   # ... and of an arm without them
PART_SECONDS = 1.5      # each later part: the factors, a closed form, a lost direction, a search for zeros
PARTS_SECONDS = 5.0     # all of those of one analysis together
FACTOR_OPS = 400        # a measure of constant angles larger than this is split only where it is a product


def rank_measure(J, context: SolveContext | None = None) -> tuple[sympy.Expr, Recursion]:
    """det J (square), det(J^T J) (tall) or det(J J^T) (wide), compacted, and which of them.

    Columns that are identically zero on the selected rows (joints that do not move
    them, like a wrist for the position rows) do not change the rank and are left out first.

    >>> t2 = sympy.Symbol("theta2")
    >>> rank_measure(sympy.Matrix([[1, 0], [0, sympy.sin(t2)]]))
    (sin(theta2), <Recursion.DET: 'det'>)
    """
    J = sympy.Matrix(J)
    nonzero = [c for c in range(J.cols) if any(x != 0 for x in J.col(c))]
    if 0 < len(nonzero) < J.cols and len(nonzero) >= J.rows:
        J = J.extract(list(range(J.rows)), nonzero)
    rows, cols = J.shape
    if rows == cols:
        return compact_det(J, context), Recursion.DET
    if rows > cols:
        return compact_det(compact_matrix(J.T * J, (), context), context), Recursion.DET_JTJ
    return compact_det(compact_matrix(J * J.T, (), context), context), Recursion.DET_JJT


def factor_measure(measure) -> tuple[sympy.Expr, list]:
    """(coefficient, [(factor, multiplicity)]) of the rank measure.

    ``factor_list`` factors over the rationals; on the large measures of arms with generic
    constant angles (polynomials in many more generators) it takes minutes, so those are split
    only into the product :func:`compact_det` found -- still exact factors, fewer of them.

    >>> t2 = sympy.Symbol("theta2")
    >>> factor_measure(2*sympy.sin(t2)**2)
    (2, [(sin(theta2), 2)])
    """
    if not has_atoms(measure) or count_ops(measure) <= FACTOR_OPS:
        return sympy.factor_list(measure)
    return product_factors(measure)


def product_factors(measure) -> tuple[sympy.Expr, list]:
    """(coefficient, [(factor, multiplicity)]) as the measure is written: its product's factors.

    >>> a, t2 = sympy.symbols("a theta2")
    >>> product_factors(3*a*sympy.sin(t2)**2)
    (3, [(a, 1), (sin(theta2), 2)])
    """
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


def _numbers_in_front(coeff, factors) -> tuple[sympy.Expr, list]:
    """Factors that are numbers (``8*sqrt(3) - 35``, which ``factor_list`` keeps apart over the
    rationals) belong to the coefficient: they are no condition on anything."""
    for f, k in factors:
        if f.is_number:
            coeff *= f ** k
    return coeff, [(f, k) for f, k in factors if not f.is_number]


def measure_seconds(J) -> float:
    """The time the symbolic rank measure (or J^-1) of ``J`` may take: :data:`MEASURE_SECONDS`
    with constant-angle atoms, else :data:`EXACT_MEASURE_SECONDS`."""
    return MEASURE_SECONDS if has_atoms(J) else EXACT_MEASURE_SECONDS


def part_seconds() -> float:
    """The time each later symbolic part may take (:data:`PART_SECONDS`)."""
    return PART_SECONDS


def timed_symbolic(function, J, *args):
    """``function(J, *args)``, or None when that takes longer than :func:`measure_seconds` (or than
    half of what the command's time limit leaves)."""
    seconds = measure_seconds(J)
    done, value = Allowance.starting(seconds, seconds).attempt(function, J, *args)
    return value if done else None


def symbolic_measure(J, context: SolveContext | None = None):
    """((measure, recursion), (coefficient, factors), unfinished), or None when the measure takes
    longer than :func:`measure_seconds` -- with constant angles, the measure and its factors
    together. Without them the factorisation has :data:`PART_SECONDS` of its own; when it does not
    finish, the measure is split where it is a product and ``unfinished`` says so."""
    if has_atoms(J):
        both = timed_symbolic(_measured_and_factored, J, context)
        return None if both is None else (both[0], _numbers_in_front(*both[1]), ())
    measured = timed_symbolic(rank_measure, J, context)
    if measured is None:
        return None
    done, factored = Allowance.starting(PART_SECONDS, PART_SECONDS).attempt(factor_measure, measured[0])
    unfinished = () if done else ((Unfinished.FACTORS, None),)
    return measured, _numbers_in_front(*(factored if done else product_factors(measured[0]))), unfinished


def _measured_and_factored(J, context):
    measured = rank_measure(J, context)
    return measured, factor_measure(measured[0])


def solve_factor(robot: Robot, factor) -> tuple[sympy.Symbol, list] | None:
    r"""(variable, values over one turn) when the factor depends on one joint and has a closed form:
    $A\sin q + B\cos q$ (:func:`harmonic_roots`), else what ``solveset`` finds (bound its time:
    it can run for minutes, on sines of constant angles or on a quadratic in $c_q$ with surds)."""
    involved = [q for q in robot.joint_variables if factor.has(q)]
    if len(involved) != 1:
        return None
    q = involved[0]
    domain = TURN if robot.is_angle(q) else sympy.S.Reals
    roots = harmonic_roots(factor, q) if domain is TURN else None
    if roots:
        return q, roots
    if has_atoms(factor):
        return None
    try:
        found = sympy.solveset(factor, q, domain)
    except (NotImplementedError, ValueError, TypeError):
        return None
    if isinstance(found, sympy.FiniteSet) and found and all(v.is_number for v in found):
        return q, sorted(found, key=lambda v: float(sympy.N(v)))
    return None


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


def sample_values(robot: Robot, values: dict, seed: int = 0) -> dict:
    """Numbers for every symbol: the given ``values``, else seeded random lengths in [0.5, 1.5]."""
    rng = random.Random(seed)
    values = {s: v for s, v in values.items() if not sympy.sympify(v).free_symbols}
    for s in robot.symbols:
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


def numeric_arm(robot: Robot, tool: Tool | None, J, frame: int, values, context: SolveContext | None = None
                ) -> NumericArm:
    q = robot.joint_variables
    fixed = {k: v for k, v in values.items() if k not in q}
    p = sympy.Matrix(end_transform(robot, tool, context=context)[:3, 3])
    compiled = [lambdify([q], sympy.Matrix(M), "numpy", fixed=fixed) for M in
                (J, p, jacobian(list(p), q, context), robot.rotation(0, frame, context))]
    return NumericArm(*compiled)


def classify(arm: NumericArm, q0: np.ndarray, lost: np.ndarray, rows: tuple[str, ...]) -> SingularKind:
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
    translational = [i for i, r in enumerate(rows) if r in TASK_ROWS[:3]]
    if not translational or np.linalg.norm(lost[translational]) < 1e-6:
        return SingularKind.INTERIOR
    u_m = np.zeros(3)
    for i in translational:
        u_m[TASK_ROWS.index(rows[i])] = lost[i]
    u = np.array(arm.R(q0), dtype=float) @ u_m
    n = len(q0)
    _, sigma, vt = np.linalg.svd(np.array(arm.J(q0), dtype=float))
    sigma = np.concatenate([sigma, np.zeros(n - len(sigma))])
    K = vt.T[:, sigma < 1e-6 * max(1.0, sigma.max())]
    if K.shape[1] == 0:
        return SingularKind.INTERIOR
    gradient = lambda x: np.array(arm.dp(x), dtype=float).T @ u  # noqa: E731  the gradient of u·p
    h = 1e-5
    HK = np.column_stack([(gradient(q0 + h * d) - gradient(q0 - h * d)) / (2 * h) for d in K.T])
    M = K.T @ HK
    eig = np.linalg.eigvalsh((M + M.T) / 2)
    tol = 1e-8 * max(1.0, float(np.abs(np.array(arm.dp(q0), dtype=float)).max()))
    # semi-definite and not zero: joints that never move the end point (a wrist, when only
    # the position rows are analysed) add zero eigenvalues, not a second side
    one_sided = (eig.min() > -tol and eig.max() > tol) or (eig.max() < tol and eig.min() < -tol)
    return SingularKind.BOUNDARY if one_sided else SingularKind.INTERIOR


def _shape(robot, p_of, values, fixed: dict, x: np.ndarray) -> str:
    """'stretched' or 'folded': the end's distance from the previous joint's axis is a local max or min."""
    if len(fixed) != 1:
        return ""
    (q, _), = fixed.items()
    joints = robot.joints
    k = next(i for i, link in enumerate(joints) if link.q == q)
    if k == 0 or not joints[k].revolute:
        return ""
    origin = robot.transform(0, joints[k - 1].axis_frame)[:3, 3]
    o_of = lambdify([robot.joint_variables], origin, "numpy",
                    fixed={s: v for s, v in values.items() if s not in robot.joint_variables})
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


@dataclass(frozen=True)
class Analysis:
    """What :func:`analyse` found: the singular sets, the factors free of joint variables
    (parameter conditions), the factors no configuration makes zero, and the symbolic parts that
    did not finish in their time -- ``(Unfinished, factor or singular set number or None)``."""

    found: tuple[Singularity, ...]
    parameters: tuple[sympy.Expr, ...]
    never_zero: tuple[NoZero, ...]
    unfinished: tuple[tuple[Unfinished, object], ...]


def analyse(robot: Robot, tool: Tool | None, selection, frame: int, factors, values, measured=None,
            seed: int = 0, sampled=frozenset(), context: SolveContext | None = None) -> Analysis:
    """Every singular configuration (factor, joint value, kind, lost direction, and the check
    sigma_min < 1e-9), the factors free of joint variables (parameter conditions) and the factors
    that vanish nowhere (:mod:`.zeros`; claimed only when none of their parameters is among the
    ``sampled`` ones, :func:`sample_values`).

    ``selection`` holds the rows of $J$ in ``frame``, the frame the lost directions are given in;
    ``measured`` (frame, selection) the same rows in the frame of the rank measure, where a
    symbolic lost direction is cheapest to find (it is then turned into ``frame``). The symbolic
    parts -- closed forms, lost directions -- share :data:`PARTS_SECONDS`, each at most
    :data:`PART_SECONDS`; one that does not finish is done numerically and listed as unfinished.
    The numeric searches for a factor's zeros (:func:`~.zeros.search`) have a time of their own, alike.
    """
    measured = measured or (frame, selection)
    turn = robot.rotation(frame, measured[0], context) if measured[0] != frame else None
    arm = numeric_arm(robot, tool, selection.J, frame, values, context)
    symbolic = Allowance.starting(PARTS_SECONDS, PART_SECONDS)
    searches = Allowance.starting(PARTS_SECONDS, PART_SECONDS)    # the numeric searches for zeros
    rng = random.Random(seed)
    found, parameters, never, unfinished = [], [], [], []
    for factor, _ in factors:
        if not factor.has(*robot.joint_variables):
            parameters.append(factor)
            continue
        done, closed = symbolic.attempt(solve_factor, robot, factor)
        if not done:
            unfinished.append((Unfinished.CLOSED_FORM, factor))
        for fixed in ([{closed[0]: v} for v in closed[1]] if closed else [{}]):
            x = point_on(robot, factor, fixed, values, rng)
            if x is None and not fixed:
                zeros, x = _searched(robot, factor, values, rng, searches)
                if zeros.outcome is Outcome.NONE and not factor.free_symbols & sampled:
                    never.append(NoZero(factor, zeros.bound, zeros.smallest))
                    continue
            if x is None:
                found.append(Singularity(factor, tuple(fixed.items()), SingularKind.UNKNOWN, "", (), False))
                continue
            done, direction = (symbolic.attempt(symbolic_direction, measured[1], turn, fixed, context) if fixed
                               else (True, None))
            if not done:
                unfinished.append((Unfinished.DIRECTION, len(found) + 1))
            found.append(_singular_set(robot, arm, selection.rows, values, factor, fixed, x, direction))
    return Analysis(tuple(found), tuple(parameters), tuple(never), tuple(unfinished))


def _singular_set(robot: Robot, arm: NumericArm, rows, values, factor, fixed: dict, x: np.ndarray,
                  direction: list | None) -> Singularity:
    """The singular set of ``factor`` (at ``fixed``) classified at its point ``x``, with the
    symbolic lost ``direction`` where there is one, else the numeric one there."""
    Jn = np.array(arm.J(x), dtype=float)
    sigma = np.linalg.svd(Jn, compute_uv=False)
    lost = _lost_direction(Jn)
    kind = classify(arm, x, lost, rows)
    shape = _shape(robot, arm.p, values, fixed, x) if kind is SingularKind.BOUNDARY else ""
    return Singularity(factor, tuple(fixed.items()), kind, shape, tuple(direction or numeric_direction(lost)),
                       bool(sigma.min() < SINGULAR_SIGMA))


def _searched(robot: Robot, factor, values, rng, allowance: Allowance):
    """(:class:`~.zeros.Zeros`, a configuration on the factor's zero set or None) from the search
    over one turn of the revolute joints the factor involves (undecided with a prismatic one,
    or when the search does not finish within the ``allowance``)."""
    joints = [q for q in robot.joint_variables if factor.has(q)]
    parameters = {k: v for k, v in values.items() if k not in robot.joint_variables}
    zeros = None
    if all(robot.is_angle(q) for q in joints):
        _, zeros = allowance.attempt(_search, factor, joints, parameters)
    if zeros is None or zeros.point is None:
        return zeros or Zeros(Outcome.UNDECIDED), None
    at = dict(zip(joints, zeros.point))
    return zeros, np.array([at[q] if q in at else rng.uniform(-np.pi, np.pi) for q in robot.joint_variables])


def _search(factor, joints, parameters):
    form = trig_form(factor, joints, parameters)
    return search(form) if form is not None else None


def symbolic_direction(selection, turn, fixed: dict, context: SolveContext | None = None) -> list | None:
    """The lost direction at a closed-form singular set: a null vector of J^T there, scaled to
    clear its denominators and turned by ``turn`` (a rotation, or None) into the frame asked;
    None when J has more than three rows or constant angles (``simplify=True`` is slow then) or
    the vector is not short."""
    if selection.J.rows > 3 or has_atoms(selection.J):
        return None
    M = compact_matrix(sympy.Matrix(selection.J).xreplace(fixed).T, (), context)
    try:
        null = M.nullspace(simplify=True)
    except (NotImplementedError, ValueError):
        return None
    if len(null) != 1:
        return None
    entries = [sympy.together(x) for x in null[0]]
    denominator = sympy.lcm([sympy.fraction(x)[1] for x in entries])
    v = compact_matrix(sympy.Matrix(entries) * denominator, (), context)
    if turn is not None:
        v = _turn_rows(v, selection.rows, sympy.Matrix(turn).xreplace(fixed), context)
    return list(v) if sum(sympy.count_ops(x) for x in v) <= 40 else None


def numeric_direction(lost: np.ndarray) -> list:
    """A numeric lost direction as exact numbers for its expression: entries within 1e-9 of a whole
    number as that number, the others as the very floats (the presenters round them for display)."""
    return [sympy.Integer(round(x)) if abs(x - round(x)) < 1e-9 else exact_float(x) for x in lost]


def _turn_rows(v, rows, R, context=None) -> sympy.ImmutableMatrix:
    """A direction on whole-block rows (in any order, such as vz, vx, vy) rotated by R."""
    block = TASK_ROWS[:3] if rows[0] in TASK_ROWS[:3] else TASK_ROWS[3:]   # one block of three rows
    turned = R * sympy.Matrix([v[rows.index(name)] for name in block])
    return compact_matrix([turned[block.index(r)] for r in rows], (), context)
