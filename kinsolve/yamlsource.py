"""YAML files read safely, with the line of every value kept for error messages.

``yaml.safe_load`` constructs only plain data (no Python objects); a second,
equally safe pass over the node tree records where each value stands, so that
an error can name the file, the field and the line.  Duplicate keys, which
``safe_load`` would silently collapse, are refused.
"""
from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import yaml

from .errors import InputError

MAX_FILE_BYTES = 2_000_000
# one pass: compose the node tree (for lines, duplicates, aliases), then construct plain data
# from it -- the safe constructor only; libyaml's parser when PyYAML has it
SAFE_LOADER = getattr(yaml, "CSafeLoader", yaml.SafeLoader)
NUMBER_RE = re.compile(r"[+-]?(\d+\.?\d*|\.\d+)([eE][+-]?\d+)?")

FieldPath = tuple  # of str keys and int indices


def field_name(path: FieldPath) -> str:
    """('wrench', 'force', 1) -> 'wrench.force[1]'."""
    out = ""
    for part in path:
        out += f"[{part}]" if isinstance(part, int) else (f".{part}" if out else str(part))
    return out


@dataclass(frozen=True)
class Source:
    """A loaded YAML document: its data, its file name and the line of each field."""

    file: str
    data: Any
    lines: dict

    def line(self, path: FieldPath) -> int | None:
        while path:
            if path in self.lines:
                return self.lines[path]
            path = path[:-1]
        return self.lines.get((), None)

    def error(self, path: FieldPath, what: str) -> InputError:
        return InputError(what, file=self.file, field=field_name(path) or None, line=self.line(path))

    def node(self, path: FieldPath = ()) -> "Node":
        value = self.data
        for part in path:
            value = value[part]
        return Node(self, path, value)


@dataclass(frozen=True)
class Node:
    """A value of a source and where it stands; the typed getters raise InputError."""

    source: Source
    path: FieldPath
    value: Any

    def error(self, what: str) -> InputError:
        return self.source.error(self.path, what)

    def child(self, key) -> "Node":
        return Node(self.source, self.path + (key,), self.value[key])

    def mapping(self, *, required=(), optional=(), what="a mapping") -> dict:
        """The keys of a mapping node, checked against the allowed ones."""
        if not isinstance(self.value, dict):
            raise self.error(f"expected {what}, got {describe(self.value)}")
        allowed = tuple(required) + tuple(optional)
        for key in self.value:
            if key not in allowed:
                raise self.source.error(self.path + (key,), f"unknown field {key!r}; expected one of: "
                                        + ", ".join(allowed))
        missing = [k for k in required if k not in self.value]
        if missing:
            raise self.error(f"missing field {missing[0]!r} (required: {', '.join(required)})")
        return {k: self.child(k) for k in self.value}

    def items(self, length: int | None = None, what: str = "a list") -> list["Node"]:
        if not isinstance(self.value, list):
            raise self.error(f"expected {what}, got {describe(self.value)}")
        if length is not None and len(self.value) != length:
            raise self.error(f"expected {what} of {length} entries, got {len(self.value)}")
        return [self.child(i) for i in range(len(self.value))]

    def string(self) -> str:
        if not isinstance(self.value, str) or not self.value.strip():
            raise self.error(f"expected a non-empty text, got {describe(self.value)}")
        return self.value

    def integer(self, low: int, high: int, what: str = "a frame number") -> int:
        if isinstance(self.value, bool) or not isinstance(self.value, int):
            raise self.error(f"expected {what} (a whole number {low}..{high}), got {describe(self.value)}")
        if not low <= self.value <= high:
            raise self.error(f"{what} {self.value} is out of range {low}..{high}")
        return self.value

    def number(self) -> float:
        """A plain number; also text such as ``1e-3``, which YAML 1.1 leaves as a string."""
        value = self.value
        if isinstance(value, str) and NUMBER_RE.fullmatch(value.strip()):
            return float(value)
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise self.error(f"expected a number, got {describe(value)}")
        return float(value)


def describe(value: Any) -> str:
    """A short description of a YAML value for messages."""
    if value is None:
        return "nothing (null)"
    kind = {bool: "true/false", int: "a number", float: "a number", str: "the text",
            list: "a list", dict: "a mapping"}.get(type(value), type(value).__name__)
    if isinstance(value, (str, int, float)) and not isinstance(value, bool):
        shown = repr(value) if len(repr(value)) <= 40 else repr(value)[:37] + "..."
        return f"{kind} {shown}"
    return kind


def _walk(node: yaml.Node, path: FieldPath, lines: dict, file: str, seen_nodes: set) -> None:
    lines[path] = node.start_mark.line + 1
    if isinstance(node, (yaml.MappingNode, yaml.SequenceNode)):
        if id(node) in seen_nodes:   # an alias: refused, it could multiply the document's size
            raise InputError("YAML aliases (*name) are not supported; write the value out",
                             file=file, field=field_name(path) or None, line=lines[path])
        seen_nodes.add(id(node))
    if isinstance(node, yaml.MappingNode):
        seen = set()
        for key_node, value_node in node.value:
            key = key_node.value
            if key in seen:
                raise InputError(f"duplicate key {key!r}", file=file,
                                 field=field_name(path + (key,)), line=key_node.start_mark.line + 1)
            seen.add(key)
            _walk(value_node, path + (key,), lines, file, seen_nodes)
    elif isinstance(node, yaml.SequenceNode):
        for i, item in enumerate(node.value):
            _walk(item, path + (i,), lines, file, seen_nodes)


def load(path: str | Path) -> Source:
    """Read and parse a YAML file safely; every failure is an InputError naming the file."""
    file = str(path)
    p = Path(path)
    if not p.exists():
        raise InputError("no such file", file=file)
    if not p.is_file():
        raise InputError("not a file", file=file)
    try:
        raw = p.read_bytes()
    except OSError as exc:
        raise InputError(f"cannot read: {exc.strerror}", file=file) from None
    if len(raw) > MAX_FILE_BYTES:
        raise InputError(f"file is larger than {MAX_FILE_BYTES // 1000} kB", file=file)
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError:
        raise InputError("not UTF-8 text", file=file) from None
    return loads(text, file)


def loads(text: str, file: str = "<text>") -> Source:
    """Parse YAML text safely (see :func:`load`)."""
    lines: dict = {}
    loader = SAFE_LOADER(text)
    try:
        root = loader.get_single_node()
        data = None
        if root is not None:
            _walk(root, (), lines, file, set())
            data = loader.construct_document(root)
    except yaml.MarkedYAMLError as exc:
        mark = exc.problem_mark or exc.context_mark
        line = mark.line + 1 if mark else None
        problem = exc.problem or exc.context or ""
        if "nesting depth" in problem:
            problem = "nested too deeply"
        raise InputError(f"invalid YAML: {problem}", file=file, line=line) from None
    except yaml.YAMLError as exc:
        raise InputError(f"invalid YAML: {exc}", file=file) from None
    except RecursionError:
        raise InputError("invalid YAML: nested too deeply", file=file) from None
    finally:
        loader.dispose()
    return Source(file, data, lines)
