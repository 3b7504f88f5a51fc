r"""The equations of motion M(q), C(q, q̇), g(q), symbolic, beside a naive Lagrange derivation in the
same process.

    python benchmarks/equations_of_motion.py                 # three arms, the baseline too
    python benchmarks/equations_of_motion.py --quick         # kinsolve only
    python benchmarks/equations_of_motion.py --arm puma560 --limit 120

kinsolve: the task ``equations_of_motion`` on Craig's two-link arm
(``problems/craig_two_link_eom.yaml``), the three-link elbow arm (the robot of
``problems/three_link_dynamics.yaml``, the task made in code) and the PUMA 560
(``problems/robots/puma560_eom.yaml``: the library's PUMA with its inertias and motors, numbers; the
lengths a2, a3, d3, d4 and g symbols), loading included: the median of three runs after a first
one, which warms sympy's caches and is reported apart (the PUMA: one run).  Size: ``sympy.count_ops``
of M, C and g, summed over their entries, with the intermediates written out.

Baseline: the textbook route written plainly in sympy from the forward kinematics —
$M = \sum_i m_iJ_{v_i}^TJ_{v_i} + J_{\omega_i}^TR_iI_iR_i^TJ_{\omega_i}$ (the drives' $G^2I_m$ added
on the diagonal), $g = \partial V/\partial q$, $C$ by the Christoffel symbols of that M (the same
form as kinsolve's) — then ``sympy.simplify`` of every entry, in a child process.  The whole
baseline of an arm has ``--limit`` seconds (default 600); where simplify does not finish, the
table gives the count_ops of the unsimplified baseline and says so.  Before the table is printed
both must give the same M, C and g at a random point (relative 1e-9; the unsimplified baseline
where simplify did not finish).
"""
from __future__ import annotations

import argparse
import multiprocessing
import random
import statistics
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

import sympy  # noqa: E402

from kinsolve.io.problems import load_problem  # noqa: E402
from kinsolve.model.inertia import DEFAULT_GRAVITY  # noqa: E402
from kinsolve.solvers.registry import make_problem, solve  # noqa: E402
from kinsolve.symbolic.intermediates import inline  # noqa: E402

AGREEMENT = 1e-9
PARTS = ("M", "C", "g")


def _two_link():
    return load_problem(ROOT / "problems/craig_two_link_eom.yaml")


def _three_link():
    dynamics = load_problem(ROOT / "problems/three_link_dynamics.yaml")
    gravity = dynamics.spec.gravity if dynamics.spec.gravity is not None else DEFAULT_GRAVITY
    return make_problem("Three-link elbow arm — the equations of motion", dynamics.path, dynamics.robot,
                        "equations_of_motion", gravity=gravity)


def _puma560():
    return load_problem(ROOT / "problems/robots/puma560_eom.yaml")


# name: (what the table calls it, the problem (made afresh on every run, loading included), runs)
ARMS = {
    "two_link": ("Craig's two-link arm, point masses (`problems/craig_two_link_eom.yaml`)", _two_link, 3),
    "three_link": ("three-link elbow arm, uniform links (the robot of `problems/three_link_dynamics.yaml`)",
                   _three_link, 3),
    "puma560": ("PUMA 560, numeric inertias and motors (`problems/robots/puma560_eom.yaml`)", _puma560, 0),
}


def kinsolve_seconds(make, runs: int) -> tuple[float, float | None, object, dict]:
    """(first run, median of the next ``runs`` or None, the derivation, {"M": …, "C": …, "g": …}
    with the intermediates written out)."""
    times, derivation = [], None
    for _ in range(runs + 1):
        start = time.perf_counter()
        derivation = solve(make())
        times.append(time.perf_counter() - start)
    result = derivation.result
    parts = {name: sympy.Matrix(inline(getattr(result, name).expression)) for name in PARTS}
    return times[0], statistics.median(times[1:]) if runs else None, derivation, parts


def lagrange(robot, gravity) -> dict:
    """{"M", "C", "g"} by the plain route, unsimplified: frames from the DH transforms, each loaded
    link's J_v of its centre of mass and J_ω, the energies' matrices, the Christoffel symbols."""
    q, dq = list(robot.joint_variables), list(robot.joint_rates)
    n = len(q)
    T, columns = sympy.eye(4), []                # columns: each joint's ω column so far (in frame 0)
    M, V = sympy.zeros(n, n), sympy.Integer(0)
    for link in robot.links:
        T = T * sympy.Matrix(link.T)
        R = T[:3, :3]
        if link.movable:
            axis = R * sympy.Matrix(link.axis) * link.rate_scale if link.revolute else sympy.zeros(3, 1)
            columns.append(axis)
        if not link.loaded:
            continue
        m, c, I = link.inertia.mass, sympy.Matrix(link.inertia.com), sympy.Matrix(link.inertia.inertia)
        p = (T * sympy.Matrix([*c, 1]))[:3, 0]
        Jv = p.jacobian(q)
        Jw = sympy.Matrix.hstack(*columns, *[sympy.zeros(3, 1)] * (n - len(columns)))
        M += m * Jv.T * Jv + Jw.T * R * I * R.T * Jw
        V += -m * sympy.Matrix(gravity).dot(p)
    for k, link in enumerate(robot.joints):
        if link.inertia is not None:
            M[k, k] += link.inertia.armature
    g = sympy.Matrix([sympy.diff(V, x) for x in q])
    dM = [M.diff(x) for x in q]
    C = sympy.Matrix(n, n, lambda k, j: sum((dM[i][k, j] + dM[j][k, i] - dM[k][i, j]) * dq[i]
                                            for i in range(n)) / 2)
    return {"M": M, "C": C, "g": g}


