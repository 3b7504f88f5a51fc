"""Reference values for manipulator dynamics, computed with Pinocchio and Robotics Toolbox for Python.

Writes ``tests/data/dynamics_reference.json``: for a set of arms (each with its DH rows and
its links' inertial parameters, ``docs/dynamics-reference.md``), at seeded random joint
positions, rates and accelerations, with gravity and a wrench at the last frame: the joint
torques τ, the mass matrix M(q), the Christoffel Coriolis matrix C(q, q̇) and the gravity
torques g(q). Every value is computed by the peers — Pinocchio (``rnea``, ``crba``,
``computeCoriolisMatrix``, ``computeGeneralizedGravity``) and the toolbox (``rne``,
``inertia``, ``coriolis``, ``gravload`` of a ``DHRobot`` where the rows make one, and of an
``ERobot`` built link by link) — and by the two numpy routes of ``tests/dynamics_reference.py``
(Newton–Euler; Lagrange from differentiated forward kinematics). A value is frozen only where a
peer agrees with both routes; where a peer does not, the file's ``disagreements`` list says
so, with the peer's values. ``tests/test_dynamics_reference.py`` checks the file without the peers.

The peers are development tools here, not dependencies of kinsolve. Run, from the repository
root, in a virtual environment of its own:

    python3 -m venv /tmp/dynvenv
    /tmp/dynvenv/bin/pip install pin roboticstoolbox-python numpy pyyaml
    /tmp/dynvenv/bin/python tools/make_dynamics_reference.py

A peer that is not installed is recorded as missing, and the routes' values are frozen alone
(they must still agree with each other). The script does not import kinsolve: the PUMA's
Craig table is read from ``kinsolve/library/robots.yaml`` by ``tools/make_reference.py``'s reader.
"""
from __future__ import annotations

import argparse
import json
import math
import platform
import re
import sys
import zlib
from pathlib import Path

import numpy as np
import yaml

ROOT = Path(__file__).resolve().parent.parent
sys.path[:0] = [str(ROOT), str(ROOT / "tools")]

from make_reference import exact, read_robot  # noqa: E402  (the DH-table reader of the kinematics reference)
from tests.dynamics_reference import (  # noqa: E402
    GRAVITY, Arm, coriolis_matrix, craig_two_link as craig_closed_form, friction_torques, gravity_torques,
    inverse_dynamics, lagrange_coriolis, lagrange_gravity, lagrange_mass_matrix, lagrange_torques, mass_matrix,
    poses, relative, tensor_entries,
)

OUTPUT = ROOT / "tests" / "data" / "dynamics_reference.json"
SEED = 20240611
CASES = 3
AGREE = 1e-9        # a peer against route 1, relative to the quantity's largest entry
ROUTES = 1e-7       # route 2 (differences) against route 1
QUANTITIES = ("tau", "M", "C", "g")


# --- the arms -----------------------------------------------------------------------------

def row(joint, theta=0.0, d=0.0, a=0.0, alpha=0.0, mass=0.0, com=(0, 0, 0), inertia=None, **motor) -> dict:
    entry = {"joint": joint, "theta": float(theta), "d": float(d), "a": float(a), "alpha": float(alpha),
             "mass": float(mass), "com": [float(x) for x in com],
             "inertia": {k: float(v) for k, v in (inertia or tensor_entries(np.zeros((3, 3)))).items()}}
    entry.update(motor)
    return entry


def craig_two_link(convention: str, l1=0.8, l2=0.5, m1=2.0, m2=1.5) -> dict:
    """Craig's planar arm with point masses at the ends of its links (Introduction to Robotics,
    3rd ed., Example 6.6): gravity along −y₀. In Craig's frames (modified) the masses sit at
    l₁x̂₁ and l₂x̂₂ and a fixed row puts frame 3 at the tip; in the standard frames at the
    origins of frames 1 and 2, the tip."""
    if convention == "modified":
        rows = [row("revolute", mass=m1, com=(l1, 0, 0)), row("revolute", a=l1, mass=m2, com=(l2, 0, 0)),
                row("fixed", a=l2)]
    else:
        rows = [row("revolute", a=l1, mass=m1), row("revolute", a=l2, mass=m2)]
    return {"convention": convention, "rows": rows, "gravity": [0.0, -9.81, 0.0],
            "parameters": {"l1": l1, "l2": l2, "m1": m1, "m2": m2, "g": 9.81}}


def _box(m, x, y, z, R=np.eye(3)) -> dict:
    """The tensor of a box of mass m and sides x, y, z about its centre, its axes turned by R."""
    D = m / 12 * np.diag([y * y + z * z, x * x + z * z, x * x + y * y])
    return tensor_entries(R @ D @ R.T)


def _turn(axis, angle) -> np.ndarray:
    axis = np.asarray(axis, dtype=float) / np.linalg.norm(axis)
    K = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
    return np.eye(3) + math.sin(angle) * K + (1 - math.cos(angle)) * K @ K


