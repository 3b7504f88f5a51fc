"""Reference values for the robot library, computed with Peter Corke's Robotics Toolbox for Python.

Writes ``tests/data/reference.json``: for every robot of the library in ``kinsolve/library/robots.yaml``, at
seeded random joint configurations, the toolbox's forward kinematics ``fkine`` (4x4),
its Jacobians ``jacob0`` (base frame) and ``jacobe`` (end frame), and the joint torques
``jacobe(q).T @ w`` for a wrench ``w`` in the end frame; and, for every Jacobian problem in
``problems/robots/``, ``jacob0`` (frame 0) or ``jacobe`` (the end frame) at the problem's
configuration (the answer keys).
``tests/test_reference.py`` checks kinsolve against the file without the toolbox.

The toolbox is a development tool here, not a dependency of kinsolve. Run, from the
repository root, in a virtual environment of its own:

    python3 -m venv /tmp/rtbvenv
    /tmp/rtbvenv/bin/pip install roboticstoolbox-python numpy pyyaml
    /tmp/rtbvenv/bin/python tools/make_reference.py            # writes tests/data/reference.json
    /tmp/rtbvenv/bin/python tools/make_reference.py --keys     # also prints the answer keys

The script does not import kinsolve. It reads the DH tables from ``kinsolve/library/robots.yaml`` itself
(``yaml.safe_load`` and a small evaluator for the numbers, degrees and parameter names the
table uses) and builds toolbox models from the same numbers: ``RevoluteDH``/``PrismaticDH``
links for the standard convention, ``RevoluteMDH``/``PrismaticMDH`` for the modified one,
constant angles and offsets as the links' ``offset``/``theta``/``d``, a trailing ``fixed``
row as the model's ``tool``. Then it checks each model against the toolbox's own model of
the robot where the toolbox has one (``models.DH.Stanford``, ``Cobra600``, ``UR5``,
``Panda``, ``Planar3``, ``Puma560``; the URDF model ``models.URDF.LBR`` for the iiwa) and
records the differences: a table that does not describe the toolbox's robot fails here.

Conventions (the toolbox's and kinsolve's agree; the script asserts the first two):

* Jacobian rows are (vx, vy, vz, wx, wy, wz): translational velocity of the end-frame
  origin, then angular velocity; ``jacob0`` in base axes, ``jacobe`` in end-frame axes.
* ``tau = jacobe(q).T @ w`` with ``w = (fx, fy, fz, nx, ny, nz)`` at the end-frame origin in
  end-frame axes, the wrench the robot exerts on its environment: the torques the joints
  supply to hold it (a force along the axis for a prismatic joint). Where the toolbox's own
  model carries dynamics, ``rne(q, 0, 0, gravity=0, fext=w)`` gives the same numbers.
"""
from __future__ import annotations

import argparse
import ast
import json
import math
import operator
import platform
import re
import sys
import zlib
from fractions import Fraction
from pathlib import Path

import numpy as np
import yaml

ROOT = Path(__file__).resolve().parent.parent
OUTPUT = ROOT / "tests" / "data" / "reference.json"
SEED = 20240607
CASES = 5
LIBRARY = ("puma560", "stanford", "scara", "ur5", "iiwa14", "panda", "planar_3r")
# parameters for robots whose table leaves lengths symbolic without numbers (unequal on purpose)
PARAMETERS = {"planar_3r": {"a1": "1", "a2": "0.8", "a3": "0.5"}}
AGREE = 1e-12          # the built model against the toolbox's own model (same numbers)


# --- the table's numbers ------------------------------------------------------------------

_BINARY = {ast.Add: operator.add, ast.Sub: operator.sub, ast.Mult: operator.mul, ast.Div: operator.truediv,
           ast.Pow: operator.pow}


