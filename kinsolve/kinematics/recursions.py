r"""Each recursion step as one pure function, on sympy matrices and numpy arrays alike.

The solvers call these with symbolic matrices (and simplify what comes back); grading calls
the same functions with numbers to recompute a step from a student's own earlier values.
Every function takes the steps it reads as positional arguments and the constants the
formula uses (a step's ``operands``) as keyword arguments; vectors are columns (3x1), and
numpy arguments may carry leading batch dimensions (``(..., 3, 1)``, ``(..., 3, 3)``), one
per point.  :data:`RECURSIONS` maps each :class:`~kinsolve.model.formulas.Recursion` that
has a function to it; ``apply(step, inputs)`` re-applies a step's own formula.

>>> import numpy as np, sympy
>>> R = sympy.Matrix([[0, -1, 0], [1, 0, 0], [0, 0, 1]])      # a quarter turn about z
>>> rotate(sympy.Matrix([1, 0, 0]), R=R).T
Matrix([[0, 1, 0]])
>>> rotate(np.array([[1.0], [0], [0]]), R=np.array(R, dtype=float)).ravel().tolist()
[0.0, 1.0, 0.0]
"""
from __future__ import annotations

from typing import Callable, Mapping

from ..model.formulas import Recursion
from .arrays import cross as _cross, rows as _rows, scalar as _scalar, stack as _stack, symbolic as _symbolic
from .matrices import (NotNumeric, damped_least_squares, det, det_jjt, det_jtj, inverse, jacobian_of_torques, jacobian_of_twist,
                       joint_axes, least_squares, link_transform_modified, link_transform_standard, lost_direction,
                       minimum_norm, position_derivative, selected_rows)
from . import motion as _motion
from . import newton_euler as _ne


# --- frames and forces ---------------------------------------------------------------------------

def rotate(x, *, R):
    r"""$y = R\,x$: a vector (or the columns of a matrix) in frame $j$ seen from frame $i$,
    with $R = {}^i_jR$ (3x3); ${}^if_i = {}^i_{i+1}R\,{}^{i+1}f_{i+1}$, ${}^{i+1}\omega_{i+1} =
    {}^{i+1}_iR\,{}^i\omega_{i+1}$. Shapes: x (3, k) -> (3, k)."""
    return R @ x


def moment(n, f, *, R, P):
    r"""${}^in_i = {}^i_{i+1}R\,{}^{i+1}n_{i+1} + {}^iP_{i+1}\times{}^if_i$ (the inward moment):
    ``n`` the moment at the origin of frame $i+1$ (in $i+1$), ``f`` the force already in frame
    $i$, ``P`` $= {}^iP_{i+1}$ the origin of frame $i+1$ in frame $i$ (the lecture's
    ${}^iu_{i+1}$). Shapes: (3, 1).

    >>> import sympy
    >>> moment(sympy.Matrix([7, 0, 8]), sympy.Matrix([0, 6, 0]), R=sympy.eye(3), P=sympy.Matrix([0, 0, -9])).T
    Matrix([[61, 0, 8]])
    """
    return R @ n + _cross(P, f)


def tool_moment(n, f, *, R, P):
    r"""${}^tn_t = {}^t_kR\,({}^kn_k - {}^kP_t\times{}^kf_k)$: the moment about the tool point
    $P$ (in frame $k$), expressed in the tool frame, $R = {}^t_kR$. Shapes: (3, 1).

    >>> import sympy
    >>> tool_moment(sympy.Matrix([7, 0, 8]), sympy.Matrix([0, 6, 0]), R=sympy.eye(3), P=sympy.Matrix([0, 0, 9])).T
    Matrix([[61, 0, 8]])
    """
    return R @ (n - _cross(P, f))


