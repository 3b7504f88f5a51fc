r"""The Jacobian ${}^mJ$ of the end frame (or tool point), by three methods that check each other.

Rows are $(v_x, v_y, v_z, \omega_x, \omega_y, \omega_z)$, one column per movable joint;
${}^mJ$ maps joint rates to the end point's twist expressed in frame $m$ (the
reference point is always the end point; $m$ only chooses the axes).

* ``velocity`` -- propagate the velocities outward with symbolic rates and read
  column $j$ off the coefficients of $\dot q_j$;
* ``force`` -- propagate a symbolic wrench $\mathcal F = (F_1, F_2, F_3, N_1, N_2, N_3)$,
  given in frame $m$ at the end point, inward; $\tau = {}^mJ^T\mathcal F$ gives $J^T$
  (virtual work);
* ``geometric`` -- ${}^0J_v = \partial\,{}^0p/\partial q$ from the forward kinematics,
  ${}^0J_\omega$ stacks the joint axes ${}^0\hat z$ (zero for prismatic joints), then
  ${}^mJ = \operatorname{diag}({}^mR_0, {}^mR_0)\,{}^0J$.
"""
from __future__ import annotations

import dataclasses

import sympy
from sympy import ImmutableMatrix

from ..derivation import Derivation, Formula, Step, make_step
from ..model import Robot
from ..notation import SUPERSCRIPT
from ..problem import Problem, Tool
from ..simplify import compact_matrix, is_zero
from ..tasks import SOLVER_SYMBOLS
from .statics import joint_numbers, joint_torques, propagate_wrench, shift_wrench, wrench_steps
from .velocity import in_frame, propagate_velocity, rates_of, tool_twist, velocity_steps

METHODS = ("velocity", "force", "geometric")
ROWS = ("vx", "vy", "vz", "wx", "wy", "wz")
WRENCH = sympy.symbols(SOLVER_SYMBOLS["jacobian"])


def change_frame(M, R) -> ImmutableMatrix:
    r"""A Jacobian (6xn) or twist (6x1) in frame a, expressed in frame b: $\operatorname{diag}({}^bR_a, {}^bR_a)\,M$.

    >>> R = sympy.Matrix([[0, -1, 0], [1, 0, 0], [0, 0, 1]])
    >>> change_frame(sympy.Matrix([1, 0, 0, 0, 0, 1]), R).T
    Matrix([[0, 1, 0, 0, 0, 1]])
    """
    R = sympy.Matrix(R)
    block = sympy.diag(R, R)
    return compact_matrix(block * sympy.Matrix(M))


def _label(frame: int, method: str = "") -> Formula:
    sup = str(frame).translate(SUPERSCRIPT)
    suffix = {"velocity": " (velocities)", "force": " (forces)", "geometric": " (geometric)"}.get(method, "")
    return Formula(rf"{{}}^{{{frame}}}J", f"{sup}J{suffix}")


def linear_coefficients(expr, symbols) -> list:
    r"""The coefficients of ``symbols`` in an expression linear in them: $\partial e/\partial x_k$.

    Read off the terms when each holds one of the symbols as a plain factor (the collected
    form the propagation gives), else by differentiation.

    >>> x, y, a = sympy.symbols("x y a")
    >>> linear_coefficients(a*x - (a + 1)*y, (x, y))
    [a, -a - 1]
    """
    found = {x: [] for x in symbols}
    for term in sympy.Add.make_args(expr):
        factors = sympy.Mul.make_args(term)
        hits = [f for f in factors if f in found]
        if len(hits) != 1 or any(f.has(*symbols) for f in factors if f is not hits[0]):
            return [sympy.diff(expr, x) for x in symbols]
        rest = list(factors)
        rest.remove(hits[0])
        found[hits[0]].append(sympy.Mul(*rest))
    return [sympy.Add(*found[x]) for x in symbols]


def _end_frame(robot: Robot, tool: Tool | None) -> int:
    return robot.n + 1 if tool is not None else robot.n


