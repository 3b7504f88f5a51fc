"""Every bundled problem: the API's derivation writes the JSON the command line prints, for the task
command of a one-task file and for ``kinsolve solve`` of any file (a sheet part by part)."""
from __future__ import annotations

import json

import pytest
from typer.testing import CliRunner

import kinsolve as ks
from kinsolve.cli.commands import app
from tests.conftest import ROOT

RETRIES = 3
PROBLEMS = sorted(p.relative_to(ROOT).as_posix() for p in (ROOT / "problems").rglob("*.yaml"))


def _cli_json(*args) -> object:
    result = CliRunner().invoke(app, [*map(str, args), "--json"])
    assert result.exit_code in (0, 1), result.output
    return json.loads(result.output)


def _timed_out(*outputs) -> bool:
    """Whether a symbolic part gave way to the numbers when its time allowance ran out: on a busy
    machine one run may, another not -- a difference of time, not of the two ways through."""
    return any("given numerically" in n or "within" in n
               for out in outputs for item in (out if isinstance(out, list) else [out])
               for n in item.get("notes", ()))


def _pairs(path):
    """(the API's JSON, the command line's) for the task command of a one-task file and for ``solve``."""
    loaded = ks.load(path)
    parts = _cli_json("solve", path)
    derivations = loaded.solve() if isinstance(loaded, ks.Sheet) else (loaded.solve(),)
    assert len(parts) == len(derivations)
    pairs = [(d.as_dict(), {k: v for k, v in part.items() if k not in ("file", "part")})
             for d, part in zip(derivations, parts)]
    if not isinstance(loaded, ks.Sheet):
        pairs.append((json.loads(derivations[0].to_json()), _cli_json(loaded.task, path)))
    return pairs


@pytest.mark.slow
@pytest.mark.parametrize("name", PROBLEMS)
def test_the_api_and_the_command_line_write_the_same_json(name):
    pairs = _pairs(ROOT / name)
    for _ in range(RETRIES):               # again while a time allowance ran out in one of the runs
        if all(a == b for a, b in pairs) or not _timed_out(*(x for pair in pairs for x in pair)):
            break
        pairs = _pairs(ROOT / name)
    differ = [(api, cli) for api, cli in pairs if api != cli]
    if differ and all(_timed_out(api) != _timed_out(cli) for api, cli in differ):
        pytest.skip(f"{name}: in each of {RETRIES + 1} runs a symbolic part of one side ran out of its time "
                    "allowance (the machine is busy) and gave way to the numbers; not compared")
    for api, cli in pairs:
        assert api == cli
