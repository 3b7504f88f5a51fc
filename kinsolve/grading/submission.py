"""A student's submission file -> :class:`Submission`, whatever the file holds.

Submissions are untrusted.  Reading one never raises: a file that cannot be used
(missing, a link, several names, too large, empty, binary, not UTF-8, broken YAML or
JSON, no valid student id) becomes a Submission whose ``error`` says why, and the batch
goes on.  Files are opened without following links and checked on the opened
descriptor before a bounded read (:func:`kinsolve.io.yamlsource.read_limited`).  YAML goes
through :mod:`kinsolve.io.yamlsource` (safe, no aliases, no duplicate or complex keys);
JSON through :mod:`json` with duplicate keys refused.  Values stay plain data here;
they are parsed, with the whitelist parser, when they are graded.

The student id is text, checked the same way whatever YAML or JSON made of it: the
characters as written (``0x1F`` stays ``0x1F``, ``0123`` stays ``0123``; ``1:30``, which
YAML reads as 90, is refused for its colon), never trimmed.

A submission::

    student: s1234567            # required: letters, digits and . _ - + @ (up to 64)
    name: Alice Example          # optional
    email: alice@example.org     # optional
    lms_id: 52017                # optional: the student's user id in the learning platform (Canvas's ID)
    answers:                     # problem id -> item -> value
      p1:
        n_3: [7*c4, 7*s4, 8 + 6*sqrt(2)*c4]
        tau_value: [18.707, 12.707, 16.485, 8]
"""
from __future__ import annotations

import json
import os
import re
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Iterable, Mapping

from ..io import yamlsource
from ..errors import InputError

MAX_BYTES = 256_000
SUFFIXES = (".yaml", ".yml", ".json")
FIELDS = ("student", "name", "email", "lms_id", "answers")
LMS_ID_RE = re.compile(r"[0-9]{1,20}")
STUDENT_RE = re.compile(r"[A-Za-z0-9][A-Za-z0-9._+@-]{0,63}")
NULL_TAG = "tag:yaml.org,2002:null"
EMAIL_RE = re.compile(r"[A-Za-z0-9._%+-]+@[A-Za-z0-9-]+(\.[A-Za-z0-9-]+)+")
MARKUP_CHARACTERS = set("<>[]{}|`\\")   # no name has them; markup and links need them
MAX_LISTED = 5          # names a note lists before "and N more"


class Note(str):
    """A note on a submission (a name that was ignored): its text, and its ``kind`` for counting
    ("unknown item", "field 'name'" ...).  A note never makes a submission need a person."""

    kind: str

    def __new__(cls, text: str, kind: str) -> "Note":
        note = super().__new__(cls, text)
        note.kind = kind
        return note

    def __reduce__(self):
        return Note, (str(self), self.kind)


@dataclass(frozen=True)
class Submission:
    """One file's content: who (``student``) and ``answers`` (problem -> item -> plain value)."""

    file: str
    student: str | None = None
    name: str = ""
    email: str = ""
    lms_id: str = ""
    answers: Mapping[str, Mapping[str, Any]] = field(default_factory=dict)
    notes: tuple[str, ...] = ()
    error: str | None = None


def short(text: str, limit: int = 300) -> str:
    """One line of at most ``limit`` characters."""
    text = " ".join(str(text).split())
    return text if len(text) <= limit else text[:limit - 1] + "…"


def quoted(name: Any) -> str:
    """A name from a file, for a message: ``repr``, at most 40 characters."""
    text = repr(str(name))
    return text if len(text) <= 40 else text[:36] + "...'"


def names_note(what: str, names: Iterable[Any], tail: str, quote=quoted) -> Note:
    """One note for every name of a kind: "unknown items 'a', 'b', … (12 in all) ignored; …"."""
    names = list(names)
    shown = ", ".join(quote(n) for n in names[:MAX_LISTED])
    if len(names) > MAX_LISTED:
        shown += f", … ({len(names)} in all)"
    return Note(f"{what}{'s' if len(names) > 1 else ''} {shown} ignored; {tail}", what)


