"""What some tests need of the machine besides Python, and the one way they skip without it.

Chromium renders the HTML reports and prints the PDFs, and draws the pages' text with a font the
system has; poppler reads the printed pages back (their size, their text); Node.js runs KaTeX,
which checks the reports' LaTeX, and npm installs it on first use.
A test marked ``@needs("rendering the HTML reports", "chromium", "font")`` -- or a fixture that calls
``require(...)`` the same way -- is skipped when one of them is absent, with a reason that says what
was not done, what it needs and where it was looked for.  Programs are looked for on ``PATH``
(Chromium under the names kinsolve itself looks for), when the tests are collected.
"""
from __future__ import annotations

import shutil
import subprocess
from typing import Callable

import pytest

from kinsolve.app.printing import BROWSERS


def _names(programs: tuple[str, ...]) -> str:
    return programs[0] if len(programs) == 1 else f"{', '.join(programs[:-1])} or {programs[-1]}"


def _program(*names: str) -> Callable[[], str | None]:
    return lambda: next((path for name in names if (path := shutil.which(name))), None)


def _font() -> str | None:
    """A font file to draw text with: the first fontconfig lists (what Chromium draws with), or, where
    its ``fc-list`` is not installed, the first that matplotlib finds in the usual font folders."""
    fc_list = shutil.which("fc-list")
    if fc_list:
        listed = subprocess.run([fc_list, ":", "file"], capture_output=True, text=True, timeout=60).stdout
        return next((line.rstrip().rstrip(":") for line in listed.splitlines() if line.strip()), None)
    from matplotlib.font_manager import findSystemFonts
    return next(iter(sorted(findSystemFonts())), None)


# tool -> (what it is, for a reader; where it is looked for; how it is found: its path, or None)
TOOLS: dict[str, tuple[str, str, Callable[[], str | None]]] = {
    "chromium": ("Chromium", f"{_names(BROWSERS)} on PATH", _program(*BROWSERS)),
    "node": ("Node.js", "node on PATH", _program("node")),
    "npm": ("npm", "npm on PATH", _program("npm")),
    "font": ("a font to draw the pages' text with", "fontconfig's fc-list, else the usual font folders",
             _font),
    "poppler": ("poppler's pdfinfo and pdftotext (Debian: poppler-utils)", "pdfinfo and pdftotext on PATH",
                lambda: _program("pdftotext")() if _program("pdfinfo")() else None),
}


def found(tool: str) -> str | None:
    """Where the tool is (a program's path, a font's file), or None."""
    return TOOLS[tool][2]()


def _first_missing(doing: str, tools: tuple[str, ...]) -> str | None:
    """The skip reason for the first of ``tools`` that is absent (``rendering the HTML reports needs
    Chromium (chromium, chromium-browser or google-chrome on PATH); not found``), or None."""
    for tool in tools:
        if found(tool) is None:
            what, where, _ = TOOLS[tool]
            return f"{doing} needs {what} ({where}); not found"
    return None


def needs(doing: str, *tools: str) -> pytest.MarkDecorator:
    """Skip the test, saying why, when one of ``tools`` is absent."""
    reason = _first_missing(doing, tools)
    return pytest.mark.skipif(reason is not None, reason=reason or "")


def require(doing: str, *tools: str) -> str:
    """Inside a test or fixture: skip, saying why, when one of ``tools`` is absent; else where the last is."""
    reason = _first_missing(doing, tools)
    if reason is not None:
        pytest.skip(reason)
    return found(tools[-1])


def needs_chromium(args: list[str]) -> bool:
    """Whether a kinsolve command line needs Chromium: a PDF report (``report … --format pdf``)."""
    if args[:1] != ["report"] or "--format" not in args:
        return False
    at = args.index("--format")
    return args[at + 1:at + 2] == ["pdf"]


def on_this_machine(args: list[str], status: int) -> tuple[int, str]:
    """The exit status a documented command has here, and words its output must hold ('' for none):
    one that needs Chromium ends, where there is none, with the documented fallback -- exit status 2
    and the message that names Chromium and how to install it."""
    if needs_chromium(args) and found("chromium") is None:
        return 2, "prints the HTML report with headless Chromium, and none was found on PATH"
    return status, ""
