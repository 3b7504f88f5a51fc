r"""Numbers for many configurations at once: a derived closed form compiled once, evaluated with numpy.

The symbolic result (a Jacobian, say) is turned into one numpy function with
common-subexpression elimination (``sympy.lambdify(..., cse=True)``; each intermediate $u_k$
computed once from its definition, :func:`kinsolve.symbolic.intermediates.lambdify`) and applied
to a whole batch of configurations; the values are the same expressions the
derivation shows, so they cannot disagree with it.

>>> t = sympy.Symbol("theta1")
>>> f = compile_matrix(sympy.Matrix([[sympy.cos(t), 1]]), (t,))
>>> f(np.array([[0.0], [np.pi]])).round(12).tolist()
[[[1.0, 1.0]], [[-1.0, 1.0]]]
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Callable, Mapping, Sequence

import numpy as np
import sympy

from ..symbolic.intermediates import Intermediate, lambdify

CHUNK = 8192   # configurations per numpy pass: the temporaries of one pass stay in the CPU cache


def compile_matrix(M, variables: Sequence[sympy.Symbol], constants: Mapping | None = None
                   ) -> Callable[[np.ndarray], np.ndarray]:
    """A function Q (N x k, one configuration per row) -> (N, rows, cols) for the matrix ``M``."""
    constants = dict(constants or {})
    extra = unvalued(M, variables, constants)
    if extra:
        raise ValueError("symbols without values: " + ", ".join(sorted(s.name for s in extra)))
    M = sympy.Matrix(M)
    rows, cols = M.shape
    entries = [e.xreplace(constants) for e in M]
    varying = [k for k, e in enumerate(entries) if e.free_symbols]
    constant = [(k, float(e)) for k, e in enumerate(entries) if not e.free_symbols]
    f = lambdify([list(variables)], [entries[k] for k in varying], "numpy", fixed=constants, cse=True)

    def evaluate(Q: np.ndarray) -> np.ndarray:
        Q = np.atleast_2d(np.asarray(Q, dtype=float))
        QT = np.ascontiguousarray(Q.T)                 # one contiguous row per joint variable
        n = Q.shape[0]
        out = np.empty((rows * cols, n))               # every row is written below
        for start in range(0, n, CHUNK):               # chunks small enough to stay in the cache
            stop = min(start + CHUNK, n)
            for k, v in zip(varying, f(QT[:, start:stop])):
                out[k, start:stop] = v
        for k, v in constant:
            out[k] = v
        return out.reshape(rows, cols, n).transpose(2, 0, 1)

    return evaluate


def unvalued(M, variables: Sequence[sympy.Symbol], constants: Mapping) -> set:
    """The symbols ``M`` depends on (through the definitions of its intermediates too) that are
    neither ``variables`` nor given a value by ``constants``."""
    free = {s for s in sympy.Matrix(M).free_symbols if not isinstance(s, Intermediate)}
    return free - set(variables) - set(constants)


def random_configurations(joints: Sequence, n: int, seed: int = 0, reach: float = 1.0) -> np.ndarray:
    """n configurations: revolute angles uniform in [-pi, pi), prismatic offsets in [-reach, reach)."""
    rng = np.random.default_rng(seed)
    span = np.array([np.pi if link.revolute else reach for link in joints])
    return (rng.random((n, len(joints))) * 2 - 1) * span


@dataclass(frozen=True)
class Survey:
    """Singular-value statistics of a Jacobian over a batch of configurations."""

    samples: int
    manipulability: tuple[float, float, float]   # min, median, max of sqrt(det J J^T)
    sigma_min: tuple[float, float, float]        # min, median, max of the smallest singular value
    near_singular_share: float                   # share with sigma_min <= threshold * sigma_max
    threshold: float
    seconds: float                               # evaluation time of the batch (compiling excluded)


def survey(J_batch: np.ndarray, threshold: float, seconds: float = 0.0) -> Survey:
    """Statistics of a batch (N, m, n) of Jacobians."""
    sigma = np.linalg.svd(J_batch, compute_uv=False)
    smin, smax = sigma.min(axis=1), sigma.max(axis=1)
    manip = np.prod(sigma, axis=1)
    stats = lambda x: (float(x.min()), float(np.median(x)), float(x.max()))  # noqa: E731
    return Survey(len(J_batch), stats(manip), stats(smin), float(np.mean(smin <= threshold * smax)),
                  threshold, seconds)


def jacobian_survey(problem, J, samples: int, seed: int = 0) -> tuple[Survey, tuple[str, ...]]:
    """The manipulability survey of a derived Jacobian over ``samples`` random configurations.

    The rows analysed are chosen as for singularities (the problem's ``rows``, else the
    rows that matter); parameters take the problem's numeric values.
    """
    import time

    from ..errors import InputError
    from .taskspace import select_rows
    robot = problem.robot
    selection = select_rows(J, problem.spec.rows)
    constants = {k: v for k, v in problem.values.items() if k not in robot.joint_variables}
    missing = unvalued(selection.J, robot.joint_variables, constants)
    if missing:
        raise InputError("sampling needs numbers for " + ", ".join(sorted(s.name for s in missing))
                         + " (give them under parameters:)", file=problem.path, field="--samples")
    f = compile_matrix(selection.J, robot.joint_variables, constants)
    Q = random_configurations(robot.joints, samples, seed)
    start = time.perf_counter()
    batch = f(Q)
    seconds = time.perf_counter() - start
    return survey(batch, problem.spec.threshold, seconds), selection.rows
