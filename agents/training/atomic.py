"""Files written atomically: a temporary file in the same folder, then a rename."""

from __future__ import annotations

import os
from pathlib import Path


def save_atomically(write, path: Path) -> Path:
    """write(temporary path) in path's folder, then a rename onto path: a process killed while
    it writes leaves the previous file (or none), never a cut one. Returns path."""
    path = Path(path)
    tmp = path.with_name(f".{path.stem}.{os.getpid()}.tmp{path.suffix}")  # SB3 appends .zip to a name without it
    try:
        write(str(tmp))
        os.replace(tmp, path)
    finally:
        tmp.unlink(missing_ok=True)
    return path
