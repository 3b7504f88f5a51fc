r"""The jacobian task: ${}^mJ$ of the end frame (or tool point) by three methods that check each other.

* ``velocity`` -- propagate the velocities outward with symbolic rates and read column $j$
  off the coefficients of $\dot q_j$;
* ``force`` -- propagate a symbolic wrench $\mathcal F = (F_1, F_2, F_3, N_1, N_2, N_3)$, given
  in frame $m$ at the end point, inward; $\tau = {}^mJ^T\mathcal F$ gives $J^T$;
* ``geometric`` -- ${}^0J_v = \partial\,{}^0p/\partial q$ from ${}^0_eT$, ${}^0J_\omega$ from the
  axes of the revolute joints that precede the end point's frame, each block turned into
  frame $m$: ${}^mJ_v = {}^m_0R\,{}^0J_v$, ${}^mJ_\omega = {}^m_0R\,{}^0J_\omega$.

See :mod:`kinsolve.kinematics.jacobian` for the pieces.
"""
from __future__ import annotations

import sympy
from sympy import ImmutableMatrix

from ..derivation import names
from ..derivation import Derivation, Note, NoteCode, Quantity, Recursion, Step, make_step
from ..derivation.results import JacobianResult
from ..kinematics.applied import Applied, apply
from ..kinematics.jacobian import (WRENCH, axes_jacobian, axes_operands, differences, end_transform, position_jacobian,
                                   torques_jacobian, twist_jacobian)
from ..kinematics.statics import inward, inward_step, joint_torque
from ..kinematics.velocity import ZERO, end_frame, end_twist, outward, rates_of, turned
from ..model.problem import Problem, Tool
from ..model.robot import Joint, Robot
from ..model.tasks import Method
from ..symbolic.evaluation import Evaluation
from .context import SolveContext, finished
from .propagation import (applied_step, base_steps, given_wrench, inward_steps, joint_numbers,
                          values_of, velocity_steps)

WRENCH_ENTRIES = ("fx", "fy", "fz", "nx", "ny", "nz")


def method_jacobian(method: Method) -> str:
    """The name of the Jacobian one method derives (``J_velocity``): a step of that method, and with
    several methods also a result; ``J`` is the result, the first method's.

    >>> method_jacobian(Method.FORCE)
    'J_force'
    """
    return names.method_jacobian(method.value)


def by_velocity(robot: Robot, frame: int, tool: Tool | None, values, context: SolveContext | None = None
                ) -> tuple[ImmutableMatrix, list[Step]]:
    """Columns of J = coefficients of the joint rates in the propagated end twist."""
    method, rates = Method.VELOCITY, robot.joint_rates
    links = outward(robot, rates_of(robot), collect_on=rates, context=context)
    twists = {0: (ZERO, ZERO), **{j: (out.omega.value, out.v.value) for j, out in links.items()}}
    twist = end_twist(robot, twists, frame, tool, rates, context)
    J = twist_jacobian(twist.value, rates, context)
    k = tool.frame if tool else robot.n
    steps = base_steps(ZERO, ZERO, values, method) + velocity_steps(links, values, method)
    steps.append(applied_step("twist", Quantity.TWIST, twist, (names.twist("v", k), names.twist("omega", k)),
                              values, frame=frame, of=end_frame(robot, tool), method=method))
    steps.append(make_step(method_jacobian(method), Quantity.J, J, values, frame=frame, method=method,
                           recursion=Recursion.JACOBIAN_OF_TWIST, inputs=("twist",),
                           operands=(("rates", ImmutableMatrix(rates)),)))
    return J, steps


def by_force(robot: Robot, frame: int, tool: Tool | None, values, context: SolveContext | None = None
             ) -> tuple[ImmutableMatrix, list[Step]]:
    """J^T read off tau for a symbolic wrench given in ``frame`` at the end point."""
    method = Method.FORCE
    F = make_step("F", Quantity.WRENCH, sympy.Matrix(WRENCH), values, frame=frame, method=method,
                  components=WRENCH_ENTRIES)
    end = end_frame(robot, tool)
    k = tool.frame if tool else robot.n                 # the frame the end point is fixed to
    R = robot.rotation(k, frame, context)
    R = tool.rotation.T * R if tool else R
    f_end = apply(Recursion.WRENCH_FORCE, (F.expression,), {"R": R}, WRENCH, context=context)
    n_end = apply(Recursion.WRENCH_MOMENT, (F.expression,), {"R": R}, WRENCH, context=context)
    steps = [F, *given_wrench(end, None, None, values, method, source=F, applied=(f_end, n_end))]
    f_k, n_k = f_end.value, n_end.value
    if tool is not None:
        at_k = inward_step(tool.T, f_k, n_k, robot.convention.moment, WRENCH, context)
        steps += inward_steps({k: at_k}, end, values, method)
        f_k, n_k = at_k[0].value, at_k[1].value
    applied = inward(robot, k, f_k, n_k, WRENCH, context)
    steps += inward_steps(applied, k, values, method)
    wrenches = values_of(applied, k, f_k, n_k)
    tau = _joint_loads(robot, k, wrenches, values)
    steps.append(tau)
    J = torques_jacobian(tau.expression, context=context)
    steps.append(make_step(method_jacobian(method), Quantity.J, J, values, frame=frame, method=method,
                           recursion=Recursion.JACOBIAN_OF_TORQUES, inputs=("tau",),
                           operands=(("wrench", ImmutableMatrix(WRENCH)),)))
    return J, steps


