r"""The Newton–Euler recursions, each one pure function on sympy matrices and numpy arrays alike.

Outward, link by link from the base (joint $j = i+1$ between frames $i$ and $j$; ``rate``
$= k\dot q_j$, ``accel`` $= k\ddot q_j$ with $k$ the joint's rate scale; vectors 3x1):

* modified DH (Craig 6.45–6.50), straight into frame $j$:
  ${}^j\dot\omega_j = {}^j_iR\,{}^i\dot\omega_i + {}^j_iR\,{}^i\omega_i\times k\dot\theta_j\hat z + k\ddot\theta_j\hat z$,
  ${}^j\dot v_j = {}^j_iR\,({}^i\dot\omega_i\times{}^iP_j + {}^i\omega_i\times({}^i\omega_i\times{}^iP_j) + {}^i\dot v_i)$
  ($+\,2\,{}^j\omega_j\times k\dot d_j\hat z + k\ddot d_j\hat z$ prismatic);
* standard DH (the lecture's way): link $j$'s quantities in frame $i$ first,
  ${}^i\dot\omega_j = {}^i\dot\omega_i + {}^i\omega_i\times k\dot\theta_j\,{}^i\hat z_i + k\ddot\theta_j\,{}^i\hat z_i$,
  ${}^i\dot v_j = {}^i\dot v_i + {}^i\dot\omega_j\times{}^iu_j + {}^i\omega_j\times({}^i\omega_j\times{}^iu_j)$
  ($+\,2\,{}^i\omega_i\times k\dot d_j\,{}^i\hat z_i + k\ddot d_j\,{}^i\hat z_i$ prismatic), then turned into frame $j$;
* both: the centre of mass ${}^i\dot v_{C_i}$, ${}^iF_i = m_i\,{}^i\dot v_{C_i}$,
  ${}^iN_i = {}^{C_i}I_i\,{}^i\dot\omega_i + {}^i\omega_i\times{}^{C_i}I_i\,{}^i\omega_i$.

Inward, from the end wrench to the base:

* modified (Craig 6.51–6.52): link $i$'s load at frame $i$,
  ${}^if_i = {}^i_{i+1}R\,{}^{i+1}f_{i+1} + {}^iF_i$,
  ${}^in_i = {}^iN_i + {}^i_{i+1}R\,{}^{i+1}n_{i+1} + {}^iP_{C_i}\times{}^iF_i + {}^iP_{i+1}\times{}^i_{i+1}R\,{}^{i+1}f_{i+1}$;
* standard: the wrench at frame $i$ is what joint $i+1$ passes to link $i+1$, so link $i+1$'s
  load joins it: ${}^if_i = {}^i_{i+1}R\,({}^{i+1}f_{i+1} + {}^{i+1}F_{i+1})$,
  ${}^in_i = {}^i_{i+1}R\,({}^{i+1}n_{i+1} + {}^{i+1}N_{i+1} + {}^{i+1}P_{C_{i+1}}\times{}^{i+1}F_{i+1}) + {}^iu_{i+1}\times{}^if_i$.

Without a load both reduce to the statics recursions.  The joint's drive adds
$G^2I_m\ddot q_j + B\dot q_j + T_c\operatorname{sign}\dot q_j$ to its torque.
"""
from __future__ import annotations

from .arrays import cross as _cross, rows as _rows, scalar as _scalar, symbolic as _symbolic


# --- outward ---------------------------------------------------------------------------------------

def rotate_angular_acceleration(dw, w, *, R, rate, accel, axis):
    r"""${}^j\dot\omega_j = {}^j_iR\,{}^i\dot\omega_i + {}^j_iR\,{}^i\omega_i\times k\dot\theta_j\,\hat z
    + k\ddot\theta_j\,\hat z$ (Craig 6.46; modified DH, revolute): ``R`` $= {}^j_iR$. Shapes: (3, 1).

    >>> import sympy
    >>> z = sympy.Matrix([0, 0, 1])
    >>> rotate_angular_acceleration(sympy.zeros(3, 1), sympy.Matrix([1, 0, 0]), R=sympy.eye(3),
    ...                             rate=sympy.Matrix([[2]]), accel=sympy.Matrix([[3]]), axis=z).T
    Matrix([[0, -2, 3]])
    """
    return R @ dw + _cross(R @ w, _scalar(rate) * axis) + _scalar(accel) * axis


