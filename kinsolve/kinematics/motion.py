r"""The equations of motion $\tau = M(q)\ddot q + C(q, \dot q)\dot q + g(q) + \tau_f(\dot q)$, each
part one pure function: taken from the Newton–Euler torques, which are linear in $\ddot q$.

* $M_{kj} = \partial\tau_k/\partial\ddot q_j$ (the coefficients of the accelerations; a drive's
  $G^2I_m$ is on the diagonal);
* $g_k = \tau_k\,|_{\dot q = 0,\ \ddot q = 0}$ (the arm held still against gravity; friction is 0 at rest);
* $C_{kj} = \sum_i c_{ijk}\,\dot q_i$, $c_{ijk} = \tfrac12\big(\partial M_{kj}/\partial q_i +
  \partial M_{ki}/\partial q_j - \partial M_{ij}/\partial q_k\big)$, the Christoffel symbols of the
  first kind. $C$ is not unique (any $C'$ with $C'\dot q = C\dot q$ gives the same torques); this is
  the one for which $\dot M - 2C$ is skew-symmetric;
* forward dynamics $\ddot q = M^{-1}(\tau - C\dot q - g - \tau_f)$, on numbers and formulas alike.

The first three need their inputs as formulas (:class:`~kinsolve.kinematics.matrices.NotNumeric`
on numbers); registered with the other recursions in :data:`kinsolve.kinematics.recursions.RECURSIONS`.
"""
from __future__ import annotations

from ..symbolic.calculus import derivative, jacobian
from ..symbolic.intermediates import inline, intermediates_in
from ..symbolic.ring import Unsupported
from .arrays import symbolic
from .matrices import NotNumeric

__all__ = ["mass_matrix", "gravity_torques", "christoffel", "mass_matrix_rate", "forward_dynamics", "NotNumeric"]


def _formulas(x, what: str) -> None:
    if symbolic(x):
        return
    if getattr(getattr(x, "dtype", None), "kind", "") == "O":      # the ring's polynomials: in sympy instead
        raise Unsupported(f"{what} is taken in sympy")
    raise NotNumeric(f"{what} needs its input as a formula")


def mass_matrix(tau, *, accelerations):
    r"""$M_{kj} = \partial\tau_k/\partial\ddot q_j$: ``tau`` the torques (n x 1), linear in the joint
    ``accelerations`` (n x 1). Shapes: -> (n, n).

    >>> import sympy
    >>> a1, a2, t2 = sympy.symbols("ddtheta1 ddtheta2 theta2")
    >>> mass_matrix(sympy.Matrix([3*a1 + sympy.cos(t2)*a2, sympy.cos(t2)*a1 + a2]),
    ...             accelerations=sympy.Matrix([a1, a2]))
    Matrix([
    [          3, cos(theta2)],
    [cos(theta2),           1]])
    """
    _formulas(tau, "the mass matrix")
    return jacobian(list(tau), list(accelerations))


def gravity_torques(tau, *, rates, accelerations):
    r"""$g(q) = \tau\,|_{\dot q = 0,\ \ddot q = 0}$: the torques of the arm held still (n x 1).

    >>> import sympy
    >>> d1, a1, t1, g = sympy.symbols("dtheta1 ddtheta1 theta1 g")
    >>> gravity_torques(sympy.Matrix([2*a1 + d1**2 + g*sympy.cos(t1)]), rates=sympy.Matrix([d1]),
    ...                 accelerations=sympy.Matrix([a1]))
    Matrix([[g*cos(theta1)]])
    """
    import sympy
    _formulas(tau, "the gravity torques")
    rest = {x: 0 for x in (*rates, *accelerations)}
    return sympy.ImmutableMatrix([_at(e, rest) for e in tau])


def _at(e, values: dict):
    """``e`` at ``values``, through the definitions of the intermediates that hold them."""
    if any(set(values) & u.definition.free_symbols for u in intermediates_in([e])):
        e = inline(e)
    return e.xreplace(values)


def _by(M, x):
    """∂M/∂x entry by entry, through the intermediates M holds (the chain rule)."""
    import sympy
    return sympy.Matrix(M).applyfunc(lambda e: derivative(e, x))


def christoffel(M, *, q, rates):
    r"""$C_{kj} = \sum_i \tfrac12\big(\partial M_{kj}/\partial q_i + \partial M_{ki}/\partial q_j -
    \partial M_{ij}/\partial q_k\big)\dot q_i$ of a symmetric ``M`` (n x n) in the joint variables
    ``q`` and ``rates`` (n x 1 each). Shapes: -> (n, n).

    >>> import sympy
    >>> t2, d1, d2 = sympy.symbols("theta2 dtheta1 dtheta2")
    >>> M = sympy.Matrix([[3 + 2*sympy.cos(t2), 1 + sympy.cos(t2)], [1 + sympy.cos(t2), 1]])
    >>> christoffel(M, q=sympy.Matrix([sympy.Symbol("theta1"), t2]), rates=sympy.Matrix([d1, d2]))
    Matrix([
    [-dtheta2*sin(theta2), -(dtheta1 + dtheta2)*sin(theta2)],
    [ dtheta1*sin(theta2),                                0]])
    """
    import sympy
    _formulas(M, "the Christoffel symbols")
    n = M.shape[0]
    dM = [_by(M, x) for x in q]                                   # ∂M/∂q_i
    entries = [[sum((dM[i][k, j] + dM[j][k, i] - dM[k][i, j]) * rates[i] for i in range(n)) / 2
                for j in range(n)] for k in range(n)]
    return sympy.ImmutableMatrix(entries).applyfunc(sympy.factor_terms)


def mass_matrix_rate(M, *, q, rates):
    r"""$\dot M = \sum_i \partial M/\partial q_i\,\dot q_i$ (n x n).

    >>> import sympy
    >>> t, d = sympy.symbols("theta2 dtheta2")
    >>> mass_matrix_rate(sympy.Matrix([[sympy.cos(t)]]), q=sympy.Matrix([t]), rates=sympy.Matrix([d]))
    Matrix([[-dtheta2*sin(theta2)]])
    """
    import sympy
    _formulas(M, "the mass matrix's rate")
    return sympy.ImmutableMatrix(sum((_by(M, x) * r for x, r in zip(q, rates)), sympy.zeros(*M.shape)))


def forward_dynamics(M, C, g, *, tau, rates, friction):
    r"""$\ddot q = M^{-1}(\tau - C\dot q - g - \tau_f)$: the joint accelerations the torques ``tau``
    give at the joint ``rates`` (n x 1 each; ``friction`` $\tau_f$ n x 1). Numbers: numpy arrays with
    leading batch dimensions; formulas: sympy, solved by LU. Shapes: -> (n, 1).

    >>> import numpy as np
    >>> forward_dynamics(np.array([[2.0, 0], [0, 4]]), np.zeros((2, 2)), np.array([[1.0], [0]]),
    ...                  tau=np.array([[5.0], [8]]), rates=np.zeros((2, 1)), friction=np.zeros((2, 1))).tolist()
    [[2.0], [2.0]]
    """
    rhs = tau - C @ rates - g - friction
    if symbolic(M):
        import sympy
        return sympy.ImmutableMatrix(sympy.Matrix(M).LUsolve(sympy.Matrix(rhs)))
    import numpy as np
    return np.linalg.solve(M, rhs)
