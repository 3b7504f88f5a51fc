"""The dynamics reference: frozen peer values against two numpy routes written from the physics.

``tests/data/dynamics_reference.json`` holds τ, M, C and g of a set of arms at seeded states,
computed by Pinocchio and Robotics Toolbox for Python (``tools/make_dynamics_reference.py``; the
versions are in the file) and frozen where a peer agreed with both routes of
``tests/dynamics_reference.py``; where a peer did not, the file records it. These tests need
neither peer nor kinsolve: they check the routes against the file, against Craig's closed forms
and against the identities of the equations of motion, and that the recorded disagreements are
the ones the routes confirm. The convention: ``docs/dynamics-reference.md``.
"""
from __future__ import annotations

import json
import random
from functools import cache

import numpy as np
import pytest

from tests import dynamics_reference as dyn
from tests.dynamics_reference import relative
from tests.conftest import ROOT, float_rows, numeric_frames, random_rows

REFERENCE = json.loads((ROOT / "tests/data/dynamics_reference.json").read_text(encoding="utf-8"))
ARMS = REFERENCE["arms"]
NAMES = tuple(ARMS)
QUANTITIES = ("tau", "M", "C", "g")
TOLERANCE = 1e-9
PEERS = ("pinocchio", "toolbox DHRobot", "toolbox ERobot")


def arm(name: str) -> dyn.Arm:
    return dyn.Arm.from_json(ARMS[name])


@cache
def route_1(name: str, index: int) -> dict:
    """Route 1's τ, M, C, g at the arm's state ``index``."""
    a, g, case = arm(name), ARMS[name]["gravity"], ARMS[name]["cases"][index]
    q, qd = case["q"], case["qd"]
    return {"tau": dyn.inverse_dynamics(a, q, qd, case["qdd"], g, case["wrench"]), "M": dyn.mass_matrix(a, q),
            "C": dyn.coriolis_matrix(a, q, qd), "g": dyn.gravity_torques(a, q, g)}


@cache
def route_2(name: str, index: int) -> dict:
    """Route 2's (τ from its own M, C and g)."""
    a, g, case = arm(name), ARMS[name]["gravity"], ARMS[name]["cases"][index]
    q, qd, qdd = (np.array(case[k]) for k in ("q", "qd", "qdd"))
    M, C, gravity = dyn.lagrange_mass_matrix(a, q), dyn.lagrange_coriolis(a, q, qd), dyn.lagrange_gravity(a, q, g)
    tau = M @ qdd + C @ qd + gravity + dyn.friction_torques(a, qd) + dyn.end_jacobian(a, q).T @ case["wrench"]
    return {"tau": tau, "M": M, "C": C, "g": gravity}


# --- the file -------------------------------------------------------------------------------

def test_the_file_records_its_peers_and_covers_the_arms():
    versions = REFERENCE["versions"]
    assert versions["numpy"] and REFERENCE["seed"]
    missing = REFERENCE["missing_peers"]
    assert all(versions[p] is None for p in missing) and all(versions[p] for p in ("pinocchio", "roboticstoolbox-python")
                                                             if p not in missing)
    rows = {name: [r["joint"] for r in entry["rows"]] for name, entry in ARMS.items()}
    movable = {name: [k for k in kinds if k != "fixed"] for name, kinds in rows.items()}
    assert {len(m) for m in movable.values()} >= set(range(2, 8))
    for convention in ("standard", "modified"):
        mine = [n for n in NAMES if ARMS[n]["convention"] == convention]
        assert any(movable[n][0] == "prismatic" for n in mine), convention
        assert any("prismatic" in movable[n] for n in mine) and any(rows[n][-1] == "fixed" for n in mine)
        assert any(ARMS[n].get("base_rotation") for n in mine), convention
        # a fixed row between two joints
        assert any("fixed" in kinds[kinds.index(m[0]):len(kinds) - kinds[::-1].index(m[-1])]
                   for n in mine for kinds, m in [(rows[n], movable[n])]), convention
    assert rows["random_modified_fixed"][0] == "fixed"
    for name, entry in ARMS.items():
        assert len(entry["cases"]) >= 3 and entry["description"], name
        assert max(entry["agreement"]["routes"].values()) <= REFERENCE["tolerances"]["route_2_against_route_1"]
        for quantity, peer in entry["frozen_from"].items():
            if peer == "routes":                 # no peer installed agreed: only where one is missing
                assert missing, (name, quantity)
                continue
            assert peer in PEERS and entry["agreement"][peer][quantity] <= TOLERANCE, (name, quantity)
    assert (ROOT / "tests/data/dynamics_reference.json").stat().st_size < 300_000


