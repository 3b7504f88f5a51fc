"""Robotics Toolbox models in and out: kinsolve's ⁰J of a model read with ``from_rtb`` against the
toolbox's own ``jacob0`` at random configurations, and the round trip ``to_rtb(from_rtb(model))``.

Where the toolbox is installed every DH model of ``roboticstoolbox.models.DH`` is checked (those kinsolve
cannot represent are named, with the reason); without it, the models frozen in
``tests/data/rtb_models.json`` (``tools/make_rtb_models.py``) are read as data and checked against the
toolbox's Jacobians recorded there."""
from __future__ import annotations

import json
from types import SimpleNamespace

import numpy as np
import pytest

import kinsolve as ks
from kinsolve.errors import InputError
from tests.conftest import ROOT

FROZEN = json.loads((ROOT / "tests" / "data" / "rtb_models.json").read_text(encoding="utf-8"))["models"]
# the toolbox's DH models kinsolve refuses, and why: a base that is not one DH row of the convention
REFUSED = {"Baxter": "base transform is not one DH row", "P8": "base transform is not one DH row"}
LONG = {"Ball", "Coil", "Hyper", "Hyper3d"}        # ten joints: seconds each to derive


def _jacobian_of(robot) -> callable:
    return ks.jacobian(robot, frame=0, method="geometric", tool=robot.tool).result.compile("J")


def _frozen_model(data: dict) -> SimpleNamespace:
    """A model as the toolbox's attributes, from the frozen data (no toolbox needed)."""
    links = [SimpleNamespace(**link, isjoint=True) for link in data["links"]]
    return SimpleNamespace(name=data["name"], mdh=data["mdh"], base=np.array(data["base"]),
                           tool=np.array(data["tool"]), links=links, manufacturer="")


@pytest.mark.parametrize("name", sorted(FROZEN))
def test_the_frozen_models_jacobians_are_the_toolboxs(name):
    data = FROZEN[name]
    robot = ks.from_rtb(_frozen_model(data))
    J = _jacobian_of(robot)
    got = J(np.array(data["q"]))
    assert np.allclose(got, np.array(data["jacob0"]), atol=1e-9)


def test_the_frozen_set_covers_flip_modified_rows_a_base_and_a_tool():
    models = FROZEN.values()
    assert any(m["mdh"] for m in models) and any(not m["mdh"] for m in models)
    assert any(link["isflip"] for m in models for link in m["links"])
    assert any(link["isprismatic"] for m in models for link in m["links"])
    assert any(not np.allclose(m["base"], np.eye(4)) for m in models)
    assert any(not np.allclose(m["tool"], np.eye(4)) for m in models)


def test_a_base_that_is_no_dh_row_is_refused_with_what_to_do():
    data = {**FROZEN["Puma560"], "base": [[0, 0, 1, 0], [0, 1, 0, 0], [-1, 0, 0, 0], [0, 0, 0, 1]]}
    with pytest.raises(InputError, match="base transform is not one DH row of its convention.*set model.base"):
        ks.from_rtb(_frozen_model(data))


try:
    import roboticstoolbox as rtb
except ImportError:          # the tests above still run, on the frozen models
    rtb = None
needs_rtb = pytest.mark.skipif(rtb is None, reason="the Robotics Toolbox (roboticstoolbox-python) is not installed: "
                               "the toolbox's own DH models and to_rtb are not checked (pip install 'kinsolve[rtb]'); "
                               "the frozen models of tests/data/rtb_models.json are")
DH_MODELS = sorted(n for n in dir(rtb.models.DH) if n[:1].isupper()) if rtb else ["Puma560"]


def _model(name):
    return getattr(rtb.models.DH, name)()


@needs_rtb
@pytest.mark.parametrize("name", [pytest.param(n, marks=pytest.mark.slow) if n in LONG else n for n in DH_MODELS])
def test_every_toolbox_dh_model_is_read_exactly_or_refused_with_the_reason(name):
    model = _model(name)
    if name in REFUSED:
        with pytest.raises(InputError, match=REFUSED[name]):
            ks.from_rtb(model)
        return
    robot = ks.from_rtb(model)
    J = _jacobian_of(robot)
    Q = np.random.default_rng(7).uniform(-np.pi, np.pi, (4, model.n))
    batch = J(Q)
    for q, got in zip(Q, batch):
        assert np.allclose(got, model.jacob0(q), atol=1e-9)
    back = ks.to_rtb(robot)
    assert back.mdh == model.mdh and back.n == model.n
    for a, b in zip(back.links, model.links):
        for field in ("theta", "d", "a", "alpha", "offset"):
            assert np.isclose(getattr(a, field), getattr(b, field), atol=1e-12), field
        assert (a.isprismatic, a.isflip) == (b.isprismatic, b.isflip)
    assert np.allclose(back.base.A, model.base.A) and np.allclose(back.tool.A, model.tool.A)
    for q in Q:
        assert np.allclose(back.jacob0(q), model.jacob0(q), atol=1e-12)


@needs_rtb
def test_the_refused_models_are_the_toolboxs_and_no_others():
    assert set(REFUSED) <= set(DH_MODELS)


@needs_rtb
def test_a_kinsolve_robot_goes_out_and_back():
    arm = ks.robot("puma560")
    model = ks.to_rtb(arm)
    again = ks.from_rtb(model)
    assert [r.joint for r in again.model.rows] == [r.joint for r in arm.model.rows]
    q = np.random.default_rng(3).uniform(-np.pi, np.pi, model.n)
    J = ks.jacobian(arm, frame=0, method="geometric").result.compile("J")
    assert np.allclose(J(q), model.jacob0(q), atol=1e-9)


@needs_rtb
def test_symbols_without_values_and_fixed_rows_are_refused_by_to_rtb():
    with pytest.raises(InputError, match="needs a value for a1"):
        ks.to_rtb(ks.robot("planar_2r"))
    assert ks.to_rtb(ks.robot("planar_2r"), a1=1, a2=0.5).n == 2
