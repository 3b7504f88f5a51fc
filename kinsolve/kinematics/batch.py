r"""Numbers for many configurations at once: a derived closed form compiled once, evaluated with numpy.

The symbolic result (a Jacobian, say) is turned into one numpy function with
common-subexpression elimination (``sympy.lambdify(..., cse=True)``; each intermediate $u_k$
computed once from its definition, :func:`kinsolve.symbolic.intermediates.lambdify`) and applied
to a whole batch of configurations; the values are the same expressions the
derivation shows, so they cannot disagree with it.  The ``--samples`` surveys are here: a
Jacobian's manipulability over random configurations (:func:`jacobian_samples`) and the joint
torques of an inverse dynamics over random states, checked against the numeric Newton-Euler
recursion (:func:`dynamics_samples`); each task names its own (:attr:`kinsolve.tasks.Task.survey`).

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

    rows: tuple[str, ...]                        # the task-space rows analysed (vx, vy, ...)
    samples: int
    manipulability: tuple[float, float, float]   # min, median, max of sqrt(det J J^T)
    sigma_min: tuple[float, float, float]        # min, median, max of the smallest singular value
    near_singular_share: float                   # share with sigma_min <= threshold * sigma_max
    threshold: float
    seconds: float                               # evaluation time of the batch (compiling excluded)


def survey(J_batch: np.ndarray, threshold: float, seconds: float = 0.0, rows: Sequence[str] = ()) -> Survey:
    """Statistics of a batch (N, m, n) of Jacobians (``rows``: the names of their rows)."""
    sigma = np.linalg.svd(J_batch, compute_uv=False)
    smin, smax = sigma.min(axis=1), sigma.max(axis=1)
    manip = np.prod(sigma, axis=1)
    stats = lambda x: (float(x.min()), float(np.median(x)), float(x.max()))  # noqa: E731
    return Survey(tuple(rows), len(J_batch), stats(manip), stats(smin), float(np.mean(smin <= threshold * smax)),
                  threshold, seconds)


def _no_values(problem, missing) -> None:
    """Refuse to sample a closed form with symbols that have no numbers."""
    from ..errors import InputError
    if missing:
        raise InputError("sampling needs numbers for " + ", ".join(sorted(s.name for s in missing))
                         + " (give them under parameters:)", file=problem.path, field="--samples")


def jacobian_survey(problem, J, samples: int, seed: int = 0) -> Survey:
    """The manipulability survey of a derived Jacobian over ``samples`` random configurations.

    The rows analysed are chosen as for singularities (the problem's ``rows``, else the
    rows that matter); parameters take the problem's numeric values.
    """
    import time

    from .taskspace import select_rows
    robot = problem.robot
    selection = select_rows(J, problem.spec.rows)
    constants = {k: v for k, v in problem.values.items() if k not in robot.joint_variables}
    _no_values(problem, unvalued(selection.J, robot.joint_variables, constants))
    f = compile_matrix(selection.J, robot.joint_variables, constants)
    Q = random_configurations(robot.joints, samples, seed)
    start = time.perf_counter()
    batch = f(Q)
    seconds = time.perf_counter() - start
    return survey(batch, problem.spec.threshold, seconds, selection.rows)


def jacobian_samples(problem, derivation, samples: int) -> Survey:
    """The jacobian task's survey (``--samples``): :func:`jacobian_survey` of the derived J."""
    return jacobian_survey(problem, derivation.quantity("J").expression, samples)


# --- inverse dynamics at random states ----------------------------------------------------

AGREEMENT = 1e-9      # the closed form against the numeric Newton-Euler: largest relative difference allowed
CHECKED = 1000        # states the closed form is checked at (the first ones)


@dataclass(frozen=True)
class TorqueSurvey:
    """The joint torques (forces, at slides) of a derived inverse dynamics over a batch of random
    states, and how far the compiled closed form is from the numeric Newton-Euler recursion."""

    samples: int
    peak: tuple[float, ...]          # per joint: the largest |tau|
    rms: tuple[float, ...]           # per joint: the root mean square of tau
    seconds: float                   # evaluation time of the batch (compiling excluded)
    compile_seconds: float           # compiling the closed form
    checked: int                     # states the numeric Newton-Euler recomputed (the first ones)
    max_relative_difference: float   # the largest over them of max_j |tau_closed - tau_numeric| / max_j |tau_numeric|


