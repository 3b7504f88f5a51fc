"""A student's submission file -> :class:`Submission`, whatever the file holds.

Submissions are untrusted.  Reading one never raises: a file that cannot be used
(missing, a link, too large, empty, binary, not UTF-8, broken YAML or JSON, no
student id) becomes a Submission whose ``error`` says why, and the batch goes on.
YAML goes through :mod:`kinsolve.yamlsource` (safe, no aliases, no duplicate
keys); JSON through :mod:`json` with duplicate keys refused.  Values stay plain
data here; they are parsed, with the whitelist parser, when they are graded.

A submission::

    student: s1234567            # required: letters, digits and . _ - + @ (up to 64)
    name: Alice Example          # optional
    email: alice@example.org     # optional
    answers:                     # problem id -> item -> value
      p1:
        n_3: [7*c4, 7*s4, 8 + 6*sqrt(2)*c4]
        tau_value: [18.707, 12.707, 16.485, 8]
"""
from __future__ import annotations

import json
import os
import re
import stat
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Mapping

from .. import yamlsource
from ..errors import InputError

MAX_BYTES = 256_000
SUFFIXES = (".yaml", ".yml", ".json")
FIELDS = ("student", "name", "email", "answers")
STUDENT_RE = re.compile(r"[A-Za-z0-9][A-Za-z0-9._+@-]{0,63}")
_CONTROL_RE = re.compile(r"[\x00-\x1f\x7f]")


@dataclass(frozen=True)
class Submission:
    """One file's content: who (``student``) and ``answers`` (problem -> item -> plain value)."""

    file: str
    student: str | None = None
    name: str = ""
    email: str = ""
    answers: Mapping[str, Mapping[str, Any]] = field(default_factory=dict)
    notes: tuple[str, ...] = ()
    error: str | None = None


def _refuse(file: str, why: str, **known) -> Submission:
    """A submission that cannot be graded; ``why`` is made one line of at most 300 characters."""
    why = " ".join(why.split())
    return Submission(file, error=why if len(why) <= 300 else why[:299] + "…", **known)


def _read_bytes(path: Path) -> bytes | str:
    """The file's bytes, or the reason it cannot be used."""
    try:
        info = path.lstat()
    except OSError as exc:
        return f"cannot read: {exc.strerror or exc}"
    if stat.S_ISLNK(info.st_mode):
        return "is a symbolic link; links are not followed"
    if not stat.S_ISREG(info.st_mode):
        return "is not a regular file"
    if info.st_size > MAX_BYTES:
        return f"file of {info.st_size} bytes is larger than the limit of {MAX_BYTES // 1000} kB"
    try:
        with open(path, "rb") as handle:
            return handle.read(MAX_BYTES + 1)
    except OSError as exc:
        return f"cannot read: {exc.strerror or exc}"


def _json(text: str, file: str) -> Any:
    def pairs(items):
        keys = [k for k, _ in items]
        duplicate = next((k for k in keys if keys.count(k) > 1), None)
        if duplicate is not None:
            raise InputError(f"duplicate key {duplicate!r}", file=file)
        return dict(items)
    try:
        return json.loads(text, object_pairs_hook=pairs)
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


def _student_id(value: Any, source: yamlsource.Source | None, lines: list[str]) -> str:
    """The id as written; a YAML number keeps its digits (``0123`` would read as octal 83)."""
    if value is None:
        raise ValueError("missing field 'student' (the student's id)")
    if isinstance(value, int) and not isinstance(value, bool) and source is not None:
        line = source.line(("student",))
        text = lines[line - 1] if line is not None and 0 < line <= len(lines) else ""
        match = re.search(r"student\s*:\s*([0-9][0-9_]*)\s*(#.*)?$", text)
        if match:
            return match.group(1)
    if isinstance(value, bool) or not isinstance(value, (str, int)):
        raise ValueError(f"'student' must be an id (text), got {yamlsource.describe(value)}")
    ident = str(value).strip()
    if not STUDENT_RE.fullmatch(ident):
        shown = ident if len(ident) <= 40 else ident[:37] + "..."
        raise ValueError(f"'student' id {shown!r} is not allowed: use up to 64 letters, digits "
                         "and . _ - + @, starting with a letter or digit")
    return ident


def _optional_text(data: dict, key: str, limit: int = 200) -> tuple[str, str | None]:
    value = data.get(key)
    if value is None:
        return "", None
    if not isinstance(value, str) or _CONTROL_RE.search(value) or len(value) > limit:
        return "", f"field {key!r} ignored: expected a line of text of at most {limit} characters"
    return value.strip(), None


def parse_submission(text: str, file: str) -> Submission:
    """A submission from its text (YAML, or JSON when ``file`` ends in .json)."""
    source = None
    try:
        if file.lower().endswith(".json"):
            data = _json(text, file)
        else:
            source = yamlsource.loads(text, file)
            data = source.data
    except InputError as exc:
        return _refuse(file, exc.what + (f" (line {exc.line})" if exc.line else ""))
    if not isinstance(data, dict):
        return _refuse(file, f"expected a mapping with 'student' and 'answers', got {yamlsource.describe(data)}")
    try:
        student = _student_id(data.get("student"), source, text.splitlines())
    except ValueError as exc:
        return _refuse(file, str(exc))
    notes = [f"unknown field {k!r} ignored (fields: {', '.join(FIELDS)})" for k in data if k not in FIELDS]
    name, note = _optional_text(data, "name")
    email, note2 = _optional_text(data, "email", 254)
    notes += [n for n in (note, note2) if n]
    answers = data.get("answers")
    if not isinstance(answers, dict):
        return _refuse(file, f"'answers' must be a mapping problem -> item -> value, got "
                       f"{yamlsource.describe(answers)}", student=student, name=name, email=email,
                       notes=tuple(notes))
    clean, problems = {}, []
    for pid, items in answers.items():
        if isinstance(items, dict):
            clean[str(pid)] = {str(k): v for k, v in items.items()}
        else:
            problems.append(f"answers of problem {str(pid)[:40]!r} ignored: expected a mapping item -> value")
    return Submission(file, student, name, email, clean, tuple(notes + problems))


def read_submission(path: str | Path, display: str | None = None) -> Submission:
    """Read one submission file (see the module docstring); never raises for bad content."""
    path = Path(path)
    file = display or path.name
    raw = _read_bytes(path)
    if isinstance(raw, str):
        return _refuse(file, raw)
    if len(raw) > MAX_BYTES:
        return _refuse(file, f"file is larger than the limit of {MAX_BYTES // 1000} kB")
    text, why = _decode(raw, file)
    if text is None:
        return _refuse(file, why)
    return parse_submission(text, file)


def find_submissions(root: Path) -> tuple[list[tuple[Path, str]], list[str]]:
    """Submission files under a folder, and the names of its other files.

    The folder is walked recursively without following links to folders; names that
    start with a dot are skipped; both lists are sorted by the name relative to ``root``
    (a link to a file is listed, and refused when read).
    """
    found, others = [], []
    for folder, subfolders, names in os.walk(root, followlinks=False):
        subfolders[:] = sorted(d for d in subfolders if not d.startswith("."))
        for name in names:
            if name.startswith("."):
                continue
            path = Path(folder) / name
            relative = path.relative_to(root).as_posix()
            if path.suffix.lower() in SUFFIXES:
                found.append((path, relative))
            else:
                others.append(relative)
    return sorted(found, key=lambda pair: pair[1]), sorted(others)
