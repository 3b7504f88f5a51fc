"""The layers of docs/architecture.md, enforced: ``lint-imports`` (import-linter) passes on the
package, and fails on a copy of it that imports upward."""
from __future__ import annotations

import re
import shutil
import subprocess
import sys
from pathlib import Path

from tests.conftest import ROOT

LINT_IMPORTS = Path(sys.executable).with_name("lint-imports")


def lint(folder: Path, *arguments: str) -> subprocess.CompletedProcess:
    return subprocess.run([str(LINT_IMPORTS), *arguments], cwd=folder, capture_output=True, text=True,
                          timeout=120, env={"PYTHONPATH": str(folder), "PATH": ""})


def test_every_import_follows_the_layers():
    """``lint-imports`` in the repository, as docs/architecture.md shows it: exit status 0."""
    result = lint(ROOT)
    assert result.returncode == 0, result.stdout + result.stderr
    assert "0 broken" in result.stdout


def _probe(tmp_path: Path, line: str, into: str) -> subprocess.CompletedProcess:
    """A copy of the package under another name, ``line`` added to module ``into``, linted."""
    copy = tmp_path / "kinsolve_probe"
    shutil.copytree(ROOT / "kinsolve", copy, ignore=shutil.ignore_patterns("__pycache__"))
    target = copy / into
    target.write_text(target.read_text() + f"\n{line}\n")
    config = (ROOT / "pyproject.toml").read_text()
    config = re.sub(r'"kinsolve(\.|")', r'"kinsolve_probe\1', config)
    (tmp_path / "pyproject.toml").write_text(config)
    return lint(tmp_path, str(tmp_path / "pyproject.toml"), "--no-cache")


def test_an_upward_import_breaks_the_layers(tmp_path):
    result = _probe(tmp_path, "from ..present import notation  # noqa", "model/robot.py")
    assert result.returncode != 0
    assert "kinsolve_probe.model is not allowed to import kinsolve_probe.present" in result.stdout


def test_a_solver_that_imports_another_breaks_their_independence(tmp_path):
    result = _probe(tmp_path, "from . import statics  # noqa", "solvers/jacobian.py")
    assert result.returncode != 0 and "Solvers are independent of each other BROKEN" in result.stdout
