"""Text files as the readers see them: plain or gzip, split in lines, errors that name a line."""

from __future__ import annotations

import gzip
from pathlib import Path
from typing import TextIO

from dimerbase.errors import DimervizError

__all__ = ["open_text", "Lines", "read_lines", "line_error"]


def open_text(path: Path) -> TextIO:
    """``path`` opened as UTF-8 text, gunzipped when it starts with gzip's magic bytes; a byte-order
    mark (Windows editors write one) is dropped, so every reader sees the file's first line as written."""
    with open(path, "rb") as f:
        magic = f.read(2)
    if magic == b"\x1f\x8b":
        return gzip.open(path, "rt", encoding="utf-8-sig", errors="replace")
    return open(path, encoding="utf-8-sig", errors="replace")


class Lines(list):
    """A file's lines; ``cut_short``: its last line has no line break (every writer we know ends its last
    line, so a missing break means the file was cut short)."""

    cut_short = False


def read_lines(path: Path) -> Lines:
    try:
        with open_text(path) as f:
            text = f.read()
    except (OSError, EOFError) as e:  # truncated gzip and the like
        raise DimervizError(f"{path}: cannot be read ({e}); the file is damaged or truncated") from None
    lines = Lines(text.splitlines())
    lines.cut_short = bool(text) and not text.endswith(("\n", "\r"))
    return lines


def line_error(path: str | Path, lineno: int, msg: str) -> DimervizError:
    """The error for line ``lineno`` (1-based) of ``path``."""
    return DimervizError(f"{path}, line {lineno}: {msg}")
