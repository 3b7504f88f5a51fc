"""Manipulator dynamics written anew for the tests: two numpy routes from the physics.

Nothing here calls kinsolve, and nothing but numpy is imported, so that
``tools/make_dynamics_reference.py`` can use it beside the peers it checks. The inertial
parameters follow ``docs/dynamics-reference.md``: per DH row its link's ``mass``, ``com``
(frame *i*'s coordinates) and ``inertia`` (the tensor about the centre of mass in frame *i*'s
axes); per joint ``motor_inertia``, ``gear_ratio`` and ``friction``; gravity in frame 0, or in
the world when the arm stands on a turned base.

* Route 1, :func:`inverse_dynamics`: the recursive Newton–Euler equations. The poses of the
  links come from the DH rows; everything else is the same for both conventions: the angular
  velocity and acceleration of each link and the velocity and acceleration of its frame's origin
  are carried outward through each joint (a rotation about, or a slide along, the joint's axis),
  the centre of mass's acceleration follows, ``F = m a_C`` and ``N = I ω̇ + ω × I ω`` about the
  centre of mass, and the forces and moments are gathered inward; the torque is the moment about
  the joint's axis (the force along it for a prismatic joint). All vectors in world axes.
  :func:`mass_matrix`, :func:`gravity_torques` and :func:`coriolis_matrix` take M, g and the
  Christoffel C from it (C from the torques of pairs of unit rates, the quadratic form polarised).
* Route 2, :func:`lagrange_mass_matrix` and its siblings: M = Σ mᵢ J_vCᵢᵀ J_vCᵢ + J_ωᵢᵀ Rᵢ Iᵢ Rᵢᵀ J_ωᵢ
  with the Jacobians as central differences of the forward kinematics, g = −Σ mᵢ J_vCᵢᵀ g⃗, and
  C from the Christoffel symbols of differences of M. It shares with route 1 only the poses.

A fixed row's link moves with the link before it (with the base, before the first joint): both
routes take it as a body of its own that no joint of its own moves.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

GRAVITY = (0.0, 0.0, -9.81)
# the step of the central differences (sixth order: the error is about h⁶/140 times the seventh
# derivative, plus the rounding error over h)
STEP = 1e-2
_STENCIL = np.array([3, 2, 1, -1, -2, -3])
_WEIGHTS = np.array([1, -9, 45, -45, 9, -1]) / 60


# --- the arm ------------------------------------------------------------------------------

def inertia_tensor(entries) -> np.ndarray:
    """The symmetric tensor of ``{xx, yy, zz, xy, yz, xz}`` (its own entries, so xy = −∫xy dm)."""
    e = {k: float(entries.get(k, 0.0)) for k in ("xx", "yy", "zz", "xy", "yz", "xz")}
    return np.array([[e["xx"], e["xy"], e["xz"]], [e["xy"], e["yy"], e["yz"]], [e["xz"], e["yz"], e["zz"]]])


def tensor_entries(I) -> dict:
    """``{xx, yy, zz, xy, yz, xz}`` of a 3×3 tensor (symmetrised)."""
    I = (np.asarray(I, dtype=float) + np.asarray(I, dtype=float).T) / 2
    return {"xx": I[0, 0], "yy": I[1, 1], "zz": I[2, 2], "xy": I[0, 1], "yz": I[1, 2], "xz": I[0, 2]}


@dataclass(frozen=True)
class Arm:
    """An arm's DH rows with their links' inertial parameters, as plain arrays.

    ``rows``: (joint, theta, d, a, alpha) with the joint variable's field its constant part
    (the field is q + that value); ``mass`` (R,), ``com`` (R, 3), ``inertia`` (R, 3, 3) per row;
    ``motor_inertia`` I_m and ``gear`` G (n,) per joint, and its friction on the joint's side of
    the gear, ``viscous`` B (n,) and ``coulomb`` (n, 2) = (Tc for q̇ > 0, Tc for q̇ < 0);
    ``base`` the pose of frame 0 in the world.
    """

    convention: str
    rows: tuple
    mass: np.ndarray
    com: np.ndarray
    inertia: np.ndarray
    motor_inertia: np.ndarray
    gear: np.ndarray
    viscous: np.ndarray
    coulomb: np.ndarray
    base: np.ndarray

    @property
    def n(self) -> int:
        return sum(row[0] != "fixed" for row in self.rows)

    @property
    def armature(self) -> np.ndarray:
        """G²·I_m per joint: the motor's inertia seen by the joint."""
        return self.gear ** 2 * self.motor_inertia

    @classmethod
    def from_json(cls, entry: dict) -> "Arm":
        """An arm as ``tests/data/dynamics_reference.json`` writes it: ``convention``, ``rows``
        (each ``joint, theta, d, a, alpha`` and the link's ``mass, com, inertia``; a joint's row
        may add ``motor_inertia``, ``gear_ratio`` and ``friction: {viscous, coulomb}``) and
        ``base_rotation`` (3×3, frame 0's axes in the world; default none)."""
        rows, mass, com, inertia, motor_inertia, gear, viscous, coulomb = [], [], [], [], [], [], [], []
        for row in entry["rows"]:
            joint = row["joint"]
            if joint not in ("revolute", "prismatic", "fixed"):
                raise ValueError(f"unknown joint {joint!r}")
            rows.append((joint, *(float(row[k]) for k in ("theta", "d", "a", "alpha"))))
            mass.append(float(row.get("mass", 0.0)))
            com.append([float(x) for x in row.get("com", (0, 0, 0))])
            inertia.append(inertia_tensor(row.get("inertia", {})))
            motor = ("motor_inertia", "gear_ratio", "friction")
            if joint == "fixed":
                if any(k in row for k in motor):
                    raise ValueError("a fixed row has no motor and no friction")
                continue
            motor_inertia.append(float(row.get("motor_inertia", 0.0)))
            gear.append(float(row.get("gear_ratio", 1.0)))
            friction = row.get("friction", {})
            viscous.append(float(friction.get("viscous", 0.0)))
            tc = friction.get("coulomb", 0.0)
            coulomb.append((float(tc[0]), float(tc[1])) if isinstance(tc, (list, tuple)) else (float(tc), -float(tc)))
        base = np.eye(4)
        if entry.get("base_rotation") is not None:
            base[:3, :3] = np.array(entry["base_rotation"], dtype=float)
        return cls(entry["convention"], tuple(rows), np.array(mass), np.array(com).reshape(-1, 3),
                   np.array(inertia).reshape(-1, 3, 3), np.array(motor_inertia), np.array(gear), np.array(viscous),
                   np.array(coulomb).reshape(-1, 2), base)


