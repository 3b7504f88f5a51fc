r"""Follow-through credit: recompute a propagation step from the student's own earlier values.

Static forces and moments are propagated inward, one frame at a time:

$$ {}^if_i = {}^i_{i+1}R\,{}^{i+1}f_{i+1}, \qquad
   {}^in_i = {}^i_{i+1}R\,{}^{i+1}n_{i+1} + {}^iP_{i+1}\times{}^if_i, \qquad
   \tau_j = {}^an_a\cdot\hat z \ \text{(or } {}^af_a\cdot\hat z\text{)} $$

A step that is wrong only because an earlier one was wrong follows correctly
from the student's own earlier value.  Each :class:`Relation` below is one such
recursion written as data (so that it travels to worker processes): the link's
rotation and offset are known numerically at the key's random points and at the
configuration, and :func:`apply` recomputes the step from any inputs, the
student's where given, the expected ones otherwise.  Every relation is checked
once against the expected derivation (:func:`consistent`); one that does not
reproduce it is not used.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Mapping

import numpy as np

from ..derivation import Derivation
from ..model.problem import Problem, Tolerance
from ..checking.numeric import Values, agree, matrix_values

__all__ = ["Relation", "statics_relations", "apply", "consistent"]


@dataclass(frozen=True)
class Relation:
    """``output`` from ``inputs`` by ``kind``: rotate (R·a), moment (R·a + P × b), moment_next
    (R·a + P × R·b), or pick (rows ``rows`` of the inputs, (input index, row) pairs; -1: zero),
    each picked row times its entry of ``scales`` when given (a joint's rate scale k: τ = k·n·ẑ)."""

    output: str
    inputs: tuple[str, ...]
    kind: str
    R: Values | None = None
    P: Values | None = None
    rows: tuple[tuple[int, int], ...] = ()
    scales: tuple[float, ...] = ()


def _link_values(problem: Problem, i: int, env, env_config, size) -> tuple[Values, Values]:
    link = problem.robot.link(i)
    return (matrix_values(link.R, env, env_config, size), matrix_values(link.P, env, env_config, size))


def statics_relations(problem: Problem, derivation: Derivation, env: Mapping, env_config: Mapping | None,
                      size: int) -> dict[str, tuple[Relation, ...]]:
    """Every inward-propagation step of a derivation that holds ``f_i``/``n_i`` steps -> its relations."""
    names = set(derivation.names())
    relations: dict[str, list[Relation]] = {}
    frames = sorted(int(n[2:]) for n in names if n.startswith("f_") and n[2:].isdigit())
    for i in frames:
        j = i + 1
        if {f"f_{j}", f"n_{j}", f"n_{i}"} <= names and j <= problem.robot.n:
            R, P = _link_values(problem, j, env, env_config, size)
            relations.setdefault(f"f_{i}", []).append(Relation(f"f_{i}", (f"f_{j}",), "rotate", R))
            relations.setdefault(f"n_{i}", []).extend([
                Relation(f"n_{i}", (f"n_{j}", f"f_{i}"), "moment", R, P),
                Relation(f"n_{i}", (f"n_{j}", f"f_{j}"), "moment_next", R, P)])
    torques, from_joints = [], []
    scales = tuple(float(link.rate_scale) for link in problem.robot.joints)
    for link, k in zip(problem.robot.joints, scales):
        source = f"{'n' if link.revolute else 'f'}_{link.axis_frame}"
        torque = f"tau_{link.index}"
        if source in names and torque in names:
            relations.setdefault(torque, []).append(Relation(torque, (source,), "pick", rows=((0, 2),),
                                                             scales=(k,)))
        torques.append(source if source in names else None)
        from_joints.append(torque if torque in names else None)
    if "tau" in names:
        for sources, row, scaled in ((torques, 2, scales), (from_joints, 0, ())):
            inputs = tuple(dict.fromkeys(s for s in sources if s))
            rows = tuple((inputs.index(s), row) if s else (-1, 0) for s in sources)
            if inputs:
                relations.setdefault("tau", []).append(Relation("tau", inputs, "pick", rows=rows, scales=scaled))
    for axis in ("force", "moment"):
        z, whole = f"tool_{axis}_z", f"tool_{axis}"
        if z in names and whole in names:
            relations.setdefault(z, []).append(Relation(z, (whole,), "pick", rows=((0, 2),)))
    return {name: tuple(found) for name, found in relations.items()}


def _product(R: np.ndarray | None, a: np.ndarray | None, points: bool) -> np.ndarray | None:
    if R is None or a is None:
        return None
    return np.einsum("ijp,jkp->ikp", R, a) if points else R @ a


def _combine(relation: Relation, inputs: list[np.ndarray | None], points: bool) -> np.ndarray | None:
    if any(x is None for x in inputs):
        return None
    if relation.kind == "pick":
        template = inputs[0]
        zero = np.zeros_like(template[0:1, 0:1])
        scales = relation.scales or (1.0,) * len(relation.rows)
        return np.concatenate([zero if k < 0 else scale * inputs[k][r:r + 1, 0:1]
                               for (k, r), scale in zip(relation.rows, scales)])
    R = relation.R.points if points else relation.R.config
    if relation.kind == "rotate":
        return _product(R, inputs[0], points)
    P = relation.P.points if points else relation.P.config
    if P is None or R is None:
        return None
    force = inputs[1] if relation.kind == "moment" else _product(R, inputs[1], points)
    return _product(R, inputs[0], points) + np.cross(P, force, axis=0)


def apply(relation: Relation, inputs: Mapping[str, Values]) -> Values:
    """The relation's output computed from ``inputs`` (name -> values), at the points and the configuration."""
    given = [inputs[name] for name in relation.inputs]
    with np.errstate(all="ignore"):
        return Values(_combine(relation, [v.points for v in given], True),
                      _combine(relation, [v.config for v in given], False))


def consistent(relation: Relation, expected: Mapping[str, Values]) -> bool:
    """Whether the relation, fed the expected inputs, reproduces the expected output."""
    out = apply(relation, expected)
    want = expected[relation.output].points
    if out.points is None or out.points.shape != want.shape:
        return False
    tight = Tolerance(relative=1e-9, absolute=1e-9)
    return all(agree(out.points[i, j], want[i, j], tight) for i in range(want.shape[0])
               for j in range(want.shape[1]))
