r"""A formula that :mod:`kinsolve.present.fitting` set as lines and displays, joined into one again.

Fitting may only set a formula differently, never change it: :func:`joined` undoes each of its
ways -- the lines of a sum (:func:`kinsolve.present.breaking.joined`), a sum continued in the next
display, a vector's entries as displays of their own, a matrix's blocks of columns -- and the
tests compare what it gives with the formula as it was, after :func:`normal` on both.

>>> from kinsolve.present.fitting import fit
>>> tex = r"{}^{2}n_{2} = \begin{pmatrix} a + b + c + d \\ e \\ f \end{pmatrix}"
>>> fit(tex, 8)
['\\begin{aligned} {}^{2}n_{2x} &= a + b \\\\ &\\quad + c \\\\ &\\quad + d\\end{aligned}', '{}^{2}n_{2y} = e', '{}^{2}n_{2z} = f']
>>> normal(joined(fit(tex, 8))) == normal(tex)
True
"""
from __future__ import annotations

import re

from .breaking import joined as joined_lines, normal
from .fitting import component, entry_of, equation, matrix, members_of, pmatrix, stacked

__all__ = ["joined", "normal"]
_BLOCK_LABEL = re.compile(r"(.*?)\\text\{, columns? (\d+)(?: to (\d+))?\}")


def joined(displays: list[str] | str) -> str:
    """The displays of :func:`kinsolve.present.fitting.fit` as the one formula again (a run of spaces as
    one; compare with :func:`normal`); ValueError when they are not one formula so set."""
    merged: list[str] = []
    for text in (joined_lines(d) for d in ([displays] if isinstance(displays, str) else displays)):
        if merged and text[:1] in "+-":
            merged[-1] += " " + text                        # a sum continued
        else:
            merged.append(text)
    equations = _side_by_side(_stacked([members_of(text) for text in merged]))
    if len(equations) != 1:
        raise ValueError(f"{len(equations)} formulas, not one: {[equation(e)[:60] for e in equations]}")
    return " ".join(equation(equations[0]).split())


def _stacked(equations: list) -> list:
    """Runs of ``entry's label = entry`` as their vector, after its ``label = formula`` if it was shown
    (a stack's, such as a twist's, as its vectors' runs one after the other)."""
    out, k = [], 0
    while k < len(equations):
        run = _run(equations, k)
        if len(run) < 2:                    # one entry's formula, not a vector's entries
            out.append(equations[k])
            k += 1
            continue
        label = entry_of(run[0][0][1])[0]
        shown = out and normal(out[-1][0][1]) == normal(label)
        stack = stacked(out[-1][0][1]) if out and not shown else None
        if stack and normal(stack[0]) == normal(label):
            label, shown = out[-1][0][1], True
            for _ in stack[1:]:
                run = run + _run(equations, k + len(run))
        if any(normal(e[0][1]) != normal(component(label, i, len(run))) for i, e in enumerate(run)):
            raise ValueError(f"the entries of {label} are not labelled as those of a vector of {len(run)}")
        vector = ("=", pmatrix("", [[e[1][1]] for e in run]))
        k += len(run)
        if shown:
            out[-1] = out[-1] + [vector]
        else:
            out.append([("", label), vector])
    return out


def _run(equations: list, k: int) -> list:
    """The equations from ``k`` on that are the entries 1, 2, … of one vector."""
    entry = entry_of(equations[k][0][1]) if k < len(equations) and len(equations[k]) == 2 else None
    run = []
    while entry is not None and k + len(run) < len(equations) and len(equations[k + len(run)]) == 2 and \
            entry_of(equations[k + len(run)][0][1]) == (entry[0], len(run)):
        run.append(equations[k + len(run)])
    return run


def _side_by_side(equations: list) -> list:
    """Runs of ``label, columns a to b = block`` as their matrix, after its ``label = formula`` if shown."""
    out, last = [], None            # last: (label, its last column, factor) of the block before
    for equation in equations:
        block = _BLOCK_LABEL.fullmatch(equation[0][1]) if len(equation) == 2 else None
        part = matrix(equation[1][1]) if block else None
        if part is None:
            out.append(equation)
            last = None
            continue
        label, first, end = block.group(1), int(block.group(2)), int(block.group(3) or block.group(2))
        if last is None and first == 1:
            if not (out and normal(out[-1][0][1]) == normal(label)):
                out.append([("", label)])
            out[-1] = out[-1] + [("=", pmatrix(*part))]
        elif last == (label, first - 1, part[0]):
            factor, rows = matrix(out[-1][-1][1])
            out[-1][-1] = ("=", pmatrix(factor, [old + new for old, new in zip(rows, part[1])]))
        else:
            raise ValueError(f"not the next block of columns: {equation[0][1]}")
        last = (label, end, part[0])
    return out