def three_link() -> dict:
    """A spatial RRR arm in Craig's convention (shoulder yaw, shoulder pitch, elbow) with a tool
    frame, box-shaped links whose axes are turned against the link frames (so every tensor has
    products of inertia), geared motors with viscous and Coulomb friction."""
    motor = {"motor_inertia": 2e-4, "gear_ratio": 80.0, "friction": {"viscous": 0.6, "coulomb": 0.4}}
    return {"convention": "modified", "rows": [
        row("revolute", d=0.3, mass=4.0, com=(0.0, 0.02, -0.12),
            inertia=_box(4.0, 0.12, 0.12, 0.3, _turn((1, 2, 0.5), 0.3)), **motor),
        row("revolute", alpha=-math.pi / 2, a=0.1, d=0.15, mass=3.0, com=(0.25, 0.0, -0.03),
            inertia=_box(3.0, 0.5, 0.08, 0.08, _turn((0.2, 1, 1), 0.4)), **motor),
        row("revolute", a=0.5, mass=1.5, com=(0.2, -0.01, 0.0),
            inertia=_box(1.5, 0.45, 0.05, 0.06, _turn((1, -1, 2), 0.5)),
            motor_inertia=5e-5, gear_ratio=-60.0, friction={"viscous": 0.2, "coulomb": [0.15, -0.1]}),
        row("fixed", a=0.45, mass=0.4, com=(0.03, 0.0, 0.0), inertia=_box(0.4, 0.06, 0.06, 0.06)),
    ]}


def random_arm(name: str, convention: str, kinds: str, base=False) -> dict:
    """Seeded random rows (R, P or F: revolute, prismatic, fixed), links with random box tensors
    turned against their frames, motors on joints 1, 3, 5 …; with ``base``, a turned base."""
    rng = np.random.default_rng([SEED, zlib.crc32(name.encode())])
    rows, joints = [], 0
    for kind in kinds:
        joint = {"R": "revolute", "P": "prismatic", "F": "fixed"}[kind]
        m = round(rng.uniform(0.5, 4.0), 3)
        sides = rng.uniform(0.05, 0.5, 3)
        R = _turn(rng.normal(size=3), rng.uniform(0, math.pi))
        entry = row(joint, theta=round(rng.uniform(-math.pi, math.pi), 4), d=round(rng.uniform(-0.4, 0.4), 4),
                    a=round(rng.uniform(-0.5, 0.5), 4), alpha=round(rng.uniform(-math.pi, math.pi), 4), mass=m,
                    com=np.round(rng.uniform(-0.25, 0.25, 3), 4), inertia=_box(m, *sides, R))
        if joint != "fixed" and joints % 2 == 0:
            entry.update(motor_inertia=round(rng.uniform(1e-5, 3e-4), 7), gear_ratio=round(rng.uniform(-100, 100), 2),
                         friction={"viscous": round(rng.uniform(0, 1), 3), "coulomb": round(rng.uniform(0, 0.5), 3)})
        joints += joint != "fixed"
        rows.append(entry)
    arm = {"convention": convention, "rows": rows}
    if base:
        arm["base_rotation"] = _turn(rng.normal(size=3), rng.uniform(0.5, math.pi)).tolist()
    return arm


def puma560() -> dict:
    """The toolbox's Puma560 (``models.DH.Puma560``): Corke's standard-DH table and the inertial
    and motor parameters of Armstrong, Khatib and Burdick (1986) and Corke and Armstrong-Hélouvry
    (1994) that it ships; friction turned to the joint's side (B·G², Tc·|G|)."""
    import roboticstoolbox as rtb
    rows = []
    for link in rtb.models.DH.Puma560().links:
        G = float(link.G)
        rows.append(row("revolute", theta=link.offset, d=link.d, a=link.a, alpha=link.alpha, mass=link.m,
                        com=np.asarray(link.r, dtype=float).ravel(), inertia=tensor_entries(link.I),
                        motor_inertia=float(link.Jm), gear_ratio=G,
                        friction={"viscous": float(link.B) * G * G,
                                  "coulomb": [float(t) * abs(G) for t in np.ravel(link.Tc)]}))
    return {"convention": "standard", "rows": rows}


PUMA_OFFSET = np.array([0, math.pi, 0, 0, 0, 0])    # Puma560.fkine(q + offset) = Tz(d1) Rz(π) ⁰T₆(q)


