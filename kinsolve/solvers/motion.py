r"""The equations of motion task: $\tau = M(q)\ddot q + C(q, \dot q)\dot q + g(q)\ (+\,\tau_f)$,
taken from the Newton–Euler torques.

The route (stated in every derivation's notes): the Newton–Euler steps with the joint rates and
accelerations as symbols give τ, which is linear in $\ddot q$; $M$ is its coefficients of the
accelerations, $g$ its value at rest, and $C$ follows from $M$ by the Christoffel symbols
(:mod:`kinsolve.kinematics.motion`).  Friction ($B\dot q + T_c\operatorname{sign}\dot q$) is
part of neither $C$ nor $g$; a drive's $G^2I_m$ is part of $M$.  Checked as facts, each with
the states it was checked at: $M$ symmetric (exactly), $\dot M - 2C$ skew-symmetric and
$M\ddot q + C\dot q + g + \tau_f$ equal to the Newton–Euler τ (at random states), and at a
configuration $M$ positive definite (its eigenvalues).  With ``joint_torques``, the forward
dynamics $\ddot q = M^{-1}(\tau - C\dot q - g - \tau_f)$ at the configuration and joint rates.
"""
from __future__ import annotations

import random

import numpy as np
import sympy
from sympy import ImmutableMatrix

from ..derivation import names
from ..derivation import Derivation, Note, NoteCode, Quantity, Recursion, Step, make_step
from ..derivation.results import EquationsOfMotionResult
from ..derivation.step import evaluate
from ..errors import InputError
from ..kinematics.applied import apply
from ..kinematics.dynamics import ZERO, friction_torques
from ..kinematics.motion import forward_dynamics, mass_matrix_rate
from ..model.inertia import DEFAULT_GRAVITY
from ..model.problem import Problem
from ..model.robot import Robot
from ..symbolic.constants import ConstantAngle
from ..symbolic.intermediates import Intermediate, inline
from ..symbolic.normal import is_zero
from .context import SolveContext
from .propagation import (applied_step, dynamics_values, inertia_notes, joint_numbers, needs_inertia,
                          newton_euler_steps, torque_vector)

STATES = 3            # random states the identities are checked at
TOLERANCE = 1e-9      # relative to the largest torque there


def solve_equations_of_motion(problem: Problem, context: SolveContext | None = None) -> Derivation:
    """The Newton–Euler steps and τ, then M, C and g; the identities checked; with torques given, q̈
    (within ``context``; without one, a plain context)."""
    context = SolveContext.new() if context is None else context
    robot, spec = problem.robot, problem.spec
    needs_inertia(problem)
    values = dynamics_values(problem, "joint_velocities")
    gravity = ImmutableMatrix(spec.gravity if spec.gravity is not None else DEFAULT_GRAVITY)
    steps = newton_euler_steps(robot, gravity, (ZERO, ZERO), values, context)
    tau = torque_vector(robot, steps, values)
    steps.append(tau)
    q, rates, accelerations = (ImmutableMatrix(x) for x in (robot.joint_variables, robot.joint_rates,
                                                            robot.joint_accelerations))
    joints = joint_numbers(robot)
    M = applied_step(names.MASS_MATRIX, Quantity.MASS_MATRIX,
                     apply(Recursion.MASS_MATRIX, (tau.expression,), {"accelerations": accelerations}, context=context),
                     (tau.name,), values)
    g = applied_step(names.GRAVITY_TORQUES, Quantity.GRAVITY_TORQUES,
                     apply(Recursion.GRAVITY_TORQUES, (tau.expression,), {"rates": rates, "accelerations": accelerations},
                           context=context), (tau.name,), values, components=joints)
    C = applied_step(names.CORIOLIS, Quantity.CORIOLIS,
                     apply(Recursion.CHRISTOFFEL, (M.expression,), {"q": q, "rates": rates}, tuple(rates),
                           context=context), (M.name,), values)
    notes = [Note.of(NoteCode.EOM_ROUTE)]
    friction = any(link.inertia is not None and link.inertia.has_drive and (link.inertia.viscous or any(link.inertia.coulomb))
                   for link in robot.joints)
    if friction:
        notes.append(Note.of(NoteCode.FRICTION_APART))
    facts, failures = _identities(robot, tau, M, C, g, context, friction)
    notes += facts
    notes += _definiteness(M)
    ddq = _forward(problem, M, C, g, values) if spec.joint_torques is not None else None
    result = EquationsOfMotionResult(M, C, g, ddq, gravity=tuple(gravity))
    return Derivation("equations_of_motion", problem.title, robot, tuple(steps), result, tuple(values.items()),
                      notes=(*inertia_notes(robot), *notes), failures=tuple(failures))