def relative(a, b) -> float:
    """The reference's measure of a difference: max |a − b| over max |b| (b the reference; the
    plain difference where b vanishes)."""
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    scale = np.abs(b).max()
    return float(np.abs(a - b).max() / scale) if scale > 0 else float(np.abs(a - b).max())


def friction_torques(arm: Arm, qd) -> np.ndarray:
    """B·q̇ + Tc·sign(q̇) per joint (the Coulomb value of the rate's direction; none at rest)."""
    qd = np.asarray(qd, dtype=float)
    coulomb = np.where(qd > 0, arm.coulomb[:, 0], np.where(qd < 0, arm.coulomb[:, 1], 0.0))
    return arm.viscous * qd + coulomb


# --- poses (batched over configurations) ----------------------------------------------------

def _turn(axis: int, angle):
    """Homogeneous rotations about x (axis 0) or z (axis 2) by each of ``angle``'s entries."""
    i, j = (1, 2) if axis == 0 else (0, 1)
    c, s = np.cos(angle), np.sin(angle)
    T = np.zeros(np.shape(angle) + (4, 4))
    T[..., [0, 1, 2, 3], [0, 1, 2, 3]] = 1.0
    T[..., i, i], T[..., i, j], T[..., j, i], T[..., j, j] = c, -s, s, c
    return T