def puma560_craig(standard: dict) -> tuple[dict, dict]:
    """The library's ``puma560`` (Craig's table, numbers of the toolbox's model) with the
    toolbox's inertial parameters moved into Craig's frames: link i's frames in the two tables
    differ by a constant transform X_i (checked at several configurations)."""
    spec = yaml.safe_load((ROOT / "kinsolve/library/robots.yaml").read_text(encoding="utf-8"))["puma560"]
    rows = read_robot("puma560", spec, {k: exact(v) for k, v in spec["parameters"].items()})
    craig = {"convention": "modified", "rows": [row(*r) for r in rows]}
    std = Arm.from_json(standard)
    d1 = standard["rows"][0]["d"]
    pedestal = np.eye(4)
    pedestal[:3, :3] = _turn((0, 0, 1), math.pi)
    pedestal[2, 3] = d1
    rng = np.random.default_rng([SEED, 560])
    Q = rng.uniform(-math.pi, math.pi, (4, 6))
    A = poses(std, Q + PUMA_OFFSET)[0][:, 1:]
    B = pedestal @ poses(Arm.from_json(craig), Q)[0][:, 1:]
    X = np.linalg.inv(A) @ B                                   # (K, 6, 4, 4): frame i of Craig in frame i of Corke
    spread = float(np.abs(X - X[:1]).max())
    if spread > 1e-12:
        raise SystemExit(f"puma560: Craig's link frames are not fixed in Corke's ({spread:.3g})")
    for i, (entry, source) in enumerate(zip(craig["rows"], standard["rows"])):
        Xi = X[0, i]
        Xinv = np.linalg.inv(Xi)
        entry["mass"] = source["mass"]
        entry["com"] = (Xinv[:3, :3] @ np.array(source["com"]) + Xinv[:3, 3]).tolist()
        I = Arm.from_json({"convention": "standard", "rows": [source]}).inertia[0]
        entry["inertia"] = {k: float(v) for k, v in tensor_entries(Xi[:3, :3].T @ I @ Xi[:3, :3]).items()}
        for key in ("motor_inertia", "gear_ratio", "friction"):
            entry[key] = source[key]
    relation = {"offset": PUMA_OFFSET.tolist(), "pedestal": pedestal.tolist(), "frame_6": X[0, 5].tolist(),
                "statement": "puma560 at q + offset is puma560_craig at q on the pedestal Tz(d1) Rz(180 deg): "
                             "the same torques, M, C and g",
                "frames_fixed_to_within": spread}
    return craig, relation


def arms(toolbox=True) -> dict:
    """Every arm of the reference, by name, with its description (the PUMA's parameters come from
    the toolbox: without it, no PUMA)."""
    puma = {}
    if toolbox:
        standard = puma560()
        craig, relation = puma560_craig(standard)
        puma = {"puma560": ("Unimation PUMA 560, the toolbox's models.DH.Puma560 with its dynamics", standard),
                "puma560_craig": ("the PUMA 560 in Craig's table (kinsolve's library), the same parameters in "
                                  "Craig's frames", {**craig, "relation": relation})}
    table = {
        "craig_two_link": ("Craig's two-link planar arm, point masses at the link ends, his frames",
                           craig_two_link("modified")),
        "craig_two_link_standard": ("the same arm in standard DH frames", craig_two_link("standard")),
        "three_link": ("a spatial RRR arm in modified DH with a tool, full tensors, motors and friction",
                       three_link()),
        **puma,
        "random_standard_rpr": ("random, standard: R P R", random_arm("random_standard_rpr", "standard", "RPR")),
        "random_modified_rrpr": ("random, modified: R R P R", random_arm("random_modified_rrpr", "modified", "RRPR")),
        "random_standard_prismatic_first": ("random, standard: P R R P on a turned base",
                                            random_arm("random_standard_prismatic_first", "standard", "PRRP",
                                                       base=True)),
        "random_modified_prismatic_first": ("random, modified: P R P R R",
                                            random_arm("random_modified_prismatic_first", "modified", "PRPRR")),
        "random_standard_fixed": ("random, standard: R F P R F (fixed rows between and after the joints)",
                                  random_arm("random_standard_fixed", "standard", "RFPRF")),
        "random_modified_fixed": ("random, modified: F R R F P R F (fixed rows before, between and after)",
                                  random_arm("random_modified_fixed", "modified", "FRRFPRF")),
        "random_standard_fixed_first": ("random, standard: F R P R (a fixed row before the joints only)",
                                        random_arm("random_standard_fixed_first", "standard", "FRPR")),
        "random_modified_fixed_end": ("random, modified: R P R F (a fixed row after the joints only)",
                                      random_arm("random_modified_fixed_end", "modified", "RPRF")),
        "random_standard_base": ("random, standard: R R P R R R on a turned base",
                                 random_arm("random_standard_base", "standard", "RRPRRR", base=True)),
        "random_modified_base": ("random, modified: P R R R P R R F on a turned base",
                                 random_arm("random_modified_base", "modified", "PRRRPRRF", base=True)),
    }
    return {name: {"description": text, **arm} for name, (text, arm) in table.items()}


# --- the peers ----------------------------------------------------------------------------