def angular_acceleration(dw, w, *, rate, accel, axis):
    r"""${}^i\dot\omega_j = {}^i\dot\omega_i + {}^i\omega_i\times k\dot\theta_j\,{}^i\hat z_i
    + k\ddot\theta_j\,{}^i\hat z_i$ (standard DH, revolute, in frame $i$). Shapes: (3, 1).

    >>> import sympy
    >>> z = sympy.Matrix([0, 0, 1])
    >>> angular_acceleration(sympy.zeros(3, 1), sympy.Matrix([0, 1, 0]), rate=sympy.Matrix([[2]]),
    ...                      accel=sympy.Matrix([[1]]), axis=z).T
    Matrix([[2, 0, 1]])
    """
    return dw + _cross(w, _scalar(rate) * axis) + _scalar(accel) * axis


def _lever_acceleration(dv, dw, w, P):
    return dv + _cross(dw, P) + _cross(w, _cross(w, P))


def rotate_lever_acceleration(dv, dw, w, *, R, P):
    r"""${}^j\dot v_j = {}^j_iR\,({}^i\dot\omega_i\times{}^iP_j + {}^i\omega_i\times({}^i\omega_i\times{}^iP_j)
    + {}^i\dot v_i)$ (Craig 6.47; modified DH, revolute or fixed). Shapes: (3, 1).

    >>> import sympy
    >>> rotate_lever_acceleration(sympy.zeros(3, 1), sympy.zeros(3, 1), sympy.Matrix([0, 0, 2]),
    ...                           R=sympy.eye(3), P=sympy.Matrix([1, 0, 0])).T     # centripetal: -ω²P
    Matrix([[-4, 0, 0]])
    """
    return R @ _lever_acceleration(dv, dw, w, P)


def rotate_lever_acceleration_slide(dv, dw, w, w_next, *, R, P, rate, accel, axis):
    r"""${}^j\dot v_j = {}^j_iR\,({}^i\dot\omega_i\times{}^iP_j + {}^i\omega_i\times({}^i\omega_i\times{}^iP_j)
    + {}^i\dot v_i) + 2\,{}^j\omega_j\times k\dot d_j\,\hat z + k\ddot d_j\,\hat z$ (Craig 6.50; modified
    DH, prismatic; ``w_next`` $= {}^j\omega_j$). Shapes: (3, 1).

    >>> import sympy
    >>> z, o = sympy.Matrix([0, 0, 1]), sympy.zeros(3, 1)
    >>> rotate_lever_acceleration_slide(o, o, o, sympy.Matrix([1, 0, 0]), R=sympy.eye(3), P=o,
    ...                                 rate=sympy.Matrix([[3]]), accel=sympy.Matrix([[1]]), axis=z).T
    Matrix([[0, -6, 1]])
    """
    rate_z = _scalar(rate) * axis
    return R @ _lever_acceleration(dv, dw, w, P) + 2 * _cross(w_next, rate_z) + _scalar(accel) * axis


def lever_acceleration(dv, dw, w, *, u):
    r"""${}^i\dot v_j = {}^i\dot v_i + {}^i\dot\omega_j\times{}^iu_j + {}^i\omega_j\times({}^i\omega_j\times{}^iu_j)$
    (standard DH, revolute or fixed, in frame $i$; ``dw``, ``w`` link $j$'s, in frame $i$). Shapes: (3, 1).

    >>> import sympy
    >>> lever_acceleration(sympy.zeros(3, 1), sympy.Matrix([0, 0, 1]), sympy.zeros(3, 1), u=sympy.Matrix([2, 0, 0])).T
    Matrix([[0, 2, 0]])
    """
    return _lever_acceleration(dv, dw, w, u)


def lever_acceleration_slide(dv, dw, w, *, u, rate, accel, axis):
    r"""${}^i\dot v_j = {}^i\dot v_i + {}^i\dot\omega_i\times{}^iu_j + {}^i\omega_i\times({}^i\omega_i\times{}^iu_j)
    + 2\,{}^i\omega_i\times k\dot d_j\,{}^i\hat z_i + k\ddot d_j\,{}^i\hat z_i$ (standard DH, prismatic, in
    frame $i$: link $j$ turns with link $i$). Shapes: (3, 1).

    >>> import sympy
    >>> z, o = sympy.Matrix([0, 0, 1]), sympy.zeros(3, 1)
    >>> lever_acceleration_slide(o, o, sympy.Matrix([1, 0, 0]), u=o, rate=sympy.Matrix([[3]]),
    ...                          accel=sympy.Matrix([[1]]), axis=z).T
    Matrix([[0, -6, 1]])
    """
    return _lever_acceleration(dv, dw, w, u) + 2 * _cross(w, _scalar(rate) * axis) + _scalar(accel) * axis