def _translate(axis: int, length):
    T = np.zeros(np.shape(length) + (4, 4))
    T[..., [0, 1, 2, 3], [0, 1, 2, 3]] = 1.0
    T[..., axis, 3] = length
    return T


def poses(arm: Arm, q):
    """(frames, joints) for configurations ``q`` (K, n): ``frames`` (K, R + 1, 4, 4), the world
    poses of frames 0 … R; ``joints`` (K, R, 4, 4), for each row the pose whose z axis through
    its origin is the row's joint axis (standard: frame i − 1; modified: frame i − 1 turned by
    α and moved by a, where θ and d then act)."""
    q = np.atleast_2d(np.asarray(q, dtype=float))
    K = q.shape[0]
    frames = [np.broadcast_to(arm.base, (K, 4, 4))]
    joints = []
    k = 0
    for joint, theta, d, a, alpha in arm.rows:
        theta = theta + (q[:, k] if joint == "revolute" else np.zeros(K))
        d = d + (q[:, k] if joint == "prismatic" else np.zeros(K))
        k += joint != "fixed"
        if arm.convention == "standard":
            before = frames[-1]
            link = _turn(2, theta) @ _translate(2, d) @ _translate(0, a) @ _turn(0, alpha)
        else:
            before = frames[-1] @ _turn(0, alpha) @ _translate(0, a)
            link = _turn(0, alpha) @ _translate(0, a) @ _turn(2, theta) @ _translate(2, d)
        joints.append(before)
        frames.append(frames[-1] @ link)
    return np.stack(frames, axis=1), np.stack(joints, axis=1)


# --- route 1: recursive Newton–Euler --------------------------------------------------------

def _apply(R, v):
    return np.einsum("kij,kj->ki", R, v)


def inverse_dynamics(arm: Arm, q, qd, qdd, gravity=GRAVITY, wrench=None, friction=True) -> np.ndarray:
    """τ (K, n) for configurations, rates and accelerations (K, n) (one configuration: (n,) each).

    ``gravity``: the gravitational acceleration in world axes (frame 0's without a base);
    ``wrench``: (f, n) the robot exerts on its environment at the last frame's origin, in that
    frame's axes (a 6-vector, or (K, 6)). τ is what each actuator applies to its link: the
    rigid-body torques, G²·I_m·q̈, and with ``friction`` B·q̇ + Tc·sign(q̇)."""
    single = np.ndim(q) == 1
    q, qd, qdd = (np.atleast_2d(np.asarray(x, dtype=float)) for x in (q, qd, qdd))
    K = q.shape[0]
    frames, joints = poses(arm, q)
    g = np.broadcast_to(np.asarray(gravity, dtype=float), (K, 3))
    zero = np.zeros((K, 3))
    w, dw, v, a = zero, zero, zero, zero
    origin = frames[:, 0, :3, 3]
    kept = []                           # per body: origin, axis, axis point, ω, ω̇, a_C, c, R
    k = 0
    for i, (joint, *_) in enumerate(arm.rows):
        o = frames[:, i + 1, :3, 3]
        z, p = joints[:, i, :3, 2], joints[:, i, :3, 3]
        rate, accel = (qd[:, k:k + 1], qdd[:, k:k + 1]) if joint != "fixed" else (0.0, 0.0)
        if joint == "revolute":
            # the point p on the axis belongs to both links: carry it on the parent, then turn
            r = p - origin
            v_p = v + np.cross(w, r)
            a_p = a + np.cross(dw, r) + np.cross(w, np.cross(w, r))
            w_new = w + z * rate
            dw = dw + z * accel + np.cross(w, z * rate)
            w = w_new
            r = o - p
            v = v_p + np.cross(w, r)
            a = a_p + np.cross(dw, r) + np.cross(w, np.cross(w, r))
        else:
            # a slide along the parent's axis (none for a fixed row): the relative velocity z·ḋ
            # and acceleration z·d̈, and the Coriolis term 2 ω × z·ḋ
            slide = z * rate
            r = o - origin
            v = v + np.cross(w, r) + slide
            a = a + np.cross(dw, r) + np.cross(w, np.cross(w, r)) + 2 * np.cross(w, slide) + z * accel
        R = frames[:, i + 1, :3, :3]
        c = o + _apply(R, np.broadcast_to(arm.com[i], (K, 3)))
        rc = c - o
        a_c = a + np.cross(dw, rc) + np.cross(w, np.cross(w, rc))
        kept.append((o, z, p, w, dw, a_c, c, R))
        origin = o
        k += joint != "fixed"
    # inward: f, n the force and moment (about the body's origin) its parent exerts on it
    if wrench is None:
        f_next, n_next = zero, zero
    else:
        wrench = np.broadcast_to(np.asarray(wrench, dtype=float), (K, 6))
        R_end = frames[:, -1, :3, :3]
        f_next, n_next = _apply(R_end, wrench[:, :3]), _apply(R_end, wrench[:, 3:])
    o_next = frames[:, -1, :3, 3]
    tau = np.zeros((K, arm.n))
    k = arm.n
    for i in reversed(range(len(arm.rows))):
        o, z, p, w, dw, a_c, c, R = kept[i]
        m, I = arm.mass[i], R @ arm.inertia[i] @ np.swapaxes(R, 1, 2)
        F = m * a_c
        N = _apply(I, dw) + np.cross(w, _apply(I, w))
        f = F - m * g + f_next
        n = N + n_next + np.cross(o_next - c, f_next) - np.cross(o - c, f)
        joint = arm.rows[i][0]
        if joint != "fixed":
            k -= 1
            if joint == "revolute":
                tau[:, k] = np.einsum("ki,ki->k", z, n + np.cross(o - p, f))
            else:
                tau[:, k] = np.einsum("ki,ki->k", z, f)
        f_next, n_next, o_next = f, n, o
    tau += arm.armature * qdd
    if friction:
        tau += friction_torques(arm, qd)
    return tau[0] if single else tau


