r"""The velocity task: the joint rates propagated outward, the end twist in a frame and in the base.

See :mod:`kinsolve.kinematics.velocity` for the recursions of each convention.  The steps are
shown as the lecture groups a sum of rates that terms share, $a_1c_2\dot\theta_1 +
a_2(\dot\theta_1 + \dot\theta_2)$, when that is no longer than collecting on each rate.
"""
from __future__ import annotations

from ..derivation import names
from ..derivation import Derivation, Quantity, Recursion
from ..derivation.results import VelocityResult
from ..kinematics.velocity import ZERO, end_frame, end_quantities, outward, rates_of
from ..model.problem import Problem
from ..symbolic.evaluation import Evaluation
from ..symbolic.lecture import group_matrix_on_sums
from .context import SolveContext, finished
from .propagation import applied_step, base_steps, velocity_steps


def solve_velocity(problem: Problem, context: SolveContext | None = None) -> Derivation:
    """Velocity propagation; the end-frame (or tool-point) twist in the requested frame and the base
    (within ``context``; without one, a plain context, :mod:`.context`)."""
    context = SolveContext.new() if context is None else context
    robot, spec = problem.robot, problem.spec
    values = Evaluation({**problem.values, **dict(spec.joint_velocities)})
    omega0, v0 = spec.base_velocity or (ZERO, ZERO)
    rates = robot.joint_rates
    links = outward(robot, rates_of(robot), omega0, v0, rates, context=context)

    def shown(vector):        # the lecture's form: common rate sums kept, a2·(θ̇1 + θ̇2)
        return group_matrix_on_sums(vector, rates)

    steps = base_steps(omega0, v0, values) + velocity_steps(links, values, shown=shown)
    twists = {0: (omega0, v0), **{j: (out.omega.value, out.v.value) for j, out in links.items()}}
    end = end_frame(robot, spec.tool)
    frame = spec.frame if spec.frame is not None else end
    result = {}
    for target, suffix in ((frame, ""), (0, "_0")):
        omega, v, k = end_quantities(robot, twists, target, spec.tool, rates, context)
        twice = suffix and target == frame          # frame 0 asked for: one quantity, two names
        at_point = v.recursion is Recursion.END_VELOCITY   # the tool point: v + ω × P
        for name, quantity, applied, inputs in (("omega", Quantity.OMEGA, omega, (names.twist("omega", k),)),
                                                ("v", Quantity.V, v, (names.twist("v", k), names.twist("omega", k))
                                                 if at_point else (names.twist("v", k),))):
            result[name + suffix] = applied_step(name + suffix, quantity, applied, inputs, values, shown=shown,
                                                 frame=target, of=end, same_as=name if twice else "")
    return finished(Derivation("velocity", problem.title, robot, tuple(steps), VelocityResult(frame=frame, **result),
                               tuple(values.items())), context)