def _simplify_all(entries, connection) -> None:
    """In the child: each entry simplified, sent back as it is done (index, expression)."""
    for index, e in enumerate(entries):
        connection.send((index, sympy.simplify(e)))
    connection.close()


def simplified(parts: dict, seconds: float) -> tuple[dict | None, int, int]:
    """(parts with every entry through ``sympy.simplify``, or None when the child did not finish in
    ``seconds``; entries done; entries in all).  M first, then g, then C."""
    order = ("M", "g", "C")
    entries = [e for name in order for e in parts[name]]
    context = multiprocessing.get_context("fork")
    receive, send = context.Pipe(duplex=False)
    child = context.Process(target=_simplify_all, args=(entries, send), daemon=True)
    child.start()
    send.close()
    done, deadline = {}, time.perf_counter() + seconds
    try:
        while len(done) < len(entries):
            left = deadline - time.perf_counter()
            if left <= 0 or not receive.poll(left):
                break
            index, e = receive.recv()
            done[index] = e
    except EOFError:
        pass
    finally:
        if child.is_alive():
            child.terminate()
        child.join()
        receive.close()
    if len(done) < len(entries):
        return None, len(done), len(entries)
    out, at = {}, 0
    for name in order:
        shape = parts[name].shape
        out[name] = sympy.Matrix(*shape, [done[at + k] for k in range(shape[0] * shape[1])])
        at += shape[0] * shape[1]
    return out, len(entries), len(entries)


def baseline(robot, gravity, limit: float) -> dict:
    """The Lagrange route and its simplify within ``limit`` seconds in all: the parts, the seconds,
    and whether simplify finished."""
    start = time.perf_counter()
    raw = lagrange(robot, gravity)
    derived = time.perf_counter() - start
    allowed = max(0.0, limit - derived)
    parts, done, total = simplified(raw, allowed)
    seconds = time.perf_counter() - start
    return {"parts": parts if parts is not None else raw, "finished": parts is not None, "derived": derived,
            "allowed": allowed, "seconds": seconds, "done": done, "total": total}


def size(parts: dict) -> dict:
    return {name: sum(sympy.count_ops(e) for e in parts[name]) for name in PARTS}


def difference(ours: dict, theirs: dict) -> float:
    """The largest of max|ΔX| / max|X| over M, C and g at one random point (every symbol in [0.3, 1.7))."""
    rng = random.Random(1)
    symbols = set().union(*(X.free_symbols for parts in (ours, theirs) for X in parts.values()))
    point = {s: sympy.Float(rng.uniform(0.3, 1.7), 30) for s in sorted(symbols, key=str)}
    worst = 0.0
    for name in PARTS:
        a = [float(e.xreplace(point).evalf(30)) for e in ours[name]]
        b = [float(e.xreplace(point).evalf(30)) for e in theirs[name]]
        scale = max(max(abs(x) for x in a), 1e-300)
        worst = max(worst, max(abs(x - y) for x, y in zip(a, b)) / scale)
    return worst


def _ops(sizes: dict) -> str:
    return " / ".join(f"{sizes[name]:,}" for name in PARTS)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="kinsolve only, no baseline")
    parser.add_argument("--arm", choices=sorted(ARMS), help="one arm only")
    parser.add_argument("--limit", type=float, default=600.0,
                        help="seconds for the whole baseline of an arm (default 600)")
    args = parser.parse_args()
    rows = []
    for name in [args.arm] if args.arm else ARMS:
        title, make, runs = ARMS[name]
        first, median, derivation, ours = kinsolve_seconds(make, runs)
        row = {"title": title, "first": first, "median": median, "ours": size(ours), "base": None}
        if not args.quick:
            base = baseline(derivation.robot, derivation.result.gravity, args.limit)
            worst = difference(ours, base["parts"])
            if not worst <= AGREEMENT:
                raise SystemExit(f"{name}: kinsolve and the Lagrange baseline differ by {worst:.3g} (relative): "
                                 "no table")
            row["base"], row["worst"] = base, worst
            row["base_size"] = size(base["parts"])
        rows.append(row)

    print("| arm | kinsolve: seconds | kinsolve: count_ops M / C / g | naive Lagrange + `simplify`: seconds "
          "| Lagrange: count_ops M / C / g |")
    print("|---|---|---|---|---|")
    for row in rows:
        seconds = (f"{row['median']:.2f} s (median of 3); first {row['first']:.2f} s" if row["median"] is not None
                   else f"{row['first']:.2f} s (one run)")
        base = row["base"]
        if base is None:
            theirs, their_size = "—", "—"
        elif base["finished"]:
            theirs = f"{base['seconds']:.1f} s (derivation {base['derived']:.1f} s)"
            their_size = f"{_ops(row['base_size'])} (simplified)"
        else:
            theirs = (f"simplify did not finish in {base['allowed']:.0f} s ({base['done']} of {base['total']} entries; "
                      f"derivation {base['derived']:.1f} s)")
            their_size = f"{_ops(row['base_size'])} (unsimplified)"
        print(f"| {row['title']} | {seconds} | {_ops(row['ours'])} | {theirs} | {their_size} |")
    if not args.quick:
        worst = max(row["worst"] for row in rows)
        print(f"\nM, C and g agree at a random point: largest relative difference {worst:.1e}.")


if __name__ == "__main__":
    main()
