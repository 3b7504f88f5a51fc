"""Writing files safely: a reader sees the old file or the complete new one, never a part.

>>> import tempfile, pathlib
>>> folder = pathlib.Path(tempfile.mkdtemp())
>>> write_atomic(folder / "a.txt", "one\\n").read_text()
'one\\n'
>>> sorted(p.name for p in folder.iterdir())
['a.txt']
"""
from __future__ import annotations

import contextlib
import os
import re
import tempfile
from pathlib import Path

__all__ = ["write_atomic", "new_file_mode", "probe_writable", "TEMPORARY_RE"]

TEMPORARY_RE = re.compile(r"\..+\.[A-Za-z0-9_]{8}\.tmp")   # the names of write_atomic's temporary files


def new_file_mode() -> int:
    """The mode an ordinary new file gets here (0666 less the umask), not ``mkstemp``'s 0600."""
    mask = os.umask(0o022)
    os.umask(mask)
    return 0o666 & ~mask


def probe_writable(folder: Path) -> None:
    """Create a file in ``folder`` and remove it again: an OSError says the folder cannot be written
    (read-only, no permission, a full or read-only file system). The file is named like
    :func:`write_atomic`'s temporary files, so one a kill left behind is found as such."""
    fd, name = tempfile.mkstemp(prefix=".kinsolve-probe.", suffix=".tmp", dir=folder)
    os.close(fd)
    os.unlink(name)


def write_atomic(path: Path, data: bytes | str) -> Path:
    """Replace ``path`` by ``data`` (text is written as UTF-8, line ends as given) all at once:
    a temporary file in the same folder, flushed to disk, then ``os.replace``.  The file keeps
    the permissions of the one it replaces (a new one gets :func:`new_file_mode`); a file whose
    content is unchanged is not touched.  Returns ``path``."""
    if isinstance(data, str):
        data = data.encode("utf-8")
    if path.is_file() and path.read_bytes() == data:
        return path
    path.parent.mkdir(parents=True, exist_ok=True)
    mode = path.stat().st_mode & 0o7777 if path.exists() else new_file_mode()
    fd, temporary = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    try:
        with os.fdopen(fd, "wb") as f:
            f.write(data)
            f.flush()
            os.fsync(f.fileno())
        os.chmod(temporary, mode)
        os.replace(temporary, path)
    except BaseException:
        with contextlib.suppress(OSError):
            os.unlink(temporary)
        raise
    return path
