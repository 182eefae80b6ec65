"""File IO shared by every layer: atomic writes (readers see the old file or the new one,
never a part), CSV text from rows, and the numeric-CSV reader of training logs. Imports
nothing of washenv."""

from __future__ import annotations

import csv
import io
import os
import tempfile
from collections.abc import Iterable, Mapping
from pathlib import Path
from typing import Any

import numpy as np

_UMASK = os.umask(0)
os.umask(_UMASK)


def atomic_write_bytes(path: Path, data: bytes) -> None:
    """Write a file so that readers see the old content or the new, never a part.

    Any failure (a full disk, a read-only directory, an interrupt) removes the temp
    file and leaves ``path`` as it was; an OSError is raised again with its errno and
    ``path`` as its filename, so its message names the file ("[Errno 28] No space left
    on device: '.../episodes.csv'").
    """
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    except OSError as exc:
        raise OSError(exc.errno, exc.strerror, str(path)) from exc
    try:
        os.fchmod(fd, 0o666 & ~_UMASK)  # mkstemp's 0600 would hide results from others
        with os.fdopen(fd, "wb") as f:
            f.write(data)
            f.flush()
            os.fsync(f.fileno())  # a full disk shows here, before the rename
        os.replace(tmp, path)
    except BaseException as exc:
        Path(tmp).unlink(missing_ok=True)
        if isinstance(exc, OSError) and exc.errno is not None:
            raise OSError(exc.errno, exc.strerror, str(path)) from exc
        raise


def atomic_write_text(path: Path, text: str) -> None:
    atomic_write_bytes(path, text.encode())


def append_text(path: Path, text: str) -> None:
    """Append ``text`` (whole lines) to an existing file in one write, flushed to disk.

    A failure (a full disk, an interrupt) truncates the file back to its old size, so it
    holds whole lines only, and an OSError is raised again naming ``path``."""
    try:
        with open(path, "ab") as f:
            size = f.tell()
            try:
                f.write(text.encode())
                f.flush()
                os.fsync(f.fileno())
            except BaseException:
                f.truncate(size)
                raise
    except OSError as exc:
        if exc.errno is None:
            raise
        raise OSError(exc.errno, exc.strerror, str(path)) from exc


def atomic_write_npz(path: Path, arrays: Mapping[str, np.ndarray]) -> None:
    buf = io.BytesIO()
    np.savez(buf, **arrays)  # type: ignore[arg-type]  # the stub mistypes **kwds
    atomic_write_bytes(path, buf.getvalue())


def rows_to_csv(rows: Iterable[Mapping[str, Any]], columns: Iterable[str], *,
                header: bool = True) -> str:
    """CSV text (a header unless ``header`` is False, then one line per row,
    "\\n"-terminated) of ``columns`` of ``rows``; KeyError for a row that lacks one."""
    columns = list(columns)
    buf = io.StringIO()
    w = csv.DictWriter(buf, fieldnames=columns, lineterminator="\n")
    if header:
        w.writeheader()
    for r in rows:
        w.writerow({k: r[k] for k in columns})
    return buf.getvalue()


def read_float_csv(path: Path) -> list[dict[str, float]]:
    """Rows of a CSV whose every column is a number (training logs); [] if absent."""
    if not path.is_file():
        return []
    with path.open(newline="") as f:
        return [{k: float(v) for k, v in row.items()} for row in csv.DictReader(f)]
