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

import numpy as np
import sympy

from ..derivation.ids import Unfinished
from ..derivation.results import NoZero, SingularKind, Singularity, Unreal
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
from .folds import NumericArm, classify, numeric_arm, shape
from .roots import ClosedForm, Linear, solve_factor
from .zeros import Outcome, Zeros, point_on, search, trig_form

SINGULAR_SIGMA = 1e-9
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
    kept = measured_columns(J)
    if len(kept) < J.cols:
        J = J.extract(list(range(J.rows)), list(kept))
    rows, cols = J.shape
    if rows == cols:
        return compact_det(J, context), Recursion.DET
    if rows > cols:
        return compact_det(compact_matrix(J.T * J, (), context), context), Recursion.DET_JTJ
    return compact_det(compact_matrix(J * J.T, (), context), context), Recursion.DET_JJT


def measured_columns(J) -> tuple[int, ...]:
    """The columns of J the rank measure is taken of: all, or -- when some are identically zero
    on the selected rows and enough others are left -- the others (a zero column changes no rank).

    >>> measured_columns(sympy.Matrix([[sympy.Symbol("x"), 0]])), measured_columns(sympy.Matrix([[1, 0], [0, 0]]))
    ((0,), (0, 1))
    """
    nonzero = tuple(c for c in range(J.cols) if any(x != 0 for x in J.col(c)))
    return nonzero if 0 < len(nonzero) < J.cols and len(nonzero) >= J.rows else tuple(range(J.cols))


def column_selection(J) -> sympy.ImmutableMatrix | None:
    """C with J C the columns :func:`measured_columns` keeps (None: all of them).

    >>> column_selection(sympy.Matrix([[sympy.Symbol("x"), 0]]))
    Matrix([
    [1],
    [0]])
    """
    kept = measured_columns(J)
    if len(kept) == J.cols:
        return None
    return sympy.ImmutableMatrix(J.cols, len(kept), lambda i, k: int(i == kept[k]))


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


def sample_values(robot: Robot, values: dict, seed: int = 0) -> dict:
    """Numbers for every symbol: the given ``values``, else seeded random lengths in [0.5, 1.5]."""
    rng = random.Random(seed)
    values = {s: v for s, v in values.items() if not sympy.sympify(v).free_symbols}
    for s in robot.symbols:
        values.setdefault(s, sympy.Rational(rng.randint(50, 150), 100))
    return values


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


@dataclass(frozen=True)
class Numbers:
    """What the numbers of a singular set are computed with: the compiled arm, every symbol's value,
    the lengths among them drawn because the problem gives none (``drawn``), and the problem's
    configuration (None: it gives none)."""

    arm: NumericArm
    values: dict
    drawn: tuple[tuple[sympy.Symbol, sympy.Expr], ...]
    configuration: dict | None


def analyse(robot: Robot, tool: Tool | None, selection, frame: int, factors, values, measured=None,
            seed: int = 0, sampled=frozenset(), configuration: dict | None = None,
            context: SolveContext | None = None) -> Analysis:
    """Every singular configuration (factor, joint value, kind, lost direction, and the check
    sigma_min < 1e-9), the factors free of joint variables (parameter conditions) and the factors
    that vanish nowhere (:mod:`.zeros`, or a linear factor's closed form; claimed only when none of
    their parameters is among the ``sampled`` ones, :func:`sample_values`).

    ``selection`` holds the rows of $J$ in ``frame``, the frame the lost directions are given in;
    ``measured`` (frame, selection) the same rows in the frame of the rank measure, where a
    symbolic lost direction is cheapest to find (it is then turned into ``frame``). The symbolic
    parts -- closed forms, lost directions -- share :data:`PARTS_SECONDS`, each at most
    :data:`PART_SECONDS`; one that does not finish is done numerically and listed as unfinished.
    The numeric searches for a factor's zeros (:func:`~.zeros.search`) have a time of their own, alike.
    Numbers of a lost direction belong to the problem's ``configuration`` where it lies on the set
    (completed with the set's joint value), else to the point used, which the result names.
    """
    measured = measured or (frame, selection)
    turn = robot.rotation(frame, measured[0], context) if measured[0] != frame else None
    lengths = sorted(sampled & selection.J.free_symbols, key=lambda s: s.name)
    numbers = Numbers(numeric_arm(robot, tool, selection.J, frame, values, context), values,
                      tuple((s, values[s]) for s in lengths), configuration)
    symbolic = Allowance.starting(PARTS_SECONDS, PART_SECONDS)
    searches = Allowance.starting(PARTS_SECONDS, PART_SECONDS)    # the numeric searches for zeros
    given = {k: v for k, v in values.items() if k not in sampled and k not in robot.joint_variables}
    rng = random.Random(seed)
    found, parameters, never, unfinished = [], [], [], []
    for factor, _ in factors:
        if not factor.has(*robot.joint_variables):
            parameters.append(factor)
            continue
        done, closed = symbolic.attempt(solve_factor, robot, factor, given)
        if not done:
            unfinished.append((Unfinished.CLOSED_FORM, factor))
        if closed is not None and not closed.values:          # no real zero for the given lengths
            never.append(unreal(closed.linear, factor, given))
            continue
        own = _real_lengths(robot, tool, selection, frame, numbers, closed, sampled, seed, context)
        for fixed in ([{closed.joint: v} for v in closed.values] if closed else [{}]):
            x = point_on(robot, factor, fixed, own.values, rng)
            if x is None and not fixed:
                zeros, x = _searched(robot, factor, own.values, rng, searches)
                if zeros.outcome is Outcome.NONE and not factor.free_symbols & sampled:
                    never.append(NoZero(factor, zeros.bound, zeros.smallest))
                    continue
            if x is None:
                found.append(Singularity(factor, tuple(fixed.items()), SingularKind.UNKNOWN, "", (), False))
                continue
            done, direction = _direction(robot, measured[1], turn, own, factor, fixed, x, rng, symbolic, context)
            if not done:
                unfinished.append((Unfinished.DIRECTION, len(found) + 1))
            bounded = closed.linear.ratio if closed is not None and closed.bounded else None
            found.append(_singular_set(robot, own, selection.rows, factor, fixed, x, direction, bounded, context))
    return Analysis(tuple(found), tuple(parameters), tuple(never), tuple(unfinished))