def by_velocity(robot: Robot, frame: int, tool: Tool | None, values) -> tuple[ImmutableMatrix, list[Step]]:
    """Columns of J = coefficients of the joint rates in the propagated end twist."""
    group = "velocity propagation"
    rates = robot.joint_rates
    twists = propagate_velocity(robot, rates_of(robot), collect_on=rates)
    steps = velocity_steps(robot, twists, values, group)
    omega, v, end = tool_twist(robot, twists, tool, rates)
    twist = sympy.Matrix(in_frame(robot, v, end, frame, tool)).col_join(
        sympy.Matrix(in_frame(robot, omega, end, frame, tool)))
    sup = str(frame).translate(SUPERSCRIPT)
    steps.append(make_step("twist", Formula(rf"\begin{{pmatrix}}{{}}^{{{frame}}}v\\{{}}^{{{frame}}}\omega\end{{pmatrix}}",
                                            f"({sup}v, {sup}ω)"),
                           twist, values, frame=frame, group=group,
                           formula=Formula(rf"{{}}^{{{frame}}}_{{{end}}}R \text{{ applied to }} {{}}^{{{end}}}v_{{{end}}}, {{}}^{{{end}}}\omega_{{{end}}}",
                                           f"the end twist in frame {frame}")))
    J = compact_matrix(sympy.Matrix([linear_coefficients(twist[r], rates) for r in range(6)]))
    steps.append(make_step("J", _label(frame, "velocity"), J, values, frame=frame, group=group,
                           formula=Formula(r"J_{rj} = \partial\,\dot y_r / \partial \dot q_j",
                                           "J[r, j] = coefficient of q̇_j in row r")))
    return J, steps


def by_force(robot: Robot, frame: int, tool: Tool | None, values) -> tuple[ImmutableMatrix, list[Step]]:
    """J^T read off tau for a symbolic wrench given in ``frame`` at the end point."""
    group = "force propagation"
    f, n = sympy.Matrix(WRENCH[:3]), sympy.Matrix(WRENCH[3:])
    steps = [make_step("F", Formula(rf"{{}}^{{{frame}}}\mathcal{{F}}", f"{str(frame).translate(SUPERSCRIPT)}F"),
                       f.col_join(n), values, frame=frame, group=group, components=("fx", "fy", "fz", "nx", "ny", "nz"),
                       formula=Formula("a wrench at the end point, in frame %d" % frame,
                                       f"a wrench at the end point, in frame {frame}"))]
    end = _end_frame(robot, tool)
    R = (tool.rotation.T * robot.rotation(tool.frame, frame)) if tool else robot.rotation(robot.n, frame)
    f_end, n_end = compact_matrix(R * f, WRENCH), compact_matrix(R * n, WRENCH)
    k = robot.n
    if tool is not None:
        k = tool.frame
        f_k, n_k = shift_wrench(tool.T, f_end, n_end, WRENCH)
    else:
        f_k, n_k = f_end, n_end
    wrenches = propagate_wrench(robot, k, f_k, n_k, WRENCH)
    shown = {end: (f_end, n_end), **wrenches} if tool is not None else wrenches
    given = Formula(rf"{{}}^{{{end}}}_{{{frame}}}R\,(F_1, F_2, F_3)^T,\; {{}}^{{{end}}}_{{{frame}}}R\,(N_1, N_2, N_3)^T",
                    f"the wrench turned from frame {frame} into frame {end}") if frame != end else \
        Formula(r"(F_1, F_2, F_3)^T,\; (N_1, N_2, N_3)^T", f"the wrench {str(end).translate(SUPERSCRIPT)}F at the end point")
    steps += [dataclasses.replace(s, group=group) for s in
              wrench_steps(robot, shown, values, robot.convention.offset_symbol, given)]
    tau = joint_torques(robot, k, wrenches)
    steps.append(make_step("tau", Formula(r"\tau", "τ"), tau, values, group=group, components=joint_numbers(robot),
                           formula=Formula(r"\tau_j = {}^{a}n_{a}\cdot\hat z_{a}", "τ_j = n·ẑ (f·ẑ prismatic)")))
    JT = sympy.Matrix([linear_coefficients(t, WRENCH) for t in tau])
    J = compact_matrix(JT.T)
    steps.append(make_step("J", _label(frame, "force"), J, values, frame=frame, group=group,
                           formula=Formula(r"\tau = J^T \mathcal{F} \;\Rightarrow\; J^T_{jr} = \partial\tau_j/\partial\mathcal{F}_r",
                                           "τ = Jᵀ·F  ⇒  Jᵀ[j, r] = ∂τ_j/∂F_r")))
    return J, steps