def joint_load(x, *, k):
    r"""$\tau_j = k\,{}^an_a\cdot\hat z$ (revolute; ${}^af_a\cdot\hat z$ prismatic): the $z$ entry
    of the moment (force) in the joint's axis frame $a$, times the rate scale $k$ (1x1).
    Shapes: x (3, 1) -> (1, 1).

    >>> import numpy as np
    >>> joint_load(np.array([[7.0], [0.0], [8.0]]), k=np.array([[-1.0]])).tolist()
    [[-8.0]]
    """
    return _scalar(k) * _rows(x, 2, 3)


def no_load(*, value):
    r"""$\tau_j = 0$: a joint beyond the frame the wrench acts in carries none (``value`` is 0, 1x1).

    >>> import sympy
    >>> no_load(value=sympy.Matrix([[0]]))
    Matrix([[0]])
    """
    return value


def joint_loads(*wrenches, M):
    r"""$\tau = M\,(x_{1z}, \dots, x_{mz})^T$: every joint's torque from the $z$ entries of the
    moments (forces) at the axis frames, ``M`` (joints x m) holding each joint's rate scale in
    the column of its frame (zero rows for joints beyond the wrench). Shapes: m x (3, 1) -> (joints, 1).

    >>> import sympy
    >>> n1, n2 = sympy.Matrix([0, 0, 5]), sympy.Matrix([0, 0, 3])
    >>> joint_loads(n1, n2, M=sympy.Matrix([[1, 0], [0, 2], [0, 0]])).T    # k = 2 for joint 2; joint 3 beyond
    Matrix([[5, 6, 0]])
    """
    if not wrenches:                          # every joint beyond the wrench: no load anywhere
        if _symbolic(M):
            import sympy
            return sympy.ImmutableMatrix.zeros(M.rows, 1)
        import numpy as np
        return np.zeros(M.shape[:-1] + (1,))
    return M @ _stack([_rows(w, 2, 3) for w in wrenches])


def stack(*entries):
    """A vector of scalar steps, in order: (1, 1) each -> (m, 1).

    >>> import numpy as np
    >>> stack(np.array([[1.0]]), np.array([[2.0]])).ravel().tolist()
    [1.0, 2.0]
    """
    return _stack(list(entries))


def z_component(x):
    """The $z$ entry of a vector: (3, 1) -> (1, 1); batches (N, 3, 1) -> (N, 1, 1).

    >>> import numpy as np
    >>> z_component(np.arange(6.0).reshape(2, 3, 1)).ravel().tolist()
    [2.0, 5.0]
    """
    return _rows(x, 2, 3)


def same(x):
    """A result that is an earlier step, unchanged.

    >>> same(3)
    3
    """
    return x


# --- velocities ------------------------------------------------------------------------------------

def angular_rate(w, *, rate, axis):
    r"""${}^i\omega_{i+1} = {}^i\omega_i + k\dot\theta_{i+1}\,{}^i\hat z_i$ (standard DH, in frame $i$):
    ``rate`` $= k\dot\theta_{i+1}$ (1x1), ``axis`` $= {}^i\hat z_i$ (3x1). Shapes: (3, 1).

    >>> import sympy
    >>> angular_rate(sympy.Matrix([0, 0, 1]), rate=sympy.Matrix([[2]]), axis=sympy.Matrix([0, 0, 1])).T
    Matrix([[0, 0, 3]])
    """
    return w + _scalar(rate) * axis


def lever(v, w, *, u):
    r"""${}^iv_{i+1} = {}^iv_i + {}^i\omega_{i+1}\times{}^iu_{i+1}$ (standard DH, in frame $i$):
    ``w`` the angular velocity of link $i+1$ (of link $i$ for a fixed row), ``u`` $= {}^iP_{i+1}$.
    Shapes: (3, 1).

    >>> import sympy
    >>> lever(sympy.zeros(3, 1), sympy.Matrix([0, 0, 1]), u=sympy.Matrix([2, 0, 0])).T
    Matrix([[0, 2, 0]])
    """
    return v + _cross(w, u)


