"""Symbolic inverse dynamics with every step, beside a naive Lagrange derivation in the same process.

    python benchmarks/dynamics.py            # both arms, the baseline too
    python benchmarks/dynamics.py --quick    # kinsolve only

kinsolve: ``kinsolve dynamics`` on Craig's two-link arm (``problems/craig_two_link_dynamics.yaml``)
and on the three-link elbow arm (``problems/three_link_dynamics.yaml``): every Newton–Euler step
symbolic and compacted (the median of five runs; the first run, which warms sympy's caches, is
reported apart).  Baseline: the textbook Lagrange route written plainly in sympy — forward
kinematics, each centre of mass's velocity and each link's angular velocity, the kinetic and
potential energy, $\\tau = \\frac{d}{dt}\\partial L/\\partial\\dot q - \\partial L/\\partial q$ — then
``sympy.simplify`` of each torque; it checks that both give the same τ at a random point.
"""
from __future__ import annotations

import argparse
import random
import statistics
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

import sympy  # noqa: E402

from kinsolve.io.problems import load_problem  # noqa: E402
from kinsolve.solvers.registry import solve  # noqa: E402

PROBLEMS = ("problems/craig_two_link_dynamics.yaml", "problems/three_link_dynamics.yaml")


def kinsolve_seconds(path: str, runs: int = 5) -> tuple[float, float, int, object]:
    """(first run, median of the next ``runs``, steps, the derivation) of ``path``, loading included."""
    times, derivation = [], None
    for _ in range(runs + 1):
        start = time.perf_counter()
        derivation = solve(load_problem(ROOT / path))
        times.append(time.perf_counter() - start)
    return times[0], statistics.median(times[1:]), len(derivation.steps), derivation


def lagrange(robot, gravity) -> tuple[float, list]:
    """(seconds, τ) by the plain Lagrange route on the robot's own transforms (revolute joints only)."""
    start = time.perf_counter()
    q, dq, ddq = robot.joint_variables, robot.joint_rates, robot.joint_accelerations
    T, kinetic, potential = sympy.eye(4), 0, 0
    omega = sympy.zeros(3, 1)
    for link in robot.links:
        T = T * sympy.Matrix(link.T)
        if link.movable:
            omega = omega + T[:3, 2] * link.rate_scale * dq[robot.joints.index(link)]
        if not link.loaded:
            continue
        m, c, I = link.inertia.mass, sympy.Matrix(link.inertia.com), sympy.Matrix(link.inertia.inertia)
        p = (T * sympy.Matrix([*c, 1]))[:3, 0]
        v = p.jacobian(q) * sympy.Matrix(dq)
        R = T[:3, :3]
        kinetic += (m * v.dot(v) + (omega.T * R * I * R.T * omega)[0]) / 2
        potential += -m * sympy.Matrix(gravity).dot(p)
    L = kinetic - potential
    tau = []
    for k in range(len(q)):
        dL = sympy.diff(L, dq[k])
        ddt = sum(sympy.diff(dL, q[j]) * dq[j] + sympy.diff(dL, dq[j]) * ddq[j] for j in range(len(q)))
        tau.append(sympy.simplify(ddt - sympy.diff(L, q[k])))
    return time.perf_counter() - start, tau


def same_tau(ours, theirs, robot) -> bool:
    rng = random.Random(1)
    symbols = set().union(*(sympy.sympify(e).free_symbols for e in (*ours, *theirs)))
    point = {s: sympy.Float(rng.uniform(0.3, 1.7)) for s in symbols}
    return all(abs(float((a - b).xreplace(point))) < 1e-9 for a, b in zip(ours, theirs))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="skip the Lagrange baseline")
    args = parser.parse_args()
    print("| arm | kinsolve, every step (median; first run) | steps | naive Lagrange + simplify |")
    print("|---|---|---|---|")
    for path in PROBLEMS:
        first, median, steps, d = kinsolve_seconds(path)
        baseline = "—"
        if not args.quick:
            seconds, tau = lagrange(d.robot, d.result.gravity)
            agree = same_tau(list(d.result.tau.expression), tau, d.robot)
            baseline = f"{seconds:.2f} s (≈ {seconds / median:.0f}× slower{'' if agree else '; τ DIFFERS'})"
        print(f"| `{path}` | {median:.3f} s; {first:.3f} s | {steps} | {baseline} |")


if __name__ == "__main__":
    main()