def mass_matrix(arm: Arm, q) -> np.ndarray:
    """M(q) by route 1: column j the torques of q̈ = e_j, at rest and without gravity; for one
    configuration (n,) or several (K, n)."""
    n = arm.n
    Q = np.atleast_2d(np.asarray(q, dtype=float))
    K = Q.shape[0]
    tau = inverse_dynamics(arm, np.repeat(Q, n, axis=0), np.zeros((K * n, n)), np.tile(np.eye(n), (K, 1)),
                           gravity=(0, 0, 0))
    M = tau.reshape(K, n, n).swapaxes(1, 2)
    return M[0] if np.ndim(q) == 1 else M


def gravity_torques(arm: Arm, q, gravity=GRAVITY) -> np.ndarray:
    """g(q) by route 1: the torques at rest."""
    zero = np.zeros(arm.n)
    return inverse_dynamics(arm, q, zero, zero, gravity=gravity)


def coriolis_matrix(arm: Arm, q, qd) -> np.ndarray:
    """The Christoffel C(q, q̇) by route 1: h(u) = the torques at rates u (no gravity, no
    acceleration, no friction) is the quadratic form Σ Γ_kij u_i u_j; Γ_k(i, j) =
    (h(e_i + e_j) − h(e_i) − h(e_j)) / 2, and C_kj = Σ_i Γ_k(i, j) q̇_i."""
    n = arm.n
    pairs = [(i, j) for i in range(n) for j in range(i, n)]
    U = np.zeros((len(pairs), n))
    for row, (i, j) in enumerate(pairs):
        U[row, i] = U[row, j] = 1.0
    h = inverse_dynamics(arm, np.broadcast_to(np.asarray(q, dtype=float), U.shape), U, np.zeros_like(U),
                         gravity=(0, 0, 0), friction=False)
    alone = {i: h[row] for row, (i, j) in enumerate(pairs) if i == j}
    gamma = np.zeros((n, n, n))         # gamma[k, i, j]
    for row, (i, j) in enumerate(pairs):
        value = alone[i] if i == j else (h[row] - alone[i] - alone[j]) / 2
        gamma[:, i, j] = gamma[:, j, i] = value
    return np.einsum("kij,i->kj", gamma, np.asarray(qd, dtype=float))