def test_the_puma_carries_the_toolbox_parameters():
    """models.DH.Puma560's masses, and its motors: negative gear ratios on joints 1 and 3, the
    toolbox's asymmetric Coulomb friction turned to the joint's side."""
    rows = ARMS["puma560"]["rows"]
    assert [r["mass"] for r in rows] == [0, 17.4, 4.8, 0.82, 0.34, 0.09]
    assert rows[1]["com"] == [-0.3638, 0.006, 0.2275] and rows[0]["inertia"]["yy"] == 0.35
    assert [r["gear_ratio"] < 0 for r in rows] == [True, False, True, False, False, False]
    assert rows[0]["friction"]["coulomb"] == pytest.approx([0.395 * 62.6111, -0.435 * 62.6111])


# --- the routes against the frozen values ---------------------------------------------------

@pytest.mark.parametrize("name", NAMES)
def test_both_routes_reproduce_the_frozen_values(name):
    for index, case in enumerate(ARMS[name]["cases"]):
        for route in (route_1, route_2):
            values = route(name, index)
            for quantity in QUANTITIES:
                assert relative(values[quantity], case[quantity]) < TOLERANCE, (name, route.__name__, quantity, case["q"])


@pytest.mark.parametrize("name", NAMES)
def test_the_frozen_values_are_the_equations_of_motion(name):
    """τ = M q̈ + C q̇ + g + B q̇ + Tc sign(q̇) + J_nᵀ𝓕 with the file's own M, C, g; M symmetric
    positive definite; Ṁ − 2C skew (Ṁ from differences of M along q̇)."""
    a = arm(name)
    for case in ARMS[name]["cases"]:
        M, C = np.array(case["M"]), np.array(case["C"])
        qd = np.array(case["qd"])
        tau = (M @ case["qdd"] + C @ qd + case["g"] + dyn.friction_torques(a, qd)
               + dyn.end_jacobian(a, case["q"]).T @ case["wrench"])
        assert relative(tau, case["tau"]) < TOLERANCE, name
        assert np.abs(M - M.T).max() <= TOLERANCE * np.abs(M).max()
        assert np.linalg.eigvalsh(M).min() > 0
        Mdot = dyn.mass_matrix_derivatives(a, case["q"], dyn.mass_matrix) @ qd
        S = Mdot - 2 * C
        assert np.abs(S + S.T).max() <= 1e-8 * np.abs(Mdot).max(), name


def _random_arm(rng, convention: str, kinds: str) -> dyn.Arm:
    """Random rows of the given kinds (R, P, F), random links (turned box tensors), motors, a turned base."""
    rows = []
    for kind in kinds:
        R = np.linalg.qr(rng.normal(size=(3, 3)))[0]
        sides = rng.uniform(0.05, 0.5, 3) ** 2
        entry = {"joint": {"R": "revolute", "P": "prismatic", "F": "fixed"}[kind],
                 **dict(zip(("theta", "d", "a", "alpha"), rng.uniform(-1, 1, 4) * [np.pi, 0.5, 0.5, np.pi])),
                 "mass": rng.uniform(0.5, 4), "com": rng.uniform(-0.3, 0.3, 3).tolist(),
                 "inertia": dyn.tensor_entries(R @ np.diag(sides.sum() - sides) @ R.T)}
        if kind != "F":
            entry.update(motor_inertia=rng.uniform(0, 1e-3), gear_ratio=rng.uniform(-50, 50),
                         friction={"viscous": rng.uniform(0, 1), "coulomb": [0.3, -0.2]})
        rows.append(entry)
    return dyn.Arm.from_json({"convention": convention, "rows": rows,
                              "base_rotation": np.linalg.qr(rng.normal(size=(3, 3)))[0].tolist()})


@pytest.mark.parametrize("convention", ["standard", "modified"])
def test_the_routes_agree_on_random_arms(convention):
    """τ = M q̈ + C q̇ + g + friction + J_nᵀ𝓕 of route 2 against route 1's τ on arms of 2 to 7
    joints: prismatic joints, the first one too, fixed rows before, between and after, a turned base."""
    rng = np.random.default_rng(12 if convention == "standard" else 13)
    for kinds in ("RR", "PRF", "FRPFR", "PRRPR", "RFPRRFR", "PRRRPRRF"):
        a = _random_arm(rng, convention, kinds)
        q, qd, qdd = rng.uniform(-1.5, 1.5, (3, a.n))
        gravity, wrench = rng.uniform(-10, 10, 3), rng.uniform(-2, 2, 6)
        tau = dyn.inverse_dynamics(a, q, qd, qdd, gravity, wrench)
        assert relative(dyn.lagrange_torques(a, q, qd, qdd, gravity, wrench), tau) < 1e-9, kinds
        assert relative(dyn.lagrange_coriolis(a, q, qd), dyn.coriolis_matrix(a, q, qd)) < 1e-9, kinds