def _refuse(file: str, why: str, **known) -> Submission:
    """A submission that cannot be graded; ``why`` is made one line of at most 300 characters."""
    return Submission(file, error=short(why), **known)


def _read_bytes(path: Path) -> bytes | str:
    """The file's bytes, or the reason it cannot be used (a link, several names, too large ...)."""
    try:
        return yamlsource.read_limited(path, MAX_BYTES, single_link=True)
    except InputError as exc:
        return exc.what


class _JsonFloat(float):
    """A JSON number with a fraction or exponent, remembering its text (an id ``1e3`` stays ``1e3``)."""

    def __new__(cls, text: str) -> "_JsonFloat":
        value = super().__new__(cls, text)
        value.text = text
        return value

    def __repr__(self) -> str:
        return float.__repr__(self)


def _json_integer(text: str) -> int | yamlsource.LongInteger:
    """A JSON integer, or -- too long to convert -- a description of it (as for YAML)."""
    return yamlsource.LongInteger.of(text) if yamlsource.too_long(text) else int(text)


def _json(text: str, file: str) -> Any:
    def pairs(items):
        found = dict(items)
        if len(found) < len(items):            # a duplicate: find the first, in one pass
            seen = set()
            duplicate = next(k for k, _ in items if k in seen or seen.add(k))
            raise InputError(f"duplicate key {quoted(duplicate)}", file=file)
        return found
    try:
        return json.loads(text, object_pairs_hook=pairs, parse_float=_JsonFloat, parse_int=_json_integer)
    except json.JSONDecodeError as exc:
        raise InputError(f"invalid JSON: {exc.msg}", file=file, line=exc.lineno) from None
    except RecursionError:
        raise InputError("invalid JSON: nested too deeply", file=file) from None
    except ValueError:
        raise InputError("invalid JSON: a number with too many digits", file=file) from None


def _decode(raw: bytes, file: str) -> tuple[str | None, str | None]:
    """(text, None) or (None, reason)."""
    if not raw.strip():
        return None, "empty file"
    if b"\x00" in raw:
        return None, "not a text file (binary data)"
    try:
        return raw.decode("utf-8-sig"), None
    except UnicodeDecodeError as exc:
        return None, f"not UTF-8 text (byte {raw[exc.start]:#04x} at offset {exc.start})"


def _id_text(data: dict, source: yamlsource.Source | None, name: str = "student") -> str | None:
    """An id's characters as written: a YAML scalar's text whatever its type, a JSON value's."""
    if source is not None and (name,) in source.scalars:
        tag, text = source.scalars[(name,)]
        return None if tag == NULL_TAG else text
    value = data.get(name)
    if value is None:
        return None
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, _JsonFloat):
        return value.text
    if isinstance(value, (str, int)):
        return str(value)
    raise ValueError(f"'{name}' must be an id (text), got {yamlsource.describe(value)}")


def _student_id(data: dict, source: yamlsource.Source | None) -> str:
    ident = _id_text(data, source)
    if ident is None:
        raise ValueError("missing field 'student' (the student's id)")
    if not STUDENT_RE.fullmatch(ident):
        raise ValueError(f"'student' id {quoted(ident)} is not allowed: use up to 64 letters, digits "
                         "and . _ - + @, starting with a letter or digit (no spaces)")
    return ident


def _name(data: dict) -> tuple[str, Note | None]:
    """The optional name: one line of at most 200 characters, none of ``< > [ ] { } | ` \\``."""
    value = data.get("name")
    if value is None:
        return "", None
    if not isinstance(value, str) or not value.isprintable() or len(value) > 200 or MARKUP_CHARACTERS & set(value):
        return "", Note("field 'name' ignored: expected a line of text of at most 200 characters, without "
                        "< > [ ] { } | ` \\", "field 'name'")
    return value.strip(), None


def _email(data: dict) -> tuple[str, Note | None]:
    """The optional email address: local@domain, ASCII, at most 254 characters."""
    value = data.get("email")
    if value is None:
        return "", None
    if not isinstance(value, str) or len(value) > 254 or not EMAIL_RE.fullmatch(value.strip()):
        return "", Note("field 'email' ignored: expected an email address such as name@example.org", "field 'email'")
    return value.strip(), None


