r"""The Jacobian ${}^mJ$ of the end frame (or tool point), by three methods that check each other.

Rows are $(v_x, v_y, v_z, \omega_x, \omega_y, \omega_z)$, one column per movable joint;
${}^mJ$ maps joint rates to the end point's twist expressed in frame $m$ (the
reference point is always the end point; $m$ only chooses the axes).

* ``velocity`` -- propagate the velocities outward with symbolic rates and read
  column $j$ off the coefficients of $\dot q_j$;
* ``force`` -- propagate a symbolic wrench $\mathcal F = (F_1, F_2, F_3, N_1, N_2, N_3)$,
  given in frame $m$ at the end point, inward; $\tau = {}^mJ^T\mathcal F$ gives $J^T$
  (virtual work);
* ``geometric`` -- ${}^0J_v = \partial\,{}^0p/\partial q$ from the forward kinematics
  ${}^0_eT$, ${}^0J_\omega$ stacks the joint axes $k_j\,{}^0\hat z_{a_j}$ of the revolute
  joints that precede the end point's frame (zero for prismatic joints and joints beyond
  it), then each block is turned into frame $m$: ${}^mJ_v = {}^m_0R\,{}^0J_v$,
  ${}^mJ_\omega = {}^m_0R\,{}^0J_\omega$.

A joint whose field is $k\,q + c$ turns at $k\dot q$: the velocity method propagates that
rate, the force method reads $\tau = k\,n\cdot\hat z$, the geometric one scales the axis
(and $\partial p/\partial q$ carries $k$ by itself).
"""
from __future__ import annotations

import dataclasses

import sympy
from sympy import ImmutableMatrix

from ..derivation import Derivation, Formula, Step, make_step
from ..model.robot import Robot
from ..present.notation import SUBSCRIPT, SUPERSCRIPT
from ..model.problem import Problem, Tool
from ..symbolic.simplify import compact_matrix, is_zero
from .registry import SOLVER_SYMBOLS
from .fk import rotation_label, transform_label
from .statics import joint_numbers, joint_torques, propagate_wrench, shift_wrench, wrench_steps
from .velocity import in_frame, propagate_velocity, rates_of, tool_twist, velocity_steps

METHODS = ("velocity", "force", "geometric")
ROWS = ("vx", "vy", "vz", "wx", "wy", "wz")
WRENCH = sympy.symbols(SOLVER_SYMBOLS["jacobian"])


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


def end_transform(robot: Robot, tool: Tool | None, frames=None) -> ImmutableMatrix:
    r"""${}^0T_e$ of the end point's frame: the tool frame when there is a tool, else frame n."""
    frames = frames or robot.frames()
    return compact_matrix(frames[tool.frame] * tool.T) if tool else frames[robot.n]


