r"""The statics task: the wrench propagated inward to the base, the joint torques, the tool wrench.

See :mod:`kinsolve.kinematics.statics` for the recursion and the sign convention
($\tau = J^T\mathcal F$ for the wrench the robot exerts, as a wrist sensor reports it).
"""
from __future__ import annotations

import sympy
from sympy import ImmutableMatrix

from ..derivation import names
from ..derivation import Derivation, Note, NoteCode, Quantity, Recursion, Step, make_step
from ..derivation.results import StaticsResult
from ..errors import InputError
from ..kinematics.dynamics import end_frame, gravity_load
from ..kinematics.statics import inward, inward_step, joint_torque, tool_wrench
from ..model.problem import Problem, Tool
from ..model.inertia import GRAVITY_SYMBOL, GRAVITY_VALUE
from ..model.robot import Joint, Robot
from ..symbolic.evaluation import Evaluation
from .context import SolveContext, finished
from .propagation import (applied_step, given_wrench, inertia_notes, inward_steps, joint_numbers, term_steps,
                          torque_vector, values_of)


def torque_steps(robot: Robot, frame: int, wrenches: dict, values) -> list[Step]:
    """τⱼ of every movable joint from the wrench at its axis frame (zero beyond ``frame``)."""
    steps = []
    for link in robot.joints:
        applied = joint_torque(link, frame, wrenches)
        beyond = link.index > frame
        source = () if beyond else (names.load(link.joint is Joint.REVOLUTE, link.axis_frame),)
        steps.append(applied_step(names.torque(link.index), Quantity.TAU, applied, source, values, of=link.index,
                                  note=Note.of(NoteCode.BEYOND_WRENCH, joint=link.index, frame=frame)
                                  if beyond else None))
    return steps


def _at_tool_frame(robot: Robot, tool: Tool, f, n, values, context: SolveContext
                   ) -> tuple[int, object, object, list[Step]]:
    r"""A wrench given at the tool point, in the tool frame $t$, moved to the origin of the tool's frame
    $k$: ${}^kf_k = {}^k_tR\,{}^tf_t$, ${}^kn_k = {}^k_tR\,{}^tn_t + {}^kP_t	imes{}^kf_k$; (k, f, n, steps)."""
    t, k = robot.n + 1, tool.frame
    at_k = inward_step(tool.T, f, n, robot.convention.moment, context=context)
    steps = given_wrench(t, f, n, values) + inward_steps({k: at_k}, t, values)
    return k, at_k[0].value, at_k[1].value, steps


def solve_statics(problem: Problem, context: SolveContext | None = None) -> Derivation:
    """The statics task of a problem: propagation steps, joint torques, tool wrench (within
    ``context``; without one, a plain context, :mod:`.context`)."""
    context = SolveContext.new() if context is None else context
    robot, spec, values = problem.robot, problem.spec, Evaluation(problem.values)
    if spec.gravity is not None and any(link.loaded for link in robot.links):
        return _under_gravity(problem, context)
    k, f, n = spec.wrench.frame, spec.wrench.force, spec.wrench.moment
    if k == robot.n + 1:                                # at the tool point
        k, f, n, steps = _at_tool_frame(robot, spec.tool, f, n, values, context)
    else:
        steps = given_wrench(k, f, n, values)
    applied = inward(robot, k, f, n, context=context)
    wrenches = values_of(applied, k, f, n)
    steps += inward_steps(applied, k, values)
    torques = torque_steps(robot, k, wrenches, values)
    steps += torques
    tau = make_step("tau", Quantity.TAU, ImmutableMatrix.vstack(*(t.expression for t in torques)), values,
                    recursion=Recursion.STACK, inputs=tuple(t.name for t in torques),
                    components=joint_numbers(robot))
    if spec.wrench.frame == robot.n + 1:
        tool = _given_at_tool(robot, steps, values)
    else:
        tool = _tool_results(robot, spec.tool, k, wrenches, values, steps, context) if spec.tool is not None else {}
    return finished(Derivation("statics", problem.title, robot, tuple(steps), StaticsResult(tau, **tool),
                               tuple(values.items())), context)


