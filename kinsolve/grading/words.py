"""The words of an item's verdict, from its codes: what differs and why, what it follows from.

Grading keeps codes and values (:class:`.results.ItemResult`: each wrong entry's reason, what the
checking core saw and the numbers it names); the text is written here, through the presenter the
answer-key check uses too (:mod:`kinsolve.present.verdicts`).
"""
from __future__ import annotations

from fractions import Fraction

from ..checking.verdicts import Why
from ..present.verdicts import why_text
from .results import ItemResult, rounded

__all__ = ["item_detail", "entry_words", "share_words"]


def share_words(share: Fraction) -> str:
    return "" if share == 1 else f" (follow-through earns {rounded(100 * share)} % of the credit)"


def entry_words(entries) -> str:
    """``x: formula differs; z: -0.114905 ≠ 0.114905``: each wrong entry, named where it has a name."""
    parts = []
    for name, reason, why, values in entries:
        words = why_text(Why(why), values) if why else reason
        parts.append(f"{name}: {words}" if name else words)
    return "; ".join(parts)


def item_detail(item: ItemResult) -> str:
    """The detail of an item: the reader's message for an answer that could not be read; else what it
    follows from (follow-through) and which entries differ and why."""
    if item.message:
        return item.message
    follows = ("follows from your " + ", ".join(item.follows) + share_words(item.share)) if item.follows else ""
    return "; ".join(filter(None, [follows, entry_words(item.entries)]))
