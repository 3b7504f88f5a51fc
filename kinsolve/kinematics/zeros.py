r"""Where a factor of the rank measure vanishes, decided numerically -- with a proof either way.

A factor $f$ of the revolute joints $q_1 \dots q_k$ it involves is a polynomial in their sines
and cosines, $f = \sum_t c_t \prod_j s_j^{a_{tj}} c_j^{b_{tj}}$ (numeric $c_t$ once the
parameters have values). Since $|s_j|, |c_j| \le 1$, its slope is bounded everywhere:
$|\partial f/\partial q_j| \le L_j = \sum_t |c_t|\,(a_{tj} + b_{tj})$, so on a box of half-widths
$h_j$ around a point $x$, $|f| \ge |f(x)| - \sum_j L_j h_j$. :func:`search` covers one turn of
each joint with boxes and decides:

* ``CROSSES`` -- $f$ takes both signs: it has a zero (one turn of each joint is connected),
  found by bisection between the two points;
* ``TOUCHES`` -- no change of sign, but $|f| \le$ ``TOUCH`` $\cdot S$ ($S = \sum_t |c_t|$) at a
  point: $f$ may only touch zero there (a double root such as $(1 - c_2)^2$), so the point is
  refined and taken as a zero -- never as "no zero";
* ``NONE`` -- every box satisfies $|f(x)| > \sum_j L_j h_j + $ ``MARGIN`` $\cdot S$ (the rounding
  of the evaluation): $f$ has no zero, and $|f|$ is at least the smallest of those differences
  (``bound``);
* ``UNDECIDED`` -- boxes remain after ``MAX_LEVELS`` splittings or ``MAX_BOXES`` boxes (fewer
  for a long factor: ``TERM_BOXES`` boxes times terms).

Boxes that are not excluded are split in three along every joint (their centres stay).
:func:`point_on` comes first, as the cheaper way to a point: a change of sign along lines
through random configurations.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import sympy

from ..errors import Unsupported
from ..model.formulas import Identifier
from ..model.robot import Robot
from ..symbolic.constants import ConstantAngle
from ..symbolic.intermediates import lambdify
from ..symbolic.normal import trig_terms

TOUCH = 1e-9          # |f| below this share of S: a possible zero
MARGIN = 1e-10        # the rounding of a float evaluation, as a share of S
FIRST_BOXES = 200_000
MAX_BOXES = 400_000
TERM_BOXES = 20_000_000   # boxes times terms per level at the most: a long factor gets fewer boxes
MAX_LEVELS = 30


class Outcome(Identifier):
    CROSSES = "crosses"
    TOUCHES = "touches"
    NONE = "none"
    UNDECIDED = "undecided"


@dataclass(frozen=True)
class Zeros:
    """What :func:`search` found: the outcome, a zero (the joints' values, in order) for
    ``CROSSES`` and ``TOUCHES``, and for ``NONE`` a lower bound of $|f|$ over every turn."""

    outcome: Outcome
    point: tuple[float, ...] | None = None
    bound: float | None = None
    smallest: float | None = None        # NONE: the smallest |f| met (the minimum lies in [bound, smallest])


@dataclass(frozen=True)
class TrigForm:
    r"""$f$ as numeric terms: ``coefficients`` $c_t$ and the exponents ``sines`` $a_{tj}$,
    ``cosines`` $b_{tj}$ (terms x joints)."""

    coefficients: np.ndarray
    sines: np.ndarray
    cosines: np.ndarray

    @property
    def size(self) -> float:
        return float(np.abs(self.coefficients).sum())

    @property
    def slopes(self) -> np.ndarray:
        r"""$L_j$, a bound of $|\partial f/\partial q_j|$ everywhere."""
        return np.abs(self.coefficients) @ (self.sines + self.cosines)

    def __call__(self, x: np.ndarray) -> np.ndarray:
        """$f$ at points ``x`` (points x joints)."""
        s, c = np.sin(x), np.cos(x)
        out = np.zeros(len(x))
        for coeff, a, b in zip(self.coefficients, self.sines, self.cosines):
            out += coeff * np.prod(s ** a * c ** b, axis=1)
        return out

    def slope(self, x: np.ndarray, j: int) -> np.ndarray:
        r"""$\partial f/\partial q_j$ at points ``x``."""
        s, c = np.sin(x), np.cos(x)
        out = np.zeros(len(x))
        for coeff, a, b in zip(self.coefficients, self.sines, self.cosines):
            rest = np.prod(np.delete(s ** a * c ** b, j, axis=1), axis=1)
            aj, bj, sj, cj = a[j], b[j], s[:, j], c[:, j]
            out += coeff * rest * (aj * sj ** max(aj - 1, 0) * cj ** (bj + 1)
                                   - bj * sj ** (aj + 1) * cj ** max(bj - 1, 0))
        return out


def point_on(robot: Robot, factor, fixed: dict, values, rng) -> np.ndarray | None:
    """A numeric configuration on the factor's zero set: the fixed joints, others random, one root-found
    (None when a fixed value is not real with these ``values``)."""
    q = robot.joint_variables
    parameters = {k: v for k, v in values.items() if k not in q}
    f = lambdify([q], factor, "numpy", fixed=parameters)
    at = {v: complex(sympy.N(sympy.sympify(value).xreplace(parameters))) for v, value in fixed.items()}
    if any(abs(v.imag) > 1e-12 for v in at.values()):
        return None                 # a closed form that is not real with these lengths
    at = {v: value.real for v, value in at.items()}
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
            on = np.where(np.abs(ys) < 1e-12)[0]        # a zero on the grid itself (theta = 0, pi)
            if len(on):
                x[k] = grid[on[0]]
                return x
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


def trig_form(factor, joints, parameters: dict) -> TrigForm | None:
    """``factor`` as a :class:`TrigForm` in the sines and cosines of ``joints`` (revolute), with
    ``parameters`` (numbers; constant angles keep their symbols, evaluated at their values);
    None when it is not such a polynomial."""
    numbers = {k: v for k, v in parameters.items() if not isinstance(k, ConstantAngle)}
    terms = _terms(sympy.sympify(factor).xreplace(numbers), joints)
    if terms is None:
        return None
    index = {q: j for j, q in enumerate(joints)}
    atoms = {s for s in parameters if isinstance(s, ConstantAngle)}
    rows = []
    for coeff, factors in terms:
        a, b, rest = [0] * len(joints), [0] * len(joints), coeff
        for g, k in factors.items():
            q = g.args[0] if isinstance(g, (sympy.sin, sympy.cos)) else None
            if q in index:
                (a if isinstance(g, sympy.sin) else b)[index[q]] += k
            elif g.free_symbols <= atoms:
                rest *= g ** k              # a constant angle's sine or cosine: a number
            else:
                return None                 # another variable (a prismatic joint), or a symbol without a value
        value = complex(sympy.N(rest.xreplace(parameters), 20)) if rest.free_symbols else complex(rest)
        if abs(value.imag) > 1e-12 * max(1.0, abs(value.real)):
            return None
        rows.append((value.real, a, b))
    if not rows:
        return None
    coefficients, sines, cosines = zip(*rows)
    return TrigForm(np.array(coefficients), np.array(sines, dtype=int), np.array(cosines, dtype=int))


def _terms(expr, joints) -> list[tuple[sympy.Expr, dict]] | None:
    r"""(coefficient, {generator: exponent}) of ``expr`` expanded in single-angle sines and
    cosines: :func:`~kinsolve.symbolic.normal.trig_terms`, else sympy's ``expand_trig`` (angles
    with constant parts such as $\theta + \pi/5$); None when it is no such polynomial."""
    try:
        return trig_terms(expr)
    except Unsupported:
        pass
    gens = [g for q in joints for g in (sympy.sin(q), sympy.cos(q))]
    try:
        poly = sympy.Poly(sympy.expand(sympy.expand_trig(expr)), *gens)
    except sympy.PolynomialError:
        return None
    return [(coeff, {g: k for g, k in zip(gens, monomial) if k}) for monomial, coeff in poly.terms()]


def _first_grid(k: int, boxes: int) -> tuple[np.ndarray, float]:
    """About ``boxes`` box centres covering one turn of ``k`` joints (0 and -pi among each joint's
    values), and their width."""
    n = max(4, min(720, int(boxes ** (1.0 / k)) // 2 * 2))
    axis = -np.pi + 2 * np.pi * np.arange(n) / n
    grid = np.stack(np.meshgrid(*([axis] * k), indexing="ij"), axis=-1).reshape(-1, k)
    return grid, 2 * np.pi / n


def _split(centres: np.ndarray, width: float) -> np.ndarray:
    """Each box into 3**k boxes of a third of the width."""
    k = centres.shape[1]
    offsets = np.stack(np.meshgrid(*([np.array([-1.0, 0.0, 1.0]) * width / 3] * k), indexing="ij"),
                       axis=-1).reshape(-1, k)
    return (centres[:, None, :] + offsets[None, :, :]).reshape(-1, k)


def search(f: TrigForm) -> Zeros:
    """Whether ``f`` vanishes on one turn of its joints (see the module's docstring)."""
    size, slopes = f.size, f.slopes
    k = f.sines.shape[1]
    most = min(MAX_BOXES, TERM_BOXES // len(f.coefficients))
    centres, width = _first_grid(k, min(FIRST_BOXES, most // 2))
    bound, smallest = np.inf, np.inf
    for _ in range(MAX_LEVELS):
        y = f(centres)
        positive, negative = y > MARGIN * size, y < -MARGIN * size
        if positive.any() and negative.any():
            return Zeros(Outcome.CROSSES, _bisect(f, centres[negative.argmax()], centres[positive.argmax()]))
        least = int(np.abs(y).argmin())
        smallest = min(smallest, float(abs(y[least])))
        if abs(y[least]) <= TOUCH * size:
            refined = np.array(_refine(f, centres[least], width))
            better = abs(f(refined[None, :])[0]) < abs(y[least])
            return Zeros(Outcome.TOUCHES, tuple(float(v) for v in (refined if better else centres[least])))
        gap = np.abs(y) - slopes.sum() * width / 2 - MARGIN * size
        kept = gap <= 0
        if (~kept).any():
            bound = min(bound, float(gap[~kept].min()))
        if not kept.any():
            return Zeros(Outcome.NONE, bound=bound, smallest=smallest)
        if kept.sum() * 3 ** k > most:
            break
        centres, width = _split(centres[kept], width), width / 3
    return Zeros(Outcome.UNDECIDED)


def _bisect(f: TrigForm, low: np.ndarray, high: np.ndarray) -> tuple[float, ...]:
    """A zero on the segment from ``low`` (f < 0) to ``high`` (f > 0)."""
    for _ in range(80):
        middle = (low + high) / 2
        if f(middle[None, :])[0] < 0:
            low = middle
        else:
            high = middle
    return tuple(float(v) for v in (low + high) / 2)


def _refine(f: TrigForm, x: np.ndarray, width: float) -> tuple[float, ...]:
    """A touching zero near ``x``: for one joint the zero of the slope (f has a minimum of |f|
    there), else a compass search on |f|."""
    if len(x) == 1:
        a, b = x - width, x + width
        da, db = f.slope(a[None, :], 0)[0], f.slope(b[None, :], 0)[0]
        if da * db < 0:
            for _ in range(80):
                m = (a + b) / 2
                dm = f.slope(m[None, :], 0)[0]
                a, b, da = (m, b, dm) if np.sign(dm) == np.sign(da) else (a, m, da)
            return (float(((a + b) / 2)[0]),)
    step, best = width, abs(f(x[None, :])[0])
    while step > 1e-13:
        moves = np.concatenate([x + step * np.eye(len(x)), x - step * np.eye(len(x))])
        values = np.abs(f(moves))
        if values.min() < best:
            best, x = float(values.min()), moves[values.argmin()]
        else:
            step /= 2
    return tuple(float(v) for v in x)
