"""Robotics Toolbox for Python models in and out: a ``DHRobot`` as a kinsolve robot, and back.

Needs ``roboticstoolbox-python`` (``pip install 'kinsolve[rtb]'``).  :func:`from_rtb` writes the
toolbox's DH table as the fields of a ``robots.yaml`` entry and reads them with the same validating
reader (:func:`kinsolve.api.loading.robot_from_dict`): standard (``DHRobot``) or modified
(``mdh``) rows, revolute or prismatic; a joint's ``offset`` and ``flip`` become its field
``±q + offset``; angles that are multiples of 15° are written exactly (``pi/2``), others in
radians; joint limits (``qlim``) are not part of a kinsolve robot and are left out.  A ``base``
transform becomes a fixed first row where it is one row of the convention, and is refused otherwise
(kinsolve's frame 0 is the base, and the toolbox's joint 1 is then row 2); a ``tool``
transform is kept as the robot's ``tool`` -- the ``tool:`` field of a problem, relative to the last
frame, to pass on: ``kinsolve.jacobian(arm, tool=arm.tool)``.  :func:`to_rtb` builds the toolbox's
model of a kinsolve robot whose rows are numbers once its parameters are put in (a fixed first row
its base, the robot's ``tool`` its tool).
"""
from __future__ import annotations

import math
from typing import Any

from ..errors import InputError
from .loading import PYTHON, Robot, robot_from_dict

SOURCE = "<rtb>"
EXACT = 1e-12           # how close a number must be to a multiple of 15° (or a whole number) to be written so


def _needs():
    try:
        import roboticstoolbox
    except ImportError:
        raise InputError("the Robotics Toolbox is not installed: pip install 'kinsolve[rtb]' "
                         "(roboticstoolbox-python)", file=SOURCE) from None
    return roboticstoolbox


def angle_text(x: float):
    """An angle in radians as a file writes it: a multiple of pi/12 exactly, else ``'<x> rad'``.

    >>> angle_text(math.pi / 2), angle_text(-math.pi), angle_text(0.0), angle_text(0.3)
    ('pi/2', '-pi', 0, '0.3 rad')
    """
    k = round(x / (math.pi / 12))
    if abs(x - k * math.pi / 12) > EXACT:
        return f"{x!r} rad"
    if k == 0:
        return 0
    g = math.gcd(k, 12)
    num, den = k // g, 12 // g
    text = ("-" if num < 0 else "") + ("pi" if abs(num) == 1 else f"{abs(num)}*pi")
    return text + (f"/{den}" if den != 1 else "")


def length(x: float):
    """A length as a file writes it: a whole number as an integer, else the float."""
    return int(round(x)) if abs(x - round(x)) <= EXACT else float(x)


def _is_identity(T) -> bool:
    import numpy as np
    return bool(np.allclose(np.asarray(T.A if hasattr(T, "A") else T, dtype=float), np.eye(4), atol=EXACT))


def _row(i: int, link) -> dict:
    """One toolbox link as a DH row of a robots.yaml entry."""
    sign = "-" if getattr(link, "isflip", False) else ""
    if link.isprismatic:
        q = f"{sign}d{i}"
        offset = length(link.offset)
        d = q if offset == 0 else f"{q} + {offset!r}"
        return {"joint": "prismatic", "theta": angle_text(link.theta), "d": d, "a": length(link.a),
                "alpha": angle_text(link.alpha)}
    q = f"{sign}theta{i}"
    offset = angle_text(link.offset)
    theta = q if offset == 0 else f"{q} + {offset}"
    return {"joint": "revolute", "theta": theta, "d": length(link.d), "a": length(link.a),
            "alpha": angle_text(link.alpha)}


def from_rtb(model, name: str | None = None) -> Robot:
    """The kinsolve robot of a toolbox ``DHRobot`` (see the module); ``name``: its name (default the
    model's, as a word).  Only the model's attributes are read (``mdh``, ``base``, ``tool``, ``links``
    with ``theta``, ``d``, ``a``, ``alpha``, ``offset``, ``isprismatic``, ``isflip``), so a model written
    down as data is read too."""
    import re
    where = f"{SOURCE} {getattr(model, 'name', '')}".strip()
    if not hasattr(model, "links") or not hasattr(model, "mdh"):
        raise InputError(f"expected a Robotics Toolbox DHRobot, got {type(model).__name__}", file=where)
    rows = []
    if not _is_identity(model.base):
        base = base_row(model.base, bool(model.mdh))
        if base is None:
            raise InputError("the model's base transform is not one DH row of its convention (" +
                             ("modified: Rx(α)·Tx(a)·Rz(θ)·Tz(d)" if model.mdh else "standard: Rz(θ)·Tz(d)·Tx(a)·Rx(α)")
                             + "), so kinsolve cannot represent it exactly: set model.base to the identity (the "
                             "results are then in the toolbox's base frame) or to such a transform", file=where,
                             field="base")
        rows.append(base)
    for link in model.links:
        if not getattr(link, "isjoint", True):
            raise InputError(f"link {len(rows) + 1} is not a joint; kinsolve reads DH joints only", file=where,
                             field="links")
        rows.append(_row(len(rows) + 1, link))
    title = getattr(model, "name", "") or "rtb"
    word = name or re.sub(r"\W", "_", title).strip("_") or "rtb"
    if not word[0].isalpha():
        word = "rtb_" + word
    data: dict[str, Any] = {"convention": "modified" if model.mdh else "standard", "links": rows, "title": title}
    manufacturer = getattr(model, "manufacturer", "")
    if manufacturer:
        data["source"] = f"Robotics Toolbox for Python: {manufacturer} {title}"
    arm = robot_from_dict(data, word)
    tool = None if _is_identity(model.tool) else _tool(model.tool, arm.model.n)
    return Robot(arm.model, PYTHON, tool)