def _elementary(convention: str, joint: str, theta, d, a, alpha):
    """(A, B) of a row as lists of elementary transforms, ⁱ⁻¹Tᵢ = A J(q) B with J a turn about
    or a slide along z (as in ``benchmarks/pinocchio_model.py``); a fixed row is all A."""
    if convention == "modified":
        A, B = [("Rx", alpha), ("tx", a)], [("Rz", theta), ("tz", d)]
    else:
        A, B = [], [("Rz", theta), ("tz", d), ("tx", a), ("Rx", alpha)]
    if joint == "prismatic":
        A, B = A + B[:1], B[1:]
    if joint == "fixed":
        A, B = A + B, []
    return A, B


def _transform(elementary) -> np.ndarray:
    """The 4×4 product of elementary transforms."""
    T = np.eye(4)
    for kind, value in elementary:
        E = np.eye(4)
        c, s = math.cos(value), math.sin(value)
        if kind == "Rx":
            E[1:3, 1:3] = [[c, -s], [s, c]]
        elif kind == "Rz":
            E[0:2, 0:2] = [[c, -s], [s, c]]
        else:
            E[{"tx": 0, "tz": 2}[kind], 3] = value
        T = T @ E
    return T


def _ets(elementary):
    from roboticstoolbox import ET, ETS
    return ETS([{"Rx": ET.Rx, "Rz": ET.Rz, "tx": ET.tx, "tz": ET.tz}[kind](value) for kind, value in elementary])


def _se3(T):
    from spatialmath import SE3
    return SE3(T, check=False)


def pinocchio_model(arm: Arm):
    """A Pinocchio model of the rows: joint i at B_{i−1} A_i in the frame of joint i − 1 (fixed
    rows fold into it), each link's inertia appended to its joint at its frame's placement
    (``appendBodyToJoint`` moves it); G²·I_m as the joint's armature; the last frame an
    operational frame. Returns (model, the last frame's id)."""
    import pinocchio as pin

    def se3(T):
        return pin.SE3(T[:3, :3].copy(), T[:3, 3].copy())

    model = pin.Model()
    parent, pending = 0, arm.base
    armature = []
    for i, (joint, theta, d, a, alpha) in enumerate(arm.rows):
        inertia = pin.Inertia(arm.mass[i], arm.com[i].copy(), arm.inertia[i].copy())
        A, B = _elementary(arm.convention, joint, theta, d, a, alpha)
        if joint == "fixed":
            pending = pending @ _transform(A)
        else:
            kind = pin.JointModelRZ() if joint == "revolute" else pin.JointModelPZ()
            parent = model.addJoint(parent, kind, se3(pending @ _transform(A)), f"joint{i + 1}")
            armature.append(arm.armature[len(armature)])
            pending = _transform(B)
        if parent:
            model.appendBodyToJoint(parent, inertia, se3(pending))
    model.armature = np.array(armature)
    frame = model.addFrame(pin.Frame("end", parent, 0, se3(pending), pin.FrameType.OP_FRAME))
    return model, frame


def pinocchio_values(arm: Arm, q, qd, qdd, gravity, wrench) -> dict:
    """τ (rnea, the wrench as the external force on the last link, and the friction of the file
    added: Pinocchio has none), M (crba, its upper triangle mirrored), C
    (computeCoriolisMatrix) and g (computeGeneralizedGravity)."""
    import pinocchio as pin
    model, frame = pinocchio_model(arm)
    model.gravity = pin.Motion(np.asarray(gravity, dtype=float), np.zeros(3))
    data = model.createData()
    end = model.frames[frame]
    # the environment pushes on the robot with −wrench, at the last frame; in the joint's frame
    fext = [pin.Force.Zero() for _ in range(model.njoints)]
    fext[end.parentJoint] = end.placement.act(pin.Force(-np.asarray(wrench[:3]), -np.asarray(wrench[3:])))
    tau = pin.rnea(model, data, q, qd, qdd, fext) + friction_torques(arm, qd)
    M = pin.crba(model, data, q).copy()
    M = np.triu(M) + np.triu(M, 1).T
    C = pin.computeCoriolisMatrix(model, data, q, qd).copy()
    g = pin.computeGeneralizedGravity(model, data, q).copy()
    return {"tau": tau, "M": M, "C": C, "g": g}


