r"""The formulas of the Jacobian's family as pure functions, on sympy matrices and numpy arrays alike:
a DH row's transform, the derivatives that give J (formulas only: :class:`NotNumeric` on numbers),
the joint axes, the rows analysed, the rank measures, the inverse and the rates from it.

Registered with the other recursions in :data:`kinsolve.kinematics.recursions.RECURSIONS`.
"""
from __future__ import annotations

from .arrays import scalar, symbolic

# --- the DH rows ---------------------------------------------------------------------------------------

def _trig(*angles):
    """cos and sin of each angle: sympy's for symbols, numpy's (on the 1x1 entries) for numbers."""
    if symbolic(angles[0]):
        import sympy
        return [(sympy.cos(scalar(x)), sympy.sin(scalar(x))) for x in angles]
    import numpy as np
    return [(np.cos(x[..., 0, 0]), np.sin(x[..., 0, 0])) for x in angles]


def _transform(rows, like):
    """A 4x4 transform from its rows of entries (sympy, or numpy arrays that broadcast)."""
    if symbolic(like):
        import sympy
        return sympy.ImmutableMatrix(rows)
    import numpy as np
    shape = np.broadcast_shapes(*(np.shape(x) for row in rows for x in row))
    return np.stack([np.stack([np.broadcast_to(x, shape) for x in row], axis=-1) for row in rows], axis=-2)


def link_transform_standard(*, theta, d, a, alpha):
    r"""${}^{i-1}T_i = R_z(\theta_i)\,T_z(d_i)\,T_x(a_i)\,R_x(\alpha_i)$ (standard DH) from the row's
    entries (1x1 each). Shapes: -> (4, 4).

    >>> import numpy as np
    >>> one = lambda x: np.array([[x]])
    >>> link_transform_standard(theta=one(np.pi / 2), d=one(3.0), a=one(2.0), alpha=one(0.0))[:3, 3].round(12).tolist()
    [0.0, 2.0, 3.0]
    """
    (ct, st), (ca, sa) = _trig(theta, alpha)
    a, d = scalar(a) if symbolic(a) else a[..., 0, 0], scalar(d) if symbolic(d) else d[..., 0, 0]
    zero, one = 0 * ct, 0 * ct + 1
    return _transform([[ct, -st * ca, st * sa, a * ct], [st, ct * ca, -ct * sa, a * st],
                       [zero, sa + zero, ca + zero, d + zero], [zero, zero, zero, one]], theta)


def link_transform_modified(*, theta, d, a, alpha):
    r"""${}^{i-1}T_i = R_x(\alpha_{i-1})\,T_x(a_{i-1})\,R_z(\theta_i)\,T_z(d_i)$ (modified DH, Craig)
    from the row's entries (1x1 each; ``a``, ``alpha`` are $a_{i-1}$, $\alpha_{i-1}$). Shapes: -> (4, 4).

    >>> import sympy
    >>> d = sympy.Symbol("d")
    >>> one = lambda x: sympy.Matrix([[x]])
    >>> link_transform_modified(theta=one(0), d=one(d), a=one(0), alpha=one(sympy.pi / 2))[:3, 3].T
    Matrix([[0, -d, 0]])
    """
    (ct, st), (ca, sa) = _trig(theta, alpha)
    a, d = scalar(a) if symbolic(a) else a[..., 0, 0], scalar(d) if symbolic(d) else d[..., 0, 0]
    zero, one = 0 * ct, 0 * ct + 1
    return _transform([[ct, -st, zero, a + zero], [st * ca, ct * ca, -sa + zero, -sa * d],
                       [st * sa, ct * sa, ca + zero, ca * d], [zero, zero, zero, one]], theta)


# --- derivatives: formulas of the symbols, with no numeric form ---------------------------------------

class NotNumeric(TypeError):
    """A formula that needs its inputs as formulas (a derivative): it has no form on numbers."""


def _formulas(x, what: str) -> None:
    if not symbolic(x):
        raise NotNumeric(f"{what} needs its input as a formula")


def _derivative(y, x):
    r"""$\partial y_r/\partial x_j$ of a column ``y`` by the entries of a column ``x``: (m, 1), (n, 1) -> (m, n)."""
    import sympy
    return sympy.ImmutableMatrix(sympy.Matrix(y).jacobian(list(x)))


def position_derivative(p, *, q):
    r"""${}^0J_v = \partial\,{}^0p/\partial q$: ``q`` the joint variables (n x 1). Shapes: (3, 1) -> (3, n).

    >>> import sympy
    >>> t = sympy.Symbol("theta1")
    >>> position_derivative(sympy.Matrix([sympy.cos(t), sympy.sin(t), 0]), q=sympy.Matrix([t])).T
    Matrix([[-sin(theta1), cos(theta1), 0]])
    """
    _formulas(p, "a position's derivative")
    return _derivative(p, q)


