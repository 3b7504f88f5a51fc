"""The built-in tasks, one :class:`~kinsolve.tasks.Task` each: forward kinematics, statics,
velocity propagation, inverse dynamics, the Jacobian, singularities and inverse rates."""
from __future__ import annotations

from ..derivation.ids import Quantity
from ..derivation.results import (DynamicsResult, EquationsOfMotionResult, FkResult, InverseResult, JacobianResult, SingularityResult, StaticsResult,
                                  VelocityResult)
from ..model.problem import Problem
from ..model.tasks import (FORCE_METHOD_SYMBOLS, DynamicsSpec, EquationsOfMotionSpec, FkSpec, InverseSpec, JacobianSpec, SingularitySpec, StaticsSpec,
                           VelocitySpec)
from . import Cli, Task


def _statics(p: Problem) -> str:
    frame = p.spec.wrench.frame
    tool_point = frame == p.robot.n + 1
    return ("Find the joint torques (forces, at prismatic joints) that hold the arm in static equilibrium "
            "against the given wrench, by propagating force and moment from "
            + (f"the tool point (frame {frame})" if tool_point else f"frame {frame}") + " to the base"
            + (", and the wrench the tool point exerts" if p.spec.tool and not tool_point else "") + ".")


def _end(p: Problem) -> int:
    if p.spec.frame is not None:
        return p.spec.frame
    return p.robot.n + 1 if p.spec.tool else p.robot.n


def _jacobian(p: Problem) -> str:
    how = (" by the velocity propagation, the force propagation and the derivative of the forward "
           "kinematics; the three must agree." if p.spec.method is None else f" by the {p.spec.method} method.")
    return f"Find the Jacobian of the end point in frame {p.spec.frame or 0}" + how


STATICS = Task(
    "statics", StaticsSpec, "kinsolve.solvers.statics:solve_statics", StaticsResult, _statics,
    Cli("Static force/moment propagation from a wrench to the base, and the joint torques.",
        ("kinsolve statics problems/p01.yaml", "kinsolve statics problems/p01.yaml --no-steps --set 'theta2=30 deg'",
         "kinsolve statics problems/p01.yaml --json")))

FK = Task(
    "fk", FkSpec, "kinsolve.solvers.fk:solve_fk", FkResult,
    lambda p: "Find the pose of the end frame in the base frame, link by link (forward kinematics).",
    Cli("Forward kinematics: every link transform and the end frame in the base.",
        ("kinsolve fk problems/tum_3r_fk.yaml", "kinsolve fk problems/tum_3r_fk.yaml --set l1=1 --set l2=1 --set l3=0.5")))

VELOCITY = Task(
    "velocity", VelocitySpec, "kinsolve.solvers.velocity:solve_velocity", VelocityResult,
    lambda p: ("Propagate the angular and linear velocity from the base outward, link by link, and give the "
               f"end point's velocity in frame {_end(p)} and in the base frame."),
    Cli("Outward velocity propagation, link by link; the end twist in a frame and in the base.",
        ("kinsolve velocity problems/planar_2r_velocity.yaml", "kinsolve velocity problems/planar_2r_velocity.yaml --frame 0"),
        options=("frame",)),
    lists_rates=True, arrows=(Quantity.V,))

JACOBIAN = Task(
    "jacobian", JacobianSpec, "kinsolve.solvers.jacobian:solve_jacobian", JacobianResult, _jacobian,
    Cli("The Jacobian in any frame, by velocity propagation, force propagation and geometry.",
        ("kinsolve jacobian problems/p02.yaml", "kinsolve jacobian problems/robots/puma560_jacobian.yaml --method geometric",
         "kinsolve jacobian problems/robots/puma560_jacobian.yaml --samples 10000 --no-steps"),
        options=("frame", "method", "samples")),
    symbols=FORCE_METHOD_SYMBOLS, lists_rates=True, survey="kinsolve.kinematics.batch:jacobian_samples")

SINGULARITY = Task(
    "singularity", SingularitySpec, "kinsolve.solvers.singularity:solve_singularity", SingularityResult,
    lambda p: ("Find the configurations where the Jacobian" + (f" (rows {', '.join(p.spec.rows)})" if p.spec.rows else "")
               + " loses rank, and the direction lost at each."),
    Cli("Where the arm loses a degree of freedom: det J factored, each singular configuration classified.",
        ("kinsolve singularity problems/planar_2r_singularity.yaml", "kinsolve singularity problems/p02.yaml --rows vx,vy,wz"),
        options=("frame", "rows", "threshold")),
    pictures=("singularity-map",))

INVERSE = Task(
    "inverse", InverseSpec, "kinsolve.solvers.inverse:solve_inverse", InverseResult,
    lambda p: "Find the joint rates that give the wanted Cartesian velocity of the end point.",
    Cli("Joint rates from a wanted Cartesian velocity: J⁻¹, least squares, minimum norm or damped.",
        ("kinsolve inverse problems/planar_2r_inverse.yaml", "kinsolve inverse problems/planar_2r_inverse.yaml --set 'theta2=60 deg'"),
        options=("frame", "rows", "threshold")))

DYNAMICS = Task(
    "dynamics", DynamicsSpec, "kinsolve.solvers.dynamics:solve_dynamics", DynamicsResult,
    lambda p: ("Find the joint torques (forces, at prismatic joints) that give the arm the stated joint rates and "
               "accelerations, by the Newton–Euler equations: the angular velocity and acceleration and the linear "
               "acceleration carried outward from the base, each link's inertial force and moment, then the forces "
               "and moments gathered inward."),
    Cli("Inverse dynamics by Newton–Euler: ω, ω̇, v̇ outward, each link's F and N, f and n inward, τ.",
        ("kinsolve dynamics problems/craig_two_link_dynamics.yaml", "kinsolve dynamics problems/three_link_dynamics.yaml --no-steps",
         "kinsolve dynamics problems/robots/puma560_dynamics.yaml --samples 100000 --no-steps"),
        options=("samples",)),
    lists_rates=True, survey="kinsolve.kinematics.batch:dynamics_samples")

def _equations_of_motion(p: Problem) -> str:
    forward = (" Then find the joint accelerations the given joint torques give at this configuration and these "
               "joint rates (forward dynamics)." if p.spec.joint_torques is not None else "")
    return ("Find the equations of motion τ = M(q)q̈ + C(q, q̇)q̇ + g(q): the mass matrix, the Coriolis and "
            "centrifugal matrix and the gravity torques, from the Newton–Euler torques." + forward)


EQUATIONS_OF_MOTION = Task(
    "equations_of_motion", EquationsOfMotionSpec, "kinsolve.solvers.motion:solve_equations_of_motion",
    EquationsOfMotionResult, _equations_of_motion,
    Cli("The equations of motion: M(q), C(q, q̇) by Christoffel symbols, g(q); forward dynamics q̈.",
        ("kinsolve equations_of_motion problems/craig_two_link_eom.yaml",
         "kinsolve equations_of_motion problems/craig_two_link_eom.yaml --no-steps --json")),
    lists_rates=True)

BUILTIN = (STATICS, FK, VELOCITY, DYNAMICS, EQUATIONS_OF_MOTION, JACOBIAN, SINGULARITY, INVERSE)