def _lumped(arm: Arm):
    """The rows as a DHRobot takes them: leading fixed rows into the base, trailing ones into
    the tool with their links' inertia lumped into the last moving link; None when a fixed row
    stands between two joints."""
    kinds = [r[0] for r in arm.rows]
    movable = [i for i, k in enumerate(kinds) if k != "fixed"]
    first, last = movable[0], movable[-1]
    if any(kinds[i] == "fixed" for i in range(first, last)):
        return None
    base = arm.base
    for r in arm.rows[:first]:
        base = base @ _transform(_elementary(arm.convention, *r)[0])
    tool, parts = np.eye(4), [(np.eye(4), last)]
    for i in range(last + 1, len(arm.rows)):
        tool = tool @ _transform(_elementary(arm.convention, *arm.rows[i])[0])
        parts.append((tool, i))
    mass = sum(arm.mass[i] for _, i in parts)
    centres = [T[:3, :3] @ arm.com[i] + T[:3, 3] for T, i in parts]
    com = sum(arm.mass[i] * c for (_, i), c in zip(parts, centres)) / mass if mass else np.zeros(3)
    inertia = np.zeros((3, 3))
    for (T, i), c in zip(parts, centres):
        r = c - com
        inertia += T[:3, :3] @ arm.inertia[i] @ T[:3, :3].T + arm.mass[i] * (r @ r * np.eye(3) - np.outer(r, r))
    return movable, base, tool, (mass, com, inertia)


def _motor(arm: Arm, j: int) -> dict:
    """A joint's motor as the toolbox has it: referred to the motor (B/G², Tc/|G|)."""
    G = arm.gear[j]
    return {"Jm": arm.motor_inertia[j], "G": G, "B": arm.viscous[j] / G ** 2, "Tc": arm.coulomb[j] / abs(G)}


def toolbox_dh_model(arm: Arm):
    """A DHRobot of the rows (``RevoluteDH``/``PrismaticDH``, or the MDH links), the inertial
    parameters in the link frames as the toolbox wants them; None if a fixed row stands between
    two joints (a DHRobot has no such link)."""
    import roboticstoolbox as rtb
    lumped = _lumped(arm)
    if lumped is None:
        return None
    movable, base, tool, (mass, com, inertia) = lumped
    standard = arm.convention == "standard"
    links = []
    for j, i in enumerate(movable):
        joint, theta, d, a, alpha = arm.rows[i]
        m, r, I = (mass, com, inertia) if i == movable[-1] else (arm.mass[i], arm.com[i], arm.inertia[i])
        dynamics = {"m": m, "r": r, "I": I, **_motor(arm, j)}
        if joint == "revolute":
            cls = rtb.RevoluteDH if standard else rtb.RevoluteMDH
            links.append(cls(d=d, a=a, alpha=alpha, offset=theta, **dynamics))
        else:
            cls = rtb.PrismaticDH if standard else rtb.PrismaticMDH
            links.append(cls(theta=theta, a=a, alpha=alpha, offset=d, **dynamics))
    return rtb.DHRobot(links, base=_se3(base), tool=_se3(tool))


def toolbox_e_model(arm: Arm):
    """An ERobot of the rows, link by link: a movable row's link ends with its joint (the
    toolbox's rule), so its frame is the joint's, and the row's constant part after the joint
    (B) opens the next link; its inertial parameters are moved into the joint's frame
    (r = B·c, I = R_B I R_Bᵀ). A fixed row is a link without a joint, in the row's own frame.
    The last frame is a massless link ``end``."""
    import roboticstoolbox as rtb
    from roboticstoolbox import ET, ETS
    links, parent, pending = [], None, ETS()
    for i, (joint, theta, d, a, alpha) in enumerate(arm.rows):
        A, B = _elementary(arm.convention, joint, theta, d, a, alpha)
        if joint == "fixed":
            ets = pending * _ets(A)
            m, r, I, motor = arm.mass[i], arm.com[i], arm.inertia[i], {}
        else:
            ets = pending * _ets(A) * (ET.Rz() if joint == "revolute" else ET.tz())
            T = _transform(B)
            R = T[:3, :3]
            m, r, I = arm.mass[i], R @ arm.com[i] + T[:3, 3], R @ arm.inertia[i] @ R.T
            motor = _motor(arm, sum(k != "fixed" for k, *_ in arm.rows[:i]))
        link = rtb.Link(ets, name=f"link{i + 1}", parent=parent, m=m, r=r, I=I, **motor)
        links.append(link)
        parent, pending = link, _ets(B)
    links.append(rtb.Link(pending if len(pending) else ETS(ET.tx(0.0)), name="end", parent=parent))
    return rtb.Robot(links, base=_se3(arm.base))


def toolbox_dh_values(model, q, qd, qdd, gravity, wrench) -> dict:
    """``rne`` (the wrench as ``fext``), ``inertia``, ``coriolis``, ``gravload`` of a DHRobot.
    ``fext`` acts at the last link's frame, not at the tool: the wrench is moved there first."""
    T = model.tool.A
    force = T[:3, :3] @ wrench[:3]
    fext = np.r_[force, T[:3, :3] @ wrench[3:] + np.cross(T[:3, 3], force)]
    return {"tau": lambda: model.rne(q, qd, qdd, gravity=gravity, fext=fext), "M": lambda: model.inertia(q),
            "C": lambda: model.coriolis(q, qd), "g": lambda: model.gravload(q, gravity=gravity)}