def by_geometry(robot: Robot, frame: int, tool: Tool | None, values) -> tuple[ImmutableMatrix, list[Step]]:
    """J_v from differentiating the FK position, J_w from the joint axes, then a frame change."""
    group = "geometric"
    frames = robot.frames()
    T = frames[tool.frame] * tool.T if tool else frames[robot.n]
    p = compact_matrix(sympy.Matrix(T[:3, 3]))
    q = robot.joint_variables
    Jv = compact_matrix(p.jacobian(q))
    axes = [frames[link.axis_frame][:3, 2] if link.joint == "revolute" else sympy.zeros(3, 1)
            for link in robot.joints]
    Jw = compact_matrix(sympy.Matrix.hstack(*axes))
    J0 = ImmutableMatrix(sympy.Matrix(Jv).col_join(sympy.Matrix(Jw)))
    steps = [
        make_step("p", Formula("{}^{0}p", "⁰p"), p, values, frame=0, group=group,
                  formula=Formula(r"\text{translation of } {}^{0}T_{e}", "the end point from the FK")),
        make_step("J_v", Formula("{}^{0}J_v", "⁰J_v"), Jv, values, frame=0, group=group,
                  formula=Formula(r"\partial\,{}^{0}p / \partial q", "∂⁰p/∂q")),
        make_step("J_w", Formula(r"{}^{0}J_\omega", "⁰J_ω"), Jw, values, frame=0, group=group,
                  formula=Formula(r"({}^{0}\hat z_{a_1}\;\cdots\;{}^{0}\hat z_{a_n})",
                                  "the joint axes ⁰ẑ of revolute joints, 0 for prismatic")),
    ]
    if frame == 0:
        J = J0
    else:
        J = ImmutableMatrix(in_frame(robot, Jv, 0, frame).col_join(in_frame(robot, Jw, 0, frame)))   # link by link
        steps.append(make_step("J_0", _label(0, ""), J0, values, frame=0, group=group,
                               formula=Formula(r"\begin{pmatrix}{}^{0}J_v\\{}^{0}J_\omega\end{pmatrix}", "(⁰J_v; ⁰J_ω)")))
    steps.append(make_step("J", _label(frame, "geometric"), J, values, frame=frame, group=group,
                           formula=Formula(rf"\operatorname{{diag}}({{}}^{{{frame}}}_{{0}}R, {{}}^{{{frame}}}_{{0}}R)\,{{}}^{{0}}J",
                                           f"diag({str(frame).translate(SUPERSCRIPT)}R₀, "
                                           f"{str(frame).translate(SUPERSCRIPT)}R₀)·⁰J")))
    return J, steps


BY_METHOD = {"velocity": by_velocity, "force": by_force, "geometric": by_geometry}


def differences(A, B) -> list[tuple[int, int]]:
    """Entries (row, column) where two Jacobians are not identically equal."""
    return [(r, c) for r in range(A.rows) for c in range(A.cols) if not is_zero(A[r, c] - B[r, c])]


def solve_jacobian(problem: Problem) -> Derivation:
    """The Jacobian by the requested method(s); with several, a check that they agree."""
    robot, values = problem.robot, problem.values
    frame = problem.frame if problem.frame is not None else 0
    methods = METHODS if problem.method == "all" else (problem.method,)
    results, steps = {}, []
    for method in methods:
        results[method], method_steps = BY_METHOD[method](robot, frame, problem.tool, values)
        steps += method_steps
    J = results[methods[0]]
    result = [make_step("J", _label(frame), J, values, frame=frame)]
    failures, meta = [], [("frame", frame), ("methods", list(methods))]
    if len(methods) > 1:
        for method in methods:
            result.append(make_step(f"J_{method}", _label(frame, method), results[method], values,
                                    frame=frame, secondary=True))
        for method in methods[1:]:
            wrong = differences(results[methods[0]], results[method])
            if wrong:
                cells = ", ".join(f"({ROWS[r]}, q{c + 1})" for r, c in wrong)
                failures.append(f"the {method} method disagrees with the {methods[0]} method at {cells}")
        meta.append(("methods_agree", not failures))
    notes = (f"the {', '.join(methods)} methods give the same Jacobian",) if len(methods) > 1 and not failures else ()
    return Derivation("jacobian", problem.title, robot, tuple(steps), tuple(result), tuple(values.items()),
                      notes=notes, meta=tuple(meta), failures=tuple(failures))
