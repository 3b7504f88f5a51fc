"""kinsolve's speed figures, each beside a baseline measured in the same run.

    python benchmarks/run.py            # all figures
    python benchmarks/run.py --quick    # skip the slow naive baselines

Figures: symbolic PUMA 560 Jacobians (frames 6 and 0) against a naive sympy derivation
(FK product -> differentiate -> trigsimp per entry), the Panda's 6x7 Jacobian, the cold
start of `kinsolve jacobian problems/p02.yaml` against importing its libraries, and a
numeric batch of 100,000 PUMA Jacobians against Pinocchio and Robotics Toolbox when
they are installed.
"""
from __future__ import annotations

import argparse
import compileall
import statistics
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "benchmarks"))

import numpy as np  # noqa: E402
import sympy  # noqa: E402

from kinsolve.kinematics.batch import compile_matrix, random_configurations# noqa: E402
from kinsolve.io.robots import load_robots# noqa: E402
from kinsolve.symbolic.simplify import compact_det# noqa: E402
from kinsolve.solvers.jacobian import solve_jacobian# noqa: E402
from kinsolve.solvers.registry import make_problem# noqa: E402

NAIVE_LIMIT = 300  # seconds the naive baseline may take before it is reported as unfinished

NAIVE = r'''
import sys, time, sympy
sys.path.insert(0, {root!r})
from kinsolve.io.robots import load_robots
robot = load_robots({robots!r}, only={name!r})[{name!r}]
frame = {frame}
start = time.perf_counter()
T = sympy.eye(4)
frames = [T]
for link in robot.links:
    T = T * sympy.Matrix(link.T)
    frames.append(T)
q = robot.joint_variables
Jv = T[:3, 3].jacobian(q)
Jw = sympy.Matrix.hstack(*[frames[l.axis_frame][:3, 2] for l in robot.joints])
J = Jv.col_join(Jw)
if frame:
    R = frames[frame][:3, :3].T
    J = sympy.diag(R, R) * J
J = J.applyfunc(sympy.trigsimp)
print(time.perf_counter() - start, sum(sympy.count_ops(e) for e in J))
'''


def timed(f, *args):
    start = time.perf_counter()
    value = f(*args)
    return time.perf_counter() - start, value


def size(M) -> int:
    return int(sum(sympy.count_ops(e) for e in M))


def naive(name: str, frame: int) -> tuple[float | None, int | None]:
    code = NAIVE.format(root=str(ROOT), robots=str(ROOT / "kinsolve" / "library" / "robots.yaml"), name=name, frame=frame)
    try:
        out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=NAIVE_LIMIT)
        seconds, ops = out.stdout.split()
        return float(seconds), int(ops)
    except subprocess.TimeoutExpired:
        return None, None


def symbolic(robots, quick: bool) -> None:
    print("\n## Symbolic Jacobians (fully symbolic parameters, simplified)")
    puma = robots["puma560"]
    print(f"{'robot':10} {'frame':>5} {'method':>10} {'kinsolve s':>10} {'ops':>6} {'naive s':>10} {'ops':>6} {'ratio':>7}")
    for frame, method in ((6, "velocity"), (0, "geometric"), (6, "all"), (0, "all")):
        problem = make_problem("b", "b", puma, "jacobian", frame=frame, method=method)
        seconds, d = timed(solve_jacobian, problem)
        J = d.quantity("J").expression
        base, base_ops = (None, None) if quick or method == "all" else naive("puma560", frame)
        ratio = f"{base / seconds:7.1f}x" if base else "      -"
        shown = f"{base:10.2f}" if base else (f"{'>' + str(NAIVE_LIMIT):>10}" if not quick and method != "all" else f"{'-':>10}")
        print(f"{'puma560':10} {frame:5d} {method:>10} {seconds:10.2f} {size(J):6d} {shown} "
              f"{base_ops if base_ops else '-':>6} {ratio}")
    problem = make_problem("b", "b", puma, "jacobian", frame=3, method="velocity")
    J = solve_jacobian(problem).quantity("J").expression
    seconds, det = timed(compact_det, J)
    factors = [f for f, _ in sympy.factor_list(det)[1] if f.has(*puma.joint_variables)]
    print(f"puma560 det J (frame 3): {seconds:.2f} s, {len(factors)} singularity factors: "
          + "; ".join(sympy.sstr(f) for f in factors))
    panda = robots["panda"]
    seconds, d = timed(solve_jacobian, make_problem("b", "b", panda, "jacobian", frame=0, method="geometric"))
    print(f"panda 6x7 J (frame 0, geometric): {seconds:.2f} s, {size(d.quantity('J').expression)} ops")


