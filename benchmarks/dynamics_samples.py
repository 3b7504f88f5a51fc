"""The PUMA 560's inverse dynamics at many random states: kinsolve's compiled closed form, its
numeric Newton–Euler recursion and Pinocchio's ``rnea``, in one process.

    python benchmarks/dynamics_samples.py                    # 100,000 states, best of 3 rounds
    python benchmarks/dynamics_samples.py --samples 20000 --rounds 5

The arm is ``problems/robots/puma560_dynamics.yaml`` (the library's PUMA 560: Craig's table, the
inertial, motor and friction data Robotics Toolbox ships). Its τ(q, q̇, q̈) is derived symbolically
once (timed apart), then evaluated at the states ``kinsolve dynamics --samples`` draws (seed 0: q
as ``random_configurations`` draws it, q̇ and q̈ uniform in [-1, 1)) by

- kinsolve's closed form: the derived τ compiled once with numpy (``compile_matrix``, common
  subexpressions shared; compiling timed apart), the whole batch in one call;
- kinsolve's numeric Newton–Euler: ``kinsolve.kinematics.dynamics.inverse_dynamics``, the same
  recursions on numpy arrays, the whole batch in one call;
- Pinocchio's ``rnea``, called in a Python loop, one state per call, on a model built from the
  same DH rows, inertias and armature (``benchmarks/pinocchio_model.py``).

All three under the same gravity, (0, 0, −9.81) m/s² in frame 0, with the motors' armature G²I_m,
and with the joints' friction on all three sides: kinsolve's τ has the viscous and Coulomb terms
(B q̇ + T_c sign q̇); Pinocchio has none, so they are added to its ``rnea`` by one numpy expression
over the batch, inside its timing (``pinocchio_model.friction``). The rounds alternate between the
three; the best round of each is shown. Before the table is printed the three must agree: the
largest relative difference over the states (max_j |Δτ_j| / max_j |τ_j|, per state) at most 1e-9.

Pinocchio is not a dependency of kinsolve (``pip install pin``); without it its row says "not
installed" and the other two are still timed and compared.
"""
from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "benchmarks"))

import numpy as np  # noqa: E402

from kinsolve.io.problems import load_problem  # noqa: E402
from kinsolve.kinematics.batch import AGREEMENT, compile_matrix, random_states, relative_difference  # noqa: E402
from kinsolve.kinematics.dynamics import inverse_dynamics  # noqa: E402
from kinsolve.model.inertia import GRAVITY_SYMBOL, GRAVITY_VALUE  # noqa: E402
from kinsolve.solvers.registry import solve  # noqa: E402

PROBLEM = "problems/robots/puma560_dynamics.yaml"
GRAVITY = (0.0, 0.0, -9.81)


def pinocchio_route(robot):
    """(a function of the batch (Q, Q̇, Q̈) -> τ by ``rnea`` in a loop, friction added; its version),
    or (None, why not)."""
    try:
        import pinocchio as pin
    except ImportError:
        return None, "not installed (pip install pin)"
    from pinocchio_model import build, friction
    model, _ = build(robot)
    model.gravity = pin.Motion(np.array(GRAVITY), np.zeros(3))
    data = model.createData()
    rnea = pin.rnea

    def route(Q, QD, QDD):
        out = np.empty_like(Q)
        for k, (q, qd, qdd) in enumerate(zip(Q, QD, QDD)):
            out[k] = rnea(model, data, q, qd, qdd)
        return out + friction(robot, QD)

    return route, pin.__version__


def timed(f, *args) -> tuple[float, object]:
    start = time.perf_counter()
    out = f(*args)
    return time.perf_counter() - start, out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--samples", type=int, default=100_000)
    parser.add_argument("--rounds", type=int, default=3)
    args = parser.parse_args()
    n = args.samples

    problem = load_problem(ROOT / PROBLEM)
    robot = problem.robot
    derive, derivation = timed(solve, problem)
    variables = (*robot.joint_variables, *robot.joint_rates, *robot.joint_accelerations)
    constants = {k: v for k, v in {GRAVITY_SYMBOL: GRAVITY_VALUE, **problem.values}.items() if k not in variables}
    compiling, closed = timed(compile_matrix, derivation.result.tau.expression, variables, constants)
    Q, QD, QDD = random_states(robot.joints, n, seed=0)
    states = np.hstack([Q, QD, QDD])
    routes = {"kinsolve closed form": lambda: closed(states)[..., 0],
              "kinsolve numeric Newton–Euler": lambda: inverse_dynamics(robot, Q, QD, QDD, GRAVITY, None, constants)}
    pinocchio, version = pinocchio_route(robot)
    if pinocchio is not None:
        routes[f"Pinocchio {version} `rnea` in a Python loop"] = lambda: pinocchio(Q, QD, QDD)
    best, values = dict.fromkeys(routes, float("inf")), {}
    for _ in range(args.rounds):              # alternating, so that a busy moment hits every route
        for name, route in routes.items():
            seconds, values[name] = timed(route)
            best[name] = min(best[name], seconds)
    reference = values["kinsolve numeric Newton–Euler"]
    differences = {name: relative_difference(tau, reference) for name, tau in values.items()}
    for name, difference in differences.items():
        if not difference <= AGREEMENT:
            raise SystemExit(f"{name} differs from the numeric Newton–Euler by {difference:.3g} (relative): no table")

    print(f"## PUMA 560 inverse dynamics at {n:,} random states (best of {args.rounds} rounds)\n")
    print(f"symbolic derivation of τ (`{PROBLEM}`, once): {derive:.2f} s; compiling the closed form: {compiling:.2f} s\n")
    print("| route | µs per state | the batch | largest relative difference from the numeric Newton–Euler |")
    print("|---|---|---|---|")
    for name in routes:
        print(f"| {name} | {best[name] / n * 1e6:.2f} | {best[name]:.3f} s | {differences[name]:.1e} |")
    if pinocchio is None:
        print(f"| Pinocchio `rnea` | {version} — skipped | | |")


if __name__ == "__main__":
    main()