# --- Craig's closed forms -------------------------------------------------------------------

@pytest.mark.parametrize("convention", ["modified", "standard"])
def test_craig_closed_forms_by_sampling(convention):
    """Craig's τ₁, τ₂ and their M, C, g at random lengths, masses, g and states, by both
    routes, in his frames (masses at l₁x̂₁, l₂x̂₂) and in the standard ones (at the frame origins)."""
    name = "craig_two_link" if convention == "modified" else "craig_two_link_standard"
    rng = np.random.default_rng(6)
    for _ in range(20):
        l1, l2, m1, m2, g = rng.uniform(0.1, 2, 5) * [1, 1, 5, 5, 10]
        entry = json.loads(json.dumps(ARMS[name]))
        entry["rows"][0]["mass"], entry["rows"][1]["mass"] = m1, m2
        if convention == "modified":
            entry["rows"][0]["com"], entry["rows"][1]["com"] = [l1, 0, 0], [l2, 0, 0]
            entry["rows"][1]["a"], entry["rows"][2]["a"] = l1, l2
        else:
            entry["rows"][0]["a"], entry["rows"][1]["a"] = l1, l2
        a = dyn.Arm.from_json(entry)
        q, qd, qdd = rng.uniform(-np.pi, np.pi, 2), rng.uniform(-3, 3, 2), rng.uniform(-5, 5, 2)
        gravity = (0, -g, 0)
        closed = dyn.craig_two_link(l1, l2, m1, m2, g, q, qd, qdd)
        one = {"tau": dyn.inverse_dynamics(a, q, qd, qdd, gravity), "M": dyn.mass_matrix(a, q),
               "C": dyn.coriolis_matrix(a, q, qd), "g": dyn.gravity_torques(a, q, gravity)}
        two = {"tau": dyn.lagrange_torques(a, q, qd, qdd, gravity), "M": dyn.lagrange_mass_matrix(a, q),
               "C": dyn.lagrange_coriolis(a, q, qd), "g": dyn.lagrange_gravity(a, q, gravity)}
        for quantity in QUANTITIES:
            assert relative(one[quantity], closed[quantity]) < 1e-12, (quantity, convention)
            assert relative(two[quantity], closed[quantity]) < TOLERANCE, (quantity, convention)
    p = ARMS[name]["parameters"]
    for case in ARMS[name]["cases"]:
        closed = dyn.craig_two_link(p["l1"], p["l2"], p["m1"], p["m2"], p["g"], case["q"], case["qd"], case["qdd"])
        assert all(relative(case[k], closed[k]) < TOLERANCE for k in QUANTITIES)


# --- frames and bases -------------------------------------------------------------------------

def test_the_puma_in_both_tables_is_one_arm():
    """The toolbox's PUMA at q + (0, 180°, 0, 0, 0, 0) and Craig's table at q (its inertial
    parameters moved into Craig's frames) have the same τ, M, C, g: frozen separately, from peers
    that built each table in its own convention."""
    offset = np.array(ARMS["puma560_craig"]["relation"]["offset"])
    for corke, craig in zip(ARMS["puma560"]["cases"], ARMS["puma560_craig"]["cases"]):
        np.testing.assert_allclose(np.array(corke["q"]) - offset, craig["q"], atol=1e-15)
        for quantity in QUANTITIES:
            assert relative(craig[quantity], corke[quantity]) < TOLERANCE, quantity