def jacobian_of_twist(twist, *, rates):
    r"""$J_{rj} = \partial\,\dot y_r/\partial\dot q_j$: the columns of J from a twist linear in the
    joint ``rates`` (n x 1). Shapes: (6, 1) -> (6, n).

    >>> import sympy
    >>> w1, w2 = sympy.symbols("dtheta1 dtheta2")
    >>> jacobian_of_twist(sympy.Matrix([2*w1 + w2, 0, 0, 0, 0, w1]), rates=sympy.Matrix([w1, w2]))[:, 0].T
    Matrix([[2, 0, 0, 0, 0, 1]])
    """
    _formulas(twist, "a twist's Jacobian")
    return _derivative(twist, rates)


def jacobian_of_torques(tau, *, wrench):
    r"""$J$ from $\tau = J^T\mathcal F$: $J^T_{jr} = \partial\tau_j/\partial\mathcal F_r$, ``wrench``
    the symbols $(F_1, F_2, F_3, N_1, N_2, N_3)$ (6 x 1). Shapes: (n, 1) -> (6, n).

    >>> import sympy
    >>> F = sympy.Matrix(sympy.symbols("F1 F2 F3 N1 N2 N3"))
    >>> jacobian_of_torques(sympy.Matrix([2*F[1] + F[5]]), wrench=F).T
    Matrix([[0, 2, 0, 0, 0, 1]])
    """
    _formulas(tau, "the Jacobian of the joint torques")
    return _derivative(tau, wrench).T


def joint_axes(*, Z, k):
    r"""${}^0J_\omega = (k_1\,{}^0\hat z_{a_1}\ \cdots)$: ``Z`` holds each joint's axis in frame 0
    (a zero column for a prismatic joint, or one beyond the end point's frame; 3 x n), ``k`` each
    joint's rate scale (1 x n). Shapes: -> (3, n).

    >>> import numpy as np
    >>> joint_axes(Z=np.array([[0.0, 0], [0, 1], [1, 0]]), k=np.array([[1.0, -3.0]]))[1].tolist()
    [0.0, -3.0]
    """
    if symbolic(Z):
        import sympy
        return sympy.ImmutableMatrix(Z.rows, Z.cols, lambda r, c: Z[r, c] * k[0, c])
    return Z * k


def selected_rows(*, J, S):
    r"""The rows of ${}^mJ$ analysed: $S\,J$, ``S`` picking them (a 0/1 matrix, rows x 6), ``J`` the
    whole Jacobian (6 x n). Shapes: -> (rows, n).

    >>> import numpy as np
    >>> selected_rows(J=np.arange(12.0).reshape(6, 2), S=np.eye(6)[[0, 1]]).tolist()
    [[0.0, 1.0], [2.0, 3.0]]
    """
    return S @ J


# --- determinants and inverses ---------------------------------------------------------------------

def _columns(J, C):
    """J C: the columns of J a rank measure is taken of (``C`` None: J itself)."""
    return J if C is None else J @ C


def det(J, *, C=None):
    r"""$\det J$ of a square J -- of $J C$ where ``C`` (n, k) keeps the columns measured (the others
    are identically zero on the rows). Shapes: (n, n) -> (1, 1).

    >>> import numpy as np
    >>> det(np.array([[2.0, 1.0], [0.0, 3.0]])).tolist()
    [[6.0]]
    >>> det(np.array([[2.0, 0.0]]), C=np.array([[1.0], [0.0]])).tolist()
    [[2.0]]
    """
    J = _columns(J, C)
    if symbolic(J):
        import sympy
        return sympy.ImmutableMatrix([[sympy.Matrix(J).det(method="berkowitz")]])
    import numpy as np
    return np.linalg.det(J)[..., None, None]


def det_jtj(J, *, C=None):
    r"""$\det(J^TJ)$ of a tall J (more rows than columns; of $JC$ with ``C`` as for :func:`det`).
    Shapes: (m, n) -> (1, 1).

    >>> import numpy as np
    >>> det_jtj(np.array([[1.0], [2.0]])).round(12).tolist()
    [[5.0]]
    """
    J = _columns(J, C)
    return det(J.T @ J if symbolic(J) else J.swapaxes(-1, -2) @ J)


def det_jjt(J, *, C=None):
    r"""$\det(JJ^T)$ of a wide J (more columns than rows; of $JC$ with ``C`` as for :func:`det`).
    Shapes: (m, n) -> (1, 1).

    >>> import numpy as np
    >>> det_jjt(np.array([[1.0, 2.0]])).round(12).tolist()
    [[5.0]]
    """
    J = _columns(J, C)
    return det(J @ J.T if symbolic(J) else J @ J.swapaxes(-1, -2))