def _joint_loads(robot: Robot, frame: int, wrenches: dict, values) -> Step:
    r"""τ of every joint from the wrenches at the axis frames: $M\,(x_{1z}, \dots)$, with $M$ each
    joint's rate scale in the column of the wrench it reads (a zero row beyond ``frame``)."""
    sources, weights = [], []
    for link in robot.joints:
        if link.index > frame:
            weights.append(None)
            continue
        name = names.load(link.joint is Joint.REVOLUTE, link.axis_frame)
        if name not in sources:
            sources.append(name)
        weights.append((sources.index(name), link.rate_scale))
    M = sympy.zeros(len(weights), len(sources))
    for row, weight in enumerate(weights):
        if weight is not None:
            M[row, weight[0]] = weight[1]
    tau = ImmutableMatrix.vstack(*(joint_torque(link, frame, wrenches).value for link in robot.joints))
    return make_step("tau", Quantity.TAU, tau, values, method=Method.FORCE, components=joint_numbers(robot),
                     recursion=Recursion.JOINT_LOADS, inputs=tuple(sources), operands=(("M", M),))


def by_geometry(robot: Robot, frame: int, tool: Tool | None, values, context: SolveContext | None = None
                ) -> tuple[ImmutableMatrix, list[Step]]:
    r"""${}^0J_v$ from differentiating the FK position, ${}^0J_\omega$ from the axes of the joints that
    precede the end point's frame, then both blocks turned into ``frame``."""
    method = Method.GEOMETRIC
    frames = robot.frames(context)
    k = tool.frame if tool else robot.n                 # the frame the end point is fixed to
    end = end_frame(robot, tool)
    T = end_transform(robot, tool, frames, context)
    chain = tuple(range(k + 1)) + ((end,) if tool else ())
    factors = [(names.transform(i - 1, i), robot.link(i).T) for i in range(1, k + 1)] + ([("tool", tool.T)] if tool else [])
    Jv = position_jacobian(T[:3, 3], robot.joint_variables, context)
    Jw = axes_jacobian(robot, frames, k, context)
    steps = [make_step(names.transform(0, end), Quantity.T, T, values, frame=0, of=(0, end), chain=chain, method=method,
                       recursion=Recursion.TRANSFORM_PRODUCT, operands=factors),
             make_step("p", Quantity.POINT, T[:3, 3], values, frame=0, method=method,
                       recursion=Recursion.TRANSLATION, inputs=(names.transform(0, end),)),
             make_step("J_v", Quantity.J_V, Jv, values, frame=0, method=method,
                       recursion=Recursion.POSITION_DERIVATIVE, inputs=("p",),
                       operands=(("q", ImmutableMatrix(robot.joint_variables)),)),
             make_step("J_w", Quantity.J_W, Jw, values, frame=0, method=method, recursion=Recursion.JOINT_AXES,
                       operands=axes_operands(robot, frames, k, context))]
    blocks = ("J_v", "J_w")
    if frame != 0:
        R0 = frames[frame][:3, :3]
        operands = (("R", ImmutableMatrix(R0.T)),)      # the values are turned link by link
        Jv_m = Applied(Recursion.ROTATE_BLOCK, operands, turned(robot, Jv, 0, frame, context=context))
        Jw_m = Applied(Recursion.ROTATE_BLOCK, operands, turned(robot, Jw, 0, frame, context=context))
        Jv, Jw = Jv_m.value, Jw_m.value
        blocks = (names.block("J_v", frame), names.block("J_w", frame))
        steps += [make_step(names.rotation(frame, 0), Quantity.R, ImmutableMatrix(R0.T), values, frame=frame, of=(frame, 0),
                            method=method, recursion=Recursion.TRANSPOSE, operands=(("R", R0),)),
                  applied_step(blocks[0], Quantity.J_V, Jv_m, ("J_v",), values, frame=frame, method=method),
                  applied_step(blocks[1], Quantity.J_W, Jw_m, ("J_w",), values, frame=frame, method=method)]
    J = ImmutableMatrix(sympy.Matrix(Jv).col_join(sympy.Matrix(Jw)))
    steps.append(make_step(method_jacobian(method), Quantity.J, J, values, frame=frame, method=method,
                           recursion=Recursion.STACK_BLOCKS, inputs=blocks))
    return J, steps


BY_METHOD = {Method.VELOCITY: by_velocity, Method.FORCE: by_force, Method.GEOMETRIC: by_geometry}


def solve_jacobian(problem: Problem, context: SolveContext | None = None) -> Derivation:
    """The Jacobian by the requested method(s); with several, a check that they agree (within
    ``context``; without one, a plain context, :mod:`.context`)."""
    context = SolveContext.new() if context is None else context
    robot, spec, values = problem.robot, problem.spec, Evaluation(problem.values)
    frame = spec.frame if spec.frame is not None else 0
    methods = spec.methods
    results, steps = {}, []
    for method in methods:
        results[method], method_steps = BY_METHOD[method](robot, frame, spec.tool, values, context)
        steps += method_steps
    first = methods[0]
    J = make_step("J", Quantity.J, results[first], values, frame=frame, recursion=Recursion.SAME,
                  inputs=(method_jacobian(first),))
    failures, by_method, agree = [], (), None
    if len(methods) > 1:
        by_method = tuple(make_step(method_jacobian(m), Quantity.J, results[m], values, frame=frame, method=m,
                                    secondary=True) for m in methods)
        for method in methods[1:]:
            wrong = differences(results[first], results[method], context)
            if wrong:
                failures.append(Note.of(NoteCode.METHODS_DISAGREE, method=method, reference=first,
                                        cells=tuple(wrong)))
        agree = not failures
    notes = (Note.of(NoteCode.METHODS_AGREE, methods=methods),) if agree else ()
    return finished(Derivation("jacobian", problem.title, robot, tuple(steps),
                               JacobianResult(J, by_method, frame, methods, agree), tuple(values.items()),
                               notes=notes, failures=tuple(failures)), context)
