r"""Joint rates from a wanted Cartesian velocity: $\dot q$ with $J\dot q = \dot y$ on the selected rows.

* square and regular: $\dot q = J^{-1}\dot y$, with $J^{-1} = \operatorname{adj}J/\det J$ shown symbolically
  (the lecture's $\frac{1}{a_1a_2s_2}(\dots)$);
* tall (more rows than joints): least squares $\dot q = (J^TJ)^{-1}J^T\dot y$, with the residual;
* wide (more joints): the minimum-norm solution $\dot q = J^T(JJ^T)^{-1}\dot y$; every null-space
  motion may be added;
* at or near a singularity ($\sigma_{min} \le$ threshold $\cdot\,\sigma_{max}$) the plain inverse is
  refused and the damped least-squares solution $\dot q = J^T(JJ^T + \lambda^2 I)^{-1}\dot y$ is given,
  with its damping $\lambda$ stated.
"""
from __future__ import annotations

import numpy as np
import sympy

from ..derivation import Derivation, Formula, make_step
from ..model.problem import Problem
from ..symbolic.constants import has_atoms
from ..symbolic.simplify import common_factor, compact, compact_matrix
from .jacobian import by_velocity
from .singularity import MEASURE_SECONDS, attempt
from .statics import joint_numbers
from .taskspace import ROW_LATEX, conditioning, numeric, select_rows


def symbolic_inverse(J) -> tuple[sympy.Expr, sympy.ImmutableMatrix]:
    """(det J, adj J) of a square J, compacted: J^-1 = adj J / det J."""
    J = sympy.Matrix(J)
    return compact(J.det(method="berkowitz")), compact_matrix(J.adjugate(method="berkowitz"))


def _symbolic_inverse(J, notes: list):
    """(det J, adj J), or None -- with a note -- when an arm with generic constant angles makes
    them too large to derive within :data:`~kinsolve.solvers.singularity.MEASURE_SECONDS`."""
    if not has_atoms(J):
        return symbolic_inverse(J)
    found = attempt(MEASURE_SECONDS, symbolic_inverse, J)
    if found is None:
        notes.append(f"the symbolic J⁻¹ of this arm (generic constant angles) is too large to derive within "
                     f"{MEASURE_SECONDS:g} s: the joint rates are solved numerically")
    return found


def damped(Jn: np.ndarray, y: np.ndarray, damping: float) -> np.ndarray:
    r"""Damped least squares $J^T(JJ^T + \lambda^2I)^{-1}y$ (finite at any configuration).

    >>> damped(np.array([[1.0, 0.0], [0.0, 0.0]]), np.array([1.0, 1.0]), 0.1).round(6).tolist()
    [0.990099, 0.0]
    """
    m = Jn.shape[0]
    return Jn.T @ np.linalg.solve(Jn @ Jn.T + damping ** 2 * np.eye(m), y)


