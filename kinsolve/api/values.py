"""Python values as a problem file's values: the fields of a call read by the same validating reader
as a YAML file.

A call's keyword arguments become a document whose source is named ``<python>``; each value
must be of a kind a file can hold -- text (``"30 deg"``, ``"a1*c2"``), numbers, True/False,
None, lists and mappings -- and tuples, numpy arrays and numbers, sympy matrices and
expressions are taken as the lists and numbers (or the text) they stand for.  A sympy expression
is written out as text and read by kinsolve's whitelist parser, as a file's would be.

>>> import numpy as np
>>> plain({"force": np.array([0, 6.5, 0]), "frame": 4}, ("wrench",))
{'force': [0.0, 6.5, 0.0], 'frame': 4}
>>> try:
...     plain(object(), ("tool",))
... except InputError as exc:
...     print(exc.message())
<python>: tool: expected text, a number, a list or a mapping, got an object
"""
from __future__ import annotations

from numbers import Integral, Real
from typing import Any, Mapping

from ..errors import InputError
from ..io import yamlsource

SOURCE = "<python>"          # how messages name the values of a call


def plain(value: Any, path: tuple = ()) -> Any:
    """``value`` as the plain data a YAML file holds (see the module); ``path``: the field, for messages."""
    if value is None or isinstance(value, (str, bool)):
        return value
    if isinstance(value, Integral):
        return int(value)
    if isinstance(value, Real):
        return float(value)
    if isinstance(value, Mapping):
        return {(k if isinstance(k, str) else _key(k, path)): plain(v, path + (str(k),)) for k, v in value.items()}
    if hasattr(value, "tolist") and not _is_sympy(value):     # numpy arrays and numbers
        return plain(value.tolist(), path)
    if _is_sympy(value):
        return _sympy(value, path)
    if isinstance(value, (list, tuple)):
        return [plain(v, path + (i,)) for i, v in enumerate(value)]
    raise InputError(f"expected text, a number, a list or a mapping, got {_article(type(value).__name__)}",
                     file=SOURCE, field=yamlsource.field_name(path) or None)


def _key(key, path: tuple) -> str:
    """A mapping key of a JointSymbol or a sympy symbol is its name (``{theta1: ...}`` in code)."""
    name = getattr(key, "name", None)
    if isinstance(name, str):
        return name
    raise InputError(f"expected a name as the key, got {key!r}", file=SOURCE, field=yamlsource.field_name(path) or None)


def _is_sympy(value) -> bool:
    return type(value).__module__.startswith("sympy")


def _sympy(value, path: tuple):
    """A sympy matrix as its rows (a column as a list), an expression as its text."""
    import sympy
    if isinstance(value, sympy.MatrixBase):
        rows = [[plain(value[i, j], path) for j in range(value.cols)] for i in range(value.rows)]
        return [r[0] for r in rows] if value.cols == 1 else rows
    if getattr(value, "is_Integer", False):
        return int(value)
    if getattr(value, "is_Float", False):
        return float(value)
    return sympy.sstr(value)


def _article(name: str) -> str:
    return ("an " if name[:1] in "aeiou" else "a ") + name


def source(data: Mapping[str, Any]) -> yamlsource.Source:
    """A document of plain data (:func:`plain`) as a source the readers take, named ``<python>``."""
    return yamlsource.Source(SOURCE, plain(data), {})
