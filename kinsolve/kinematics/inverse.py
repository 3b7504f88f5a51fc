r"""Joint rates from a wanted Cartesian velocity: $\dot q$ with $J\dot q = \dot y$ on the selected rows.

* square and regular: $\dot q = J^{-1}\dot y$, with $J^{-1} = \operatorname{adj}J/\det J$ symbolically
  (the lecture's $\frac{1}{a_1a_2s_2}(\dots)$);
* tall (more rows than joints): least squares $\dot q = (J^TJ)^{-1}J^T\dot y$, with the residual;
* wide (more joints): the minimum-norm solution $\dot q = J^T(JJ^T)^{-1}\dot y$; every null-space
  motion may be added;
* at or near a singularity ($\sigma_{min} \le$ threshold $\cdot\,\sigma_{max}$) the plain inverse is
  refused and the damped least-squares solution $\dot q = J^T(JJ^T + \lambda^2 I)^{-1}\dot y$ is given,
  with its damping $\lambda$ stated.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import sympy

from ..derivation.results import Conditioning, InverseMethod
from ..symbolic.context import SolveContext
from ..symbolic.simplify import compact, compact_matrix
from .taskspace import conditioning


def symbolic_inverse(J, context: SolveContext | None = None) -> tuple[sympy.Expr, sympy.ImmutableMatrix]:
    """(det J, adj J) of a square J, compacted: J^-1 = adj J / det J."""
    J = sympy.Matrix(J)
    return (compact(J.det(method="berkowitz"), (), context),
            compact_matrix(J.adjugate(method="berkowitz"), (), context))


def damped(Jn: np.ndarray, y: np.ndarray, damping: float) -> np.ndarray:
    r"""Damped least squares $J^T(JJ^T + \lambda^2I)^{-1}y$ (finite at any configuration).
    Shapes: J (m, n), y (m,) -> (n,).

    >>> damped(np.array([[1.0, 0.0], [0.0, 0.0]]), np.array([1.0, 1.0]), 0.1).round(6).tolist()
    [0.990099, 0.0]
    """
    m = Jn.shape[0]
    return Jn.T @ np.linalg.solve(Jn @ Jn.T + damping ** 2 * np.eye(m), y)


@dataclass(frozen=True)
class Solution:
    """The numeric joint rates, how they were found, and the numbers that decided it."""

    rates: np.ndarray
    method: InverseMethod
    residual: float
    conditioning: Conditioning
    damping: float | None = None           # lambda, for the damped solution


def solve_rates(Jn: np.ndarray, yn: np.ndarray, threshold: float, damping: float | None) -> Solution:
    r"""$\dot q$ for $J\dot q = \dot y$ at numbers: the inverse, least squares, minimum norm, or
    damped least squares where $J$ is (near) singular (``damping`` None: chosen as
    $\max(10^{-3}, 0.1\,\sigma_{max}\sqrt{\text{threshold}})$).

    >>> s = solve_rates(np.array([[2.0, 0.0], [0.0, 1.0]]), np.array([1.0, 1.0]), 1e-2, None)
    >>> s.rates.tolist(), str(s.method)
    ([0.5, 1.0], 'inverse')
    """
    y = yn.ravel()
    c = conditioning(Jn, threshold)
    lam = None
    if c.near_singular:
        lam = damping or max(1e-3, 0.1 * c.sigma_max * threshold ** 0.5)
        qd, method = damped(Jn, y, lam), InverseMethod.DAMPED
    elif Jn.shape[0] == Jn.shape[1]:
        qd, method = np.linalg.solve(Jn, y), InverseMethod.INVERSE
    elif Jn.shape[0] > Jn.shape[1]:
        qd, method = np.linalg.solve(Jn.T @ Jn, Jn.T @ y), InverseMethod.LEAST_SQUARES
    else:
        qd, method = Jn.T @ np.linalg.solve(Jn @ Jn.T, y), InverseMethod.MINIMUM_NORM
    return Solution(qd, method, float(np.linalg.norm(Jn @ qd - y)), c, lam)
