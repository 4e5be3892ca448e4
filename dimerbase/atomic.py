"""Atomic file writes: write to a temporary name in the same folder, then rename."""

from __future__ import annotations

import json
import os
import tempfile
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

from .errors import DimervizError

__all__ = [
    "atomic_path", "check_writable", "is_temporary", "temporary_beside", "write_bytes", "write_json", "write_text"
]  # fmt: skip


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def check_writable(path: Path | str, what: str = "output") -> None:
    """Raise :class:`DimervizError` naming ``path`` unless a file can be written there: its folder
    exists (or can be made in an existing, writable one) and is writable, and ``path`` is no folder.
    Called before long work, so that it does not end in a write that fails."""
    path = Path(path)
    if path.is_dir():
        raise DimervizError(f"{what} {path} is a folder; give a file name")
    parent = path.parent
    while not parent.exists():
        parent = parent.parent
    if not parent.is_dir():
        raise DimervizError(f"{what} {path}: {parent} is a file, not a folder")
    try:  # a real write, not os.access (root passes that everywhere; a read-only mount does not)
        fd, probe = tempfile.mkstemp(dir=parent, prefix=".dimerviz-write-check.")
        os.close(fd)
        os.unlink(probe)
    except OSError as e:
        raise DimervizError(f"{what} {path}: cannot write in {parent} ({e.strerror}); choose another place") from None


def is_temporary(name: str, of: str, suffix: str = ".tmp") -> bool:
    """Whether file name ``name`` is one of :func:`temporary_beside`'s for a file named ``of``: what an
    atomic write of ``of`` leaves behind when its process is killed before the rename."""
    return name.startswith("." + of + ".") and name.endswith(suffix)


def temporary_beside(path: Path, suffix: str = ".tmp") -> str:
    """A new empty file next to ``path`` with the permissions of a normal file (mkstemp's are 0600).
    A folder that refuses it is an error naming ``path``, not the hidden temporary name."""
    try:
        fd, tmp = tempfile.mkstemp(dir=path.parent, prefix="." + path.name + ".", suffix=suffix)
    except OSError as e:
        raise DimervizError(f"cannot write {path}: {e.strerror} (in {path.parent})") from None
    os.close(fd)
    os.chmod(tmp, 0o666 & ~_umask())
    return tmp


@contextmanager
def atomic_path(path: Path | str, suffix: str = ".tmp") -> Iterator[str]:
    """Yield a temporary name beside ``path`` to write to; rename it to ``path`` if the block
    succeeds, remove it if not. A reader never sees a half-written ``path``."""
    path = Path(path)
    if not path.parent.exists():
        try:
            path.parent.mkdir(parents=True)
        except OSError as e:
            raise DimervizError(f"cannot write {path}: cannot make its folder ({e.strerror})") from None
    tmp = temporary_beside(path, suffix)
    try:
        yield tmp
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise


def write_text(path: Path | str, text: str) -> None:
    with atomic_path(path) as tmp, open(tmp, "w") as f:
        f.write(text)
        f.flush()
        os.fsync(f.fileno())


def write_bytes(path: Path | str, data: bytes) -> None:
    with atomic_path(path) as tmp, open(tmp, "wb") as f:
        f.write(data)
        f.flush()
        os.fsync(f.fileno())


def write_json(path: Path | str, obj: object) -> None:
    write_text(path, json.dumps(obj, indent=2, sort_keys=True) + "\n")
