"""The propagations as steps, shared by the solvers: velocities outward, wrenches inward.

Every step names the steps it was computed from (``inputs``) and keeps the formula's
identifier and constants (``recursion``, ``operands``) from the kinematics.
"""
from __future__ import annotations

from typing import Callable

from sympy import ImmutableMatrix

from ..derivation import names
from ..derivation import Note, NoteCode, Quantity, Recursion, Step, make_step
from ..errors import InputError
from ..kinematics.applied import Applied
from ..kinematics.velocity import OutwardLink
from ..model.inertia import GRAVITY_SYMBOL, GRAVITY_VALUE, consistency
from ..model.robot import Robot
from ..model.tasks import Method


def joint_numbers(robot: Robot) -> tuple[str, ...]:
    """Entry names of a per-joint vector such as τ or q̇: the joints' row numbers."""
    return tuple(str(link.index) for link in robot.joints)


def applied_step(name: str, quantity: Quantity, applied: Applied, inputs: tuple[str, ...], values, *,
                 shown: Callable | None = None, **fields) -> Step:
    """A step from an applied recursion (its value shown as ``shown`` makes it, when given)."""
    value = applied.value if shown is None else shown(applied.value)
    return make_step(name, quantity, value, values, recursion=applied.recursion, inputs=inputs,
                     operands=applied.operands, **fields)


def base_steps(omega0, v0, values, method: Method | None = None) -> list[Step]:
    """The base's twist, given (at rest unless the problem moves it)."""
    return [make_step(names.twist(name, 0), quantity, vec, values, frame=0, of=0, method=method)
            for name, quantity, vec in (("omega", Quantity.OMEGA, omega0), ("v", Quantity.V, v0))]


def velocity_steps(links: dict[int, OutwardLink], values, method: Method | None = None,
                   shown: Callable | None = None) -> list[Step]:
    """The outward propagation as steps, frame 1 to n; for standard DH each link's quantities in
    frame i before the rotation into frame i+1 come first, as in the lecture.

    ``shown`` (a function of a vector) gives the form each vector is shown in; by default as
    propagated, collected on each joint rate (the Jacobian's columns).
    """
    steps = []
    for j, out in sorted(links.items()):
        i = j - 1
        omega_in, v_in = names.twist("omega", i), names.twist("v", i)
        if out.omega_before is not None:
            steps.append(applied_step(names.before("omega", i, j), Quantity.OMEGA, out.omega_before, (omega_in,), values,
                                      shown=shown, frame=i, of=j, method=method))
        omega_j_in = names.before("omega", i, j) if out.omega_before is not None else omega_in
        steps.append(applied_step(names.twist("omega", j), Quantity.OMEGA, out.omega, (omega_j_in,), values,
                                  shown=shown, frame=j, of=j, method=method))
        if out.v_before is not None:
            steps.append(applied_step(names.before("v", i, j), Quantity.V, out.v_before, (v_in, omega_j_in), values,
                                      shown=shown, frame=i, of=j, method=method))
            v_inputs = (names.before("v", i, j),)
        else:
            v_inputs = (v_in, omega_in)
        steps.append(applied_step(names.twist("v", j), Quantity.V, out.v, v_inputs, values, shown=shown,
                                  frame=j, of=j, method=method))
    return steps


def given_wrench(frame: int, f, n, values, method: Method | None = None, *, source: Step | None = None,
                 applied: tuple[Applied, Applied] | None = None) -> list[Step]:
    """The wrench the propagation starts from, at the origin of ``frame``: given, or (``applied``)
    computed from the wrench step ``source``."""
    if applied is None:
        return [make_step(names.force(frame), Quantity.F, f, values, frame=frame, of=frame, method=method),
                make_step(names.moment(frame), Quantity.N, n, values, frame=frame, of=frame, method=method)]
    return [applied_step(name(frame), quantity, a, (source.name,), values, frame=frame, of=frame, method=method)
            for name, quantity, a in ((names.force, Quantity.F, applied[0]), (names.moment, Quantity.N, applied[1]))]


def wrench_steps(frame: int, source: int, applied: tuple[Applied, Applied], values,
                 method: Method | None = None) -> list[Step]:
    r"""${}^if_i$ and ${}^in_i$ of ``frame`` $i$ from the wrench at frame ``source``."""
    f, n = applied
    return [applied_step(names.force(frame), Quantity.F, f, (names.force(source),), values, frame=frame, of=frame,
                         method=method),
            applied_step(names.moment(frame), Quantity.N, n, (names.moment(source), names.force(frame)), values, frame=frame,
                         of=frame, method=method)]