def _lms_id(data: dict, source: yamlsource.Source | None) -> tuple[str, Note | None]:
    """The optional user id in the learning platform: digits as written (``0123`` stays ``0123``)."""
    try:
        ident = _id_text(data, source, "lms_id")
    except ValueError:
        ident = ""
    if ident is None:
        return "", None
    if not LMS_ID_RE.fullmatch(ident):
        return "", Note("field 'lms_id' ignored: expected the student's user id in the learning platform "
                        "(up to 20 digits)", "field 'lms_id'")
    return ident, None


def _answers(answers: dict) -> tuple[dict, list[str]]:
    clean, refused = {}, []
    for pid, items in answers.items():
        if isinstance(items, dict):
            clean[str(pid)] = {str(k): v for k, v in items.items()}
        else:
            refused.append(pid)
    notes = [names_note("answers of problem", refused, "expected a mapping item -> value")] if refused else []
    return clean, notes


def parse_submission(text: str, file: str) -> Submission:
    """A submission from its text (YAML, or JSON when ``file`` ends in .json)."""
    source = None
    try:
        if file.lower().endswith(".json"):
            data = _json(text, file)
        else:
            source = yamlsource.loads(text, file, raw=(("student",), ("lms_id",)), untrusted=True)
            data = source.data
    except InputError as exc:
        return _refuse(file, exc.what + (f" (line {exc.line})" if exc.line else ""))
    if not isinstance(data, dict):
        return _refuse(file, "expected a mapping with 'student' and 'answers', got "
                       + yamlsource.describe(data, excerpt=False))
    try:
        student = _student_id(data, source)
    except ValueError as exc:
        return _refuse(file, str(exc))
    unknown = [k for k in data if k not in FIELDS]
    notes = [names_note("unknown field", unknown, "the fields are: " + ", ".join(FIELDS))] if unknown else []
    name, note = _name(data)
    email, note2 = _email(data)
    lms_id, note3 = _lms_id(data, source)
    notes += [n for n in (note, note2, note3) if n]
    answers = data.get("answers")
    if not isinstance(answers, dict):
        return _refuse(file, f"'answers' must be a mapping problem -> item -> value, got "
                       f"{yamlsource.describe(answers)}", student=student, name=name, email=email,
                       lms_id=lms_id, notes=tuple(notes))
    clean, problems = _answers(answers)
    return Submission(file, student, name, email, lms_id, clean, tuple(notes + problems))


def read_submission(path: str | Path, display: str | None = None) -> Submission:
    """Read one submission file (see the module docstring); never raises for bad content."""
    path = Path(path)
    file = display or path.name
    raw = _read_bytes(path)
    if isinstance(raw, str):
        return _refuse(file, raw)
    text, why = _decode(raw, file)
    if text is None:
        return _refuse(file, why)
    return parse_submission(text, file)


def find_submissions(root: Path) -> tuple[list[tuple[Path, str]], list[str]]:
    """Submission files under a folder, and the names of its other files.

    The folder is walked recursively without following links to folders; names that
    start with a dot are skipped; both lists are sorted by the name relative to ``root``.
    A link (to a file or a folder) and a folder that cannot be read are listed with the
    submissions, so that each is reported (as not read, and why) rather than passed over.
    """
    found, others = [], []

    def unreadable(error: OSError) -> None:
        if error.filename and Path(error.filename) != root:
            found.append((Path(error.filename), Path(error.filename).relative_to(root).as_posix()))

    for folder, subfolders, names in os.walk(root, onerror=unreadable, followlinks=False):
        links = [d for d in subfolders if os.path.islink(os.path.join(folder, d))]
        subfolders[:] = sorted(d for d in subfolders if not d.startswith(".") and d not in links)
        for name in names + [d for d in links if not d.startswith(".")]:
            if name.startswith("."):
                continue
            path = Path(folder) / name
            relative = path.relative_to(root).as_posix()
            if path.suffix.lower() in SUFFIXES or name in links:
                found.append((path, relative))
            else:
                others.append(relative)
    return sorted(found, key=lambda pair: pair[1]), sorted(others)