def _adjugate(J):
    """adj J by cofactors (finite at a singular J, unlike det J · J⁻¹): (..., n, n)."""
    import numpy as np
    n = J.shape[-1]
    if n == 1:
        return np.ones_like(J)
    out = np.empty_like(J)
    for r in range(n):
        for c in range(n):
            minor = np.delete(np.delete(J, r, axis=-2), c, axis=-1)
            out[..., c, r] = (-1) ** (r + c) * np.linalg.det(minor)
    return out


def inverse(J, d):
    r"""$J^{-1} = \operatorname{adj}J/\det J$, from J and its determinant ``d`` (1 x 1).
    Shapes: (n, n), (1, 1) -> (n, n).

    >>> import numpy as np
    >>> inverse(np.array([[2.0, 1.0], [0.0, 4.0]]), np.array([[8.0]]))[0].tolist()
    [0.5, -0.125]
    """
    if symbolic(J):
        import sympy
        return sympy.ImmutableMatrix(sympy.Matrix(J).adjugate(method="berkowitz") / scalar(d))
    return _adjugate(J) / d


def _solve(A, b):
    if symbolic(A):
        import sympy
        return sympy.ImmutableMatrix(sympy.Matrix(A).adjugate(method="berkowitz") * b / sympy.Matrix(A).det(method="berkowitz"))
    import numpy as np
    return np.linalg.solve(A, b)


def _transposed(J):
    return J.T if symbolic(J) else J.swapaxes(-1, -2)


def least_squares(J, y):
    r"""$\dot q = (J^TJ)^{-1}J^T\dot y$ (a tall J). Shapes: (m, n), (m, 1) -> (n, 1).

    >>> import numpy as np
    >>> least_squares(np.array([[1.0], [1.0]]), np.array([[1.0], [3.0]])).tolist()
    [[2.0]]
    """
    JT = _transposed(J)
    return _solve(JT @ J, JT @ y)


def minimum_norm(J, y):
    r"""$\dot q = J^T(JJ^T)^{-1}\dot y$ (a wide J). Shapes: (m, n), (m, 1) -> (n, 1).

    >>> import numpy as np
    >>> minimum_norm(np.array([[1.0, 1.0]]), np.array([[2.0]])).tolist()
    [[1.0], [1.0]]
    """
    JT = _transposed(J)
    return JT @ _solve(J @ JT, y)


def damped_least_squares(J, y, *, damping):
    r"""$\dot q = J^T(JJ^T + \lambda^2I)^{-1}\dot y$, finite at any configuration; ``damping`` is
    $\lambda$ (1 x 1). Shapes: (m, n), (m, 1) -> (n, 1).

    >>> import numpy as np
    >>> damped_least_squares(np.array([[1.0, 0.0], [0.0, 0.0]]), np.array([[1.0], [1.0]]),
    ...                      damping=np.array([[0.1]])).round(6).ravel().tolist()
    [0.990099, 0.0]
    """
    JT, lam = _transposed(J), scalar(damping)
    if symbolic(J):
        import sympy
        return JT @ _solve(J @ JT + lam ** 2 * sympy.eye(J.rows), y)
    import numpy as np
    return JT @ np.linalg.solve(J @ JT + lam ** 2 * np.eye(J.shape[-2]), y)


def lost_direction(J, *, q, at, R):
    r"""A direction $u$ the end point cannot move in where J loses rank: $u^TJ = 0$ with J at
    ``q`` $=$ ``at`` (columns of the symbols fixed by the singular set and their values), turned
    by ``R`` (rows x rows) into the frame asked.  Any multiple of $u$ is the same direction: two
    results agree when they are parallel.  Shapes: (rows, n) -> (rows, 1).

    >>> import sympy
    >>> t = sympy.Symbol("theta2")
    >>> J = sympy.Matrix([[-sympy.sin(t), 0], [1 + sympy.cos(t), 1]])
    >>> lost_direction(J, q=sympy.Matrix([t]), at=sympy.Matrix([0]), R=sympy.eye(2)).applyfunc(abs).T
    Matrix([[1.0, 0]])
    """
    _formulas(J, "a lost direction")
    import sympy
    there = dict(zip(q, at))
    M, R = sympy.Matrix(J).xreplace(there), sympy.Matrix(R).xreplace(there)
    if M.free_symbols:
        null = M.T.nullspace(simplify=M.rows <= 3)
        if len(null) != 1:
            raise ArithmeticError(f"J^T has {len(null)} null directions there, not one")
        return sympy.ImmutableMatrix(R @ null[0])
    import numpy as np                      # numbers: the left singular vector of the least singular value
    U, sigma, _ = np.linalg.svd(np.array(M.evalf(), dtype=float))
    if len(sigma) == M.rows and sigma[-1] > 1e-9 * max(1.0, sigma[0]):
        raise ArithmeticError("J has full rank there")
    return sympy.ImmutableMatrix(R.evalf() @ sympy.Matrix(U[:, -1].tolist()))

