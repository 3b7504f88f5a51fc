r"""Display formulas made to fit the printed page's text column: broken over lines, never cut.

A display wider than :data:`WIDTH` (its estimated width, :mod:`kinsolve.present.texwidth`) is
set again, and nothing else changes.  The lower of these two, if it is at most :data:`HEIGHT` high:

1. the value beside ``label = formula =``, broken (below), when that leaves it half the column
   or more;
2. the equation one member a line, aligned at its ``=`` (``\begin{aligned} {}^{2}n_{2} &= … \\
   &= …``), each member broken to the width left of its ``=``.

Else, one display of ``label = formula``, then the lecture's rows, each a display of its own
(between which a page may break):

3. a vector's entries, ``{}^{2}n_{2x} = …``, ``\tau_{1} = …`` (:func:`component`);
4. a matrix's blocks of consecutive columns, ``{}^{0}J\text{, columns 1 to 3} = …``, each set as
   this function sets a formula (a tall column as its entries);
5. a sum taller than :data:`PAGE` in lines over more displays, each continuing the one before.

A value is broken as a sum (:mod:`kinsolve.present.breaking`) or, a vector or matrix, entry by
entry inside its brackets, each column given an equal share of the width left by the columns
that fit.  :func:`kinsolve.present.joining.joined` puts the lines and displays together again
and gives the very formula, which the tests compare with the unbroken one.  A formula with no
place to break stays as it is.

>>> fit("x = a + b")
['x = a + b']
>>> fit(r"x = \begin{pmatrix} a + b + c & d \end{pmatrix}", 9)
['x = \\begin{pmatrix}\\begin{aligned} &a + b \\\\ &\\quad + c\\end{aligned} & d\\end{pmatrix}']
>>> for d in fit(r"J = \begin{pmatrix} 0.123456 & 0.234567 & 0.345678 \end{pmatrix}", 20): print(d)
J\text{, column 1} = \begin{pmatrix}0.123456\end{pmatrix}
J\text{, column 2} = \begin{pmatrix}0.234567\end{pmatrix}
J\text{, column 3} = \begin{pmatrix}0.345678\end{pmatrix}
"""
from __future__ import annotations

import re

from .breaking import aligned, broken_sum, lines_of, normal, split_at, terms, tokens_of, top_level
from .texwidth import CELL, MATRIX, height, width

# The text column of an A4 page (210 mm less two 18 mm margins: 174 mm, 657.6 px) in em of the
# formula font (1.1 x 16 px): 37.4 em; less 1.4 em for the estimate's error.
WIDTH = 36.0
# A display at most this high where it can be (44 % of A4's text height, 259 mm: 55.6 em): a taller
# one is set as more displays, between which a page may break -- Chromium cuts a formula that is
# taller than what is left of a page, lines through the middle, where it cannot move it whole.
HEIGHT = 24.0
PAGE = 45.0             # A4's text height less the estimate's error: no display may be higher
_RELATIONS = {"=", r"\Rightarrow"}
_PMATRIX = (r"\begin{pmatrix}", r"\end{pmatrix}")


def members_of(tex: str) -> list[tuple[str, str]]:
    r"""An equation's members: ``a = b \Rightarrow c`` is [('', 'a'), ('=', 'b'), ('\Rightarrow', 'c')]."""
    return split_at(tex, lambda previous, token: token in _RELATIONS)


def equation(parts: list[tuple[str, str]]) -> str:
    """The members again as an equation: the inverse of :func:`members_of`."""
    return " ".join(f"{relation} {member}" if relation else member for relation, member in parts)


def _lead(text: str) -> float:
    """The width of what stands before a value (``label = formula =``), its last ``=`` spaced."""
    return width(text + " x") - width("x")


# --- matrices ---------------------------------------------------------------------------------------

