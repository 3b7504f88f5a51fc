r"""A sum broken over lines: the lines of a display formula too wide for the page.

The places to break are a sum's top-level ``+`` and ``-`` (a sign that begins a term -- at the
start, after ``=``, ``(`` or another operator -- is not one).  :func:`broken_sum` fills the terms
into ``aligned`` lines of a given width, term by term; each continuation line starts with its
sign and is indented by a ``\quad``.  A term wider than a line of its own is opened:

* a product with a bracketed sum, ``c_{1} \left(… + …\right)``, at that inner sum -- its
  brackets become ``\Bigl(`` and ``\Bigr)``, which may stand on different lines, and its
  continuation lines are indented one ``\quad`` further (the same again inside);
* a fraction, at its numerator's sum, which is then lines above the fraction bar.

Joining the lines again (:func:`joined`) gives back the very formula: the breaking only adds
``aligned`` with its ``&``, ``\\`` and ``\quad``, and writes ``\left(``/``\right)`` as
``\Bigl(``/``\Bigr)``.  Widths are estimates (:mod:`kinsolve.present.texwidth`), in em.

>>> print(broken_sum("a + b + c + d", 6))
\begin{aligned} &a + b + c \\ &\quad + d\end{aligned}
>>> joined(broken_sum("a + b + c + d", 6))
'a + b + c + d'
>>> broken_sum("a + b", 6), broken_sum("abcdefghij", 6)
('a + b', None)
"""
from __future__ import annotations

import re
from dataclasses import dataclass, replace

from .texwidth import width

QUAD = r"\quad"
INDENT = 1.0                                   # a \quad: how far a continuation line is indented
_TOKEN = re.compile(r"\\[A-Za-z]+\*?|\\.|\s+|.", re.S)
_OPERATORS = {"+", "-", r"\times", r"\cdot", ",", r"\;", r"\,", "=", r"\Rightarrow"}       # a sign after one
_OPEN, _CLOSE = {"{", "(", "[", r"\left", r"\begin", r"\Bigl"}, {"}", ")", "]", r"\right", r"\end", r"\Bigr"}


def tokens_of(tex: str) -> list[str]:
    return _TOKEN.findall(tex)


def top_level(tokens: list[str]):
    """(index, token) of the tokens at depth 0 (outside braces, brackets, ``\\left…\\right`` and
    environments); the bracket a ``\\left`` or ``\\right`` takes is part of it."""
    depth, skip = 0, False
    for i, token in enumerate(tokens):
        if skip:
            skip = token.isspace()
            continue
        if token in _CLOSE:
            depth -= 1
            skip = token in (r"\right", r"\Bigr")
        if depth == 0:
            yield i, token
        if token in _OPEN:
            depth += 1
            skip = token in (r"\left", r"\Bigl")


def split_at(tex: str, at) -> list[tuple[str, str]]:
    """``tex`` cut before each top-level token that ``at(previous, token)`` accepts: [(cut, piece)],
    the first with cut ''; each piece without the cut token, stripped."""
    tokens = tokens_of(tex)
    pieces, start, cut, previous = [], 0, "", None
    for i, token in top_level(tokens):
        if token.isspace():
            continue
        if previous is not None and at(previous, token):
            pieces.append((cut, "".join(tokens[start:i]).strip()))
            start, cut = i + 1, token
        previous = token
    pieces.append((cut, "".join(tokens[start:]).strip()))
    return pieces


def terms(tex: str) -> list[tuple[str, str]]:
    """A sum's top-level terms with their signs: ``a - b c + d`` is [('', 'a'), ('-', 'b c'), ('+', 'd')]."""
    return split_at(tex, lambda previous, token: token in ("+", "-") and previous not in _OPERATORS)


# --- a sum as lines -------------------------------------------------------------------------------

@dataclass(frozen=True)
class _Chunk:
    text: str
    width: float
    level: int                  # how deep in brackets it is: its continuation line's indent - 1
    breakable: bool             # a line may start with it


