"""YAML files read safely, with the line of every value kept for error messages.

Files are checked to be regular files no larger than the limit on the opened descriptor (``fstat``) and read with a bounded read,
so a huge or sparse file, a pipe or a device is refused before anything is read;
untrusted files (submissions) are also opened without following a symbolic link.
``yaml.safe_load`` constructs only plain data (no Python objects); a second,
equally safe pass over the node tree records where each value stands, so that
an error can name the file, the field and the line.  Duplicate keys, which
``safe_load`` would silently collapse, are refused, as are aliases (``*a``, of any
value: they multiply what a small file costs) and keys that are lists or mappings.
Only JSON's kinds of value are read -- text, numbers, true/false, null, lists and mappings:
any other YAML tag (``!!set``, ``!!omap``, ``!!pairs``, ``!!binary``, a date that YAML reads
as ``!!timestamp``, the merge key ``<<``, any tag of one's own) is refused before anything is
constructed.  An integer of more than ``MAX_INTEGER_DIGITS`` digits (in any base: ``0x...``,
``0o...``, ``0b...``, YAML 1.1's octal ``0...`` and sexagesimal ``1:30``) is never converted:
in a file the user named it is an error, in an untrusted one a :class:`LongInteger` that
only describes it.  Messages never quote the content of a file beyond a short, escaped
excerpt of the offending value.
"""
from __future__ import annotations

import difflib
import errno
import os
import re
import stat
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Iterable

import yaml

from ..errors import InputError

MAX_FILE_BYTES = 2_000_000
MAX_MESSAGE = 160       # characters of a parser's own message that are shown
YAML_TAG = "tag:yaml.org,2002:"
STR_TAG, INT_TAG, TIMESTAMP_TAG = YAML_TAG + "str", YAML_TAG + "int", YAML_TAG + "timestamp"
JSON_TAGS = frozenset(YAML_TAG + kind for kind in ("str", "int", "float", "bool", "null", "seq", "map"))
LONG_TAG = "tag:kinsolve,2025:long-integer"     # given, while reading, to an integer too long to convert
MAX_INTEGER_DIGITS = 60  # digits of an integer as written that are converted (the expression parser's limit)
_BASES = (("0x", "hexadecimal"), ("0b", "binary"), ("0o", "octal"))
# one pass: compose the node tree (for lines, duplicates, aliases), then construct plain data
# from it -- the safe constructor only; libyaml's parser when PyYAML has it
SAFE_LOADER = getattr(yaml, "CSafeLoader", yaml.SafeLoader)
NUMBER_RE = re.compile(r"[+-]?(\d+\.?\d*|\.\d+)([eE][+-]?\d+)?")

FieldPath = tuple  # of str keys and int indices


@dataclass(frozen=True)
class LongInteger:
    """An integer of more than ``MAX_INTEGER_DIGITS`` digits in an untrusted file, in place of its
    value: converting it (and printing it) would cost time that grows with the square of its
    length, and Python refuses it beyond 4,300 digits. It is only described.

    >>> str(LongInteger.of("0x" + "f" * 4000)), str(LongInteger.of("-" + "9" * 70))
    ('an integer of 4,002 digits (hexadecimal)', 'an integer of 70 digits')
    """

    digits: int          # characters of the literal as written, without its sign
    base: str = ""       # "hexadecimal", "binary", "octal", "sexagesimal"; "" for decimal

    @classmethod
    def of(cls, text: str) -> "LongInteger":
        written = text.strip().lstrip("+-")
        lower = written.lower()
        base = next((name for prefix, name in _BASES if lower.startswith(prefix)), "")
        if not base and ":" in written:
            base = "sexagesimal"
        elif not base and len(written) > 1 and written.startswith("0"):
            base = "octal"
        return cls(len(written), base)

    def __str__(self) -> str:
        return f"an integer of {self.digits:,} digits" + (f" ({self.base})" if self.base else "")


def too_long(text: str) -> bool:
    """Whether an integer written as ``text`` has more than ``MAX_INTEGER_DIGITS`` digits (sign aside)."""
    return len(text.strip().lstrip("+-")) > MAX_INTEGER_DIGITS


def field_name(path: FieldPath) -> str:
    """A field's name in messages; positions in a list count from 1, as rows do (``links[3]`` is row 3).

    >>> field_name(('wrench', 'force', 1)), field_name(('links', 2, 'theta'))
    ('wrench.force[2]', 'links[3].theta')
    """
    out = ""
    for part in path:
        out += f"[{part + 1}]" if isinstance(part, int) else (f".{part}" if out else str(part))
    return out


