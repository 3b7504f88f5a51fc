r"""Text from files made safe for each output it reaches: one function per output format.

Every piece of text that comes from a file -- a submission's answers, ids, names and file
names, a sheet's or problem's titles, messages that quote any of them -- goes through
exactly one of these on its way out:

* :func:`terminal_text` -- the terminal (and any plain-text line);
* :func:`markdown_text` -- running Markdown text, also safe where the Markdown becomes HTML;
* :func:`code_span` -- a Markdown code span, also inside a table cell;
* :func:`csv_cell` -- a cell of a CSV file that a spreadsheet may open;
* :func:`xml_text` -- text content of an XML/SVG element;
* :func:`plot_text` -- a label of a matplotlib picture.

All of them first make control characters visible (:func:`visible`): every character
Python does not call printable -- C0 and C1 controls with ESC and CSI, DEL, bidirectional
overrides, zero-width and other format characters, line and paragraph separators, spaces
other than the ASCII one -- is written as its escape (``\x1b``, ``\n``, ``\u202e``), so
nothing can clear a screen, set a window title, reorder a line or hide in plain sight.

>>> terminal_text("ok\x1b[2J\u202e")
'ok\\x1b[2J\\u202e'
>>> markdown_text("<img src=x> [a](javascript:b)")
'&lt;img src=x&gt; \\[a\\](javascript\\:b)'
>>> code_span("a|b`c")
'`` a\\|b`c ``'
>>> csv_cell("=1+1"), csv_cell("Bob;=cmd"), csv_cell("Ada")
("'=1+1", "Bob;'=cmd", 'Ada')
"""
from __future__ import annotations

import re
import urllib.parse

__all__ = ["visible", "terminal_text", "markdown_text", "code_span", "csv_cell", "xml_text", "plot_text"]

_NAMED = {"\n": "\\n", "\t": "\\t", "\r": "\\r"}


def _escape(char: str) -> str:
    code = ord(char)
    if char in _NAMED:
        return _NAMED[char]
    if code < 0x100:
        return f"\\x{code:02x}"
    return f"\\u{code:04x}" if code < 0x10000 else f"\\U{code:08x}"


def visible(text: str) -> str:
    """``text`` with every non-printable character (``str.isprintable``) written as its escape."""
    text = str(text)
    if text.isprintable():
        return text
    return "".join(c if c.isprintable() else _escape(c) for c in text)


def terminal_text(text: str) -> str:
    """Text for the terminal: control characters visible (print it with markup off)."""
    return visible(text)


# Markdown: HTML's three, and the ASCII punctuation that can start markup inline --
# emphasis, code, links and images, tables, strikethrough, headings, maths, autolinks
# (``https://``, ``www.``, ``a@b.c``; escaping ``:``, ``.`` after ``www`` and ``@`` breaks them).
_ENTITIES = str.maketrans({"&": "&amp;", "<": "&lt;", ">": "&gt;"})
_MARKDOWN_RE = re.compile(r"[\\`*_\[\]|~#!$:@{}]|(?<=www)\.", re.IGNORECASE)


def markdown_text(text: str) -> str:
    """Running text in Markdown that renders as ``text`` and nothing else: no HTML, links or markup.

    One line: a line break becomes ``\\n``, so the text cannot end a table row or start a block.
    """
    text = visible(text)
    return _MARKDOWN_RE.sub(r"\\\g<0>", text.translate(_ENTITIES))


def code_span(text: str) -> str:
    """``text`` as a Markdown code span, safe inside a table cell (empty text gives nothing).

    A code span shows its content literally (no HTML, no links); pipes are escaped for
    tables, the fence is longer than any run of backticks inside, and a line break (which
    would end the span and the table row) is shown as ``\\n``.
    """
    text = visible(text)
    if not text:
        return ""
    text = text.replace("|", "\\|")
    fence = "`" * (max((len(run) for run in re.findall(r"`+", text)), default=0) + 1)
    pad = " " if fence != "`" or text[0] in "` " or text[-1] in "` " else ""
    return f"{fence}{pad}{text}{pad}{fence}"


# OWASP, CSV injection: a cell that begins with = + - @ (or tab or carriage return, which
# visible() has already written out) is a formula to a spreadsheet; so is a piece of one
# after a separator, for spreadsheets that split cells on ; or , themselves.
_FORMULA_START = ("=", "+", "-", "@")
_AFTER_SEPARATOR_RE = re.compile(r"([,;]\s*)(?=[=+\-@])")


def csv_cell(text: str) -> str:
    """A CSV cell that no spreadsheet reads as a formula: such cells get a leading ``'``.

    Also every piece after a ``,`` or ``;`` that would begin a formula gets one.
    """
    text = visible(text)
    text = _AFTER_SEPARATOR_RE.sub(r"\1'", text)
    return "'" + text if text.startswith(_FORMULA_START) else text


def xml_text(text: str) -> str:
    """Text content of an XML or SVG element (and a double-quoted attribute)."""
    text = visible(text)
    return text.replace("&", "&amp;").replace("<", "&lt;").replace(">", "&gt;").replace('"', "&quot;")


def plot_text(text: str) -> str:
    r"""A label for matplotlib: control characters visible, and every ``$`` escaped, so that no
    part of it is read as mathematics (matplotlib's mathtext) -- it shows as written.

    >>> plot_text("Costs $5 and $6\x07")
    'Costs \\$5 and \\$6\\x07'
    """
    return visible(text).replace("$", r"\$")


def link_target(path: str) -> str:
    """A file path or URI as the target of a Markdown link or image: percent-encoded, so that a
    space, a parenthesis or a bracket in a folder's or file's name cannot end the link early.

    >>> link_target("../my sheet (v2)/p 1.yaml"), link_target("file:///C:/x.yaml")
    ('../my%20sheet%20%28v2%29/p%201.yaml', 'file:///C:/x.yaml')
    """
    return urllib.parse.quote(path, safe="/:#~._-")
