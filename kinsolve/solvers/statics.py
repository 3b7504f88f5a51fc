r"""The statics task: the wrench propagated inward to the base, the joint torques, the tool wrench.

See :mod:`kinsolve.kinematics.statics` for the recursion and the sign convention
($\tau = J^T\mathcal F$ for the wrench the robot exerts, as a wrist sensor reports it).
"""
from __future__ import annotations

import sympy
from sympy import ImmutableMatrix

from ..derivation import Derivation, Note, NoteCode, Quantity, Recursion, Step, make_step
from ..derivation.results import StaticsResult
from ..kinematics.statics import inward, joint_torque, tool_wrench
from ..model.problem import Problem, Tool
from ..model.robot import Joint, Robot
from .propagation import applied_step, given_wrench, inward_steps, joint_numbers, values_of


def torque_steps(robot: Robot, frame: int, wrenches: dict, values) -> list[Step]:
    """τⱼ of every movable joint from the wrench at its axis frame (zero beyond ``frame``)."""
    steps = []
    for link in robot.joints:
        applied = joint_torque(link, frame, wrenches)
        beyond = link.index > frame
        source = () if beyond else (f"{'n' if link.joint is Joint.REVOLUTE else 'f'}_{link.axis_frame}",)
        steps.append(applied_step(f"tau_{link.index}", Quantity.TAU, applied, source, values, of=link.index,
                                  note=Note.of(NoteCode.BEYOND_WRENCH, joint=link.index, frame=frame)
                                  if beyond else None))
    return steps


def solve_statics(problem: Problem) -> Derivation:
    """The statics task of a problem: propagation steps, joint torques, tool wrench."""
    robot, spec, values = problem.robot, problem.spec, problem.values
    k, f, n = spec.wrench.frame, spec.wrench.force, spec.wrench.moment
    applied = inward(robot, k, f, n)
    wrenches = values_of(applied, k, f, n)
    steps = given_wrench(k, f, n, values) + inward_steps(applied, k, values)
    torques = torque_steps(robot, k, wrenches, values)
    steps += torques
    tau = make_step("tau", Quantity.TAU, ImmutableMatrix.vstack(*(t.expression for t in torques)), values,
                    recursion=Recursion.STACK, inputs=tuple(t.name for t in torques),
                    components=joint_numbers(robot))
    tool = _tool_results(robot, spec.tool, k, wrenches, values, steps) if spec.tool is not None else {}
    return Derivation("statics", problem.title, robot, tuple(steps), StaticsResult(tau, **tool),
                      tuple(values.items()))


def _tool_wrench(robot: Robot, tool: Tool, frame: int, wrenches: dict):
    """(source frame, f, n at the tool point): from the tool's own frame when the propagation
    reached it, else from the wrench's frame through the transform between them."""
    w = tool.frame
    if w in wrenches:
        return w, tool_wrench(tool.rotation.T, tool.position, *wrenches[w])
    T = robot.transform(frame, w)                       # the tool frame's parent seen from the wrench's frame
    point = (T * sympy.Matrix([*tool.position, 1]))[:3, 0]
    R = tool.rotation.T * robot.rotation(w, frame)
    return frame, tool_wrench(R, ImmutableMatrix(point), *wrenches[frame])


def _tool_results(robot, tool, frame, wrenches, values, steps) -> dict:
    k = robot.n + 1
    source, (ft, nt) = _tool_wrench(robot, tool, frame, wrenches)
    steps += [applied_step(f"f_{k}", Quantity.F, ft, (f"f_{source}",), values, frame=k, of=k),
              applied_step(f"n_{k}", Quantity.N, nt, (f"n_{source}", f"f_{source}"), values, frame=k, of=k)]
    force = make_step("tool_force", Quantity.F, ft.value, values, frame=k, of=k,
                      recursion=Recursion.SAME, inputs=(f"f_{k}",))
    moment = make_step("tool_moment", Quantity.N, nt.value, values, frame=k, of=k,
                       recursion=Recursion.SAME, inputs=(f"n_{k}",))
    return dict(tool_force=force, tool_moment=moment,
                tool_force_z=make_step("tool_force_z", Quantity.F_Z, ft.value[2], values, frame=k, of=k,
                                       recursion=Recursion.Z_COMPONENT, inputs=("tool_force",),
                                       note=Note.of(NoteCode.TOOL_FORCE_Z)),
                tool_moment_z=make_step("tool_moment_z", Quantity.N_Z, nt.value[2], values, frame=k, of=k,
                                        recursion=Recursion.Z_COMPONENT, inputs=("tool_moment",),
                                        note=Note.of(NoteCode.TOOL_MOMENT_Z)))