def _tool_wrench(robot: Robot, tool: Tool, frame: int, wrenches: dict, context: SolveContext):
    """(source frame, f, n at the tool point): from the tool's own frame when the propagation
    reached it, else from the wrench's frame through the transform between them."""
    w = tool.frame
    if w in wrenches:
        return w, tool_wrench(tool.rotation.T, tool.position, *wrenches[w], context=context)
    T = robot.transform(frame, w, context)              # the tool frame's parent seen from the wrench's frame
    point = (T * sympy.Matrix([*tool.position, 1]))[:3, 0]
    R = tool.rotation.T * robot.rotation(w, frame, context)
    return frame, tool_wrench(R, ImmutableMatrix(point), *wrenches[frame], context=context)


def _tool_results(robot, tool, frame, wrenches, values, steps, context) -> dict:
    k = robot.n + 1
    source, (ft, nt) = _tool_wrench(robot, tool, frame, wrenches, context)
    steps += [applied_step(names.force(k), Quantity.F, ft, (names.force(source),), values, frame=k, of=k),
              applied_step(names.moment(k), Quantity.N, nt, (names.moment(source), names.force(source)), values, frame=k, of=k)]
    return _tool_quantities(k, ft.value, nt.value, values)


def _given_at_tool(robot: Robot, steps: list[Step], values) -> dict:
    """The tool's results where the wrench is given at the tool point: that wrench."""
    k = robot.n + 1
    f, n = (next(s for s in steps if s.name == name(k)).expression for name in (names.force, names.moment))
    return _tool_quantities(k, f, n, values)


def _tool_quantities(k: int, ft, nt, values) -> dict:
    """``tool_force``, ``tool_moment`` (the steps ``f_k``, ``n_k``) and their z components."""
    force = make_step("tool_force", Quantity.F, ft, values, frame=k, of=k, recursion=Recursion.SAME,
                      inputs=(names.force(k),))
    moment = make_step("tool_moment", Quantity.N, nt, values, frame=k, of=k, recursion=Recursion.SAME,
                       inputs=(names.moment(k),))
    return dict(tool_force=force, tool_moment=moment,
                tool_force_z=make_step("tool_force_z", Quantity.F_Z, ft[2], values, frame=k, of=k,
                                       recursion=Recursion.Z_COMPONENT, inputs=("tool_force",),
                                       note=Note.of(NoteCode.TOOL_FORCE_Z)),
                tool_moment_z=make_step("tool_moment_z", Quantity.N_Z, nt[2], values, frame=k, of=k,
                                        recursion=Recursion.Z_COMPONENT, inputs=("tool_moment",),
                                        note=Note.of(NoteCode.TOOL_MOMENT_Z)))


def _under_gravity(problem: Problem, context: SolveContext) -> Derivation:
    r"""Statics with the links' weights: gravity turned into each frame, each link's weight $m_i\,{}^ig$ at its
    centre of mass gathered inward with the wrench (at the last frame), the torques ($g(q) + J^T\mathcal F$)."""
    robot, spec = problem.robot, problem.spec
    if spec.wrench.frame != robot.n or spec.tool is not None:
        raise InputError(f"with gravity the wrench is taken at the last frame, {robot.n}, and without a tool "
                         f"(the weights of every link load the joints): give wrench.frame: {robot.n}",
                         file=problem.path, field="wrench.frame" if spec.tool is None else "tool")
    values = {GRAVITY_SYMBOL: GRAVITY_VALUE, **problem.values}
    given, terms = gravity_load(robot, spec.gravity, (spec.wrench.force, spec.wrench.moment), context=context)
    e = end_frame(robot)
    steps = [make_step(names.gravity(0), Quantity.GRAVITY, given[names.gravity(0)], values, frame=0, of=0,
                       note=Note.of(NoteCode.GRAVITY_LOAD, links=tuple(l.index for l in robot.links if l.loaded)))]
    steps += given_wrench(e, given[names.force(e)], given[names.moment(e)], values)
    steps += term_steps(terms, values)
    return Derivation("statics", problem.title, robot, tuple(steps), StaticsResult(torque_vector(robot, steps, values)),
                      tuple(values.items()),
                      notes=inertia_notes(robot))