@pytest.mark.parametrize("name", ["random_standard_base", "random_modified_base", "random_standard_prismatic_first"])
def test_a_turned_base_turns_gravity_only(name):
    """Without its base the arm has the same M and C; g is that of gravity turned into frame 0
    (the file's gravity_in_frame_0), and differs from g of the unturned gravity."""
    turned, entry = arm(name), dict(ARMS[name])
    entry.pop("base_rotation")
    upright = dyn.Arm.from_json(entry)
    gravity, in_frame_0 = ARMS[name]["gravity"], ARMS[name]["gravity_in_frame_0"]
    np.testing.assert_allclose(turned.base[:3, :3].T @ gravity, in_frame_0, atol=1e-15)
    for case in ARMS[name]["cases"]:
        q, qd = case["q"], case["qd"]
        for route in (dyn.mass_matrix, dyn.lagrange_mass_matrix):
            assert relative(route(upright, q), route(turned, q)) < 1e-12
        assert relative(dyn.coriolis_matrix(upright, q, qd), dyn.coriolis_matrix(turned, q, qd)) < 1e-12
        for route in (dyn.gravity_torques, dyn.lagrange_gravity):
            assert relative(route(upright, q, in_frame_0), route(turned, q, gravity)) < 1e-12
            assert relative(route(upright, q, gravity), case["g"]) > 1e-3


def test_the_poses_are_the_independent_forward_kinematics():
    """The routes' batched poses equal tests/conftest.py's numeric_frames."""
    rnd = random.Random(11)
    for convention in ("standard", "modified"):
        for n in (2, 4, 7):
            rows = float_rows(random_rows(rnd, n, fixed=True))
            entry = {"convention": convention, "rows": [dict(zip(("joint", "theta", "d", "a", "alpha"), r)) for r in rows]}
            a = dyn.Arm.from_json(entry)
            q = np.array([rnd.uniform(-3, 3) for _ in range(a.n)])
            frames, _ = dyn.poses(a, q)
            np.testing.assert_allclose(frames[0], np.array(numeric_frames(rows, convention, q)), atol=1e-13)


# --- the disagreements ------------------------------------------------------------------------

def test_the_recorded_disagreements_are_exactly_the_ones_the_routes_confirm():
    """Every peer/quantity pair of every arm either agrees with the routes to 1e-9 or is in the
    list; a listed one's values are off by the recorded error by both routes (or it raised)."""
    listed = {(d["case"], d["quantity"], d["peer"]): d for d in REFERENCE["disagreements"]}
    for name, entry in ARMS.items():
        for peer in PEERS:
            record = entry["agreement"][peer]
            if isinstance(record, str):          # a missing peer, or a model it cannot build
                assert record == "not installed" or (peer == "toolbox DHRobot" and "fixed row between" in record)
                continue
            for quantity, error in record.items():
                key = (name, quantity, peer)
                if isinstance(error, float) and error <= TOLERANCE:
                    assert key not in listed, key
                else:
                    assert key in listed, key
    for (name, quantity, peer), d in listed.items():
        assert d["cause"], (name, quantity, peer)
        if d["raises"]:
            assert d["values"] is None and ARMS[name]["agreement"][peer][quantity] == d["raises"]
            continue
        for route in (route_1, route_2):
            errors = [relative(v, route(name, index)[quantity]) for index, v in enumerate(d["values"])]
            assert max(errors) == pytest.approx(d["max_relative_error"], rel=1e-6), (name, quantity, peer)
            assert min(errors) > 1e-3, (name, quantity, peer)


def test_the_toolbox_failure_modes():
    """DHRobot, modified DH, a prismatic first joint: M₁₁ is the motor's G²·I_m alone and M is not
    symmetric; standard DH: only the terms with gravity are wrong. ERobot: coriolis raises on every
    arm; fixed rows between the joints put τ, M, g off, fixed rows before them τ and g."""
    listed = {(d["case"], d["quantity"], d["peer"]): d for d in REFERENCE["disagreements"]}
    d = listed[("random_modified_prismatic_first", "M", "toolbox DHRobot")]
    joint_1 = arm("random_modified_prismatic_first").armature[0]
    for M in map(np.array, d["values"]):
        assert M[0, 0] == pytest.approx(joint_1, rel=1e-12) and np.abs(M - M.T).max() > 0.1 * np.abs(M).max()
    assert {q for c, q, p in listed if c == "random_standard_prismatic_first" and p == "toolbox DHRobot"} == {"tau", "g"}
    assert {c for c, q, p in listed if q == "C" and p == "toolbox ERobot"} == set(NAMES)
    for name in ("random_standard_fixed", "random_modified_fixed"):
        assert {q for c, q, p in listed if c == name and p == "toolbox ERobot"} == set(QUANTITIES)
    assert {q for c, q, p in listed if c == "random_standard_fixed_first" and p == "toolbox ERobot"} == {"tau", "C", "g"}
    assert ARMS["random_standard_fixed_first"]["agreement"]["toolbox DHRobot"]["tau"] <= TOLERANCE
