"""Renderables in ASCII notation, for an output that cannot encode the lecture's symbols.

The words come from :func:`kinsolve.present.notation.ascii_notation` (the one mapping); this module
only walks what the presenters build -- texts, tables, panels, groups, padding -- and returns the same
layout with ASCII text, so that rich measures the text it will print and columns stay aligned.
"""
from __future__ import annotations

import copy

from rich.console import Group
from rich.padding import Padding
from rich.panel import Panel
from rich.table import Table
from rich.text import Text

from .notation import ascii_notation


def ascii_text(text: Text) -> Text:
    """A rich text in ASCII notation, each styled piece kept with its style."""
    cuts = sorted({i for span in text.spans for i in (span.start, span.end)})
    out = Text(style=text.style, justify=text.justify, overflow=text.overflow, no_wrap=text.no_wrap,
               end=text.end)
    for piece in text.divide(cuts):
        styles = [span.style for span in piece.spans if span.start == 0 and span.end >= len(piece)]
        out.append(ascii_notation(piece.plain), style=" ".join(str(s) for s in styles) or None)
    return out


def asciified(renderable):
    """``renderable`` with every text in ASCII notation (a copy; what it cannot see into is left)."""
    if isinstance(renderable, str):
        return ascii_notation(renderable)
    if isinstance(renderable, Text):
        return ascii_text(renderable)
    if isinstance(renderable, Table):
        table = copy.copy(renderable)
        table.title = asciified(table.title) if table.title is not None else None
        table.columns = []
        for column in renderable.columns:
            column = copy.copy(column)
            column.header = asciified(column.header)
            column._cells = [asciified(c) for c in column._cells]
            table.columns.append(column)
        return table
    if isinstance(renderable, Panel):
        panel = copy.copy(renderable)
        panel.renderable = asciified(panel.renderable)
        panel.title = asciified(panel.title) if panel.title is not None else None
        return panel
    if isinstance(renderable, Group):
        return Group(*(asciified(r) for r in renderable.renderables), fit=renderable.fit)
    if isinstance(renderable, Padding):
        padding = copy.copy(renderable)
        padding.renderable = asciified(padding.renderable)
        return padding
    return renderable