def by_velocity(robot: Robot, frame: int, tool: Tool | None, values, *,
                with_steps: bool = True) -> tuple[ImmutableMatrix, list[Step]]:
    """Columns of J = coefficients of the joint rates in the propagated end twist
    (without the steps, which cost simplifications of their own, when ``with_steps`` is off)."""
    group = "velocity propagation"
    rates = robot.joint_rates
    twists = propagate_velocity(robot, rates_of(robot), collect_on=rates)
    omega, v, end = tool_twist(robot, twists, tool, rates)
    twist = sympy.Matrix(in_frame(robot, v, end, frame, tool)).col_join(
        sympy.Matrix(in_frame(robot, omega, end, frame, tool)))
    J = compact_matrix(sympy.Matrix([linear_coefficients(twist[r], rates) for r in range(6)]))
    if not with_steps:
        return J, []
    steps = velocity_steps(robot, twists, values, group)
    sup = str(frame).translate(SUPERSCRIPT)
    turned = Formula(rf"{{}}^{{{frame}}}_{{{end}}}R \text{{ applied to }} {{}}^{{{end}}}v_{{{end}}}, {{}}^{{{end}}}\omega_{{{end}}}",
                     f"the end twist in frame {frame}") if frame != end else \
        Formula(rf"\begin{{pmatrix}}{{}}^{{{end}}}v_{{{end}}}\\{{}}^{{{end}}}\omega_{{{end}}}\end{{pmatrix}}",
                f"({sup}v{str(end).translate(SUBSCRIPT)}, {sup}ω{str(end).translate(SUBSCRIPT)})")
    steps.append(make_step("twist", Formula(rf"\begin{{pmatrix}}{{}}^{{{frame}}}v\\{{}}^{{{frame}}}\omega\end{{pmatrix}}",
                                            f"({sup}v, {sup}ω)"),
                           twist, values, frame=frame, group=group, formula=turned))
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
    r"""${}^0J_v$ from differentiating the FK position, ${}^0J_\omega$ from the axes of the joints that
    precede the end point's frame, then both blocks turned into ``frame``."""
    group = "geometric"
    frames = robot.frames()
    k = tool.frame if tool else robot.n                 # the frame the end point is fixed to
    end = _end_frame(robot, tool)
    T = end_transform(robot, tool, frames)
    p = T[:3, 3]
    q = robot.joint_variables
    Jv = compact_matrix(p.jacobian(q))
    Jw = compact_matrix(sympy.Matrix.hstack(*(joint_axis(frames, link, k) for link in robot.joints)))
    steps = [make_step(f"T_0_{end}", transform_label(0, end), T, values, frame=0, group=group,
                       formula=_end_transform_formula(robot, tool)),
             make_step("p", Formula("{}^{0}p", "⁰p"), p, values, frame=0, group=group,
                       formula=Formula(rf"\text{{translation of }} {{}}^{{0}}_{{{end}}}T",
                                       f"the translation of {transform_label(0, end).text}")),
             make_step("J_v", Formula("{}^{0}J_v", "⁰J_v"), Jv, values, frame=0, group=group,
                       formula=Formula(r"\partial\,{}^{0}p / \partial q", "∂⁰p/∂q")),
             make_step("J_w", Formula(r"{}^{0}J_\omega", "⁰J_ω"), Jw, values, frame=0, group=group,
                       formula=_axes_formula(robot))]
    sup = str(frame).translate(SUPERSCRIPT)
    if frame != 0:
        R = ImmutableMatrix(frames[frame][:3, :3].T)
        Jv, Jw = in_frame(robot, Jv, 0, frame), in_frame(robot, Jw, 0, frame)     # turned link by link
        steps += [
            make_step(f"R_{frame}_0", rotation_label(frame, 0), R, values, frame=frame, group=group,
                      formula=Formula(rf"({{}}^{{0}}_{{{frame}}}R)^T", f"({rotation_label(0, frame).text})ᵀ")),
            make_step(f"J_v_{frame}", Formula(rf"{{}}^{{{frame}}}J_v", f"{sup}J_v"), Jv, values, frame=frame,
                      group=group, formula=Formula(rf"{{}}^{{{frame}}}_{{0}}R\,{{}}^{{0}}J_v",
                                                   f"{rotation_label(frame, 0).text}·⁰J_v")),
            make_step(f"J_w_{frame}", Formula(rf"{{}}^{{{frame}}}J_\omega", f"{sup}J_ω"), Jw, values,
                      frame=frame, group=group, formula=Formula(rf"{{}}^{{{frame}}}_{{0}}R\,{{}}^{{0}}J_\omega",
                                                                f"{rotation_label(frame, 0).text}·⁰J_ω"))]
    J = ImmutableMatrix(sympy.Matrix(Jv).col_join(sympy.Matrix(Jw)))
    steps.append(make_step("J", _label(frame, "geometric"), J, values, frame=frame, group=group,
                           formula=Formula(rf"\begin{{pmatrix}}{{}}^{{{frame}}}J_v\\{{}}^{{{frame}}}J_\omega\end{{pmatrix}}",
                                           f"({sup}J_v; {sup}J_ω)")))
    return J, steps


def joint_axis(frames, link, end: int) -> ImmutableMatrix:
    r"""The column of ${}^0J_\omega$ of a joint: $k\,{}^0\hat z_a$ for a revolute joint that precedes
    frame ``end`` (the one the end point is fixed to); zero for a prismatic joint or one beyond it."""
    if link.joint != "revolute" or link.index > end:
        return ImmutableMatrix.zeros(3, 1)
    return ImmutableMatrix(link.rate_scale * frames[link.axis_frame][:3, 2])


def _axes_formula(robot: Robot) -> Formula:
    """How the columns of ⁰J_ω are made (with the rate scales k when a joint has one)."""
    if all(link.rate_scale == 1 for link in robot.joints):
        return Formula(r"({}^{0}\hat z_{a_1}\;\cdots\;{}^{0}\hat z_{a_n})",
                       "the axes ⁰ẑ of the revolute joints before the end point, 0 for the others")
    return Formula(r"(k_1\,{}^{0}\hat z_{a_1}\;\cdots\;k_n\,{}^{0}\hat z_{a_n})",
                   "the axes k·⁰ẑ of the revolute joints before the end point (k: the rate scale "
                   "of a field k·q + c), 0 for the others")


def _end_transform_formula(robot: Robot, tool: Tool | None) -> Formula:
    """The product of link transforms that gives the end point's frame."""
    k = tool.frame if tool else robot.n
    factors = [transform_label(i - 1, i) for i in range(1, k + 1)]
    if tool:
        factors.append(transform_label(k, robot.n + 1))
    return Formula(r"\,".join(f.latex for f in factors) or "I", "·".join(f.text for f in factors) or "I")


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