def _fenced(term: str) -> tuple[str, str, str] | None:
    r"""``P \left( S \right) Q`` -> (P, S, Q) for the widest top-level bracketed sum of a term."""
    tokens = tokens_of(term)
    opens = [i for i, token in top_level(tokens) if token == r"\left" and tokens[i + 1:i + 2] == ["("]]
    best = None
    for i in opens:
        j = next((i + j for j, token in top_level(tokens[i:]) if token == r"\right"), None)    # its \right
        if j is None or tokens[j + 1:j + 2] != [")"]:
            continue
        inner = "".join(tokens[i + 2:j]).strip()
        if len(terms(inner)) > 1 and (best is None or width(inner) > width(best[1])):
            best = ("".join(tokens[:i]).strip(), inner, "".join(tokens[j + 2:]).strip())
    return best


def _chunks(tex: str, room: float, level: int, head: str = "", tail: str = "") -> list[_Chunk]:
    """The terms of a sum as chunks (``head`` before the first, ``tail`` after the last); a term too
    wide for a line of its own is opened at its brackets, its terms one level deeper."""
    pieces = terms(tex)
    chunks: list[_Chunk] = []
    for k, (sign, term) in enumerate(pieces):
        before = head if k == 0 else ""
        after = tail if k == len(pieces) - 1 else ""
        text = " ".join(t for t in (before, sign, term, after) if t)
        size = _chunk_width(text)
        fenced = _fenced(term) if size + INDENT * (level + 1) > room else None
        if fenced is None:
            if size + INDENT * (level + 1) > room:
                text = _broken_fraction(before, sign, term, after, room - INDENT * (level + 1)) or text
            chunks.append(_Chunk(text, _chunk_width(text), level, k > 0))
            continue
        prefix, inner, suffix = fenced
        opened = " ".join(t for t in (before, sign, prefix, r"\Bigl(") if t)
        closed = " ".join(t for t in (r"\Bigr)", suffix, after) if t)
        nested = _chunks(inner, room, level + 1, opened, closed)
        chunks += [replace(nested[0], level=level, breakable=k > 0), *nested[1:]]
    return chunks


def _broken_fraction(before: str, sign: str, term: str, after: str, room: float) -> str | None:
    r"""A term ``\frac{N}{D}`` in at most ``room`` em, its numerator in lines, or None."""
    tokens = tokens_of(term.strip())
    top = [i for i, t in top_level(tokens) if not t.isspace()]
    minus = [tokens[top.pop(0)]] if top and tokens[top[0]] == "-" else []        # - \frac{…}{…}
    if len(top) != 5 or [tokens[i] for i in top] != [r"\frac", "{", "}", "{", "}"]:
        return None
    numerator, denominator = "".join(tokens[top[1] + 1:top[2]]), "".join(tokens[top[3] + 1:top[4]])
    around = _chunk_width(" ".join(t for t in (before, sign, *minus, "x", after) if t)) - width("x") + .12
    lines = broken_sum(numerator, room - around)
    if lines is None or lines == numerator or width(denominator) > room - around:
        return None
    return " ".join(t for t in (before, sign, *minus, rf"\frac{{{lines}}}{{{denominator}}}", after) if t)


def _chunk_width(text: str) -> float:
    """A chunk's width; one that starts with a sign is measured as a binary operator (it follows ``{}``
    or the line before)."""
    return width("x " + text) - width("x") if text[:1] in "+-" else width(text)


def _lines(chunks: list[_Chunk], room: float) -> list[tuple[int, str]] | None:
    """Chunks filled into lines of at most ``room`` em: [(indent, text)], or None if one cannot fit."""
    lines: list[tuple[int, list[_Chunk], float]] = []
    for chunk in chunks:
        if lines and (not chunk.breakable or lines[-1][2] + chunk.width <= room):
            indent, held, used = lines[-1]
            lines[-1] = (indent, held + [chunk], used + chunk.width)
        else:
            indent = chunk.level + 1 if lines else 0
            lines.append((indent, [chunk], INDENT * indent + chunk.width))
    if any(used > room for _, _, used in lines):
        return None
    return [(indent, _unopened(" ".join(c.text for c in held))) for indent, held, _ in lines]


