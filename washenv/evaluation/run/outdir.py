"""An evaluation's output directory: its lock, its preparation, and the check that an
existing summary.json may be rebuilt.

- **Two runs into one directory**: ``OUT/.lock`` is held (``fcntl.flock``) for the whole
  run; a second run refuses at once, naming the holder's pid (:func:`output_lock`).
- ``--overwrite`` empties the directory (the lock excepted), ``--resume`` keeps it, and
  without either a directory that holds results is refused (:func:`prepare_out_dir`);
  one that a failed run left with only its config.json is not.
- **A corrupt summary.json** (truncated, not JSON): ``resume`` and ``washenv report``
  refuse with a ValueError naming the file, and leave it as it is
  (:func:`check_summary_file`).
- **A resume under another protocol** (another load set, seed or env, or a kept policy
  whose env or tuned choice changed) is refused before anything is written
  (:func:`check_resumable`).
"""

from __future__ import annotations

import contextlib
import errno
import fcntl
import json
import os
import shutil
from collections.abc import Iterator
from pathlib import Path
from typing import Any


def check_summary_file(path: Path) -> dict[str, Any] | None:
    """The summary at ``path`` (None when there is none); ValueError naming ``path`` when
    it exists but is not a JSON object (truncated or damaged): it is left as it is for
    inspection, and is rebuilt once removed."""
    if not path.is_file():
        return None
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except (ValueError, UnicodeDecodeError) as exc:
        raise ValueError(f"{path}: not valid JSON ({exc}); left as it is: it is rebuilt "
                         "from episodes.csv once you remove it") from None
    if not isinstance(data, dict):
        raise ValueError(f"{path}: not a JSON object; left as it is: it is rebuilt from "
                         "episodes.csv once you remove it")
    return data


LOCK_NAME = ".lock"


@contextlib.contextmanager
def output_lock(out: Path) -> Iterator[None]:
    """Hold ``out/.lock`` (an exclusive ``fcntl.flock``) for the block; ValueError naming
    the holder's pid when another process holds it. The file is never removed (removing
    a lock file lets two processes lock different files); it holds the last pid."""
    path = out / LOCK_NAME
    try:
        fd = os.open(path, os.O_RDWR | os.O_CREAT, 0o666)
        writable = True
    except OSError as exc:  # a read-only directory: lock an existing file for reading
        if exc.errno not in (errno.EROFS, errno.EACCES, errno.EPERM) or not path.is_file():
            raise OSError(exc.errno, exc.strerror, str(path)) from exc
        fd, writable = os.open(path, os.O_RDONLY), False
    try:
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            holder = os.pread(fd, 32, 0).decode(errors="replace").strip() or "unknown"
            raise ValueError(f"--out {out}: another evaluation (pid {holder}) is writing to "
                             f"this directory ({path} is locked); wait for it to finish or "
                             "give another --out") from None
        if writable:
            with contextlib.suppress(OSError):  # the pid is for messages only
                os.ftruncate(fd, 0)
                os.pwrite(fd, f"{os.getpid()}\n".encode(), 0)
        yield
    finally:
        os.close(fd)


def prepare_out_dir(out: Path, *, overwrite: bool, resume: bool) -> None:
    """Check (and with ``overwrite`` empty) ``out``; the caller holds its lock, which is
    not counted as content and is kept."""
    if out.exists() and not out.is_dir():
        raise ValueError(f"--out {out}: exists and is not a directory")
    contents = [p for p in out.iterdir() if p.name != LOCK_NAME] if out.is_dir() else []
    # A run that failed before its first episode left only its config.json (and perhaps
    # an empty traces/): no result is lost by starting again, so its rerun is not refused.
    holds_results = [p for p in contents if p.name != "config.json"
                     and not (p.is_dir() and not any(p.iterdir()))]
    if holds_results and not (overwrite or resume):
        raise ValueError(f"--out {out}: directory exists and is not empty; pass --overwrite to "
                         "replace it or --resume to continue an interrupted run")
    if overwrite:
        for p in contents:
            if p.is_dir() and not p.is_symlink():
                shutil.rmtree(p)
            else:
                p.unlink()
    out.mkdir(parents=True, exist_ok=True)


#: config.json keys that fix every kept episode: resuming under another value would mix
#: two protocols in one episodes.csv.
RESUME_FIXED = {"loads": "--loads", "seed": "--seed", "env": "--env / --env-config",
                "env_id": "the load set's env"}


def check_resumable(config_path: Path, new: dict[str, Any], kept: set[str]) -> None:
    """Refuse to resume into ``config_path``'s directory when a kept episode would have
    been run differently now: another load set, seed, env or env id, or, for a policy
    with kept episodes, another env or another tuned choice (a tuned alias such as
    ``firmware`` whose file was rewritten since). A directory written before config.json
    recorded the tuned choices is checked on the rest."""
    try:
        old = json.loads(config_path.read_text())
    except (OSError, ValueError) as exc:
        raise ValueError(f"--resume: {config_path}: cannot be read as JSON ({exc}); "
                         "use a new --out") from None
    if not isinstance(old, dict):
        raise ValueError(f"--resume: {config_path}: must hold a JSON object; use a new --out")
    for key, flag in RESUME_FIXED.items():
        if old.get(key) != new.get(key):
            raise ValueError(f"--resume: {key} was {old.get(key)!r} when {config_path.parent}'s "
                             f"episodes were written and is {new.get(key)!r} now; pass the same "
                             f"{flag} or use a new --out")
    for record, what in (("policy_env", "env"), ("tuned", "tuned choice")):
        before, now = old.get(record) or {}, new.get(record) or {}
        for policy in sorted(kept & set(before) & set(now)):
            if before[policy] != now[policy]:
                raise ValueError(
                    f"--resume: policy {policy!r}: its {what} was {before[policy]!r} when its "
                    f"episodes in {config_path.parent} were written and is {now[policy]!r} "
                    "now; delete its rows from episodes.csv to rerun them, or use a new --out")
