"""The one atomic file writer, used by reports and by grading's outputs."""
import os

import pytest

from kinsolve.io.files import TEMPORARY_RE, write_atomic


def test_text_and_bytes_are_written_whole_and_unchanged_files_are_left_alone(tmp_path):
    path = write_atomic(tmp_path / "sub" / "a.csv", "x,y\r\n1,2\r\n")
    assert path.read_bytes() == b"x,y\r\n1,2\r\n"                   # line ends as given, UTF-8
    stamp = path.stat().st_mtime_ns, path.stat().st_ino
    write_atomic(path, b"x,y\r\n1,2\r\n")
    assert (path.stat().st_mtime_ns, path.stat().st_ino) == stamp
    write_atomic(path, "é")
    assert path.read_bytes() == "é".encode() and path.stat().st_ino != stamp[1]
    assert sorted(p.name for p in path.parent.iterdir()) == ["a.csv"]


def test_a_replaced_file_keeps_its_permissions_and_a_new_one_follows_the_umask(tmp_path):
    path = tmp_path / "a.md"
    path.write_text("old")
    path.chmod(0o600)
    write_atomic(path, "new")
    assert path.stat().st_mode & 0o777 == 0o600
    old = os.umask(0o027)
    try:
        assert write_atomic(tmp_path / "b.md", "new").stat().st_mode & 0o777 == 0o640
    finally:
        os.umask(old)


def test_a_failed_write_leaves_the_old_file_and_no_temporary_file(tmp_path, monkeypatch):
    path = tmp_path / "a.md"
    path.write_text("old")

    def full(src, dst):
        assert TEMPORARY_RE.fullmatch(os.path.basename(src))      # the name the cleaners look for
        raise OSError(28, "No space left on device")
    monkeypatch.setattr(os, "replace", full)
    with pytest.raises(OSError):
        write_atomic(path, "new")
    assert path.read_text() == "old" and [p.name for p in tmp_path.iterdir()] == ["a.md"]