def inward_steps(inward: dict[int, tuple[Applied, Applied]], start: int, values,
                 method: Method | None = None) -> list[Step]:
    """The inward propagation from frame ``start`` as steps, outermost first."""
    steps, source = [], start
    for i in sorted(inward, reverse=True):
        steps += wrench_steps(i, source, inward[i], values, method)
        source = i
    return steps


def values_of(inward: dict[int, tuple[Applied, Applied]], frame: int, f, n) -> dict[int, tuple]:
    """{frame: (f, n)} values: the given wrench at ``frame`` and every propagated one."""
    out = {frame: (ImmutableMatrix(f), ImmutableMatrix(n))}
    out.update({i: (fa.value, na.value) for i, (fa, na) in inward.items()})
    return out


def inertia_notes(robot: Robot) -> tuple[Note, ...]:
    """A coded note for each link whose tensor no body can have (not positive semidefinite, or its
    principal moments break the triangle inequality): derived all the same."""
    notes = []
    for link in robot.links:
        if link.inertia is not None and (wrong := consistency(link.inertia.inertia)) is not None:
            notes.append(Note.of(NoteCode.INERTIA_INCONSISTENT, row=link.index, reason=wrong[0], moments=wrong[1]))
    return tuple(notes)


def term_steps(terms, values, shown: Callable | None = None) -> list[Step]:
    """The Newton–Euler (or gravity-load) terms of :mod:`kinsolve.kinematics.dynamics` as steps (a joint's
    torque belongs to its joint, in no frame), each shown as ``shown`` makes it when given."""
    return [applied_step(t.name, t.quantity, t.applied, t.inputs, values, shown=shown,
                         frame=None if t.quantity is Quantity.TAU else t.frame, of=t.of) for t in terms]


def torque_vector(robot: Robot, steps: list[Step], values) -> Step:
    """τ: the joints' torque steps stacked, in joint order."""
    torques = [s for s in steps if s.quantity is Quantity.TAU]
    return make_step("tau", Quantity.TAU, ImmutableMatrix.vstack(*(t.expression for t in torques)), values,
                     recursion=Recursion.STACK, inputs=tuple(t.name for t in torques),
                     components=joint_numbers(robot))


def needs_inertia(problem) -> None:
    """Refuse a robot without inertial parameters (a dynamics task needs them)."""
    if not problem.robot.has_inertia:
        raise InputError(f"robot {problem.robot.name!r} has no inertial parameters: give its rows mass, com and "
                         "inertia (docs/formats.md, Inertial parameters)", file=problem.path, field="robot")


def dynamics_values(problem, *orders) -> dict:
    """The values to evaluate at: $g = 9.81$ unless given, the problem's, and the given joint rates and
    accelerations (the spec fields named in ``orders``)."""
    values = {GRAVITY_SYMBOL: GRAVITY_VALUE, **problem.values}
    for name in orders:
        values.update(dict(getattr(problem.spec, name, ()) or ()))
    return values


_BASE = ((names.twist("omega", 0), Quantity.OMEGA), (names.twist("domega", 0), Quantity.OMEGA_DOT),
         (names.twist("dv", 0), Quantity.V_DOT))


def newton_euler_steps(robot: Robot, gravity, wrench, values, context) -> list[Step]:
    r"""Every step of the Newton–Euler equations (:func:`kinsolve.kinematics.dynamics.newton_euler`):
    the base at rest accelerating at $-\vec g$, the end ``wrench`` (force, moment), then the
    recursions, shown as the lecture groups them (a sum of accelerations that terms share kept,
    $m_2l_2^2(\ddot\theta_1 + \ddot\theta_2)$); compacted within ``context``."""
    from ..kinematics.dynamics import end_frame, newton_euler     # here: statics and the Jacobian need no numpy
    from ..symbolic.lecture import group_matrix_on_sums
    accelerations = robot.joint_accelerations
    given, terms = newton_euler(robot, gravity, wrench, collect_on=(*accelerations, *robot.joint_rates),
                                context=context)
    steps = [make_step(name, quantity, given[name], values, frame=0, of=0,
                       note=Note.of(NoteCode.GRAVITY_AS_ACCELERATION) if quantity is Quantity.V_DOT else None)
             for name, quantity in _BASE]
    e = end_frame(robot)
    steps += given_wrench(e, given[names.force(e)], given[names.moment(e)], values)
    return steps + term_steps(terms, values, lambda vector: group_matrix_on_sums(vector, accelerations))