def com_acceleration(dv, dw, w, *, P):
    r"""${}^i\dot v_{C_i} = {}^i\dot\omega_i\times{}^iP_{C_i} + {}^i\omega_i\times({}^i\omega_i\times{}^iP_{C_i})
    + {}^i\dot v_i$ (Craig 6.48): the centre of mass ``P`` $= {}^iP_{C_i}$ of link $i$. Shapes: (3, 1).

    >>> import sympy
    >>> com_acceleration(sympy.Matrix([0, 9, 0]), sympy.zeros(3, 1), sympy.Matrix([0, 0, 1]), P=sympy.Matrix([1, 0, 0])).T
    Matrix([[-1, 9, 0]])
    """
    return _lever_acceleration(dv, dw, w, P)


def inertial_force(dvc, *, m):
    r"""${}^iF_i = m_i\,{}^i\dot v_{C_i}$ (Craig 6.49; ``m`` 1x1). Shapes: (3, 1).

    >>> import sympy
    >>> inertial_force(sympy.Matrix([1, 2, 3]), m=sympy.Matrix([[2]])).T
    Matrix([[2, 4, 6]])
    """
    return _scalar(m) * dvc


def inertial_moment(dw, w, *, I):
    r"""${}^iN_i = {}^{C_i}I_i\,{}^i\dot\omega_i + {}^i\omega_i\times{}^{C_i}I_i\,{}^i\omega_i$ (Craig 6.50,
    Euler's equation about the centre of mass; ``I`` 3x3 in frame $i$'s axes). Shapes: (3, 1).

    >>> import sympy
    >>> I = sympy.diag(1, 2, 3)
    >>> inertial_moment(sympy.Matrix([1, 1, 1]), sympy.Matrix([1, 1, 0]), I=I).T    # (1,2,3) + (0,0,1)
    Matrix([[1, 2, 4]])
    """
    return I @ dw + _cross(w, I @ w)


# --- inward -----------------------------------------------------------------------------------------

def force_balance_p(f, F, *, R):
    r"""${}^if_i = {}^i_{i+1}R\,{}^{i+1}f_{i+1} + {}^iF_i$ (Craig 6.51; modified DH). Shapes: (3, 1).

    >>> import sympy
    >>> force_balance_p(sympy.Matrix([1, 0, 0]), sympy.Matrix([0, 2, 0]), R=sympy.eye(3)).T
    Matrix([[1, 2, 0]])
    """
    return R @ f + F


def moment_balance_p(n, f, F, N, *, R, P, C):
    r"""${}^in_i = {}^iN_i + {}^i_{i+1}R\,{}^{i+1}n_{i+1} + {}^iP_{C_i}\times{}^iF_i
    + {}^iP_{i+1}\times{}^i_{i+1}R\,{}^{i+1}f_{i+1}$ (Craig 6.52; modified DH; ``C`` $= {}^iP_{C_i}$).
    Shapes: (3, 1).

    >>> import sympy
    >>> o, x = sympy.zeros(3, 1), sympy.Matrix([1, 0, 0])
    >>> moment_balance_p(o, sympy.Matrix([0, 1, 0]), sympy.Matrix([0, 2, 0]), o, R=sympy.eye(3), P=2 * x, C=x).T
    Matrix([[0, 0, 4]])
    """
    Rf = R @ f
    return N + R @ n + _cross(C, F) + _cross(P, Rf)


def force_balance_u(f, F, *, R):
    r"""${}^if_i = {}^i_{i+1}R\,({}^{i+1}f_{i+1} + {}^{i+1}F_{i+1})$ (standard DH: the wrench at frame $i$
    carries link $i+1$). Shapes: (3, 1).

    >>> import sympy
    >>> force_balance_u(sympy.Matrix([1, 0, 0]), sympy.Matrix([0, 2, 0]), R=sympy.eye(3)).T
    Matrix([[1, 2, 0]])
    """
    return R @ (f + F)


def moment_balance_u(n, F, N, f_i, *, R, u, C):
    r"""${}^in_i = {}^i_{i+1}R\,({}^{i+1}n_{i+1} + {}^{i+1}N_{i+1} + {}^{i+1}P_{C_{i+1}}\times{}^{i+1}F_{i+1})
    + {}^iu_{i+1}\times{}^if_i$ (standard DH; ``C`` $= {}^{i+1}P_{C_{i+1}}$, ``f_i`` the force of
    :func:`force_balance_u`). Shapes: (3, 1).

    >>> import sympy
    >>> o, x = sympy.zeros(3, 1), sympy.Matrix([1, 0, 0])
    >>> moment_balance_u(o, sympy.Matrix([0, 2, 0]), o, sympy.Matrix([0, 3, 0]), R=sympy.eye(3), u=x, C=x).T
    Matrix([[0, 0, 5]])
    """
    return R @ (n + N + _cross(C, F)) + _cross(u, f_i)