def toolbox_e_values(model, q, qd, qdd, gravity, wrench) -> dict:
    """``rne`` (which takes no wrench: ``jacobe`` of the last frame, transposed, times the
    wrench is added), ``inertia``, ``coriolis``, ``gravload`` of an ERobot."""
    return {"tau": lambda: model.rne(q, qd, qdd, gravity=gravity) + model.jacobe(q, end="end").T @ wrench,
            "M": lambda: model.inertia(q), "C": lambda: model.coriolis(q, qd),
            "g": lambda: model.gravload(q, gravity=gravity)}


PEERS = ("pinocchio", "toolbox DHRobot", "toolbox ERobot")
CALLS = {"pinocchio": {"tau": "rnea", "M": "crba", "C": "computeCoriolisMatrix", "g": "computeGeneralizedGravity"},
         "toolbox DHRobot": {"tau": "rne", "M": "inertia", "C": "coriolis", "g": "gravload"},
         "toolbox ERobot": {"tau": "rne", "M": "inertia", "C": "coriolis", "g": "gravload"}}


def installed() -> dict:
    """The peers' versions; a peer that cannot be imported is missing (None)."""
    versions = {}
    for name, module in (("pinocchio", "pinocchio"), ("roboticstoolbox-python", "roboticstoolbox"),
                         ("spatialmath-python", "spatialmath")):
        try:
            versions[name] = __import__(module).__version__
        except ImportError:
            versions[name] = None
    return versions


def peer_calls(peer: str, arm: Arm, versions: dict):
    """For one peer and arm: a function (q, q̇, q̈, gravity, wrench) -> {quantity: thunk}, or the
    reason there is none."""
    if peer == "pinocchio":
        if versions["pinocchio"] is None:
            return "not installed"
        return lambda *state: {k: (lambda v=v: v) for k, v in pinocchio_values(arm, *state).items()}
    if versions["roboticstoolbox-python"] is None:
        return "not installed"
    if peer == "toolbox DHRobot":
        model = toolbox_dh_model(arm)
        if model is None:
            return "no DHRobot: a fixed row between two joints"
        return lambda *state: toolbox_dh_values(model, *state)
    model = toolbox_e_model(arm)
    return lambda *state: toolbox_e_values(model, *state)


# --- why a peer is wrong ------------------------------------------------------------------

def known_cause(peer: str, quantity: str, arm: Arm, raised: str | None) -> str | None:
    """The cause of a peer's error, as found in its source (roboticstoolbox 1.5.0), where the
    arm has what triggers it; None for an error nobody has explained (the script stops)."""
    kinds = [r[0] for r in arm.rows]
    movable = [k for k in kinds if k != "fixed"]
    if peer == "toolbox DHRobot" and movable[0] == "prismatic" and raised is None:
        if arm.convention == "modified":
            return ("ne.c, modified DH, a prismatic first joint: it is given the angular velocity and "
                    "acceleration of a revolute one (ω₁ = ḋ₁ẑ, ω̇₁ = d̈₁ẑ), and the acceleration of frame 1 is "
                    "gravity alone, neither turned into frame 1 nor with the slide's d̈₁ẑ; rne_python is right")
        return ("ne.c, standard DH, a prismatic first joint: gravity is added into the joint-acceleration "
                "vector in place, and only its z entry is reset for the next joints, so gravity across z₀ (a "
                "turned base) leaks into their angular accelerations; only the terms with gravity are wrong; "
                "rne_python is right")
    if peer == "toolbox ERobot" and quantity == "C" and raised and "is not in list" in raised:
        return ("Dynamics.coriolis calls rne on nofriction()'s copy of the robot, whose links keep their "
                "parents in the original robot: links.index(parent) raises for every ERobot of two links or more")
    if peer == "toolbox ERobot" and raised is None:
        first = kinds.index(movable[0])
        between = any(k == "fixed" for k in kinds[first:len(kinds) - kinds[::-1].index(movable[-1])])
        if between:
            return ("Robot.rne (ERobot): a joint whose parent is a link without a joint is moved by its own "
                    "link's ETS alone; the fixed links' transforms between it and the joint before are left out "
                    "of the velocities, accelerations and forces it passes on")
        if first > 0:
            return ("Robot.rne (ERobot): gravity is turned into the first joint's frame by that link's own ETS "
                    "alone, not through the fixed links before it (only the terms with gravity are wrong)")
    return None


# --- the reference file -------------------------------------------------------------------