@dataclass(frozen=True)
class Source:
    """A loaded YAML document: its data, its file name and the line of each field."""

    file: str
    data: Any
    lines: dict
    scalars: dict = field(default_factory=dict)   # path -> (tag, text as written), where asked for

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
        """The keys of a mapping node, checked against the allowed ones (a whole file that is
        not a mapping is described without quoting it)."""
        if not isinstance(self.value, dict):
            raise self.error(f"expected {what}, got {describe(self.value, excerpt=bool(self.path))}")
        allowed = tuple(dict.fromkeys(tuple(required) + tuple(optional)))
        for key in self.value:
            if key not in allowed:
                raise self.source.error(self.path + (key,), unknown("field", key, allowed))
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


def did_you_mean(name: Any, choices: Iterable[str]) -> str:
    """``"; did you mean 'wrench'?"`` when a choice is close to ``name`` (``difflib``), else ``""``."""
    if not isinstance(name, str):
        return ""
    close = difflib.get_close_matches(name, sorted(set(choices)), n=2, cutoff=0.6)
    if not close:
        return ""
    return "; did you mean " + " or ".join(repr(c) for c in close) + "?"


def unknown(kind: str, name: Any, choices: Iterable[str], listed: Iterable[str] | None = None) -> str:
    """``unknown task 'static'; did you mean 'statics'? Known tasks: ...`` (``listed``: what to list,
    default the choices, each once)."""
    choices = list(dict.fromkeys(choices))
    listing = ", ".join(dict.fromkeys(listed if listed is not None else choices)) or "none"
    short = isinstance(name, str) and len(repr(name)) <= 40
    hint = did_you_mean(name, choices) if short else ""
    shown = repr(name) if short else describe(name)
    return f"unknown {kind} {shown}" + (f"{hint} Known {kind}s: {listing}" if hint else f"; known {kind}s: {listing}")


def describe(value: Any, excerpt: bool = True) -> str:
    """A short description of a YAML value for messages: its kind and, with ``excerpt``, at most
    40 characters of it (``repr``: quotes and control characters escaped)."""
    if value is None:
        return "nothing (null)"
    if isinstance(value, LongInteger):
        return str(value)
    kind = {bool: "true/false", int: "a number", float: "a number", str: "the text",
            list: "a list", dict: "a mapping"}.get(type(value), type(value).__name__)
    if not excerpt:
        return {"the text": "a text"}.get(kind, kind)
    if isinstance(value, (str, int, float)) and not isinstance(value, bool):
        if isinstance(value, int) and abs(value).bit_length() > 200:
            return f"a number of about {int(abs(value).bit_length() * 0.30103)} digits"
        shown = repr(value) if len(repr(value)) <= 40 else repr(value)[:37] + "..."
        return f"{kind} {shown}"
    return kind


def _short(text: str) -> str:
    text = " ".join(str(text).split())
    return text if len(text) <= MAX_MESSAGE else text[:MAX_MESSAGE - 3] + "..."


# PyYAML's words for the usual slips, and what they mean for a hand-written file
_YAML_SLIPS = (
    ("mapping values are not allowed", "a ':' where this line cannot start a field: it is indented deeper "
                                       "than the field above it, or a text holding ': ' needs quotes"),
    ("did not find expected key", "the indentation of this line does not match the lines above it: the "
                                  "fields of one mapping start in the same column"),
    ("expected <block end>", "the indentation of this line does not match the lines above it: the fields "
                             "of one mapping start in the same column"),
    ("could not find expected ':'", "a line without ':' inside a mapping: write 'name: value'"),
    ("did not find expected '-' indicator", "the items of a list start with '-' in the same column"),
)


def _explained(problem: str, text: str, mark) -> str:
    """A parser's message in words that say what to fix: a tab, an indentation, a missing ':'."""
    if mark is not None and "cannot start any token" in problem:
        line = text.splitlines()[mark.line] if mark.line < len(text.splitlines()) else ""
        if "\t" in line[:mark.column + 1]:
            return (f"a tab character in column {line.index(chr(9)) + 1}: YAML indents with spaces only; "
                    f"replace the tab with spaces")
    for words, meaning in _YAML_SLIPS:
        if words in problem:
            return meaning.replace("this line", f"line {mark.line + 1}" if mark is not None else "this line")
    return _short(problem)


def _alias(file: str, path: FieldPath, line: int) -> InputError:
    return InputError("YAML aliases (*name) are not supported; write the value out",
                      file=file, field=field_name(path) or None, line=line)


def _shown_tag(tag: str) -> str:
    """A tag as one writes it (``!!set``), quoted, at most 40 characters."""
    shown = repr("!!" + tag[len(YAML_TAG):] if tag.startswith(YAML_TAG) else tag)
    return shown if len(shown) <= 40 else shown[:36] + "...'"


