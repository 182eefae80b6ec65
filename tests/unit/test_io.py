"""washenv.io's writes leave whole files and whole lines, whatever fails."""

from __future__ import annotations

import errno
import os

import pytest

from washenv import io as wio


def test_rows_to_csv_without_a_header_is_the_lines_after_it():
    rows = [{"a": 1, "b": "x,y"}, {"a": 2.5, "b": ""}]
    whole = wio.rows_to_csv(rows, ["a", "b"])
    assert whole == 'a,b\n1,"x,y"\n2.5,\n'
    assert wio.rows_to_csv(rows, ["a", "b"], header=False) == whole.split("\n", 1)[1]


def test_an_append_that_fails_is_cut_back_to_whole_lines(tmp_path, monkeypatch):
    path = tmp_path / "episodes.csv"
    wio.atomic_write_text(path, "a,b\n1,2\n")
    wio.append_text(path, "3,4\n")
    assert path.read_text() == "a,b\n1,2\n3,4\n"

    def full(fd):
        raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))

    monkeypatch.setattr(wio.os, "fsync", full)
    with pytest.raises(OSError, match=r"\[Errno 28\] No space left on device: .*episodes.csv"):
        wio.append_text(path, "5,6\n7,8\n")
    assert path.read_text() == "a,b\n1,2\n3,4\n"  # the part written is gone