def _direction(robot: Robot, measured, turn, numbers: Numbers, factor, fixed: dict, x: np.ndarray, rng,
               allowance: Allowance, context: SolveContext | None = None):
    """(done, the symbolic lost direction or None) of a singular set, within the ``allowance``: at a
    closed form :func:`symbolic_direction`, else :func:`set_direction`, checked at ``x`` and two more
    points of the set."""
    if fixed:
        return allowance.attempt(symbolic_direction, measured, turn, fixed, context)
    points = [x] + [y for y in (point_on(robot, factor, {}, numbers.values, rng) for _ in range(2)) if y is not None]
    return allowance.attempt(set_direction, robot, measured, turn, numbers, points, context)


def unreal(linear: Linear, factor, given: dict) -> NoZero:
    r"""A linear factor without a real zero for the ``given`` lengths: $|A + B\cos q| \ge |A| - |B|$
    everywhere, and equal somewhere."""
    least = linear.smallest(given)
    return NoZero(factor, least, least, Unreal(linear.trig, linear.ratio,
                                               float(sympy.N(linear.ratio.xreplace(given)))))


def _real_lengths(robot: Robot, tool, selection, frame: int, numbers: Numbers, closed: ClosedForm | None,
                  sampled, seed: int, context: SolveContext | None = None) -> Numbers:
    r"""The numbers for the sets of ``closed``: where its values are real only for some lengths
    ($|r| \le 1$) and the drawn lengths miss them, lengths drawn again (seeded) until $|r| < 1$."""
    if closed is None or not closed.bounded:
        return numbers
    ratio, values = closed.linear.ratio, numbers.values
    drawn = sorted(sampled & ratio.free_symbols, key=lambda s: s.name)
    for attempt in range(50):
        r = complex(sympy.N(ratio.xreplace(values)))
        if abs(r.imag) < 1e-12 and abs(r.real) < 0.999:
            break
        rng = random.Random(seed + attempt + 1)
        values = {**values, **{s: sympy.Rational(rng.randint(50, 150), 100) for s in drawn}}
    if values is numbers.values:
        return numbers
    lengths = tuple((s, values[s]) for s, _ in numbers.drawn)
    return Numbers(numeric_arm(robot, tool, selection.J, frame, values, context), values, lengths, numbers.configuration)


def _singular_set(robot: Robot, numbers: Numbers, rows, factor, fixed: dict, x: np.ndarray,
                  direction: list | None, bounded, context: SolveContext | None = None) -> Singularity:
    """The singular set of ``factor`` (at ``fixed``) classified at its point ``x``, with the
    symbolic lost ``direction`` where there is one (numbers at the problem's configuration, where
    it has one), else the numeric one at the configuration :func:`_numbers_at` names."""
    arm = numbers.arm
    Jn = np.array(arm.J(x), dtype=float)
    sigma = np.linalg.svd(Jn, compute_uv=False)
    kind = classify(arm, x, _lost_direction(Jn), rows)
    joint = _singular_joint(robot, factor, fixed)
    form = shape(robot, arm, joint, x) if kind is SingularKind.BOUNDARY else ""
    at, point, chosen = _numbers_at(robot, numbers, factor, fixed, x)
    if direction is not None:
        at, chosen, drawn = (() if chosen else at), False, ()
    else:
        direction, drawn = numeric_direction(_lost_direction(np.array(arm.J(point), dtype=float))), numbers.drawn
    return Singularity(factor, tuple(fixed.items()), kind, form, tuple(direction), bool(sigma.min() < SINGULAR_SIGMA),
                       at, chosen, drawn, bounded)


