r"""Singularities: where the Jacobian loses rank, symbolically first, then numerically.

On the selected task-space rows (:mod:`kinsolve.kinematics.taskspace`): square $J$ ->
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

import random
from dataclasses import dataclass
from typing import Callable

import numpy as np
import sympy

from ..derivation.results import SingularKind, Singularity
from ..model.formulas import Recursion
from ..model.problem import Tool
from ..model.robot import Robot
from ..model.tasks import TASK_ROWS
from ..symbolic import deadline
from ..symbolic.constants import has_atoms
from ..symbolic.intermediates import jacobian, lambdify
from ..symbolic.simplify import compact_det, compact_matrix
from ..symbolic.sizes import count_ops
from .jacobian import end_transform

SINGULAR_SIGMA = 1e-9
TURN = sympy.Interval.Lopen(-sympy.pi, sympy.pi)
MEASURE_SECONDS = 1.5   # the symbolic rank measure (or J^-1) of an arm with constant angles may take this long
FACTOR_OPS = 400        # a measure of constant angles larger than this is split only where it is a product


def rank_measure(J) -> tuple[sympy.Expr, Recursion]:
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
        return compact_det(J), Recursion.DET
    if rows > cols:
        return compact_det(compact_matrix(J.T * J)), Recursion.DET_JTJ
    return compact_det(compact_matrix(J * J.T)), Recursion.DET_JJT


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


def measure_and_factors(J):
    """((measure, recursion), (coefficient, factors)) of the rows ``J``: :func:`rank_measure`, :func:`factor_measure`."""
    measure, recursion = rank_measure(J)
    return (measure, recursion), factor_measure(measure)


def timed_for_atoms(function, J):
    """``function(J)``; for a J with constant-angle atoms, None when that takes longer than
    :data:`MEASURE_SECONDS` (an arm without them has no such limit)."""
    if not has_atoms(J):
        return function(J)
    return deadline.attempt(MEASURE_SECONDS, function, J)


def symbolic_measure(J):
    """:func:`measure_and_factors`, or None when an arm with generic constant angles gives a measure
    too large to derive within :data:`MEASURE_SECONDS` (:func:`timed_for_atoms`)."""
    return timed_for_atoms(measure_and_factors, J)


def solve_factor(robot: Robot, factor) -> tuple[sympy.Symbol, list] | None:
    """(variable, values over one turn) when the factor depends on one joint and has a closed form."""
    involved = [q for q in robot.joint_variables if factor.has(q)]
    if len(involved) != 1:
        return None
    q = involved[0]
    domain = TURN if robot.is_angle(q) else sympy.S.Reals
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


def numeric_arm(robot: Robot, tool: Tool | None, J, frame: int, values) -> NumericArm:
    q = robot.joint_variables
    fixed = {k: v for k, v in values.items() if k not in q}
    p = sympy.Matrix(end_transform(robot, tool)[:3, 3])
    compiled = [lambdify([q], sympy.Matrix(M), "numpy", fixed=fixed) for M in
                (J, p, jacobian(list(p), q), robot.rotation(0, frame))]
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


def _configurations(robot: Robot, factor) -> list[dict]:
    """The singular sets of one factor: {joint: value} per closed-form value, else one set without."""
    closed = solve_factor(robot, factor)
    if closed:
        q, vals = closed
        return [{q: v} for v in vals]
    return [{}]


def _point_on(robot: Robot, factor, fixed: dict, values, rng) -> np.ndarray | None:
    """A numeric configuration on the factor's zero set: the fixed joints, others random, one root-found."""
    q = robot.joint_variables
    parameters = {k: v for k, v in values.items() if k not in q}
    f = lambdify([q], factor, "numpy", fixed=parameters)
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


def analyse(robot: Robot, tool: Tool | None, selection, frame: int, factors, values, measured=None,
            seed: int = 0) -> tuple[list[Singularity], list]:
    """Every singular configuration (factor, joint value, kind, lost direction, and the check
    sigma_min < 1e-9), and the factors free of joint variables (parameter conditions).

    ``selection`` holds the rows of $J$ in ``frame``, the frame the lost directions are given in;
    ``measured`` (frame, selection) the same rows in the frame of the rank measure, where a
    symbolic lost direction is cheapest to find (it is then turned into ``frame``).
    """
    measured = measured or (frame, selection)
    turn = robot.rotation(frame, measured[0]) if measured[0] != frame else None
    arm = numeric_arm(robot, tool, selection.J, frame, values)
    rng = random.Random(seed)
    found, parameters = [], []
    for factor, _ in factors:
        if not factor.has(*robot.joint_variables):
            parameters.append(factor)
            continue
        for fixed in _configurations(robot, factor):
            at = tuple(fixed.items())
            x = _point_on(robot, factor, fixed, values, rng)
            if x is None:
                found.append(Singularity(factor, at, SingularKind.UNKNOWN, "", (), False))
                continue
            Jn = np.array(arm.J(x), dtype=float)
            sigma = np.linalg.svd(Jn, compute_uv=False)
            lost = _lost_direction(Jn)
            kind = classify(arm, x, lost, selection.rows)
            shape = _shape(robot, arm.p, values, fixed, x) if kind is SingularKind.BOUNDARY else ""
            found.append(Singularity(factor, at, kind, shape,
                                     tuple(_symbolic_direction(measured[1], turn, fixed, lost)),
                                     bool(sigma.min() < SINGULAR_SIGMA)))
    return found, parameters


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
    block = TASK_ROWS[:3] if rows[0] in TASK_ROWS[:3] else TASK_ROWS[3:]   # one block of three rows
    turned = R * sympy.Matrix([v[rows.index(name)] for name in block])
    return compact_matrix([turned[block.index(r)] for r in rows])
