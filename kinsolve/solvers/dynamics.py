r"""The dynamics task: inverse dynamics by the recursive Newton–Euler equations, step by step.

See :mod:`kinsolve.kinematics.dynamics` for the recursions of each convention and
:mod:`kinsolve.kinematics.newton_euler` for the formulas.  The steps are symbolic first (the joint
variables, rates and accelerations as symbols where the problem gives no numbers), compacted and
shown as the lecture groups them (a sum of accelerations that terms share kept,
$m_2l_2^2(\ddot\theta_1 + \ddot\theta_2)$), then evaluated at the configuration; $g$ is 9.81 unless the problem's (or the
robot's) ``parameters`` give it.
"""
from __future__ import annotations

from sympy import ImmutableMatrix

from ..derivation import Derivation
from ..derivation.results import DynamicsResult
from ..errors import InputError
from ..kinematics.dynamics import ZERO
from ..model.inertia import DEFAULT_GRAVITY
from ..model.problem import Problem
from .context import SolveContext
from .propagation import dynamics_values, inertia_notes, newton_euler_steps, needs_inertia, torque_vector


def _wrench(problem: Problem) -> tuple:
    robot, wrench = problem.robot, problem.spec.wrench
    if wrench is None:
        return ZERO, ZERO
    if wrench.frame != robot.n:
        raise InputError(f"the dynamics take the end wrench at the last frame, {robot.n} (the wrench the robot "
                         f"exerts, in that frame's axes): give wrench.frame: {robot.n}",
                         file=problem.path, field="wrench.frame")
    return wrench.force, wrench.moment


def solve_dynamics(problem: Problem, context: SolveContext | None = None) -> Derivation:
    """Outward ω, ω̇, v̇ (gravity as the base's acceleration), each link's v̇_C, F, N; inward f, n; τ
    (within ``context``; without one, a plain context)."""
    context = SolveContext.new() if context is None else context
    robot, spec = problem.robot, problem.spec
    needs_inertia(problem)
    values = dynamics_values(problem, "joint_velocities", "joint_accelerations")
    gravity = ImmutableMatrix(spec.gravity if spec.gravity is not None else DEFAULT_GRAVITY)
    force, moment = _wrench(problem)
    steps = newton_euler_steps(robot, gravity, (force, moment), values, context)
    result = DynamicsResult(torque_vector(robot, steps, values), gravity=tuple(gravity))
    return Derivation("dynamics", problem.title, robot, tuple(steps), result, tuple(values.items()),
                      notes=inertia_notes(robot))