def _singular_joint(robot: Robot, factor, fixed: dict):
    """The one joint a singular set is a condition on (its closed form's), else None."""
    if fixed:
        return next(iter(fixed)) if len(fixed) == 1 else None
    involved = [q for q in robot.joint_variables if factor.has(q)]
    return involved[0] if len(involved) == 1 else None


def _numbers_at(robot: Robot, numbers: Numbers, factor, fixed: dict, x: np.ndarray):
    """(configuration, its numbers, chosen): the problem's configuration completed with the set's
    joint value (``fixed``) where that lies on the set with one direction lost, else the point ``x``
    the analysis found on it (``chosen``)."""
    joints = robot.joint_variables
    if numbers.configuration is not None:
        completed = {**numbers.configuration, **fixed}
        parameters = {k: v for k, v in numbers.values.items() if k not in joints}
        point = np.array([complex(sympy.N(sympy.sympify(completed[q]).xreplace(parameters))) for q in joints])
        if np.all(np.abs(point.imag) < 1e-12) and _one_lost(numbers.arm, point.real):
            return tuple((q, completed[q]) for q in joints), point.real, False
    return tuple((q, exact_float(float(v))) for q, v in zip(joints, x)), x, True


def _one_lost(arm: NumericArm, point: np.ndarray) -> bool:
    """Whether J loses exactly one direction at ``point``."""
    sigma = np.linalg.svd(np.array(arm.J(point), dtype=float), compute_uv=False)
    if sigma.min() >= SINGULAR_SIGMA:
        return False
    return len(sigma) < 2 or np.sort(sigma)[1] > 1e-6 * max(1.0, sigma.max())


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


def set_direction(robot: Robot, measured, turn, numbers: Numbers, points: list, context: SolveContext | None = None
                  ) -> list | None:
    r"""The lost direction on a singular set without a closed form, symbolic: a row of $\operatorname{adj}J$
    ($\operatorname{adj}J\,J = \det J\,I$, so each row is a null vector of $J^T$ wherever $\det J = 0$),
    cleared of the factors its entries share, turned into the frame asked -- the shortest one that is
    no longer than a few terms, checked at the set's ``points`` (in the frame asked, with the numbers'
    lengths): not zero there, and $u^TJ = 0$ (a shared factor that vanishes on the set would fail).
    None for J not square, of more than three rows or with constant angles."""
    J = sympy.Matrix(measured.J)
    if not J.is_square or J.rows > 3 or has_atoms(J):
        return None
    fixed = {k: v for k, v in numbers.values.items() if k not in robot.joint_variables}
    checks = [np.array(numbers.arm.J(x), dtype=float) for x in points]
    for v in sorted(_adjugate_rows(J, context), key=lambda v: sum(sympy.count_ops(x) for x in v)):
        v = _turn_rows(v, measured.rows, sympy.Matrix(turn), context) if turn is not None else v
        if sum(sympy.count_ops(x) for x in v) > 40:
            return None
        f = lambdify([robot.joint_variables], sympy.Matrix(v), "numpy", fixed=fixed)
        if all(_null_at(np.ravel(np.array(f(x), dtype=float)), Jn) for x, Jn in zip(points, checks)):
            return list(v)
    return None


def _adjugate_rows(J, context: SolveContext | None = None) -> list:
    """The rows of adj J that are not zero, each divided by what its entries share."""
    rows = []
    adjugate = compact_matrix(J.adjugate(), (), context)
    for r in range(adjugate.rows):
        row = [sympy.factor(x) for x in adjugate.row(r)]
        if all(x == 0 for x in row):
            continue
        shared = sympy.gcd_list([x for x in row if x != 0])
        rows.append(compact_matrix([sympy.cancel(x / shared) for x in row], (), context))
    return rows


def _null_at(u: np.ndarray, Jn: np.ndarray) -> bool:
    """``u`` is not zero and $u^TJ = 0$ (within rounding)."""
    size = float(np.linalg.norm(u))
    return size > 1e-9 and float(np.linalg.norm(u @ Jn)) <= 1e-9 * size * max(1.0, float(np.linalg.norm(Jn)))


def numeric_direction(lost: np.ndarray) -> list:
    """A numeric lost direction as exact numbers for its expression: entries within 1e-9 of a whole
    number as that number, the others as the very floats (the presenters round them for display)."""
    return [sympy.Integer(round(x)) if abs(x - round(x)) < 1e-9 else exact_float(x) for x in lost]


def _turn_rows(v, rows, R, context=None) -> sympy.ImmutableMatrix:
    """A direction on whole-block rows (in any order, such as vz, vx, vy) rotated by R."""
    block = TASK_ROWS[:3] if rows[0] in TASK_ROWS[:3] else TASK_ROWS[3:]   # one block of three rows
    turned = R * sympy.Matrix([v[rows.index(name)] for name in block])
    return compact_matrix([turned[block.index(r)] for r in rows], (), context)
