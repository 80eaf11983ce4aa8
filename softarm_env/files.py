"""Files written atomically: a temporary file in the same folder, then a rename onto the
name, so that a process killed while it writes leaves the previous file (or none), never a
cut one. Used for depth tables, checkpoints, models, run configs and the suite's and
sweeps' result files."""

from __future__ import annotations

import contextlib
import os
import stat
import tempfile
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import IO


def _umask() -> int:
    mask = os.umask(0o022)
    os.umask(mask)
    return mask


def _temporary(path: Path) -> Path:
    """A new empty file beside path, named after it, with its suffix (SB3 and numpy append
    theirs to a name without it), and the permissions path has (or a new file would get:
    mkstemp's own 0600 would hide shared results and caches from other users)."""
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.stem}.", suffix=f".tmp{path.suffix}")
    try:
        os.fchmod(fd, stat.S_IMODE(path.stat().st_mode) if path.exists() else 0o666 & ~_umask())  # as open() would
    finally:
        os.close(fd)
    return Path(tmp)


def save_atomically(write: Callable[[str], object], path: Path) -> Path:
    """write(temporary path), then a rename onto path. Returns path."""
    path = Path(path)
    tmp = _temporary(path)
    try:
        write(str(tmp))
        os.replace(tmp, path)
    finally:
        tmp.unlink(missing_ok=True)
    return path


@contextlib.contextmanager
def open_atomically(path: Path, mode: str = "w") -> Iterator[IO]:
    """A file ("w": text with newline="", as csv wants; "wb": binary) that appears at path
    only once the block ends without an error."""
    if mode not in ("w", "wb"):
        raise ValueError(f"open_atomically: mode {mode!r} is not 'w' or 'wb'")
    path = Path(path)
    tmp = _temporary(path)
    try:
        with tmp.open(mode, **({"newline": ""} if mode == "w" else {})) as fh:
            yield fh
        os.replace(tmp, path)
    finally:
        tmp.unlink(missing_ok=True)


def write_text_atomically(path: Path, text: str) -> Path:
    """path.write_text(text), atomically. Returns path."""
    with open_atomically(path) as fh:
        fh.write(text)
    return Path(path)