def base_row(T, modified: bool) -> dict | None:
    """A base transform as a fixed first row of the convention, where it is one (else None): standard
    Rz(θ)·Tz(d)·Tx(a)·Rx(α) has its x axis in the base's xy plane, modified Rx(α)·Tx(a)·Rz(θ)·Tz(d) its z
    axis in the base's yz plane, and the origin where those leave it."""
    import numpy as np
    A = np.asarray(T.A if hasattr(T, "A") else T, dtype=float)
    R, p = A[:3, :3], A[:3, 3]
    if modified:
        alpha, theta = math.atan2(-R[1, 2], R[2, 2]), math.atan2(-R[0, 1], R[0, 0])
        a, d = p[0], float(p @ R[:, 2])
    else:
        theta, alpha = math.atan2(R[1, 0], R[0, 0]), math.atan2(R[2, 1], R[2, 2])
        a, d = float(p @ R[:, 0]), p[2]
    row = {"joint": "fixed", "theta": angle_text(theta), "d": length(d), "a": length(a), "alpha": angle_text(alpha)}
    return row if np.allclose(_dh(theta, d, a, alpha, modified), A, atol=1e-9) else None


def _dh(theta: float, d: float, a: float, alpha: float, modified: bool):
    """A DH row's transform, in numbers: the definition of each convention (to check a decomposition)."""
    import numpy as np
    ct, st, ca, sa = math.cos(theta), math.sin(theta), math.cos(alpha), math.sin(alpha)
    rz = np.array([[ct, -st, 0, 0], [st, ct, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1.0]])
    rx = np.array([[1, 0, 0, 0], [0, ca, -sa, 0], [0, sa, ca, 0], [0, 0, 0, 1.0]])
    tz, tx = np.eye(4), np.eye(4)
    tz[2, 3], tx[0, 3] = d, a
    return rx @ tx @ rz @ tz if modified else rz @ tz @ tx @ rx


def _tool(T, n: int) -> dict:
    """A tool transform relative to the last frame as a problem's ``tool:`` field."""
    import numpy as np
    A = np.asarray(T.A if hasattr(T, "A") else T, dtype=float)
    return {"frame": n, "position": [length(x) for x in A[:3, 3]],
            "rotation": [[length(x) for x in row] for row in A[:3, :3]]}


def _numbers(row, values: dict, i: int) -> dict:
    """A fixed row's fields as floats."""
    out = {}
    for name in ("theta", "d", "a", "alpha"):
        value = getattr(row, name).xreplace(values)
        if value.free_symbols:
            missing = ", ".join(sorted(s.name for s in value.free_symbols))
            raise InputError(f"row {i}'s {name} needs a value for {missing}", file=SOURCE, field=f"links[{i}]")
        out[name] = float(value)
    return out


def to_rtb(robot: Robot, **parameters):
    """The toolbox ``DHRobot`` of a kinsolve robot: each row's fields must be numbers once the robot's
    parameters (and ``parameters`` given here) are put in; a joint field ``±q + c`` becomes ``flip``
    and ``offset``.  A fixed row has no toolbox link and is refused, as is a rate scale other than ±1."""
    import sympy
    rtb = _needs()
    model = robot.model if isinstance(robot, Robot) else robot
    values = {**model.constant_values, **dict(model.parameters),
              **{s: sympy.sympify(v) for s in model.symbols for k, v in parameters.items() if s.name == k}}
    modified = model.convention.name == "modified"
    links, base = [], None
    for i, (row, link) in enumerate(zip(model.rows, model.links), start=1):
        where = dict(file=SOURCE, field=f"links[{i}]")
        if link.q is None and i == 1:
            base = _numbers(row, values, i)
            continue
        if link.q is None:
            raise InputError(f"row {i} is fixed; the toolbox's DH links are joints (a fixed first row is its "
                             "base): fold it into a neighbour", **where)
        own = "theta" if link.revolute else "d"
        k = link.rate_scale
        if k not in (1, -1):
            raise InputError(f"row {i}'s {own} is {getattr(row, own)}: the toolbox has a flip (k = -1), "
                             "no other rate scale", **where)
        fields = {}
        for name in ("theta", "d", "a", "alpha"):
            value = getattr(row, name).xreplace(values)
            if name == own:
                value = (value - k * link.q).xreplace(values)
            if value.free_symbols:
                missing = ", ".join(sorted(s.name for s in value.free_symbols))
                raise InputError(f"row {i}'s {name} needs a value for {missing}: give it as a parameter "
                                 f"(to_rtb(robot, {missing.split(', ')[0]}=...))", **where)
            fields[name] = float(value)
        flip = k == -1
        kind = ("Revolute" if link.revolute else "Prismatic") + ("MDH" if modified else "DH")
        offset = fields.pop(own)
        links.append(getattr(rtb, kind)(**fields, offset=offset, flip=flip))
    out = rtb.DHRobot(links, name=model.name)
    if base is not None:
        from spatialmath import SE3
        out.base = SE3(_dh(base["theta"], base["d"], base["a"], base["alpha"], modified), check=False)
    tool = getattr(robot, "tool", None)
    if tool:
        import numpy as np
        from spatialmath import SE3
        A = np.eye(4)
        A[:3, :3] = np.asarray(tool.get("rotation", np.eye(3)), dtype=float)
        A[:3, 3] = np.asarray(tool["position"], dtype=float)
        out.tool = SE3(A, check=False)
    return out
