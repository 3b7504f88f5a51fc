r"""The Cartesian rows a task cares about, and how well conditioned a Jacobian is there.

A 6xn Jacobian of an arm with fewer than six joints always has dependent rows:
$\det(JJ^T) \equiv 0$. The analysis therefore works on selected rows: the ones the
problem names (``rows: [vx, vy]``), else the rows that are not identically zero --
and when those are still more than the joints while the non-zero translational rows
are exactly as many, those (a positioning arm: the planar 2R's $v_x, v_y$, a 3R
arm's $v_x, v_y, v_z$).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import sympy

from ..derivation.ids import Note, NoteCode
from ..derivation.results import Conditioning
from ..model.tasks import TASK_ROWS as ROWS
from ..symbolic.constants import has_named_values
from ..symbolic.context import SolveContext
from ..symbolic.evaluation import value_at
from ..symbolic.normal import is_zero


@dataclass(frozen=True)
class Selection:
    """Rows picked from a 6xn Jacobian, and why: the rows dropped as identically zero, the
    translational rows chosen for a positioning arm (``reduced``), the frame the J was taken in
    when another one has more zeros (``measure_frame``, with ``frame`` the one asked)."""

    rows: tuple[str, ...]
    J: sympy.ImmutableMatrix
    dropped: tuple[str, ...] = ()
    reduced: tuple[int, int] | None = None       # (rows before, joints) when the translational rows were chosen
    measure_frame: tuple[int, int] | None = None  # (frame taken, frame asked)
    whole: sympy.ImmutableMatrix | None = None    # the 6xn J the rows were picked from

    @property
    def operands(self) -> tuple[tuple[str, sympy.ImmutableMatrix], ...]:
        """The constants of the rows' step (:func:`~kinsolve.kinematics.matrices.selected_rows`):
        the whole ``J`` and ``S``, the 0/1 matrix that picks the rows."""
        S = sympy.ImmutableMatrix(len(self.rows), 6, lambda r, c: int(ROWS[c] == self.rows[r]))
        return (("J", self.whole), ("S", S))

    @property
    def note(self) -> Note | None:
        """The coded note on the choice, None when there is nothing to say."""
        if not (self.dropped or self.reduced or self.measure_frame):
            return None
        return Note.of(NoteCode.ROW_SELECTION, dropped=self.dropped, reduced=self.reduced, rows=self.rows,
                       measure_frame=self.measure_frame)



def select_rows(J, rows: tuple[str, ...] | None = None, context: SolveContext | None = None) -> Selection:
    """The task-space rows of ``J`` (6xn, rows vx..wz) to analyse.

    >>> t1, t2 = sympy.symbols("theta1 theta2")
    >>> s1, c1, s12, c12 = sympy.sin(t1), sympy.cos(t1), sympy.sin(t1 + t2), sympy.cos(t1 + t2)
    >>> J = sympy.Matrix([[-s1 - s12, -s12], [c1 + c12, c12], [0, 0], [0, 0], [0, 0], [1, 1]])
    >>> select_rows(J).rows
    ('vx', 'vy')
    """
    dropped, reduced = (), None
    if rows:
        chosen = tuple(rows)
    else:
        chosen = tuple(r for i, r in enumerate(ROWS) if not all(is_zero(x, context) for x in J.row(i)))
        dropped = tuple(r for r in ROWS if r not in chosen)
        translational = tuple(r for r in chosen if r in ROWS[:3])
        if len(chosen) > J.cols and len(translational) == J.cols:
            reduced = (len(chosen), J.cols)
            chosen = translational
    picked = sympy.ImmutableMatrix.vstack(*(J.row(ROWS.index(r)) for r in chosen))
    return Selection(chosen, picked, dropped, reduced, whole=sympy.ImmutableMatrix(J))


def row_turn(rows: tuple[str, ...], R) -> sympy.ImmutableMatrix:
    r"""The rotation ``R`` acting on a direction given on ``rows`` (whole $v$ and/or $\omega$ blocks,
    in any order): entry $(a, b)$ is $R$'s entry for rows $a$ and $b$ of one block, else 0.

    >>> row_turn(("vy", "vx"), sympy.Matrix([[0, -1, 0], [1, 0, 0], [0, 0, 1]]))
    Matrix([
    [ 0, 1],
    [-1, 0]])
    """
    def entry(a: int, b: int):
        (ka, ia), (kb, ib) = divmod(ROWS.index(rows[a]), 3), divmod(ROWS.index(rows[b]), 3)
        return R[ia, ib] if ka == kb else 0
    return sympy.ImmutableMatrix(len(rows), len(rows), entry)


def numeric(M, values) -> np.ndarray | None:
    """A matrix at ``values`` as floats, or None while symbols remain."""
    M = sympy.Matrix(M)
    if has_named_values(M):        # constant angles, u's (by their definitions): 40-digit evaluation, fast
        entries = [value_at(x, values) for x in M]
        return None if None in entries else np.array(entries, dtype=float).reshape(M.shape)
    M = M.xreplace(dict(values))
    if M.free_symbols:
        return None
    return np.array(M.evalf(), dtype=float)


def conditioning(J: np.ndarray, threshold: float) -> Conditioning:
    r"""Rank, singular values, condition number and manipulability of a numeric J, and the
    direction of the task space that goes with $\sigma_{min}$ (the left singular vector: the end
    point moves least that way, and not at all when the rank drops).

    ``near_singular`` when $\sigma_{min} \le$ ``threshold`` $\cdot\,\sigma_{max}$.

    >>> c = conditioning(np.array([[1.0, 0.0], [0.0, 1e-12]]), 1e-2)
    >>> c.rank, c.near_singular, c.condition_number
    (1, True, None)
    """
    U, sigma, _ = np.linalg.svd(J)
    smax = float(sigma.max()) if sigma.size else 0.0
    smin = float(sigma.min()) if sigma.size == min(J.shape) and sigma.size else 0.0
    tol = 1e-9 * max(smax, 1.0)
    rank = int((sigma > tol).sum())
    full = min(J.shape)
    cond = smax / smin if rank == full and smin > 0 else None
    square = J @ J.T if J.shape[0] <= J.shape[1] else J.T @ J
    manip = float(np.sqrt(max(np.linalg.det(square), 0.0)))
    det = float(np.linalg.det(J)) if J.shape[0] == J.shape[1] else None
    weakest = U[:, full - 1] if full else np.zeros(0)
    if weakest.size and weakest[np.argmax(np.abs(weakest))] < 0:
        weakest = -weakest                 # its largest entry positive, as the lost directions are
    return Conditioning(rank, smin, smax, cond, manip, det, rank < full or smin <= threshold * smax,
                        tuple(float(x) for x in weakest))