def _identities(robot: Robot, tau: Step, M: Step, C: Step, g: Step, context, friction: bool
                ) -> tuple[list[Note], list[Note]]:
    """M symmetric (exactly where its numbers are exact, else at random states), Ṁ − 2C skew and
    Mq̈ + Cq̇ + g + τ_f = τ (at random states): facts, or failures."""
    facts, failures = [], []
    n = M.expression.rows
    exact = not any(e.has(sympy.Float) for e in M.expression)
    if exact:
        asymmetric = [(k + 1, j + 1) for k in range(n) for j in range(k + 1, n)
                      if not is_zero(M.expression[k, j] - M.expression[j, k], context)]
        if asymmetric:
            failures.append(Note.of(NoteCode.EOM_IDENTITY_FAILED, identity="symmetric", cells=tuple(asymmetric)))
    largest = _at_random_states(robot, tau, M, C, g)
    for identity, code in (("symmetric", NoteCode.MASS_MATRIX_SYMMETRIC), ("skew", NoteCode.SKEW_SYMMETRIC),
                           ("match", NoteCode.EQUATIONS_MATCH)):
        if identity == "symmetric" and exact:
            if not failures:
                facts.append(Note.of(code, exact=True))
        elif largest[identity] > TOLERANCE:
            failures.append(Note.of(NoteCode.EOM_IDENTITY_FAILED, identity=identity, largest=largest[identity],
                                    states=STATES))
        else:
            facts.append(Note.of(code, largest=largest[identity], states=STATES,
                                 **({"friction": True} if friction and identity == "match" else {})))
    return facts, failures


def _at_random_states(robot: Robot, tau: Step, M: Step, C: Step, g: Step) -> dict[str, float]:
    """The largest relative residual of each identity over :data:`STATES` random states:
    |M − Mᵀ|, |N + Nᵀ| with N = Ṁ − 2C, |Mq̈ + Cq̇ + g + τ_f − τ|."""
    q, rates, accelerations = robot.joint_variables, robot.joint_rates, robot.joint_accelerations
    Mdot = mass_matrix_rate(M.expression, q=q, rates=rates)
    largest = {"symmetric": 0.0, "skew": 0.0, "match": 0.0}
    rng = random.Random(0)
    symbols = set().union(*(x.free_symbols for x in (tau.expression, M.expression, C.expression, g.expression)),
                          q, rates, accelerations)
    symbols = {s for s in symbols if not isinstance(s, (Intermediate, ConstantAngle))}
    for _ in range(STATES):
        point = _random_state(robot, symbols, rng)
        at = lambda X: np.array(evaluate(ImmutableMatrix(X), point), dtype=float)  # noqa: E731
        Mv, Cv, gv, tv, Mdv = (at(X) for X in (M.expression, C.expression, g.expression, tau.expression, Mdot))
        qd = np.array([[float(point[r])] for r in rates])
        qdd = np.array([[float(point[a])] for a in accelerations])
        N = Mdv - 2 * Cv
        tau_f = friction_torques(robot, qd[:, 0], point)
        for identity, residual, scale in (("symmetric", Mv - Mv.T, Mv), ("skew", N + N.T, Mdv),
                                          ("match", Mv @ qdd + Cv @ qd + gv + tau_f - tv, tv)):
            relative = float(np.abs(residual).max()) / max(1.0, float(np.abs(scale).max()))
            largest[identity] = max(largest[identity], relative)
    return largest