def lever_slide(v, w, *, u, rate, axis):
    r"""${}^iv_{i+1} = {}^iv_i + {}^i\omega_{i+1}\times{}^iu_{i+1} + k\dot d_{i+1}\,{}^i\hat z_i$
    (standard DH, a prismatic joint; ${}^i\omega_{i+1} = {}^i\omega_i$). Shapes: (3, 1).

    >>> import sympy
    >>> z = sympy.Matrix([0, 0, 1])
    >>> lever_slide(sympy.zeros(3, 1), sympy.zeros(3, 1), u=sympy.Matrix([1, 0, 0]), rate=sympy.Matrix([[3]]), axis=z).T
    Matrix([[0, 0, 3]])
    """
    return v + _cross(w, u) + _scalar(rate) * axis


def rotate_rate(w, *, R, rate, axis):
    r"""${}^{i+1}\omega_{i+1} = {}^{i+1}_iR\,{}^i\omega_i + k\dot\theta_{i+1}\,\hat z$ (modified DH):
    ``R`` $= {}^{i+1}_iR$, ``axis`` $= \hat z$ of frame $i+1$. Shapes: (3, 1).

    >>> import sympy
    >>> rotate_rate(sympy.Matrix([1, 0, 0]), R=sympy.eye(3), rate=sympy.Matrix([[2]]), axis=sympy.Matrix([0, 0, 1])).T
    Matrix([[1, 0, 2]])
    """
    return R @ w + _scalar(rate) * axis


def rotate_lever(v, w, *, R, P):
    r"""${}^{i+1}v_{i+1} = {}^{i+1}_iR\,({}^iv_i + {}^i\omega_i\times{}^iP_{i+1})$ (modified DH; also
    the velocity of a point $P$ fixed to frame $i$, turned by $R$). Shapes: (3, 1).

    >>> import sympy
    >>> rotate_lever(sympy.zeros(3, 1), sympy.Matrix([0, 0, 1]), R=sympy.eye(3), P=sympy.Matrix([1, 0, 0])).T
    Matrix([[0, 1, 0]])
    """
    return R @ (v + _cross(w, P))


def rotate_lever_slide(v, w, *, R, P, rate, axis):
    r"""${}^{i+1}v_{i+1} = {}^{i+1}_iR\,({}^iv_i + {}^i\omega_i\times{}^iP_{i+1}) + k\dot d_{i+1}\,\hat z$
    (modified DH, a prismatic joint). Shapes: (3, 1).

    >>> import sympy
    >>> z = sympy.Matrix([0, 0, 1])
    >>> rotate_lever_slide(z, sympy.zeros(3, 1), R=sympy.eye(3), P=z, rate=sympy.Matrix([[2]]), axis=z).T
    Matrix([[0, 0, 3]])
    """
    return R @ (v + _cross(w, P)) + _scalar(rate) * axis


def end_twist(v, w, *, R, P):
    r"""$({}^mv;\ {}^m\omega) = ({}^m_kR\,({}^kv_k + {}^k\omega_k\times{}^kP);\ {}^m_kR\,{}^k\omega_k)$:
    the twist of the end point $P$ (fixed to frame $k$; $P = 0$ without a tool) in frame $m$.
    Shapes: (3, 1), (3, 1) -> (6, 1).

    >>> import sympy
    >>> end_twist(sympy.zeros(3, 1), sympy.Matrix([0, 0, 1]), R=sympy.eye(3), P=sympy.Matrix([2, 0, 0])).T
    Matrix([[0, 2, 0, 0, 0, 1]])
    """
    return _stack([R @ (v + _cross(w, P)), R @ w])


def wrench_force(F, *, R):
    r"""${}^ef_e = {}^e_mR\,(F_1, F_2, F_3)^T$: the force part of a wrench $(F;\,N)$ given in frame $m$.
    Shapes: (6, 1) -> (3, 1).

    >>> import sympy
    >>> wrench_force(sympy.Matrix([1, 2, 3, 4, 5, 6]), R=sympy.eye(3)).T
    Matrix([[1, 2, 3]])
    """
    return R @ _rows(F, 0, 3)