def cold_start(runs: int = 9) -> None:
    print("\n## Cold start (median of %d runs)" % runs)
    # An installed package has its bytecode; an editable install under PYTHONDONTWRITEBYTECODE
    # would compile every module on every run, which no user's installation does.
    compileall.compile_dir(str(ROOT / "kinsolve"), quiet=1)
    kinsolve = [sys.executable, "-m", "kinsolve", "jacobian", str(ROOT / "problems/p02.yaml")]
    base = [sys.executable, "-c", "import sympy, numpy, typer, rich"]

    times: dict[str, list[float]] = {"kinsolve": [], "base": []}
    for _ in range(runs):                      # interleaved, so that a busy moment hits both
        for name, cmd in (("kinsolve", kinsolve), ("base", base)):
            start = time.perf_counter()
            subprocess.run(cmd, capture_output=True, check=True)
            times[name].append(time.perf_counter() - start)
    k, b = statistics.median(times["kinsolve"]), statistics.median(times["base"])
    print(f"kinsolve jacobian problems/p02.yaml: {k:.3f} s; import sympy, numpy, typer, rich: {b:.3f} s; "
          f"ratio {k / b:.2f} (target 1.5)")


def numeric(robots, n: int = 100_000, rounds: int = 5) -> None:
    print(f"\n## Numeric batch: PUMA 560 Jacobian (frame 0) at {n:,} configurations (best of {rounds} rounds)")
    puma = robots["puma560"]
    J = solve_jacobian(make_problem("b", "b", puma, "jacobian", frame=0, method="geometric")).quantity("J").expression
    constants = dict(puma.parameters)
    seconds, f = timed(compile_matrix, J, puma.joint_variables, constants)
    Q = random_configurations(puma.joints, n, seed=0)
    f(Q[:10])
    peer = _pinocchio(puma, f(Q[:200]), Q[:200])
    best = {"kinsolve": float("inf"), "pinocchio": float("inf")}
    for _ in range(rounds):              # interleaved, so that a busy moment hits both
        best["kinsolve"] = min(best["kinsolve"], timed(f, Q)[0] / n * 1e6)
        if peer:
            best["pinocchio"] = min(best["pinocchio"], _loop(peer, Q[:20000]))
    per = best["kinsolve"]
    print(f"kinsolve: compile {seconds:.2f} s, {per:.3f} µs per configuration ({per * n / 1e3:.1f} ms for the batch)")
    if peer:
        print(f"pinocchio {peer.version} computeFrameJacobian in a loop: {best['pinocchio']:.2f} µs per configuration "
              f"(same J to {peer.error:.0e}); kinsolve takes {per / best['pinocchio']:.2f} of that (target at most 0.33)")
    _peer_rtb(Q[:200], per)


def _pinocchio(puma, J_batch, Q):
    """Pinocchio's frame Jacobian of the same arm as a function of q, checked against kinsolve's."""
    try:
        import pinocchio as pin
    except ImportError:
        print("pinocchio: not installed (pip install pin) — comparison skipped")
        return None
    from pinocchio_model import build
    model, frame = build(puma)
    data = model.createData()

    def jacobian(q):
        return pin.computeFrameJacobian(model, data, q, frame, pin.LOCAL_WORLD_ALIGNED)
    jacobian.version = pin.__version__
    jacobian.error = max(float(np.abs(jacobian(q) - J).max()) for q, J in zip(Q, J_batch))
    return jacobian


def _loop(f, Q) -> float:
    """Microseconds per call of f over the rows of Q."""
    start = time.perf_counter()
    for q in Q:
        f(q)
    return (time.perf_counter() - start) / len(Q) * 1e6


def _peer_rtb(Q, per) -> None:
    try:
        import roboticstoolbox as rtb
    except ImportError:
        print("roboticstoolbox: not installed (pip install roboticstoolbox-python) — comparison skipped")
        return
    robot = rtb.models.DH.Puma560()
    each = _loop(robot.jacob0, Q)
    print(f"roboticstoolbox DHRobot.jacob0 in a loop: {each:.1f} µs per configuration; kinsolve is {each / per:.0f}x faster")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="skip the naive symbolic baselines")
    args = parser.parse_args()
    robots = {name: r for name, r in load_robots(ROOT / "kinsolve" / "library" / "robots.yaml").items()}
    print(f"python {sys.version.split()[0]}, sympy {sympy.__version__}, numpy {np.__version__}")
    symbolic(robots, args.quick)
    cold_start()
    numeric(robots)


if __name__ == "__main__":
    main()
