"""The Python examples of docs/python.md and README.md run and print what the pages show.

A page's ``python`` blocks are doctests (``>>>`` lines, each followed by what it prints), run in
order in one namespace from a copy of the repository's problems, sheets and examples, as a reader
would run them from the repository folder. A block that imports a package that is not installed
(the Robotics Toolbox) is skipped, and the test says so. The API reference command of the page runs too.
"""
from __future__ import annotations

import doctest
import importlib.util
import re
import shutil
import subprocess
import sys

import pytest

from tests.conftest import ROOT

PAGE = ROOT / "docs" / "python.md"
PAGES = (PAGE, ROOT / "README.md")
BLOCK_RE = re.compile(r"```python\n(.*?)```", re.S)
IMPORT_RE = re.compile(r"^>>> import (\w+)", re.M)
OPTIONS = doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE


def blocks(page=PAGE) -> list[str]:
    return BLOCK_RE.findall(page.read_text(encoding="utf-8"))


def test_every_python_block_of_the_pages_is_a_doctest():
    assert len(blocks()) >= 8 and len(blocks(ROOT / "README.md")) >= 1
    assert all(">>> " in b for page in PAGES for b in blocks(page))


@pytest.mark.parametrize("page", PAGES, ids=lambda p: p.name)
def test_the_python_examples_print_what_the_page_shows(tmp_path, monkeypatch, page):
    for name in ("problems", "sheets", "examples"):
        shutil.copytree(ROOT / name, tmp_path / name)
    monkeypatch.chdir(tmp_path)
    monkeypatch.delenv("KINSOLVE_ROBOTS", raising=False)
    parser, runner = doctest.DocTestParser(), doctest.DocTestRunner(optionflags=OPTIONS)
    namespace: dict = {}
    skipped = []
    for k, block in enumerate(blocks(page), start=1):
        missing = [m for m in IMPORT_RE.findall(block) if importlib.util.find_spec(m) is None]
        if missing:
            skipped.append((k, missing))
            continue
        test = parser.get_doctest(block, namespace, f"{page.name} block {k}", str(page), 0)
        runner.run(test, clear_globs=False)
        namespace = test.globs
    assert runner.summarize(verbose=False).failed == 0
    if skipped:
        pytest.skip(f"blocks not run, their packages are not installed: {skipped}")


@pytest.mark.slow
def test_the_api_reference_is_generated_by_the_documented_command(tmp_path):
    if importlib.util.find_spec("pdoc") is None:
        pytest.skip("pdoc is not installed (pip install -e '.[docs]'): the API reference is not generated")
    command = re.search(r"```sh\n(pdoc kinsolve -o \S+)\n```", PAGE.read_text(encoding="utf-8")).group(1)
    args = command.split()
    args[-1] = str(tmp_path / "api")
    subprocess.run([sys.executable, "-m", *args], check=True, capture_output=True, timeout=300, cwd=ROOT)
    page = (tmp_path / "api" / "kinsolve.html").read_text(encoding="utf-8")
    for name in ("load", "statics", "robot_from_dict", "compile"):
        assert name in page
    for method in ("to_json", "to_markdown", "compile"):
        assert method in page