def wrench_moment(F, *, R):
    r"""${}^en_e = {}^e_mR\,(N_1, N_2, N_3)^T$: the moment part. Shapes: (6, 1) -> (3, 1).

    >>> import sympy
    >>> wrench_moment(sympy.Matrix([1, 2, 3, 4, 5, 6]), R=sympy.eye(3)).T
    Matrix([[4, 5, 6]])
    """
    return R @ _rows(F, 3, 6)


# --- transforms and the Jacobian's blocks ----------------------------------------------------------

def transform_product(*transforms, **factors):
    r"""${}^0T_e = {}^0T_1\,{}^1T_2\cdots$: the transforms read, then the constant ones, in order (4x4).

    >>> import numpy as np
    >>> T = np.eye(4); T[0, 3] = 1.0
    >>> float(transform_product(T, tool=T)[0, 3])
    2.0
    """
    parts = list(transforms) + list(factors.values())
    out = parts[0]
    for T in parts[1:]:
        out = out @ T
    return out


def translation(T):
    """The translation of a homogeneous transform: (4, 4) -> (3, 1).

    >>> import numpy as np
    >>> translation(np.eye(4)).ravel().tolist()
    [0.0, 0.0, 0.0]
    """
    return T[:3, 3:4] if _symbolic(T) else T[..., :3, 3:4]


def transpose(*, R):
    r"""${}^m_0R = ({}^0_mR)^T$ (3x3).

    >>> import sympy
    >>> transpose(R=sympy.Matrix([[0, -1, 0], [1, 0, 0], [0, 0, 1]]))[0, 1]
    1
    """
    return R.T if _symbolic(R) else R.swapaxes(-1, -2)


def stack_blocks(Jv, Jw):
    r"""$J = (J_v;\ J_\omega)$: (3, n), (3, n) -> (6, n).

    >>> import numpy as np
    >>> stack_blocks(np.zeros((3, 2)), np.ones((3, 2))).shape
    (6, 2)
    """
    return _stack([Jv, Jw])


def inverse_rates(J_inv, y):
    r"""$\dot q = J^{-1}\dot y$: (n, n), (n, 1) -> (n, 1).

    >>> import numpy as np
    >>> inverse_rates(np.diag([0.5, 2.0]), np.array([[2.0], [1.0]])).ravel().tolist()
    [1.0, 2.0]
    """
    return J_inv @ y