def evaluate(text, names: dict) -> float:
    """A number of the table: ``0.4318``, ``-90 deg``, ``pi/2``, ``a2`` or sums of those."""
    if isinstance(text, (int, float)):
        return float(text)
    source = str(text).replace("°", " deg").replace("π", "pi")
    source = re.sub(r"(?<![A-Za-z_])deg(?![A-Za-z_0-9])", "*(pi/180)", source)
    source = re.sub(r"(?<![A-Za-z_])rad(?![A-Za-z_0-9])", "", source)

    def value(node):
        if isinstance(node, ast.Expression):
            return value(node.body)
        if isinstance(node, ast.Constant) and isinstance(node.value, (int, float)):
            return float(node.value)
        if isinstance(node, ast.Name):
            if node.id == "pi":
                return math.pi
            return names[node.id]
        if isinstance(node, ast.UnaryOp) and isinstance(node.op, (ast.USub, ast.UAdd)):
            return -value(node.operand) if isinstance(node.op, ast.USub) else value(node.operand)
        if isinstance(node, ast.BinOp) and type(node.op) in _BINARY:
            return _BINARY[type(node.op)](value(node.left), value(node.right))
        if isinstance(node, ast.Call) and isinstance(node.func, ast.Name) and node.func.id == "sqrt":
            return math.sqrt(value(node.args[0]))
        raise ValueError(f"cannot read {text!r}")

    return value(ast.parse(source.strip(), mode="eval"))


def exact(text) -> str:
    """A parameter as the decimal text kinsolve reads exactly (``0.4318``); refuses anything else."""
    Fraction(str(text))
    return str(text)


def read_robot(name: str, spec: dict, parameters: dict[str, str]):
    """Rows as (joint, theta, d, a, alpha) floats with the joint variable's field as its offset."""
    names = {k: float(Fraction(v)) for k, v in parameters.items()}
    rows = []
    for i, row in enumerate(spec["links"], start=1):
        joint = row["joint"]
        q = {"revolute": f"theta{i}", "prismatic": f"d{i}"}.get(joint)
        fields = {}
        for field in ("theta", "d", "a", "alpha"):
            fields[field] = evaluate(row[field], {**names, **({q: 0.0} if q else {})})
            if q and field == {"revolute": "theta", "prismatic": "d"}[joint]:
                # the toolbox adds the joint value to a constant offset: the field must be q + offset
                slope = evaluate(row[field], {**names, q: 1.0}) - fields[field]
                if abs(slope - 1) > 1e-12:
                    raise SystemExit(f"{name}: row {i}: {row[field]!r} is not {q} plus a constant")
        rows.append((joint, fields["theta"], fields["d"], fields["a"], fields["alpha"]))
    return rows


# --- toolbox models -----------------------------------------------------------------------

def build_model(name: str, convention: str, rows):
    """A DHRobot from the rows; a trailing fixed row becomes the tool."""
    import roboticstoolbox as rtb
    from spatialmath import SE3
    standard = convention == "standard"
    links, tool = [], SE3()
    for k, (joint, theta, d, a, alpha) in enumerate(rows):
        if joint == "fixed":
            if k != len(rows) - 1:
                raise SystemExit(f"{name}: a fixed row inside the chain has no toolbox link")
            T = (SE3.Rz(theta) * SE3.Tz(d) * SE3.Tx(a) * SE3.Rx(alpha)) if standard else \
                (SE3.Rx(alpha) * SE3.Tx(a) * SE3.Rz(theta) * SE3.Tz(d))
            tool = T
        elif joint == "revolute":
            cls = rtb.RevoluteDH if standard else rtb.RevoluteMDH
            links.append(cls(d=d, a=a, alpha=alpha, offset=theta))
        else:
            cls = rtb.PrismaticDH if standard else rtb.PrismaticMDH
            links.append(cls(theta=theta, a=a, alpha=alpha, offset=d))
    return rtb.DHRobot(links, name=name, tool=tool)


def _difference(a, b) -> float:
    return float(np.abs(np.asarray(a) - np.asarray(b)).max())


