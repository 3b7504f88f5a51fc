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

from ..derivation import names
from ..derivation import Derivation, Note, NoteCode, Quantity, make_step
from ..derivation.results import DynamicsResult
from ..errors import InputError
from ..kinematics.dynamics import ZERO, end_frame, newton_euler
from ..model.inertia import DEFAULT_GRAVITY, GRAVITY_SYMBOL, GRAVITY_VALUE
from ..model.problem import Problem
from ..symbolic.lecture import group_matrix_on_sums
from .context import SolveContext
from .propagation import given_wrench, inertia_notes, term_steps, torque_vector

_GIVEN = ((names.twist("omega", 0), Quantity.OMEGA), (names.twist("domega", 0), Quantity.OMEGA_DOT),
          (names.twist("dv", 0), Quantity.V_DOT))


def dynamics_values(problem: Problem, *orders) -> dict:
    """The values to evaluate at: $g = 9.81$ unless given, the problem's, and the given joint rates and
    accelerations (the spec fields named in ``orders``)."""
    values = {GRAVITY_SYMBOL: GRAVITY_VALUE, **problem.values}
    for name in orders:
        values.update(dict(getattr(problem.spec, name, ()) or ()))
    return values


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
    if not robot.has_inertia:
        raise InputError(f"robot {robot.name!r} has no inertial parameters: give its rows mass, com and inertia "
                         "(docs/formats.md, Inertial parameters)", file=problem.path, field="robot")
    values = dynamics_values(problem, "joint_velocities", "joint_accelerations")
    gravity = ImmutableMatrix(spec.gravity if spec.gravity is not None else DEFAULT_GRAVITY)
    force, moment = _wrench(problem)
    given, terms = newton_euler(robot, gravity, (force, moment),
                                collect_on=(*robot.joint_accelerations, *robot.joint_rates), context=context)
    steps = [make_step(name, quantity, given[name], values, frame=0, of=0,
                       note=Note.of(NoteCode.GRAVITY_AS_ACCELERATION) if quantity is Quantity.V_DOT else None)
             for name, quantity in _GIVEN]
    e = end_frame(robot)
    steps += given_wrench(e, given[names.force(e)], given[names.moment(e)], values)
    accelerations = robot.joint_accelerations

    def shown(vector):        # the lecture's form: common sums of accelerations kept, m2·l2²·(θ̈1 + θ̈2)
        return group_matrix_on_sums(vector, accelerations)

    steps += term_steps(terms, values, shown)
    result = DynamicsResult(torque_vector(robot, steps, values), gravity=tuple(gravity))
    return Derivation("dynamics", problem.title, robot, tuple(steps), result, tuple(values.items()),
                      notes=inertia_notes(robot))
