r"""How wide (and high) a formula prints: the LaTeX the notation layer writes, read into a tree, its
size estimated in em of the formula's font.

The width adds up the advance widths of the glyphs -- those of *DejaVu Math TeX Gyre*, the first
math font the HTML page asks for (italic letters, upright digits and signs) -- and the spaces and
boxes MathML Core puts around them in Chromium: the space around ``+``, ``-``, ``=`` (none around a
sign that begins a row); a script's glyphs at 0.8 of their size (a font's script glyphs are drawn
wider than a scaled copy); a fraction as its wider line; 0.4 em of padding on either side of a
matrix cell; a stretched bracket 0.6 em.  A matrix's cells are text style and a fraction's lines
one style smaller than what holds them (display, text, script), as Chromium and KaTeX set them;
``aligned`` rows are display style.  The constants were measured in Chromium 156
(``getBoundingClientRect`` of single formulas); over the display formulas of the bundled reports
the estimate is within a few per cent of the rendered width (docs/reports.md, *The width rule*),
and KaTeX's fonts (Computer Modern) are narrower still.  Heights add the lines of fractions and
tables, a little high.  :func:`parse` reads the subset the notation writes -- groups, scripts,
``\frac``, ``\sqrt``, ``\left``/``\right`` pairs, environments with ``&`` and ``\\`` -- and reads
any other command as one symbol.

>>> round(width(r"s_{23}"), 2), round(width(r"a + b"), 2), width("") == 0      # Chromium: 1.69, 2.59
(1.68, 2.64, True)
>>> width(r"\frac{1}{2} + \frac{1}{2}") > width(r"\begin{pmatrix} \frac{1}{2} \end{pmatrix}")
True
"""
from __future__ import annotations

import functools
import re
from dataclasses import dataclass, field

_TOKEN = re.compile(r"\\[A-Za-z]+\*?|\\.|\s+|.", re.S)

# advance widths (em) of DejaVu Math TeX Gyre: italic letters, digits and upright signs
_LETTERS = dict(zip("abcdefghijklmnopqrstuvwxyz",
                    (.66, .69, .66, .74, .67, .74, .72, .66, .38, .56, .67, .40, .97, .66, .68, .73, .66, .62,
                     .63, .51, .67, .68, .94, .71, .77, .70)))
_LETTERS.update(zip("ABCDEFGHIJKLMNOPQRSTUVWXYZ",
                    (.91, .85, .86, .93, .89, .90, .87, 1.06, .59, .78, .97, .78, 1.22, 1.08, .89, .85, .89, .89,
                     .77, .84, .92, .92, 1.19, .97, .85, .90)))
_GREEK = {"theta": .69, "alpha": .77, "omega": .90, "tau": .66, "phi": .78, "varphi": .79, "pi": .84,
          "sigma": .82, "lambda": .74, "beta": .70, "gamma": .68, "delta": .62, "psi": .85, "mu": .70,
          "epsilon": .55, "rho": .62, "Delta": .86, "Sigma": .80, "partial": .62, "circ": .5, "cdots": 1.1,
          "ldots": 1.1, "infty": 1.0, "|": .41, "vert": .28, "ell": .45}
_SIGNS = {"(": .42, ")": .42, "[": .42, "]": .42, ",": .48, ".": .32, ";": .32, ":": .32, "|": .28,
          "'": .28, "/": .5, "!": .32, "<": .79, ">": .79}
_DIGIT = .64
# operators: (glyph, space on either side)
_BINARY = {"+": (.79, .25), "-": (.79, .25), r"\times": (.66, .19), r"\cdot": (.29, .19), r"\pm": (.79, .25)}
_RELATIONS = {"=": (.79, .28), r"\Rightarrow": (.99, .30), r"\approx": (.79, .28), r"\leq": (.79, .28),
              r"\geq": (.79, .28), r"\neq": (.79, .28), r"\to": (.99, .28), r"\mapsto": (.99, .28)}
_SPACES = {r"\,": .2, r"\:": .24, r"\;": .28, r"\!": -.17, r"\quad": 1.0, r"\qquad": 2.0, "~": .33,
           r"\ ": .33}
_FUNCTIONS = {r"\sin", r"\cos", r"\tan", r"\det", r"\operatorname", r"\min", r"\max", r"\arctan", r"\atan"}
_ONE_ARG = {r"\hat": .13, r"\dot": 0, r"\bar": 0, r"\tilde": .05, r"\vec": .1, r"\mathcal": .1,
            r"\mathbf": .1, r"\boldsymbol": .1, r"\mathit": 0}
