r"""The names of steps, written in one place: what answer keys, sheets and JSON call a step, and
what a step's ``inputs`` refer to.

A solver names each step with these functions and refers to the steps it was computed from by
those steps themselves or by these names, never by a name spelt out again; a
:class:`~kinsolve.derivation.Derivation` refuses a step whose input names no earlier step.

>>> force(3), moment(3), twist("v", 3), twist("omega", 0), before("v", 1, 2)
('f_3', 'n_3', 'v_3', 'omega_0_0', 'v_1_2')
>>> transform(0, 1), rotation(2, 0), torque(2), block("J_v", 2), lost_direction(1)
('T_0_1', 'R_2_0', 'tau_2', 'J_v_2', 'singularity_1')
>>> method_jacobian("force")
'J_force'
"""
from __future__ import annotations


def force(frame: int) -> str:
    r"""${}^if_i$: ``f_i``."""
    return f"f_{frame}"


def moment(frame: int) -> str:
    r"""${}^in_i$: ``n_i``."""
    return f"n_{frame}"


def load(revolute: bool, frame: int) -> str:
    r"""What a joint's load is read from at its axis frame $a$: ${}^an_a$ (revolute) or ${}^af_a$."""
    return moment(frame) if revolute else force(frame)


def twist(name: str, frame: int) -> str:
    r"""${}^i\omega_i$ or ${}^iv_i$ (``name`` ``omega`` or ``v``; their derivatives ``domega``, ``dv``) of
    ``frame`` $i$: ``omega_2``; the
    base's is ``omega_0_0`` (${}^0\omega_0$), as ``omega_0_1`` is ${}^0\omega_1$ -- ``omega_0`` and
    ``v_0`` name the end point's twist in the base, a result of the velocity task."""
    return f"{name}_0_0" if frame == 0 else f"{name}_{frame}"


def before(name: str, frame: int, of: int) -> str:
    r"""${}^i\omega_j$ or ${}^iv_j$: frame $j$'s velocity still in frame $i$ (standard DH, before the
    rotation into frame $j$): ``omega_1_2``."""
    return f"{name}_{frame}_{of}"


def com_acceleration(frame: int) -> str:
    r"""${}^i\dot v_{C_i}$: ``dvc_i``."""
    return f"dvc_{frame}"


def inertial_force(frame: int) -> str:
    r"""${}^iF_i$, link i's inertial force: ``F_i``."""
    return f"F_{frame}"


def inertial_moment(frame: int) -> str:
    r"""${}^iN_i$, link i's inertial moment: ``N_i``."""
    return f"N_{frame}"


def weight(frame: int) -> str:
    r"""${}^iW_i$, link i's weight: ``W_i``."""
    return f"W_{frame}"


def gravity(frame: int) -> str:
    r"""${}^ig$, gravity in frame i: ``g_i``."""
    return f"g_{frame}"


def transform(i: int, j: int) -> str:
    r"""${}^i_jT$: ``T_i_j``."""
    return f"T_{i}_{j}"


def rotation(i: int, j: int) -> str:
    r"""${}^i_jR$: ``R_i_j``."""
    return f"R_{i}_{j}"


def torque(joint: int) -> str:
    r"""$\tau_j$: ``tau_j``."""
    return f"tau_{joint}"


def block(name: str, frame: int) -> str:
    r"""A Jacobian block turned into frame $m$: ``J_v_m``, ``J_w_m``."""
    return f"{name}_{frame}"


def method_jacobian(method: str) -> str:
    """The Jacobian one method gives: ``J_velocity``, ``J_force``, ``J_geometric``."""
    return f"J_{method}"


def lost_direction(k: int) -> str:
    """The direction lost at the ``k``-th singular configuration: ``singularity_k``."""
    return f"singularity_{k}"


# the equations of motion: M(q), C(q, q̇), g(q), and the forward dynamics' q̈
MASS_MATRIX, CORIOLIS, GRAVITY_TORQUES, JOINT_ACCELERATIONS = "M", "C", "g", "ddq"