def random_states(name: str, arm: Arm, wrench=True) -> list:
    """Seeded (q, q̇, q̈, wrench): angles in (−π, π], slides in (−0.5, 0.5) m, rates in
    (−2, 2), accelerations in (−4, 4), a wrench of up to 5 N and 1 N·m per axis."""
    rng = np.random.default_rng([SEED, zlib.crc32(name.encode())])
    kinds = [r[0] for r in arm.rows if r[0] != "fixed"]
    states = []
    for _ in range(CASES):
        q = np.array([rng.uniform(-math.pi, math.pi) if k == "revolute" else rng.uniform(-0.5, 0.5) for k in kinds])
        qd, qdd = rng.uniform(-2, 2, arm.n), rng.uniform(-4, 4, arm.n)
        w = rng.uniform(-1, 1, 6) * [5, 5, 5, 1, 1, 1] if wrench else np.zeros(6)
        states.append((q, qd, qdd, w))
    return states


def route_values(arm: Arm, state, gravity) -> tuple[dict, dict]:
    """Route 1's and route 2's τ, M, C, g at one state."""
    q, qd, qdd, w = state
    one = {"tau": inverse_dynamics(arm, q, qd, qdd, gravity, w), "M": mass_matrix(arm, q),
           "C": coriolis_matrix(arm, q, qd), "g": gravity_torques(arm, q, gravity)}
    two = {"tau": lagrange_torques(arm, q, qd, qdd, gravity, w), "M": lagrange_mass_matrix(arm, q),
           "C": lagrange_coriolis(arm, q, qd), "g": lagrange_gravity(arm, q, gravity)}
    return one, two


def _message(error: Exception) -> str:
    """The error's type and message; a link the toolbox prints whole is named only."""
    text = re.sub(r'Link\(\[.*?name = "(\w+)".*\) is not in list', r'Link(name = "\1", …) is not in list', str(error))
    return f"{type(error).__name__}: {text}"


def arm_reference(name: str, entry: dict, versions: dict, states=None) -> tuple[dict, list]:
    """(the arm's entry of the file, its disagreements)."""
    arm = Arm.from_json(entry)
    gravity = np.asarray(entry.get("gravity", GRAVITY), dtype=float)
    states = states or random_states(name, arm, wrench=not name.startswith("craig"))
    routes = [route_values(arm, state, gravity) for state in states]
    agreement = {"routes": {k: max(relative(two[k], one[k]) for one, two in routes) for k in QUANTITIES}}
    if max(agreement["routes"].values()) > ROUTES:
        raise SystemExit(f"{name}: the two routes differ: {agreement['routes']}")
    frozen = {k: [one[k] for one, _ in routes] for k in QUANTITIES}
    frozen_from = dict.fromkeys(QUANTITIES, "routes")
    disagreements = []
    for peer in PEERS:
        calls = peer_calls(peer, arm, versions)
        if isinstance(calls, str):
            agreement[peer] = calls
            continue
        record = {}
        for quantity in QUANTITIES:
            got, raised = [], None
            for state in states:
                try:
                    got.append(np.asarray(calls(*state[:3], gravity, state[3])[quantity](), dtype=float))
                except Exception as error:          # a peer that raises is recorded, not trusted
                    raised = _message(error)
                    break
            error = None if raised else max(relative(v, one[quantity]) for v, (one, _) in zip(got, routes))
            record[quantity] = raised or error
            if raised is None and error <= AGREE:
                if frozen_from[quantity] == "routes":
                    frozen[quantity], frozen_from[quantity] = got, peer
                continue
            cause = known_cause(peer, quantity, arm, raised)
            if cause is None:
                raise SystemExit(f"{name}: {peer} {CALLS[peer][quantity]} disagrees ({raised or error}) "
                                 "and nothing explains it")
            disagreements.append({"case": name, "quantity": quantity, "peer": peer, "call": CALLS[peer][quantity],
                                  "max_relative_error": error, "raises": raised, "cause": cause,
                                  "values": None if raised else [v.tolist() for v in got]})
        agreement[peer] = record
    every_peer = all(agreement[p] != "not installed" for p in PEERS)
    if every_peer and "routes" in frozen_from.values():
        missing = [k for k, v in frozen_from.items() if v == "routes"]
        raise SystemExit(f"{name}: no peer agrees with the routes on {missing}")
    arm_entry = {k: v for k, v in entry.items() if k not in ("rows", "gravity")}
    arm_entry.update(rows=entry["rows"], gravity=gravity.tolist(),
                     gravity_in_frame_0=(arm.base[:3, :3].T @ gravity).tolist(),
                     agreement=agreement, frozen_from=frozen_from,
                     cases=[{"q": q.tolist(), "qd": qd.tolist(), "qdd": qdd.tolist(), "wrench": w.tolist(),
                             **{k: frozen[k][i].tolist() for k in QUANTITIES}}
                            for i, (q, qd, qdd, w) in enumerate(states)])
    return arm_entry, disagreements