def matrix(tex: str) -> tuple[str, list[list[str]]] | None:
    r"""``F \begin{pmatrix} … \end{pmatrix}`` -> (F, rows of cells) when the matrix ends ``tex``; else None.

    >>> matrix(r"2 \begin{pmatrix} a & b \\ c & d \end{pmatrix}")
    ('2', [['a', 'b'], ['c', 'd']])
    """
    tokens = tokens_of(tex)
    top = [i for i, t in top_level(tokens)]
    begins = [i for i in top if tokens[i] == r"\begin" and normal("".join(tokens[i:i + 12])).startswith(_PMATRIX[0])]
    if not begins:
        return None
    start = begins[-1]
    opened = tokens.index("}", start) + 1
    ends = [i for i in top if tokens[i] == r"\end" and i > start]
    if len(ends) != 1 or normal("".join(tokens[ends[0]:])) != _PMATRIX[1]:
        return None
    body = "".join(tokens[opened:ends[0]])
    rows = [[cell for _, cell in split_at(row, lambda p, t: t == "&")]
            for _, row in split_at(body, lambda p, t: t == r"\\")]
    return "".join(tokens[:start]).strip(), rows


def pmatrix(factor: str, rows: list[list[str]]) -> str:
    body = r"\\".join(" & ".join(row) for row in rows)
    return (factor + " " if factor else "") + _PMATRIX[0] + body + _PMATRIX[1]


def _columns(rows: list[list[str]]) -> list[float]:
    """Each column's width, its cells set in text style (as a matrix sets them)."""
    return [max(width(row[c], "T") for row in rows if c < len(row)) for c in range(max(map(len, rows)))]


def _shares(natural: list[float], room: float) -> list[float]:
    """Each column's width: its own where it fits an equal share of what the others leave, else that share."""
    shares, left, narrowest = list(natural), room, sorted(range(len(natural)), key=lambda c: natural[c])
    while narrowest:
        share = left / len(narrowest)
        if natural[narrowest[0]] > share:
            for c in narrowest:
                shares[c] = share
            break
        left -= natural[narrowest.pop(0)]
    return shares


def _room(factor: str, columns: int, room: float) -> float:
    """The width a matrix leaves its cells: less the factor, the brackets and each cell's padding."""
    return room - (width(factor) if factor else 0) - (MATRIX - CELL) - CELL * columns


def _broken_matrix(tex: str, room: float) -> str | None:
    """A vector or matrix with its wide entries broken into lines, or None if one cannot be."""
    factor, rows = matrix(tex)
    natural = _columns(rows)
    shares = _shares(natural, _room(factor, len(natural), room))
    cells = [[cell if width(cell, "T") <= shares[c] else broken_sum(cell, shares[c]) for c, cell in enumerate(row)]
             for row in rows]
    if any(cell is None for row in cells for cell in row):
        return None
    return pmatrix(factor, cells)


def _broken(tex: str, room: float) -> str | None:
    """A member of an equation -- a vector, a matrix, a sum -- in at most ``room`` em, or None."""
    if width(tex) <= room:
        return tex
    return _broken_matrix(tex, room) if matrix(tex) else broken_sum(tex, room)


def _blocks(label: str, value: str, budget: float) -> list[str]:
    r"""A matrix in blocks of consecutive columns, each shown as :func:`fit` shows it, labelled with
    its columns (``{}^{0}J\text{, columns 1 to 3}``)."""
    factor, rows = matrix(value)
    natural, blocks, start = _columns(rows), [], 0
    while start < len(natural):
        end = start + 1
        while end < len(natural) and sum(natural[start:end + 1]) <= \
                _room(factor, end + 1 - start, budget - _lead(_tagged(label, start, end + 1) + " =")):
            end += 1
        blocks += fit(f"{_tagged(label, start, end)} = {pmatrix(factor, [row[start:end] for row in rows])}", budget)
        start = end
    return blocks


def _tagged(label: str, start: int, end: int) -> str:
    columns = f"column {start + 1}" if end == start + 1 else f"columns {start + 1} to {end}"
    return label + r"\text{, " + columns + "}"