# --- statics under gravity: each link's weight at its centre of mass ------------------------------------

def weight_force_p(f, W, *, R):
    r"""${}^if_i = {}^i_{i+1}R\,{}^{i+1}f_{i+1} - {}^iW_i$ (modified DH; ${}^iW_i = m_i\,{}^ig$ the link's weight).
    Shapes: (3, 1).

    >>> import sympy
    >>> weight_force_p(sympy.zeros(3, 1), sympy.Matrix([0, -5, 0]), R=sympy.eye(3)).T
    Matrix([[0, 5, 0]])
    """
    return force_balance_p(f, -W, R=R)


def weight_moment_p(n, f, W, *, R, P, C):
    r"""${}^in_i = {}^i_{i+1}R\,{}^{i+1}n_{i+1} + {}^iP_{i+1}\times{}^i_{i+1}R\,{}^{i+1}f_{i+1} - {}^iP_{C_i}\times{}^iW_i$
    (modified DH). Shapes: (3, 1).

    >>> import sympy
    >>> o = sympy.zeros(3, 1)
    >>> weight_moment_p(o, o, sympy.Matrix([0, -5, 0]), R=sympy.eye(3), P=o, C=sympy.Matrix([2, 0, 0])).T
    Matrix([[0, 0, 10]])
    """
    return moment_balance_p(n, f, -W, 0 * n, R=R, P=P, C=C)


def weight_force_u(f, W, *, R):
    r"""${}^if_i = {}^i_{i+1}R\,({}^{i+1}f_{i+1} - {}^{i+1}W_{i+1})$ (standard DH). Shapes: (3, 1).

    >>> import sympy
    >>> weight_force_u(sympy.zeros(3, 1), sympy.Matrix([0, -5, 0]), R=sympy.eye(3)).T
    Matrix([[0, 5, 0]])
    """
    return force_balance_u(f, -W, R=R)


def weight_moment_u(n, W, f_i, *, R, u, C):
    r"""${}^in_i = {}^i_{i+1}R\,({}^{i+1}n_{i+1} - {}^{i+1}P_{C_{i+1}}\times{}^{i+1}W_{i+1}) + {}^iu_{i+1}\times{}^if_i$
    (standard DH). Shapes: (3, 1).

    >>> import sympy
    >>> o = sympy.zeros(3, 1)
    >>> weight_moment_u(o, sympy.Matrix([0, -5, 0]), o, R=sympy.eye(3), u=o, C=sympy.Matrix([2, 0, 0])).T
    Matrix([[0, 0, 10]])
    """
    return moment_balance_u(n, -W, 0 * n, f_i, R=R, u=u, C=C)


def _sign(x):
    if _symbolic(x):
        import sympy
        return x.applyfunc(sympy.sign)
    import numpy as np
    return np.sign(x)


def joint_drive(x, *, k, armature, rate, accel, viscous, coulomb):
    r"""$\tau_j = k\,x_z + G^2I_m\,\ddot q_j + B\,\dot q_j + T_c\operatorname{sign}\dot q_j$: the load about
    (along) the joint's axis (``x`` the moment, or the force, in its axis frame) and its drive:
    ``armature`` $G^2I_m$, ``rate`` $\dot q_j$, ``accel`` $\ddot q_j$, ``viscous`` $B$ and
    ``coulomb`` $(T_c^+, T_c^-)$ (2x1: $T_c^+$ when $\dot q_j > 0$, $T_c^-$ when $\dot q_j < 0$, as
    $\frac{T_c^+ - T_c^-}{2}\operatorname{sign}\dot q_j + \frac{T_c^+ + T_c^-}{2}\operatorname{sign}^2\dot q_j$).
    All 1x1 but ``x`` (3, 1) and ``coulomb``. Shapes: -> (1, 1).

    >>> import numpy as np
    >>> one = lambda v: np.array([[v]])
    >>> joint_drive(np.array([[0.0], [0], [5]]), k=one(1.0), armature=one(2.0), rate=one(-1.0), accel=one(3.0),
    ...             viscous=one(0.5), coulomb=np.array([[0.4], [-0.2]])).tolist()
    [[10.3]]
    """
    s = _sign(rate)
    plus, minus = _rows(coulomb, 0, 1), _rows(coulomb, 1, 2)
    friction = (plus - minus) / 2 * _scalar(s) + (plus + minus) / 2 * _scalar(s) ** 2
    return (_scalar(k) * _rows(x, 2, 3) + _scalar(armature) * accel + _scalar(viscous) * rate + friction)