def solve_inverse(problem: Problem) -> Derivation:
    """Joint rates for the problem's ``cartesian_velocity`` on the selected rows."""
    robot, values = problem.robot, problem.values
    frame = problem.frame if problem.frame is not None else 0
    J6, _ = by_velocity(robot, frame, problem.tool, {}, with_steps=False)
    selection = select_rows(J6, problem.rows)
    J, rows = selection.J, selection.rows
    y = sympy.ImmutableMatrix(problem.cartesian_velocity)
    if y.shape != (len(rows), 1):
        from ..errors import InputError
        raise InputError(f"expected {len(rows)} entries, one per row ({', '.join(rows)}), got {y.shape[0]}",
                         file=problem.path, field="cartesian_velocity")
    rows_tex = ", ".join(ROW_LATEX[r] for r in rows)
    steps = [make_step("J", Formula(rf"{{}}^{{{frame}}}J_{{{rows_tex}}}", f"J ({', '.join(rows)})"), J, values,
                       frame=frame, note=selection.note),
             make_step("y", Formula(r"\dot y", "ẏ"), y, values, components=rows,
                       formula=Formula("wanted", "wanted Cartesian velocity"))]
    notes, meta = [n for n in (selection.note,) if n], [("frame", frame), ("rows", list(rows))]
    square = J.rows == J.cols
    symbolic = _symbolic_inverse(J, notes) if square else None
    if symbolic is not None:
        det, adj = symbolic
        steps.append(make_step("det", Formula(r"\det J", "det J"), det, values))
        inverse = compact_matrix(adj / det)
        steps.append(make_step("J_inv", Formula(r"J^{-1}", "J⁻¹"), inverse, values, factored=common_factor(inverse),
                               formula=Formula(r"J^{-1} = \frac{1}{\det J}\operatorname{adj}J",
                                               "J⁻¹ = adj J / det J"), note=""))
    Jn, yn = numeric(J, values), numeric(y, values)
    result, method, residual = _numeric_solution(problem, J, y, Jn, yn, square, notes)
    meta += [("method", method), ("residual", residual)]
    if symbolic is not None and method == "inverse":
        symbolic = compact_matrix((adj / det) * y)
        result = make_step("joint_rates", Formula(r"\dot q", "q̇"), symbolic, values, components=joint_numbers(robot),
                           formula=Formula(r"\dot q = J^{-1}\dot y", "q̇ = J⁻¹·ẏ"))
    steps.append(result)
    return Derivation("inverse", problem.title, robot, tuple(steps), (result,), tuple(values.items()),
                      notes=tuple(notes), meta=tuple(meta))


def _numeric_solution(problem, J, y, Jn, yn, square, notes):
    """(result step, method, residual) from the numeric J where available."""
    robot, values = problem.robot, problem.values
    components = joint_numbers(robot)
    label = Formula(r"\dot q", "q̇")
    if Jn is None or yn is None:
        notes.append("symbols remain in J or ẏ: the numeric solution needs a configuration and values")
        return make_step("joint_rates", label, sympy.zeros(J.cols, 1), {}, components=components), \
            "inverse" if square else ("least squares" if J.rows > J.cols else "minimum norm"), None
    c = conditioning(Jn, problem.threshold)
    if c.near_singular:
        lam = problem.damping or max(1e-3, 0.1 * c.sigma_max * problem.threshold ** 0.5)
        qd = damped(Jn, yn.ravel(), lam)
        notes.append(f"refused the plain inverse: the configuration is {'singular' if c.rank < min(Jn.shape) else 'near a singularity'} "
                     f"(σ_min = {c.sigma_min:.3g}, σ_max = {c.sigma_max:.3g}); damped least squares with λ = {lam:.3g}")
        method, formula = "damped least squares", Formula(
            rf"\dot q = J^T(JJ^T + \lambda^2 I)^{{-1}}\dot y,\ \lambda = {lam:.3g}", f"q̇ = Jᵀ(JJᵀ + λ²I)⁻¹ẏ, λ = {lam:.3g}")
    elif square:
        qd, method = np.linalg.solve(Jn, yn.ravel()), "inverse"
        formula = Formula(r"\dot q = J^{-1}\dot y", "q̇ = J⁻¹·ẏ")
    elif Jn.shape[0] > Jn.shape[1]:
        qd, method = np.linalg.solve(Jn.T @ Jn, Jn.T @ yn.ravel()), "least squares"
        formula = Formula(r"\dot q = (J^TJ)^{-1}J^T\dot y", "q̇ = (JᵀJ)⁻¹Jᵀ·ẏ")
    else:
        qd, method = Jn.T @ np.linalg.solve(Jn @ Jn.T, yn.ravel()), "minimum norm"
        formula = Formula(r"\dot q = J^T(JJ^T)^{-1}\dot y", "q̇ = Jᵀ(JJᵀ)⁻¹·ẏ")
        notes.append(f"{Jn.shape[1] - c.rank} joint motion(s) leave the end point still (the null space of J); "
                     "any of them may be added")
    residual = float(np.linalg.norm(Jn @ qd - yn.ravel()))
    exact = sympy.Matrix([sympy.Float(x, 15) for x in qd])
    return make_step("joint_rates", label, exact, values, components=components, formula=formula), method, residual