# --- a vector's entries, one display each; a long sum over displays ------------------------------

_XYZ = "xyz"
_IN_FRAME = r"(\{\}\^\{[^{}]+\}(?:f|n|v|\\omega|P|u|p))"                  # {}^{2}n, {}^{0}p
_FRAMED = _IN_FRAME + r"_\{([^{}]+)\}"                                     # {}^{2}n_{2}


def component(label: str, i: int, rows: int) -> str:
    r"""The label of entry ``i`` (from 0) of a vector of ``rows``: the lecture's ${}^{2}n_{2x}$,
    ${}^{0}v_{y}$ for a vector in a frame (a stack of them, a twist $({}^{0}v, {}^{0}\omega)$, entry by
    entry of each), $\tau_{2}$, else $(\cdot)_{i}$.

    >>> component("{}^{2}n_{2}", 0, 3), component(r"\begin{pmatrix}{}^{0}v\\{}^{0}\omega\end{pmatrix}", 4, 6)
    ('{}^{2}n_{2x}', '{}^{0}\\omega_{y}')
    >>> component(r"\tau", 1, 6), component("J", 0, 2)
    ('\\tau_{2}', '\\left(J\\right)_{1}')
    """
    framed, stack = re.fullmatch(_FRAMED, label), stacked(label)
    if rows == 3 and framed:
        return f"{framed.group(1)}_{{{framed.group(2)}{_XYZ[i]}}}"
    if rows == 3 and re.fullmatch(_IN_FRAME, label):
        return f"{label}_{{{_XYZ[i]}}}"
    if stack and rows == 3 * len(stack) and all(re.fullmatch(_IN_FRAME + "|" + _FRAMED, s) for s in stack):
        return component(stack[i // 3], i % 3, 3)
    if label == r"\tau":
        return rf"\tau_{{{i + 1}}}"
    return rf"\left({label}\right)_{{{i + 1}}}"


def stacked(label: str) -> list[str] | None:
    r"""The labels a one-column matrix label stacks (``\begin{pmatrix}{}^{0}v\\{}^{0}\omega\end{pmatrix}``), or None."""
    found = matrix(label)
    return [row[0] for row in found[1]] if found and not found[0] and all(len(r) == 1 for r in found[1]) else None


def entry_of(label: str) -> tuple[str, int] | None:
    r"""(the vector's label, the entry's number from 0) of an entry's label (:func:`component`), or None;
    an entry of a stack, as one of the vector it stacks.

    >>> entry_of("{}^{2}n_{2x}"), entry_of(r"\tau_{3}"), entry_of(r"\left(J\right)_{2}"), entry_of("a")
    (('{}^{2}n_{2}', 0), ('\\tau', 2), ('J', 1), None)
    """
    for pattern, whole in ((_IN_FRAME + r"_\{([^{}]+)([xyz])\}", r"\1_{\2}"), (_IN_FRAME + r"_\{([xyz])\}", r"\1")):
        m = re.fullmatch(pattern, label)
        if m:
            return m.expand(whole), _XYZ.index(m.groups()[-1])
    m = re.fullmatch(r"\\left\((.*)\\right\)_\{(\d+)\}", label) or re.fullmatch(r"(\\tau)_\{(\d+)\}", label)
    return (m.group(1), int(m.group(2)) - 1) if m else None


def _components(head: list[tuple[str, str]], value: str, budget: float) -> list[str] | None:
    """``label = formula``, then each entry of the vector ``value`` as :func:`fit` shows it."""
    factor, rows = matrix(value)
    if factor or len(rows) < 2 or any(len(row) != 1 for row in rows):
        return None
    label = head[0][1]
    entries = [fit(f"{component(label, i, len(rows))} = {row[0]}", budget) for i, row in enumerate(rows)]
    return ([equation(head)] if len(head) > 1 else []) + [d for entry in entries for d in entry]


def _continued(lead: str, relation: str, value: str, room: float) -> list[str]:
    """``lead``, ``relation`` and a sum in lines, over as many displays as keep each lower than
    :data:`PAGE`; a display after the first continues the sum (its first line starts with a sign)."""
    lines = lines_of(value, room)
    if lines is None:
        return [f"{lead} {relation} {value}"]
    rows = _rows(relation, aligned(lines))
    displays, held = [], [f"{lead} {rows[0]}"]
    for row in rows[1:]:
        if height(aligned(held + [row])) > PAGE:
            displays.append(aligned(held))
            held = []
        held.append(row)
    return displays + [aligned(held)]


# --- one display ------------------------------------------------------------------------------------

def _rows(relation: str, member: str) -> list[str]:
    r"""A member as rows of an ``aligned`` that its ``relation`` begins, its lines (a broken sum's) rows
    of their own: ``&= a + b``, ``&\quad + c``."""
    lines = _lines_of(member)
    if lines is None:
        return [f"&{relation} {member}"]
    return [f"&{relation} {lines[0][1:]}", *lines[1:]]


def _lines_of(member: str) -> list[str] | None:
    """The rows of a broken sum (``\\begin{aligned}&…\\\\&…\\end{aligned}``, the whole member), or None."""
    begin, end = r"\begin{aligned}", r"\end{aligned}"
    if not (member.startswith(begin) and member.endswith(end)):
        return None
    inner = member[len(begin):-len(end)]
    rows = [row for _, row in split_at(inner, lambda p, t: t == r"\\")]
    return rows if aligned(rows) == member or normal(aligned(rows)) == normal(member) else None


def _layouts(members: list[tuple[str, str]], budget: float) -> list[str]:
    """The equation in one display: its value beside ``label = formula =`` (a sum's lines aligned
    after that ``=``), or one member a line, aligned at the ``=``."""
    *head, (relation, last) = members
    found = []
    room = budget - _lead(equation(head) + f" {relation}")
    value = _broken(last, room) if room >= budget / 2 else None
    if value is not None:
        rows = _rows(relation, value)
        found.append(aligned([f"{equation(head)} {rows[0]}", *rows[1:]]) if len(rows) > 1 else
                     f"{equation(head)} {relation} {value}")
    first = members[0][1]
    room = budget - _lead(first + " =")
    broken = [(relation, _broken(member, room)) for relation, member in members[1:]]
    if all(b is not None for _, b in broken):
        rows = [row for relation, b in broken for row in _rows(relation, b)]
        found.append(aligned([f"{first} {rows[0]}", *rows[1:]]))
    return found


def fit(tex: str, budget: float = WIDTH) -> list[str]:
    """One display formula as the displays that print it at most ``budget`` em wide and, where it
    can, :data:`HEIGHT` em high -- more than one for a vector's entries, a matrix's blocks of columns
    or a sum longer than a page; the formula itself when it fits or has nowhere to break."""
    if width(tex) <= budget:
        return [tex]
    members = members_of(tex)
    if len(members) == 1:
        return [_broken(tex, budget) or tex]
    found = sorted(_layouts(members, budget), key=height)         # the lower of the two, beside on a tie
    if found and height(found[0]) <= HEIGHT:
        return found[:1]
    *head, (relation, last) = members
    first = members[0][1]
    shown = [*fit(equation(head), budget)] if len(head) > 1 else []
    if relation == "=" and matrix(last):
        return _components(head, last, budget) or shown + _blocks(first, last, budget)
    if found and height(found[0]) <= PAGE:
        return found[:1]
    if relation == "=" and len(terms(last)) > 1:
        return shown + _continued(first, relation, last, budget - _lead(first + " ="))
    return found[:1] or [tex]


def display(tex: str) -> list[str]:
    """Markdown lines of a display formula made to fit: each display a ``$$`` block on lines of its
    own, with blank lines around it."""
    return [line for block in fit(tex) for line in ("", "$$", block, "$$", "")]