def stock_checks(name: str, model, rows_for, configurations) -> dict:
    """The built model against the toolbox's own model of the robot; raises when they differ."""
    import roboticstoolbox as rtb
    from spatialmath import SE3
    DH = rtb.models.DH

    def same_model(stock, built, what):
        diff = 0.0
        for q in configurations:
            diff = max(diff, _difference(stock.fkine(q).A, built.fkine(q).A),
                       _difference(stock.jacob0(q), built.jacob0(q)), _difference(stock.jacobe(q), built.jacobe(q)))
        if diff > AGREE:
            raise SystemExit(f"{name}: the table differs from {what} by {diff:.3g}")
        return {"model": what, "compared": "fkine, jacob0, jacobe at the configurations",
                "max_difference": diff}

    if name in ("stanford", "scara", "ur5"):
        stock = {"stanford": DH.Stanford, "scara": DH.Cobra600, "ur5": DH.UR5}[name]()
        return same_model(stock, model, f"models.DH.{type(stock).__name__}")
    if name == "panda":
        stock = DH.Panda()
        stock.tool = SE3()   # the toolbox's hand; kinsolve's end frame is the flange (frame 8)
        return same_model(stock, model, "models.DH.Panda without its tool (the hand)")
    if name == "planar_3r":
        unit = build_model(name, "standard", rows_for({"a1": "1", "a2": "1", "a3": "1"}))
        check = same_model(DH.Planar3(), unit, "models.DH.Planar3")
        check["compared"] += ", with a1 = a2 = a3 = 1 as in the toolbox's model"
        return check
    if name == "puma560":
        # The toolbox's Puma560 is the same arm in Corke's standard-DH frames, with a pedestal:
        # Puma560.fkine(q + (0, 180 deg, 0, 0, 0, 0)) = Tz(26.45 in) Rz(180 deg) 0T6(q)
        stock = DH.Puma560()
        base = SE3.Tz(stock.links[0].d) * SE3.Rz(math.pi)
        offset = np.array([0, math.pi, 0, 0, 0, 0])
        diff = 0.0
        for q in configurations:
            diff = max(diff, _difference(stock.fkine(q + offset).A, (base * model.fkine(q)).A),
                       _difference(stock.jacobe(q + offset), model.jacobe(q)))
        if diff > AGREE:
            raise SystemExit(f"{name}: Craig's table is not the toolbox's Puma560 ({diff:.3g})")
        return {"model": "models.DH.Puma560 (standard DH, Corke and Armstrong-Helouvry 1994)",
                "compared": "Puma560.fkine(q + (0, 180 deg, 0, 0, 0, 0)) = Tz(0.67183) Rz(180 deg) 0T6(q), "
                            "and jacobe at those angles equals the table's jacobe(q)",
                "max_difference": diff}
    if name == "iiwa14":
        # The URDF has x offsets of -/+0.4362 mm at joints 2 and 4 that the DH table leaves out.
        stock = rtb.models.URDF.LBR()
        position = rotation = 0.0
        for q in configurations:
            A, B = stock.fkine(q, end="tool0").A, model.fkine(q).A
            position = max(position, _difference(A[:3, 3], B[:3, 3]))
            rotation = max(rotation, _difference(A[:3, :3], B[:3, :3]))
        if rotation > AGREE or position > 1e-3:
            raise SystemExit(f"{name}: the table is not the URDF's arm (rotation {rotation:.3g}, "
                             f"position {position:.3g} m)")
        return {"model": "models.URDF.LBR (kuka_lbr_iiwa_14_r820.xacro), frame tool0",
                "compared": "fkine at the configurations: rotations, and positions (the URDF's "
                            "0.4362 mm offsets at joints 2 and 4 are not in the DH table)",
                "max_rotation_difference": rotation, "max_position_difference_m": position}
    raise SystemExit(f"{name}: no toolbox model to check the table against")


def rne_check(name: str, configurations, wrenches, torques) -> dict | None:
    """rne with the wrench as fext (no gravity, at rest) on the toolbox's model with dynamics."""
    import roboticstoolbox as rtb
    from spatialmath import SE3
    factory = {"stanford": rtb.models.DH.Stanford, "ur5": rtb.models.DH.UR5, "panda": rtb.models.DH.Panda}.get(name)
    if factory is None:
        return None
    stock = factory()
    stock.tool = SE3()
    diff = 0.0
    for q, w, tau in zip(configurations, wrenches, torques):
        zero = np.zeros(stock.n)
        diff = max(diff, _difference(stock.rne(q, zero, zero, gravity=[0, 0, 0], fext=w), tau))
    if diff > 1e-9:
        raise SystemExit(f"{name}: rne(fext=w) differs from jacobe(q).T @ w by {diff:.3g}")
    return {"model": f"models.DH.{type(stock).__name__}", "max_difference": diff}


# --- the reference file -------------------------------------------------------------------

def configurations_for(name: str, rows, rng) -> list[np.ndarray]:
    import roboticstoolbox as rtb
    limits = {"stanford": rtb.models.DH.Stanford, "scara": rtb.models.DH.Cobra600}
    prismatic = {}
    if name in limits:
        stock = limits[name]()
        prismatic = {j: tuple(stock.qlim[:, j]) for j, link in enumerate(stock.links) if link.isprismatic}
    joints = [r for r in rows if r[0] != "fixed"]
    result = []
    for _ in range(CASES):
        q = []
        for j, row in enumerate(joints):
            if row[0] == "revolute":
                q.append(rng.uniform(-math.pi, math.pi))
            else:
                low, high = prismatic.get(j, (0.1, 0.5))
                q.append(rng.uniform(low, high))
        result.append(np.array(q))
    return result


