"""PDF reports: the HTML page printed by a headless Chromium, its page number and title on every page.

The page sets its paper and margins itself (``@page``, :mod:`kinsolve.present.html`), and Chromium
prints it at that size (``preferCSSPageSize``).  The footer -- the report's title, and *page k of
n* -- is Chromium's own footer template (``Page.printToPDF``, :mod:`kinsolve.app.devtools`): CSS
cannot number pages in Chromium (no ``@page`` margin boxes; ``counter(page)`` in a fixed element
reads 1 on every page), and ``--print-to-pdf`` prints either no footer or Chromium's own, which
shows the file's path and the date.  Where the DevTools pipe is not available (Windows), the page
is printed with ``--print-to-pdf``, without the footer.
"""
from __future__ import annotations

import os
import shutil
import subprocess
import tempfile
from pathlib import Path
from typing import Sequence

from ..errors import InputError
from ..io.files import write_atomic

BROWSERS = ("chromium", "chromium-browser", "google-chrome")
# the footer: a template Chromium fills in (its classes title, pageNumber, totalPages), in the
# page's bottom margin, with the page's side margins (present/html.py)
FOOTER = ('<div style="box-sizing: border-box; width: 100%; padding: 0 18mm; display: flex; gap: 2em; '
          'justify-content: space-between; font: 8pt \'DejaVu Sans\', Helvetica, Arial, sans-serif; color: #444;">'
          '<span class="title" style="overflow: hidden; text-overflow: ellipsis; white-space: nowrap;"></span>'
          '<span style="white-space: nowrap;">page <span class="pageNumber"></span> of '
          '<span class="totalPages"></span></span></div>')


def find_browser() -> str:
    """The headless browser that prints PDFs: the first of ``BROWSERS`` on PATH."""
    for name in BROWSERS:
        found = shutil.which(name)
        if found:
            return found
    raise InputError("--format pdf prints the HTML report with headless Chromium, and none was found on PATH "
                     f"(looked for {', '.join(BROWSERS)}); install it (Debian: apt-get install chromium) "
                     "or use --format html", field="--format")


def print_pdfs(pages: Sequence[tuple[str, str]], folder: Path, browser: str) -> tuple[Path, ...]:
    """Print HTML pages, (name, page), to ``folder/<name>.pdf`` with one headless Chromium; the paths."""
    folder.mkdir(parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory() as tmp:
        files = []
        for name, page in pages:
            files.append(Path(tmp) / f"{name}.html")
            files[-1].write_text(page, encoding="utf-8")
        printed = _with_footer(files, browser) if os.name == "posix" else [_plain(f, browser) for f in files]
        return tuple(write_atomic(folder / f"{f.stem}.pdf", pdf) for f, pdf in zip(files, printed))


def _with_footer(files: Sequence[Path], browser: str) -> list[bytes]:
    from .devtools import Browser
    printed = []
    with Browser(browser) as chromium:
        for file in files:
            chromium.open(file.as_uri())
            printed.append(chromium.pdf(displayHeaderFooter=True, headerTemplate="<span></span>",
                                        footerTemplate=FOOTER, preferCSSPageSize=True, printBackground=True))
    return printed


def _plain(file: Path, browser: str) -> bytes:
    """A page printed with ``--print-to-pdf`` (no footer)."""
    pdf = file.with_suffix(".pdf")
    command = [browser, "--headless", "--no-sandbox", "--disable-gpu", "--no-pdf-header-footer",
               f"--user-data-dir={file.parent / 'profile'}", f"--print-to-pdf={pdf}", file.as_uri()]
    done = subprocess.run(command, capture_output=True, text=True, timeout=120)
    if done.returncode != 0 or not pdf.is_file():
        raise InputError(f"{Path(browser).name} could not print the report: "
                         f"{(done.stderr or '').strip().splitlines()[-1:] or 'no output'}", file=str(file.name))
    return pdf.read_bytes()