def craig_check(entry: dict) -> float:
    """The frozen values of a Craig arm against his closed forms (largest relative difference)."""
    p = entry["parameters"]
    worst = 0.0
    for case in entry["cases"]:
        closed = craig_closed_form(p["l1"], p["l2"], p["m1"], p["m2"], p["g"], case["q"], case["qd"], case["qdd"])
        worst = max([worst] + [relative(case[k], closed[k]) for k in QUANTITIES])
    return worst


def puma_states(standard_states, relation) -> list:
    """The standard PUMA's states in Craig's table: q − offset, the wrench moved into Craig's
    frame 6 (f' = Rᵀf, n' = Rᵀ(n − p × f) for Craig's frame 6 at (R, p) in Corke's)."""
    X = np.array(relation["frame_6"])
    R, p = X[:3, :3], X[:3, 3]
    return [(q - PUMA_OFFSET, qd, qdd, np.r_[R.T @ w[:3], R.T @ (w[3:] - np.cross(p, w[:3]))])
            for q, qd, qdd, w in standard_states]


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--output", type=Path, default=OUTPUT)
    args = parser.parse_args(argv)
    versions = installed()
    table = arms(toolbox=versions["roboticstoolbox-python"] is not None)
    entries, disagreements = {}, []
    for name, entry in table.items():
        states = None
        if name == "puma560_craig":
            states = puma_states(random_states("puma560", Arm.from_json(table["puma560"])), entry["relation"])
        entries[name], found = arm_reference(name, entry, versions, states)
        disagreements += found
        print(f"  {name:34s} n = {Arm.from_json(entry).n}: frozen from "
              + ", ".join(f"{k} {v}" for k, v in entries[name]["frozen_from"].items())
              + (f"; {len(found)} disagreements" if found else ""))
    for name in ("craig_two_link", "craig_two_link_standard"):
        entries[name]["closed_form"] = {"source": "Craig, Introduction to Robotics, 3rd ed., Example 6.6",
                                        "max_relative_difference": craig_check(entries[name])}
        if entries[name]["closed_form"]["max_relative_difference"] > AGREE:
            raise SystemExit(f"{name}: the closed forms do not hold")
    if "puma560" in entries:
        same = max(relative(a[k], b[k]) for a, b in zip(entries["puma560"]["cases"], entries["puma560_craig"]["cases"])
                   for k in QUANTITIES)
        if same > AGREE:
            raise SystemExit(f"the PUMA in Craig's table is not the toolbox's PUMA ({same:.3g})")
        entries["puma560_craig"]["relation"]["max_relative_difference"] = same
    reference = {
        "generator": "tools/make_dynamics_reference.py",
        "versions": {**versions, "numpy": np.__version__, "python": platform.python_version()},
        "missing_peers": [p for p, v in (("pinocchio", versions["pinocchio"]),
                                          ("roboticstoolbox-python", versions["roboticstoolbox-python"])) if v is None],
        "seed": SEED,
        "tolerances": {"peer_against_routes": AGREE, "route_2_against_route_1": ROUTES},
        "conventions": {
            "document": "docs/dynamics-reference.md",
            "rows": "joint, theta, d, a, alpha (radians, metres); the joint variable is added to theta "
                    "(revolute) or d (prismatic)",
            "link": "mass (kg), com (m, frame i), inertia {xx, yy, zz, xy, yz, xz}: the tensor about the centre "
                    "of mass in frame i's axes, its own entries (xy = -integral of x*y dm)",
            "motor": "motor_inertia I_m, gear_ratio G, friction {viscous B, coulomb Tc or [Tc+, Tc-]} on the joint's "
                     "side: tau += G^2 I_m qdd + B qd + Tc sign(qd)",
            "gravity": "the gravitational acceleration in the world; gravity_in_frame_0 = base_rotation^T gravity",
            "wrench": "(fx, fy, fz, nx, ny, nz) the robot exerts on its environment at the last frame's origin, "
                      "in its axes",
            "tau": "what the actuators apply: M qdd + C qd + g + friction + J_n^T wrench",
            "C": "the Christoffel matrix: C_kj = sum_i c_ijk qd_i, c_ijk = (dM_kj/dq_i + dM_ki/dq_j - dM_ij/dq_k)/2",
            "relative_error": "max |peer - reference| / max |reference| over a quantity, the largest over the cases",
        },
        "arms": entries,
        "disagreements": disagreements,
    }
    args.output.parent.mkdir(parents=True, exist_ok=True)
    args.output.write_text(json.dumps(reference, indent=1) + "\n", encoding="utf-8")
    shown = args.output.resolve()
    shown = shown.relative_to(ROOT) if shown.is_relative_to(ROOT) else shown
    print(f"wrote {shown}: {len(entries)} arms, {sum(len(e['cases']) for e in entries.values())} states, "
          f"{len(disagreements)} disagreements")
    for d in disagreements:
        error = d["raises"] or f"{d['max_relative_error']:.3g}"
        print(f"  {d['case']:34s} {d['quantity']:4s} {d['peer']} {d['call']}: {error}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