def check_rows(model, q, T, J0, Je, h=1e-6) -> None:
    """The toolbox's rows are (v, w): v the end-frame origin's velocity, w the angular velocity
    (central differences of fkine); jacobe is jacob0 in end-frame axes."""
    for j in range(len(q)):
        dq = np.zeros(len(q))
        dq[j] = h
        Tp, Tm = model.fkine(q + dq).A, model.fkine(q - dq).A
        v = (Tp[:3, 3] - Tm[:3, 3]) / (2 * h)
        W = (Tp[:3, :3] - Tm[:3, :3]) / (2 * h) @ T[:3, :3].T
        w = np.array([W[2, 1] - W[1, 2], W[0, 2] - W[2, 0], W[1, 0] - W[0, 1]]) / 2
        if not np.allclose(np.r_[v, w], J0[:, j], atol=1e-7):
            raise SystemExit(f"{model.name}: jacob0 column {j + 1} is not (v, w) of fkine")
    R = T[:3, :3]
    if not np.allclose(np.vstack([R @ Je[:3], R @ Je[3:]]), J0, atol=1e-12):
        raise SystemExit(f"{model.name}: jacob0 is not jacobe in base axes")


def matrix(M) -> list:
    return np.asarray(M, dtype=float).tolist()


def robot_reference(name: str, spec: dict) -> dict:
    rng = np.random.default_rng([SEED, zlib.crc32(name.encode())])
    parameters = {k: exact(v) for k, v in (spec.get("parameters") or {}).items()}
    parameters.update(PARAMETERS.get(name, {}))

    def rows_for(values):
        return read_robot(name, spec, values)

    rows = rows_for(parameters)
    model = build_model(name, spec["convention"], rows)
    configurations = configurations_for(name, rows, rng)
    cases, wrenches, torques = [], [], []
    for q in configurations:
        w = rng.uniform(-1, 1, 6)
        T, J0, Je = model.fkine(q).A, model.jacob0(q), model.jacobe(q)
        check_rows(model, q, T, J0, Je)
        tau = Je.T @ w
        wrenches.append(w)
        torques.append(tau)
        cases.append({"q": q.tolist(), "fkine": matrix(T), "jacob0": matrix(J0), "jacobe": matrix(Je),
                      "wrench": w.tolist(), "tau": tau.tolist()})
    entry = {
        "title": spec.get("title", name),
        "convention": spec["convention"],
        "toolbox_model": "DHRobot of " + ("RevoluteDH/PrismaticDH" if spec["convention"] == "standard"
                                          else "RevoluteMDH/PrismaticMDH") + " links from the table"
                         + (", the fixed row as its tool" if rows[-1][0] == "fixed" else ""),
        "parameters": parameters,
        "joints": [f"theta{i}" if r[0] == "revolute" else f"d{i}"
                   for i, r in enumerate(rows, start=1) if r[0] != "fixed"],
        "end_frame": len(rows),
        "stock_model": stock_checks(name, model, rows_for, configurations),
        "cases": cases,
    }
    rne = rne_check(name, configurations, wrenches, torques)
    if rne:
        entry["rne_check"] = rne
    if name == "panda":
        entry["hand"] = panda_hand(configurations)
    return entry


def panda_hand(configurations) -> dict:
    """The toolbox's Panda with its tool (the hand): kinsolve gives it as a tool of frame 8."""
    import roboticstoolbox as rtb
    stock = rtb.models.DH.Panda()
    tool = stock.tool.A
    return {"tool_in_frame_8": matrix(tool),
            "cases": [{"q": q.tolist(), "fkine": matrix(stock.fkine(q).A), "jacob0": matrix(stock.jacob0(q))}
                      for q in configurations]}