# --- route 2: Jacobians of the forward kinematics, Lagrange's equations ---------------------

def _differences(f, q, h=STEP):
    """∂f/∂q_j for every j, by sixth-order central differences: f maps (K, n) to (K, ...);
    returns (..., n), the derivatives stacked on a last axis."""
    q = np.asarray(q, dtype=float)
    n = q.shape[-1]
    Q = q + h * _STENCIL[:, None, None] * np.eye(n)                          # (6, n, n)
    values = f(Q.reshape(-1, n))
    values = values.reshape((len(_STENCIL), n) + values.shape[1:])
    d = np.tensordot(_WEIGHTS, values, axes=1) / h                           # (n, ...)
    return np.moveaxis(d, 0, -1)


def _vee(W):
    """The vector of the skew part of W (..., 3, 3)."""
    return np.stack([W[..., 2, 1] - W[..., 1, 2], W[..., 0, 2] - W[..., 2, 0], W[..., 1, 0] - W[..., 0, 1]], -1) / 2


def link_jacobians(arm: Arm, Q):
    """(J_vC, J_ω, R) at configurations Q (K, n): per configuration and row (K, R, 3, n) the
    velocity of the link's centre of mass and its angular velocity per unit joint rate, in
    world axes, from differences of the poses; and the links' rotations (K, R, 3, 3)."""
    Q = np.atleast_2d(np.asarray(Q, dtype=float))
    K, n = Q.shape
    frames = poses(arm, Q)[0][:, 1:]                                           # (K, R, 4, 4)
    # differences of every configuration at once: (K, 6, n) shifted configurations
    shifted = Q[:, None, None, :] + STEP * _STENCIL[None, :, None, None] * np.eye(n)[None, None]
    T = poses(arm, shifted.reshape(-1, n))[0][:, 1:].reshape((K, len(_STENCIL), n) + frames.shape[1:])
    dT = np.tensordot(_WEIGHTS, T, axes=([0], [1])) / STEP                     # (K, n, R, 4, 4)
    R = frames[..., :3, :3]
    Jv = np.einsum("knrij,rj->krin", dT[..., :3, :3], arm.com) + np.einsum("knri->krin", dT[..., :3, 3])
    Jw = np.einsum("krni->krin", _vee(np.einsum("knrij,krlj->krnil", dT[..., :3, :3], R)))
    return Jv, Jw, R


def lagrange_mass_matrix(arm: Arm, q) -> np.ndarray:
    """M = Σ mᵢ J_vCᵢᵀ J_vCᵢ + J_ωᵢᵀ Rᵢ Iᵢ Rᵢᵀ J_ωᵢ, plus G²·I_m on the diagonal; for one
    configuration (n,) or several (K, n)."""
    Jv, Jw, R = link_jacobians(arm, q)
    I = R @ arm.inertia @ np.swapaxes(R, -1, -2)
    M = np.einsum("r,krin,krim->knm", arm.mass, Jv, Jv) + np.einsum("krin,krij,krjm->knm", Jw, I, Jw)
    M = M + np.diag(arm.armature)
    return M[0] if np.ndim(q) == 1 else M


def lagrange_gravity(arm: Arm, q, gravity=GRAVITY) -> np.ndarray:
    """g = ∂V/∂q with V = −Σ mᵢ g⃗·p_Cᵢ: −Σ mᵢ J_vCᵢᵀ g⃗."""
    Jv, _, _ = link_jacobians(arm, q)
    return -np.einsum("r,rin,i->n", arm.mass, Jv[0], np.asarray(gravity, dtype=float))


def mass_matrix_derivatives(arm: Arm, q, mass=None) -> np.ndarray:
    """∂M/∂q_i (n, n, n), last index i, by differences of ``mass`` (default: route 2's M; a
    function (arm, Q (K, n)) -> (K, n, n), such as either route's)."""
    mass = lagrange_mass_matrix if mass is None else mass
    return _differences(lambda Q: mass(arm, Q), q)