def _unopened(line: str) -> str:
    r"""A line's ``\Bigl(``…``\Bigr)`` that it holds both of as ``\left(``…``\right)`` again (they open
    a bracket over lines only where it has lines)."""
    tokens, opened, pairs, inside = tokens_of(line), [], {}, 0
    for i, token in enumerate(tokens):
        inside += (token == r"\begin") - (token == r"\end")      # not those of a numerator's own lines
        if token == r"\Bigl" and not inside:
            opened.append(i)
        elif token == r"\Bigr" and not inside and opened:
            pairs[opened.pop()] = i
    for i, j in pairs.items():
        tokens[i], tokens[j] = r"\left", r"\right"
    return "".join(tokens)


def lines_of(tex: str, room: float) -> list[str] | None:
    """A sum's lines of at most ``room`` em, as rows of ``aligned`` (``&``, indents), or None."""
    lines = _lines(_chunks(tex, room, 0), room)
    if lines is None:
        return None
    return ["&" + QUAD * indent + (" " if indent else "") + text for indent, text in lines]


def aligned(rows: list[str]) -> str:
    """``aligned`` of rows; a space after its ``\\begin{aligned}``, as a reader of the text expects."""
    return r"\begin{aligned} " + r" \\ ".join(rows) + r"\end{aligned}"


def broken_sum(tex: str, room: float) -> str | None:
    """A sum as ``aligned`` lines of at most ``room`` em; itself if it fits; None if it cannot be."""
    if width(tex) <= room:
        return tex
    rows = lines_of(tex, room)
    return None if rows is None or rows == ["&" + tex.strip()] else aligned(rows)


# --- the formula again ----------------------------------------------------------------------------

_MARKUP = re.compile(r"\\begin\{(\w+\*?)\}|\\end\{(\w+\*?)\}|\\\\|&|\\quad|\\Bigl\(|\\Bigr\)|\\[A-Za-z]+|\\.|[^\\&]+")


def joined(tex: str) -> str:
    r"""A broken formula joined again: ``aligned`` and its ``&``, ``\\`` and indents taken out,
    ``\Bigl(``/``\Bigr)`` written ``\left(``/``\right)``; a run of spaces as one.

    >>> joined(r"\begin{aligned} &c_{1} \Bigl( a \\ &\quad\quad + b\Bigr)\end{aligned}")
    'c_{1} \\left( a + b\\right)'
    """
    out, inside = [], []
    for m in _MARKUP.finditer(tex):
        piece, aligned = m.group(0), bool(inside) and inside[-1] == "aligned"
        if m.group(1) or m.group(2):
            if m.group(1):
                inside.append(m.group(1))
            else:
                inside.pop()
            if (m.group(1) or m.group(2)) == "aligned":
                out.append(" ")
                continue
        elif aligned and piece in ("&", "\\\\", r"\quad"):
            out.append(" ")
            continue
        out.append({r"\Bigl(": r"\left(", r"\Bigr)": r"\right)"}.get(piece, piece))
    return re.sub(r"\s+", " ", "".join(out)).strip()


_TEXT = re.compile(r"\\(?:text|mathrm|operatorname)\s*\{[^{}]*\}")


def normal(tex: str) -> str:
    r"""LaTeX without the spaces that do not matter: a space kept only where it ends a command's name,
    and the text of ``\text{…}`` as written.

    >>> normal(r"\frac{a}{b} \cdot  c + \text{ of  } x")
    '\\frac{a}{b}\\cdot c+\\text{ of  }x'
    """
    out = []
    for k, piece in enumerate(_TEXT.split(tex)):
        if k:
            out.append(_TEXT.findall(tex)[k - 1].replace(" {", "{"))
        tokens = [t for t in tokens_of(piece) if not t.isspace()]
        for i, token in enumerate(tokens):
            out.append(token)
            if re.fullmatch(r"\\[A-Za-z]+", token) and i + 1 < len(tokens) and tokens[i + 1][:1].isalpha():
                out.append(" ")
    return "".join(out)