def _tag(node: yaml.Node) -> str | None:
    """Why a node's tag is refused (None: one of JSON's kinds)."""
    if node.tag in JSON_TAGS:
        return None
    if node.tag == TIMESTAMP_TAG:
        return ("a date or time, which YAML reads as such (a !!timestamp); kinsolve reads only text, numbers, "
                "true/false, null, lists and mappings: put the value in quotes if it is text")
    if node.tag == YAML_TAG + "merge":
        return "the YAML merge key '<<' is not supported; write the fields out"
    return (f"the YAML tag {_shown_tag(node.tag)} is not supported: kinsolve reads only text, numbers, "
            "true/false, null, lists and mappings; write the value without the tag")


class _Walk:
    """The pass over the node tree: lines, duplicate keys, aliases, tags, integers too long to
    convert, raw texts of chosen scalars (``untrusted``: long integers are kept as
    :class:`LongInteger`, not refused)."""

    def __init__(self, loader, file: str, wanted: tuple, untrusted: bool = False) -> None:
        self.loader, self.file, self.wanted, self.untrusted = loader, file, wanted, untrusted
        self.lines: dict = {}
        self.scalars: dict = {}
        self.seen: set[int] = set()          # ids of the nodes met: an alias is a node met twice

    def _refuse(self, path: FieldPath, line: int, what: str) -> InputError:
        return InputError(what, file=self.file, field=_short(field_name(path)) or None, line=line)

    def _checked(self, node: yaml.Node, path: FieldPath, line: int, as_text: bool = False) -> None:
        """Refuse a tag beyond JSON's kinds; give an integer too long to convert its own tag, or read
        it (and a date) as the text it is where its text is what counts (``as_text``)."""
        if as_text and isinstance(node, yaml.ScalarNode) and node.tag in (INT_TAG, TIMESTAMP_TAG):
            node.tag = STR_TAG
        why = _tag(node)
        if why is not None:
            raise self._refuse(path, line, why)
        if node.tag == INT_TAG and too_long(node.value):
            if not self.untrusted:
                raise self._refuse(path, line, f"{LongInteger.of(node.value)}: numbers of at most "
                                               f"{MAX_INTEGER_DIGITS} digits are read")
            node.tag = LONG_TAG

    def _key(self, key_node: yaml.Node, path: FieldPath):
        """The key a mapping entry will have: its text, or for a number (``0x1F``, ``1:30``) its value
        (an untrusted integer too long to convert: its text)."""
        line = key_node.start_mark.line + 1
        if not isinstance(key_node, yaml.ScalarNode):
            raise self._refuse(path, line, "a key must be a plain value (text or a number), not a list or a mapping")
        self._checked(key_node, path, line,
                      as_text=self.untrusted and key_node.tag == INT_TAG and too_long(key_node.value))
        if key_node.tag == STR_TAG:
            return key_node.value
        return self.loader.construct_object(key_node)

    def visit(self, node: yaml.Node, path: FieldPath, near: int | None = None) -> None:
        """``near``: the line of the key or list that holds the node (an alias has its anchor's marks)."""
        line = self.lines[path] = node.start_mark.line + 1
        if id(node) in self.seen:
            raise _alias(self.file, path, near or line)
        self.seen.add(id(node))
        wanted = path in self.wanted
        if wanted and isinstance(node, yaml.ScalarNode):
            self.scalars[path] = (node.tag, node.value)
        self._checked(node, path, line, as_text=wanted)
        if isinstance(node, yaml.MappingNode):
            keys = set()
            for key_node, value_node in node.value:
                if id(key_node) in self.seen:
                    raise _alias(self.file, path, key_node.start_mark.line + 1)
                self.seen.add(id(key_node))
                key = self._key(key_node, path)
                if key in keys:
                    raise InputError(f"duplicate key {_short(repr(key))}", file=self.file,
                                     field=_short(field_name(path + (key,))), line=key_node.start_mark.line + 1)
                keys.add(key)
                self.visit(value_node, path + (key,), key_node.start_mark.line + 1)
        elif isinstance(node, yaml.SequenceNode):
            for i, item in enumerate(node.value):
                self.visit(item, path + (i,), line)
                line = item.end_mark.line + 1