def christoffel_coriolis(dM, qd) -> np.ndarray:
    """C_kj = Σ_i c_ijk q̇_i with c_ijk = (∂M_kj/∂q_i + ∂M_ki/∂q_j − ∂M_ij/∂q_k) / 2 (dM[a, b, i] = ∂M_ab/∂q_i)."""
    c = (np.einsum("kji->ijk", dM) + np.einsum("kij->ijk", dM) - dM) / 2
    return np.einsum("ijk,i->kj", c, np.asarray(qd, dtype=float))


def lagrange_coriolis(arm: Arm, q, qd) -> np.ndarray:
    """The Christoffel C(q, q̇) of route 2's M."""
    return christoffel_coriolis(mass_matrix_derivatives(arm, q), qd)


def end_jacobian(arm: Arm, q) -> np.ndarray:
    """The last frame's Jacobian in its own axes, rows (v, ω) of its origin (differences)."""
    def pose(Q):
        return poses(arm, Q)[0][:, -1]

    T = pose(np.asarray(q, dtype=float)[None])[0]
    dT = _differences(pose, q)                             # (4, 4, n)
    Jv = dT[:3, 3, :]
    Jw = _vee(np.einsum("ijn,kj->nik", dT[:3, :3], T[:3, :3])).T
    R = T[:3, :3]
    return np.vstack([R.T @ Jv, R.T @ Jw])


def lagrange_torques(arm: Arm, q, qd, qdd, gravity=GRAVITY, wrench=None) -> np.ndarray:
    """τ = M q̈ + C q̇ + g + B·q̇ + Tc·sign(q̇) + J_nᵀ 𝓕 by route 2."""
    tau = (lagrange_mass_matrix(arm, q) @ np.asarray(qdd, dtype=float)
           + lagrange_coriolis(arm, q, qd) @ np.asarray(qd, dtype=float)
           + lagrange_gravity(arm, q, gravity) + friction_torques(arm, qd))
    if wrench is not None:
        tau = tau + end_jacobian(arm, q).T @ np.asarray(wrench, dtype=float)
    return tau


# --- a closed form ------------------------------------------------------------------------

def craig_two_link(l1, l2, m1, m2, g, q, qd, qdd) -> dict:
    """Craig's planar two-link arm with point masses m₁, m₂ at the ends of its links, gravity g
    along −y₀ (Introduction to Robotics, 3rd ed., Example 6.6): τ and its M, the Christoffel C
    and g written out, with h = m₂l₁l₂s₂."""
    (t1, t2), (d1, d2), (a1, a2) = q, qd, qdd
    c1, c2, s2, c12 = np.cos(t1), np.cos(t2), np.sin(t2), np.cos(t1 + t2)
    tau = np.array([
        m2 * l2 ** 2 * (a1 + a2) + m2 * l1 * l2 * c2 * (2 * a1 + a2) + (m1 + m2) * l1 ** 2 * a1
        - m2 * l1 * l2 * s2 * d2 ** 2 - 2 * m2 * l1 * l2 * s2 * d1 * d2 + m2 * l2 * g * c12 + (m1 + m2) * l1 * g * c1,
        m2 * l1 * l2 * c2 * a1 + m2 * l1 * l2 * s2 * d1 ** 2 + m2 * l2 * g * c12 + m2 * l2 ** 2 * (a1 + a2)])
    h = m2 * l1 * l2 * s2
    M = np.array([[m2 * l2 ** 2 + 2 * m2 * l1 * l2 * c2 + (m1 + m2) * l1 ** 2, m2 * l2 ** 2 + m2 * l1 * l2 * c2],
                  [m2 * l2 ** 2 + m2 * l1 * l2 * c2, m2 * l2 ** 2]])
    C = np.array([[-h * d2, -h * (d1 + d2)], [h * d1, 0.0]])
    gravity = np.array([m2 * l2 * g * c12 + (m1 + m2) * l1 * g * c1, m2 * l2 * g * c12])
    return {"tau": tau, "M": M, "C": C, "g": gravity}