def random_states(joints: Sequence, n: int, seed: int = 0, reach: float = 1.0
                  ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """n states (q, q̇, q̈), each (n, joints): q as :func:`random_configurations` draws it (the same
    numbers for the same seed), then q̇ and q̈ uniform in [-1, 1) per joint (rad/s and rad/s², m/s
    and m/s² at a slide), from the same generator."""
    rng = np.random.default_rng(seed)
    span = np.array([np.pi if link.revolute else reach for link in joints])
    Q = (rng.random((n, len(joints))) * 2 - 1) * span
    return Q, rng.random((n, len(joints))) * 2 - 1, rng.random((n, len(joints))) * 2 - 1


def relative_difference(tau: np.ndarray, reference: np.ndarray) -> float:
    """The largest over the states (rows) of max_j |tau - reference| / max_j |reference| (a state
    whose reference is all zero: the plain difference)."""
    if not len(tau):
        return 0.0
    scale = np.abs(reference).max(axis=1)
    scale = np.where(scale > 0, scale, 1.0)
    return float((np.abs(tau - reference).max(axis=1) / scale).max())


def _numbers(M, constants: Mapping) -> np.ndarray:
    """A constant matrix (gravity, a wrench) at the values, as floats."""
    return np.array(sympy.Matrix(M).xreplace(dict(constants)).evalf().tolist(), dtype=float).ravel()


def dynamics_samples(problem, derivation, samples: int, seed: int = 0) -> TorqueSurvey:
    """The dynamics task's survey (``--samples``): the derived τ compiled once (common subexpressions
    shared; its parameters and g bound to their values) and evaluated at ``samples`` random states
    (:func:`random_states`), then checked against the numeric Newton-Euler recursion
    (:func:`kinsolve.kinematics.dynamics.inverse_dynamics`) at the first :data:`CHECKED` of them:
    a relative difference over :data:`AGREEMENT` is an error, not a survey."""
    import time

    from ..errors import KinsolveError
    from ..model.inertia import DEFAULT_GRAVITY, GRAVITY_SYMBOL, GRAVITY_VALUE
    from .dynamics import inverse_dynamics
    robot, spec = problem.robot, problem.spec
    tau = derivation.result.tau.expression
    variables = (*robot.joint_variables, *robot.joint_rates, *robot.joint_accelerations)
    constants = {k: v for k, v in {GRAVITY_SYMBOL: GRAVITY_VALUE, **problem.values}.items() if k not in variables}
    gravity = spec.gravity if spec.gravity is not None else DEFAULT_GRAVITY
    given = [gravity] + ([spec.wrench.force, spec.wrench.moment] if spec.wrench is not None else [])
    # the numeric recursion needs every symbol of the robot's rows and links, used by τ or not
    needed = sympy.Matrix([list(robot.symbols)]) if robot.symbols else sympy.zeros(1, 1)
    _no_values(problem, set().union(*(unvalued(M, variables, constants) for M in (tau, needed, *given))))
    start = time.perf_counter()
    f = compile_matrix(tau, variables, constants)
    compile_seconds = time.perf_counter() - start
    Q, QD, QDD = random_states(robot.joints, samples, seed)
    states = np.hstack([Q, QD, QDD])
    start = time.perf_counter()
    batch = f(states)[..., 0]
    seconds = time.perf_counter() - start
    k = min(samples, CHECKED)
    wrench = None if spec.wrench is None else (_numbers(spec.wrench.force, constants), _numbers(spec.wrench.moment, constants))
    numeric = inverse_dynamics(robot, Q[:k], QD[:k], QDD[:k], _numbers(gravity, constants), wrench, constants)
    difference = relative_difference(batch[:k], numeric)
    if not difference <= AGREEMENT:
        raise KinsolveError(f"{problem.path}: the compiled closed form of τ and the numeric Newton–Euler recursion "
                            f"differ by {difference:.3g} (relative) at the sampled states; no survey is given")
    return TorqueSurvey(samples, tuple(float(x) for x in np.abs(batch).max(axis=0)),
                        tuple(float(x) for x in np.sqrt(np.mean(batch ** 2, axis=0))),
                        seconds, compile_seconds, k, difference)