def read_limited(path: str | Path, limit: int, *, follow_links: bool = False,
                 single_link: bool = False) -> bytes:
    """The bytes of a regular file of at most ``limit`` bytes.

    Untrusted files (submissions) are opened without following a symbolic link; a file
    the user named (a problem, ``robots.yaml``, a sheet) may be one (``follow_links``).
    The checks run on the opened descriptor (``fstat``), before anything is read, and the
    read itself stops after ``limit + 1`` bytes (a file that grows meanwhile). With
    ``single_link``, a file with several names (hard links) is refused as well. A pipe is
    opened without blocking and refused. Every failure is an InputError naming the file.
    """
    file = str(path)
    nofollow = 0 if follow_links else getattr(os, "O_NOFOLLOW", 0)
    if not follow_links and not nofollow and os.path.islink(path):
        raise InputError("is a symbolic link; links are not followed (name the file it points to)", file=file)
    flags = os.O_RDONLY | nofollow | getattr(os, "O_NONBLOCK", 0) | getattr(os, "O_CLOEXEC", 0) \
        | getattr(os, "O_BINARY", 0)
    try:
        fd = os.open(path, flags)
    except FileNotFoundError:
        raise InputError("no such file", file=file) from None
    except ValueError:                   # a NUL character in the name
        raise InputError("no such file (the name holds a NUL character)", file=file) from None
    except OSError as exc:
        if exc.errno in (errno.ELOOP, getattr(errno, "EMLINK", -1), getattr(errno, "EFTYPE", -1)):
            raise InputError("is a symbolic link; links are not followed (name the file it points to)",
                             file=file) from None
        raise InputError(f"cannot read: {exc.strerror or exc}", file=file) from None
    try:
        info = os.fstat(fd)
        if stat.S_ISDIR(info.st_mode):
            raise InputError("not a file (a folder)", file=file)
        if not stat.S_ISREG(info.st_mode):
            raise InputError("not a regular file (a pipe, device or socket is not read)", file=file)
        if single_link and info.st_nlink > 1:
            raise InputError(f"has {info.st_nlink} names (hard links); a file with several names is not read",
                             file=file)
        if info.st_size > limit:
            raise InputError(f"file of {info.st_size} bytes is larger than the limit of {limit // 1000} kB",
                             file=file)
        chunks, left = [], limit + 1
        while left > 0:
            chunk = os.read(fd, min(left, 1 << 20))
            if not chunk:
                break
            chunks.append(chunk)
            left -= len(chunk)
    except OSError as exc:
        raise InputError(f"cannot read: {exc.strerror or exc}", file=file) from None
    finally:
        os.close(fd)
    data = b"".join(chunks)
    if len(data) > limit:
        raise InputError(f"file is larger than the limit of {limit // 1000} kB", file=file)
    return data


def load(path: str | Path) -> Source:
    """Read and parse a YAML file the user named safely (:func:`read_limited`, :func:`loads`);
    every failure is an InputError naming the file."""
    file = str(path)
    raw = read_limited(path, MAX_FILE_BYTES, follow_links=True)
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise InputError(f"not UTF-8 text (byte {raw[exc.start]:#04x} at offset {exc.start})", file=file) from None
    return loads(text, file)


class _Loader(SAFE_LOADER):
    """The safe loader, and a :class:`LongInteger` for an integer the walk found too long to convert."""


_Loader.add_constructor(LONG_TAG, lambda loader, node: LongInteger.of(node.value))


def loads(text: str, file: str = "<text>", raw: tuple = (), untrusted: bool = False) -> Source:
    """Parse YAML text safely (see :func:`load`). ``raw``: paths of scalars whose text as written
    (and resolved tag) the source keeps, in ``scalars`` -- ``0x1F`` stays ``0x1F``, and a date or
    an integer there is read as that text. ``untrusted`` (a submission): an integer too long to
    convert is a :class:`LongInteger` in the data, not an error."""
    loader = _Loader(text)
    walk = _Walk(loader, file, tuple(raw), untrusted)
    try:
        root = loader.get_single_node()
        data = None
        if root is not None:
            walk.visit(root, ())
            data = loader.construct_document(root)
    except yaml.MarkedYAMLError as exc:
        mark = exc.problem_mark or exc.context_mark
        line = mark.line + 1 if mark else None
        problem = exc.problem or exc.context or ""
        if "nesting depth" in problem:
            problem = "nested too deeply"
        raise InputError(f"invalid YAML: {_explained(problem, text, mark)}", file=file, line=line) from None
    except yaml.YAMLError as exc:
        raise InputError(f"invalid YAML: {_short(exc)}", file=file) from None
    except RecursionError:
        raise InputError("invalid YAML: nested too deeply", file=file) from None
    except ValueError as exc:            # '!!int abc', '!!float x' ...
        raise InputError(f"invalid YAML: a value that cannot be read ({_short(exc)})", file=file) from None
    finally:
        loader.dispose()
    return Source(file, data, walk.lines, walk.scalars)
