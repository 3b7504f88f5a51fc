"""Frozen Robotics Toolbox models and their Jacobians, for the round trip tested without the toolbox.

Writes ``tests/data/rtb_models.json``: for a few of the toolbox's DH models (``roboticstoolbox.models.DH``)
-- standard and modified rows, a flipped joint, a base transform that is one DH row, a tool --
the model as data (``mdh``, ``base``, ``tool``, and per link ``theta``, ``d``, ``a``, ``alpha``,
``offset``, ``isprismatic``, ``isflip``) and ``jacob0`` at seeded random configurations.
``tests/test_rtb.py`` reads the models with ``kinsolve.from_rtb`` and compares kinsolve's ⁰J with
those values; where the toolbox is installed it also checks every DH model of the toolbox directly.

The script does not import kinsolve. Run from the repository root, with the toolbox installed:

    pip install roboticstoolbox-python
    python tools/make_rtb_models.py
"""
from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import roboticstoolbox as rtb

MODELS = ("Puma560", "Stanford", "Panda", "Jaco", "Orion5", "TwoLink", "Cobra600")
SAMPLES = 3
OUT = Path(__file__).resolve().parent.parent / "tests" / "data" / "rtb_models.json"


def model_data(model) -> dict:
    links = [{"theta": float(l.theta), "d": float(l.d), "a": float(l.a), "alpha": float(l.alpha),
              "offset": float(l.offset), "isprismatic": bool(l.isprismatic), "isflip": bool(l.isflip)}
             for l in model.links]
    return {"name": model.name, "mdh": bool(model.mdh), "base": model.base.A.tolist(), "tool": model.tool.A.tolist(),
            "links": links}


def main() -> None:
    rng = np.random.default_rng(2025)
    out = {"toolbox": rtb.__version__, "models": {}}
    for name in MODELS:
        model = getattr(rtb.models.DH, name)()
        Q = rng.uniform(-np.pi, np.pi, (SAMPLES, model.n))
        out["models"][name] = {**model_data(model), "q": Q.tolist(), "jacob0": [model.jacob0(q).tolist() for q in Q]}
    OUT.write_text(json.dumps(out, indent=1) + "\n", encoding="utf-8")
    print(f"wrote {OUT}")


if __name__ == "__main__":
    main()