_TEXT_ARG = {r"\text", r"\mathrm", r"\operatorname", r"\textrm", r"\mathrm"}
_BIG = {r"\bigl", r"\bigr", r"\Bigl", r"\Bigr", r"\biggl", r"\biggr", r"\big", r"\Big", r"\bigg"}
SCRIPT = .8            # a script's glyphs, relative to the size of its base
FENCE = .6             # a stretched bracket (\left(, \Bigl( ...)
CELL = .8              # the padding of a table cell, both sides
MATRIX = 2.0           # a pmatrix's brackets and its cell's padding, around a one-column matrix


@dataclass(frozen=True)
class Node:
    """One piece of a formula: ``kind`` sym, op, space, group, script, frac, sqrt, fenced, big, env, text."""

    kind: str
    name: str = ""
    parts: tuple = ()                       # groups, scripts, fractions: their rows of nodes
    rows: tuple = field(default=())         # an environment's rows of cells, each cell a row of nodes


class _Reader:
    def __init__(self, tex: str):
        self.tokens = [t for t in _TOKEN.findall(tex)]
        self.at = 0

    def peek(self, skip_space: bool = True) -> str | None:
        at = self.at
        while skip_space and at < len(self.tokens) and self.tokens[at].isspace():
            at += 1
        return self.tokens[at] if at < len(self.tokens) else None

    def take(self) -> str | None:
        while self.at < len(self.tokens) and self.tokens[self.at].isspace():
            self.at += 1
        self.at += 1
        return self.tokens[self.at - 1] if self.at <= len(self.tokens) else None

    def argument(self) -> tuple:
        """The next argument: a group's nodes, or one token's."""
        if self.peek() == "{":
            self.take()
            return self.row(("}",))
        token = self.take()
        return () if token is None else (self.node(token),)

    def raw(self) -> str:
        """A group's text as written (``\\text{--}``, ``\\begin{pmatrix}``)."""
        if self.take() != "{":
            return ""
        depth, out = 1, []
        while self.at < len(self.tokens):
            token = self.tokens[self.at]
            self.at += 1
            depth += (token == "{") - (token == "}")
            if depth == 0:
                break
            out.append(token)
        return "".join(out)

    def row(self, ends: tuple[str, ...]) -> tuple:
        """Nodes until one of ``ends`` (taken) or the end."""
        nodes: list[Node] = []
        while True:
            token = self.peek(skip_space=False)
            if token is None:
                return tuple(nodes)
            if token.isspace():
                self.at += 1
                continue
            if token in ends or (token.startswith(r"\end") and r"\end" in ends):
                if token != r"\end":
                    self.at += 1
                return tuple(nodes)
            if token in ("&", r"\\", r"\right") and token not in ends:
                return tuple(nodes)
            self.at += 1
            if token in ("^", "_"):
                base = nodes.pop() if nodes and nodes[-1].kind != "op" else Node("group")
                held = base.parts if base.kind == "script" else (base,)
                nodes.append(Node("script", parts=(*held, self.argument())))
                continue
            nodes.append(self.node(token))

    def node(self, token: str) -> Node:
        if token == "{":
            return Node("group", parts=(self.row(("}",)),))
        if token == r"\frac":
            return Node("frac", parts=(self.argument(), self.argument()))
        if token == r"\sqrt":
            return Node("sqrt", parts=(self.argument(),))
        if token == r"\left":
            opened = self.take() or ""
            inner = self.row((r"\right",))
            return Node("fenced", name=opened + (self.take() or ""), parts=(inner,))
        if token in _BIG:
            return Node("big", name=self.take() or "")
        if token == r"\begin":
            return self.environment(self.raw())
        if token in _TEXT_ARG:
            return Node("text", name=self.raw() if self.peek() == "{" else "")
        if token in _ONE_ARG:
            return Node("group", name=token, parts=(self.argument(),))
        if token in _BINARY or token in _RELATIONS:
            return Node("op", name=token)
        if token in _SPACES:
            return Node("space", name=token)
        return Node("sym", name=token)

    def environment(self, name: str) -> Node:
        rows, cells = [], []
        while True:
            cells.append(self.row(("&", r"\\", r"\end")))
            previous = self.tokens[self.at - 1] if self.at else ""
            if previous == "&":
                continue
            rows.append(tuple(cells))
            cells = []
            if previous != r"\\":
                self.take()             # \end
                self.raw()
                return Node("env", name=name, rows=tuple(rows))


def parse(tex: str) -> tuple:
    """The formula as a row of nodes."""
    return _Reader(tex).row(())


# --- widths ----------------------------------------------------------------------------------------

_SCALE = {"D": 1.0, "T": 1.0, "S": SCRIPT, "SS": SCRIPT * SCRIPT}
_ALIGNED = ("aligned", "split", "align*", "gathered")


def _scripts(style: str) -> str:
    """The style of a script: script, then scriptscript."""
    return "S" if style in ("D", "T") else "SS"