def _random_state(robot: Robot, symbols, rng: random.Random) -> dict:
    """Every symbol a number: joint variables in [-π, π) (prismatic offsets in [-1, 1)), rates and
    accelerations in [-1, 1), other symbols (lengths, masses, g) in [0.5, 1.5)."""
    point = {}
    for s in sorted(symbols, key=lambda s: s.name):
        if s in set(robot.joint_variables):
            link = robot.joints[list(robot.joint_variables).index(s)]
            point[s] = sympy.Float(rng.uniform(-np.pi, np.pi) if link.revolute else rng.uniform(-1, 1))
        elif s in set(robot.joint_rates) or s in set(robot.joint_accelerations):
            point[s] = sympy.Float(rng.uniform(-1, 1))
        else:
            point[s] = sympy.Float(rng.uniform(0.5, 1.5))
    return point


def _definiteness(M: Step) -> list[Note]:
    """At a configuration: M's smallest and largest eigenvalue (positive definite, or not)."""
    if M.value is None or any(x is None for row in M.value for x in row):
        return []
    eigen = np.linalg.eigvalsh(np.array(M.value, dtype=float))
    code = NoteCode.MASS_MATRIX_POSITIVE_DEFINITE if eigen[0] > 0 else NoteCode.MASS_MATRIX_NOT_POSITIVE_DEFINITE
    return [Note.of(code, smallest=float(eigen[0]), largest=float(eigen[-1]))]


def inline_all(X) -> ImmutableMatrix:
    """``X`` with its intermediates written out."""
    return ImmutableMatrix(X).applyfunc(inline)


def _forward(problem: Problem, M: Step, C: Step, g: Step, values) -> Step:
    r"""$\ddot q = M^{-1}(\tau - C\dot q - g - \tau_f)$ at the configuration, the joint rates and the given torques."""
    robot = problem.robot
    rates = ImmutableMatrix(robot.joint_rates)          # the friction needs them even where C does not
    missing = sorted({s.name for X in (M.expression, C.expression, g.expression, problem.spec.joint_torques, rates)
                      if any(x is None for row in (evaluate(ImmutableMatrix(X), values) or ((None,),)) for x in row)
                      for s in inline_all(X).xreplace(dict(values)).free_symbols if not isinstance(s, ConstantAngle)})
    if missing:
        raise InputError("the forward dynamics need numbers for " + ", ".join(missing)
                         + " (give the configuration, joint_velocities and the robot's parameters)",
                         file=problem.path, field="joint_torques")
    numbers = lambda X: np.array(evaluate(ImmutableMatrix(X), values), dtype=float)  # noqa: E731
    qd = numbers(rates)
    tau = numbers(problem.spec.joint_torques)
    friction = friction_torques(robot, qd[:, 0], values)
    Mv = numbers(M.expression)
    if np.linalg.eigvalsh(Mv)[0] <= 0:
        raise InputError("M is not positive definite at this configuration (the robot's inertial parameters are "
                         "not a body's): the forward dynamics have no unique answer", file=problem.path,
                         field="joint_torques")
    ddq = forward_dynamics(Mv, numbers(C.expression), numbers(g.expression), tau=tau, rates=qd, friction=friction)
    operands = (("tau", ImmutableMatrix(tau)), ("rates", ImmutableMatrix(qd)), ("friction", ImmutableMatrix(friction)))
    return make_step(names.JOINT_ACCELERATIONS, Quantity.JOINT_ACCELERATIONS,
                     ImmutableMatrix(ddq).applyfunc(sympy.Float), values, recursion=Recursion.FORWARD_DYNAMICS,
                     inputs=(M.name, C.name, g.name), operands=operands, components=joint_numbers(robot))