def problem_keys(robots: dict) -> dict:
    """The Jacobian at each Jacobian problem's configuration in problems/robots/: jacob0 for
    frame 0, jacobe for the end frame (the answer keys)."""
    keys = {}
    for path in sorted((ROOT / "problems" / "robots").glob("*.yaml")):
        problem = yaml.safe_load(path.read_text(encoding="utf-8"))
        if problem.get("task") != "jacobian" or "configuration" not in problem:
            continue
        name = problem["robot"]
        spec = robots[name]
        parameters = {k: exact(v) for k, v in (spec.get("parameters") or {}).items()}
        parameters.update({k: exact(v) for k, v in (problem.get("parameters") or {}).items()})
        rows = read_robot(name, spec, parameters)
        frame = problem.get("frame", 0)
        if frame not in (0, len(rows)) or problem.get("tool"):
            raise SystemExit(f"{path.name}: keys are made for frame 0 or the end frame, without a tool")
        model = build_model(name, spec["convention"], rows)
        joints = [f"theta{i}" if r[0] == "revolute" else f"d{i}" for i, r in enumerate(rows, start=1)
                  if r[0] != "fixed"]
        given = problem["configuration"]
        values = given if isinstance(given, list) else [given[j] for j in joints]
        q = np.array([evaluate(v, {}) for v in values])
        method = "jacob0" if frame == 0 else "jacobe"
        keys[path.name] = {"robot": name, "parameters": parameters, "frame": frame, "q": q.tolist(),
                           "toolbox": method, "J": matrix(getattr(model, method)(q))}
    return keys


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--output", type=Path, default=OUTPUT)
    parser.add_argument("--keys", action="store_true", help="print the problems' answer keys (J, 6 decimals)")
    parser.add_argument("--write-keys", action="store_true",
                        help="write those keys into the problem files that have none yet")
    args = parser.parse_args(argv)
    import roboticstoolbox as rtb
    import spatialmath
    robots = yaml.safe_load((ROOT / "kinsolve" / "library" / "robots.yaml").read_text(encoding="utf-8"))
    reference = {
        "generator": "tools/make_reference.py",
        "versions": {"roboticstoolbox-python": rtb.__version__, "spatialmath-python": spatialmath.__version__,
                     "numpy": np.__version__, "python": platform.python_version()},
        "seed": SEED,
        "conventions": {
            "jacobian_rows": ["vx", "vy", "vz", "wx", "wy", "wz"],
            "jacob0": "end-frame origin velocity and angular velocity in base-frame axes",
            "jacobe": "the same twist in end-frame axes",
            "wrench": "(fx, fy, fz, nx, ny, nz) at the end-frame origin in end-frame axes, exerted by the robot",
            "tau": "jacobe(q).T @ wrench",
            "angles": "radians; prismatic joint values in metres",
        },
        "robots": {name: robot_reference(name, robots[name]) for name in LIBRARY},
        "problems": problem_keys(robots),
    }
    args.output.parent.mkdir(parents=True, exist_ok=True)
    args.output.write_text(json.dumps(reference, indent=1) + "\n", encoding="utf-8")
    shown = args.output.resolve()
    shown = shown.relative_to(ROOT) if shown.is_relative_to(ROOT) else shown
    print(f"wrote {shown}: {len(reference['robots'])} robots, "
          f"{sum(len(r['cases']) for r in reference['robots'].values())} configurations, "
          f"{len(reference['problems'])} problem keys")
    for name, entry in reference["robots"].items():
        check = entry["stock_model"]
        diff = check.get("max_difference", check.get("max_position_difference_m"))
        print(f"  {name:10s} vs {check['model']}: {diff:.2g}")
    if args.write_keys:
        write_keys(reference["problems"])
    if args.keys:
        for file, key in reference["problems"].items():
            print(f"# {file}, {key['toolbox']} at q = {key['q']}\n  J:")
            for row in key["J"]:
                print("    - [" + ", ".join(_short(x) for x in row) + "]")
    return 0


KEY_HEADER = ("# the answer key: Robotics Toolbox's {toolbox} at this configuration, to 6 decimals\n"
              "tolerance: {{relative: 1e-5, absolute: 1e-6}}\nexpected:\n  J:\n")


def write_keys(keys: dict) -> None:
    """Append the toolbox's J to each Jacobian problem without an ``expected:`` block."""
    for file, key in keys.items():
        path = ROOT / "problems" / "robots" / file
        text = path.read_text(encoding="utf-8")
        if "expected:" in text:
            continue
        rows = "".join("    - [" + ", ".join(_short(x) for x in row) + "]\n" for row in key["J"])
        path.write_text(text + KEY_HEADER.format(toolbox=key["toolbox"]) + rows, encoding="utf-8")
        print(f"  wrote the key of problems/robots/{file}")


def _short(x: float) -> str:
    text = f"{x:.6f}".rstrip("0").rstrip(".")
    return "0" if text in ("-0", "") else text


if __name__ == "__main__":
    sys.exit(main())