def _lines(style: str) -> str:
    """The style of a fraction's lines: text in display style, else one smaller."""
    return {"D": "T", "T": "S"}.get(style, "SS")


def _cells(node: Node, style: str) -> str:
    """The style of an environment's cells: display in ``aligned``, text (or what holds it) in a matrix."""
    return "D" if node.name in _ALIGNED else "T" if style in ("D", "T") else style


@functools.lru_cache(maxsize=1 << 14)
def width(tex: str, style: str = "D") -> float:
    """The estimated width of ``tex`` in em of the formula's font (``style``: D display, T text)."""
    return row_width(parse(tex), style)


def row_width(nodes: tuple, style: str = "D") -> float:
    """A row's width; an operator that begins a row is a sign, without space around it (anywhere
    else Chromium spaces it as a binary operator, after ``=`` too)."""
    total, previous = 0.0, None
    scale = _SCALE[style]
    for node in nodes:
        if node.kind == "op":
            glyph, space = _BINARY.get(node.name) or _RELATIONS[node.name]
            unary = previous is None
            total += scale * (glyph + (0 if unary else 2 * space))
        else:
            total += node_width(node, style)
        if node.kind != "space":
            previous = node
    return total


def node_width(node: Node, style: str) -> float:
    scale = _SCALE[style]
    kind = node.kind
    if kind == "sym":
        return scale * _symbol(node.name)
    if kind == "space":
        return scale * _SPACES[node.name]
    if kind == "text":
        return scale * .6 * len(node.name)
    if kind == "big":
        return scale * FENCE
    if kind == "group":
        return row_width(node.parts[0] if node.parts else (), style) + scale * _ONE_ARG.get(node.name, 0)
    if kind == "script":
        scripts = [row_width(s, _scripts(style)) for s in node.parts[1:]]
        return node_width(node.parts[0], style) + (max(scripts) if scripts else 0) + scale * .03
    if kind == "frac":
        return max(row_width(p, _lines(style)) for p in node.parts) + scale * .12
    if kind == "sqrt":
        return row_width(node.parts[0], style) + scale * .76
    if kind == "fenced":
        return row_width(node.parts[0], style) + scale * FENCE * sum(d != "." for d in node.name[:1] + node.name[-1:])
    if kind == "env":
        return _environment_width(node, style)
    return 0.0


def _symbol(name: str) -> float:
    if name in _LETTERS:
        return _LETTERS[name]
    if name.isdigit():
        return _DIGIT
    if name in _SIGNS:
        return _SIGNS[name]
    if name.startswith("\\"):
        command = name[1:]
        if command in _GREEK:
            return _GREEK[command]
        if name in _FUNCTIONS:
            return .62 * len(command) + .17
        return .8
    return .7                       # any other character


def _environment_width(node: Node, style: str) -> float:
    """A matrix (cells one style smaller, between brackets) or an aligned block (display style)."""
    columns = max((len(r) for r in node.rows), default=0)
    widths = [max((row_width(r[c], _cells(node, style)) for r in node.rows if c < len(r)), default=0.0)
              for c in range(columns)]
    scale = _SCALE[style]
    if node.name in _ALIGNED:       # the page sets its cells without padding (present/html.py)
        return sum(widths)
    brackets = MATRIX - CELL if node.name in ("pmatrix", "bmatrix", "vmatrix") else 0
    return sum(widths) + scale * (CELL * columns + brackets)


# --- heights ---------------------------------------------------------------------------------------

LINE = 1.0              # a row of glyphs, ascent and descent
ROW = .45               # a table row's padding, above and below it


@functools.lru_cache(maxsize=1 << 14)
def height(tex: str, style: str = "D") -> float:
    """The estimated height of ``tex`` in em: what a printed page must hold of it."""
    return row_height(parse(tex), style)


def row_height(nodes: tuple, style: str = "D") -> float:
    return max((node_height(n, style) for n in nodes), default=0.0)


def node_height(node: Node, style: str) -> float:
    scale, kind = _SCALE[style], node.kind
    if kind in ("sym", "op", "text", "space"):
        return scale * LINE if kind != "space" else 0.0
    if kind == "big":
        return scale * 1.7
    if kind == "group":
        return row_height(node.parts[0] if node.parts else (), style)
    if kind == "script":
        scripts = [row_height(s, _scripts(style)) for s in node.parts[1:]]
        return node_height(node.parts[0], style) + (max(scripts) * .6 if scripts else 0)
    if kind == "frac":
        return sum(row_height(p, _lines(style)) for p in node.parts) + scale * .3
    if kind in ("sqrt", "fenced"):
        return row_height(node.parts[0], style) + scale * .2
    if kind == "env":
        return sum(max((row_height(c, _cells(node, style)) for c in r), default=0.0) + scale * ROW for r in node.rows)
    return 0.0