RECURSIONS: Mapping[Recursion, Callable] = {
    Recursion.ROTATE: rotate, Recursion.ROTATE_BLOCK: rotate,
    Recursion.MOMENT_U: moment, Recursion.MOMENT_P: moment,
    Recursion.TOOL_MOMENT: tool_moment,
    Recursion.JOINT_TORQUE: joint_load, Recursion.JOINT_FORCE: joint_load,
    Recursion.NO_LOAD: no_load, Recursion.JOINT_LOADS: joint_loads,
    Recursion.STACK: stack, Recursion.Z_COMPONENT: z_component, Recursion.SAME: same,
    Recursion.ANGULAR_RATE: angular_rate, Recursion.LEVER_U: lever, Recursion.LEVER_U_SLIDE: lever_slide,
    Recursion.ROTATE_RATE: rotate_rate, Recursion.ROTATE_LEVER: rotate_lever,
    Recursion.ROTATE_LEVER_SLIDE: rotate_lever_slide, Recursion.END_VELOCITY: rotate_lever,
    Recursion.END_TWIST: end_twist, Recursion.WRENCH_FORCE: wrench_force, Recursion.WRENCH_MOMENT: wrench_moment,
    Recursion.TRANSFORM_PRODUCT: transform_product, Recursion.TRANSLATION: translation,
    Recursion.TRANSPOSE: transpose, Recursion.STACK_BLOCKS: stack_blocks,
    Recursion.INVERSE_RATES: inverse_rates,
    Recursion.LINK_TRANSFORM_STANDARD: link_transform_standard, Recursion.LINK_TRANSFORM_MODIFIED: link_transform_modified,
    Recursion.POSITION_DERIVATIVE: position_derivative, Recursion.JACOBIAN_OF_TWIST: jacobian_of_twist,
    Recursion.JACOBIAN_OF_TORQUES: jacobian_of_torques, Recursion.JOINT_AXES: joint_axes,
    Recursion.SELECT_ROWS: selected_rows, Recursion.DET: det, Recursion.DET_JTJ: det_jtj, Recursion.DET_JJT: det_jjt,
    Recursion.INVERSE: inverse, Recursion.LEAST_SQUARES: least_squares, Recursion.MINIMUM_NORM: minimum_norm,
    Recursion.DAMPED_LEAST_SQUARES: damped_least_squares, Recursion.LOST_DIRECTION: lost_direction,
    # dynamics (kinsolve.kinematics.newton_euler)
    Recursion.ROTATE_ANGULAR_ACCELERATION: _ne.rotate_angular_acceleration,
    Recursion.ANGULAR_ACCELERATION: _ne.angular_acceleration,
    Recursion.ROTATE_LEVER_ACCELERATION: _ne.rotate_lever_acceleration,
    Recursion.ROTATE_LEVER_ACCELERATION_SLIDE: _ne.rotate_lever_acceleration_slide,
    Recursion.LEVER_ACCELERATION: _ne.lever_acceleration, Recursion.LEVER_ACCELERATION_SLIDE: _ne.lever_acceleration_slide,
    Recursion.COM_ACCELERATION: _ne.com_acceleration,
    Recursion.INERTIAL_FORCE: _ne.inertial_force, Recursion.INERTIAL_MOMENT: _ne.inertial_moment,
    Recursion.FORCE_BALANCE_P: _ne.force_balance_p, Recursion.MOMENT_BALANCE_P: _ne.moment_balance_p,
    Recursion.FORCE_BALANCE_U: _ne.force_balance_u, Recursion.MOMENT_BALANCE_U: _ne.moment_balance_u,
    Recursion.JOINT_DRIVE: _ne.joint_drive, Recursion.WEIGHT: _ne.inertial_force,
    Recursion.WEIGHT_FORCE_P: _ne.weight_force_p, Recursion.WEIGHT_MOMENT_P: _ne.weight_moment_p,
    Recursion.WEIGHT_FORCE_U: _ne.weight_force_u, Recursion.WEIGHT_MOMENT_U: _ne.weight_moment_u,
    # the equations of motion (kinsolve.kinematics.motion)
    Recursion.MASS_MATRIX: _motion.mass_matrix, Recursion.GRAVITY_TORQUES: _motion.gravity_torques,
    Recursion.CHRISTOFFEL: _motion.christoffel, Recursion.FORWARD_DYNAMICS: _motion.forward_dynamics,
}

# The formulas that have no form on numbers (derivatives, and a direction found by solving on the
# symbols): follow-through re-applies them to the student's formulas.
SYMBOLIC_ONLY = frozenset({Recursion.POSITION_DERIVATIVE, Recursion.JACOBIAN_OF_TWIST,
                           Recursion.JACOBIAN_OF_TORQUES, Recursion.LOST_DIRECTION,
                           Recursion.MASS_MATRIX, Recursion.GRAVITY_TORQUES, Recursion.CHRISTOFFEL})


def apply(step, inputs, operands: Mapping | None = None):
    """``step``'s own formula applied to ``inputs`` (the values of its input steps, in order) and to
    ``operands`` (name -> value; default: the step's own, symbolic)."""
    function = RECURSIONS[step.recursion]
    return function(*inputs, **(dict(step.operands) if operands is None else operands))
