"""LAMMPS text dumps (``dump custom``, plain or gzip): frames of atom rows, and local dumps.

numpy's C parser reads the numbers; rows are never parsed in Python (except to name the bad
row on the error path).
"""

from __future__ import annotations

import itertools
from collections.abc import Iterator
from pathlib import Path

import numpy as np

from dimerbase.errors import DimervizError

from .columns import DumpFrame
from .precision import POSITION_COLUMNS, significant_digits
from .text import Lines, line_error, open_text, read_lines

# rows whose raw position strings are read with the numbers (the rest only if a check needs them)
TOKEN_ROWS = 1000

__all__ = [
    "read_dump_frame",
    "read_dump_frames",
    "iter_dump_frames",
    "dump_headers",
    "read_dump_local",
    "frames_index",
    "frame_header",
]


def frame_header(path: Path, lines: list[str], i: int, line0: int = 0) -> tuple[int, int]:
    """(timestep, number of atoms) of the frame header at ``lines[i]``, checked; ``line0``: file
    lines before ``lines[0]``."""
    if not lines[i].startswith("ITEM: TIMESTEP"):
        raise line_error(path, line0 + i + 1, f"expected 'ITEM: TIMESTEP', found {lines[i][:60]!r}; not a LAMMPS dump?")
    try:
        ts = int(lines[i + 1].split()[0])
        assert lines[i + 2].startswith("ITEM: NUMBER OF ATOMS")
        natoms = int(lines[i + 3].split()[0])
        assert lines[i + 4].startswith("ITEM: BOX BOUNDS")
        assert lines[i + 8].startswith("ITEM: ATOMS")
    except (IndexError, ValueError, AssertionError):
        raise line_error(
            path,
            line0 + i + 1,
            "frame header is incomplete or malformed (expected TIMESTEP, "
            "NUMBER OF ATOMS, BOX BOUNDS with 3 lines, ATOMS)",
        ) from None
    if natoms < 0:
        raise line_error(path, line0 + i + 4, f"negative number of atoms {natoms}")
    return ts, natoms


def frames_index(path: Path, lines: list[str]) -> Iterator[tuple[int, int, int]]:
    """Yield (timestep, index of its first line, number of atoms) of each frame, checking the header."""
    i, n = 0, len(lines)
    while i < n:
        if not lines[i].strip():
            i += 1
            continue
        ts, natoms = frame_header(path, lines, i)
        yield ts, i, natoms
        i += 9 + natoms


def complete_frames(path: Path, lines: list[str]) -> tuple[list[tuple[int, int, int]], int | None]:
    """The frames of ``lines`` whose header is whole, and the line (1-based) of a last header that the
    end of the file cuts short (a dump still being written, or a copy cut off), else None."""
    frames, i, n = [], 0, len(lines)
    while i < n:
        if not lines[i].strip():
            i += 1
            continue
        if n - i < 9 and lines[i].startswith("ITEM: TIMESTEP"):  # the file ends inside this header
            return frames, i + 1
        ts, natoms = frame_header(path, lines, i)
        frames.append((ts, i, natoms))
        i += 9 + natoms
    return frames, None


def read_dump_frame(path: Path | str, timestep: int | None = None) -> DumpFrame:
    """Read one frame (the last, or the one at ``timestep``) of a LAMMPS text dump. Every complete frame
    can be read; a last frame whose header the file's end cuts off is named, never read."""
    path = Path(path)
    lines = read_lines(path)
    if not any(l.strip() for l in lines):
        raise DimervizError(f"{path}: the file is empty")
    frames, cut = complete_frames(path, lines)
    if timestep is None and cut is not None:
        last = f"; --timestep {frames[-1][0]} reads the last complete frame" if frames else ""
        raise line_error(path, cut, f"the last frame's header is cut off: the file ends inside it{last}")
    if timestep is None:
        return _parse_frame(path, lines, *frames[-1])
    hit = [f for f in frames if f[0] == timestep]
    if not hit:
        raise DimervizError(
            f"{path}: no frame at timestep {timestep}; it has "
            f"{', '.join(str(f[0]) for f in frames[:10])}{' ...' if len(frames) > 10 else ''}"
        )
    return _parse_frame(path, lines, *hit[-1])


def read_dump_frames(path: Path | str) -> list[DumpFrame]:
    """Every frame of a LAMMPS text dump (a trajectory), in file order."""
    path = Path(path)
    lines = read_lines(path)
    if not any(l.strip() for l in lines):
        raise DimervizError(f"{path}: the file is empty")
    return [_parse_frame(path, lines, *f) for f in frames_index(path, lines)]


def _streamed(path: Path, rows: bool) -> Iterator[tuple[int, Lines, int, int]]:
    """(file lines before the frame, its lines, timestep, number of atoms) of each frame of a dump,
    one frame's lines held at a time; the atom rows are in the lines when ``rows``, else skipped."""
    line0, seen = 0, False  # file lines before this frame; a frame read yet
    try:
        with open_text(path) as f:
            while True:
                line = f.readline()
                while line and not line.strip():  # blank lines between frames
                    line0 += 1
                    line = f.readline()
                if not line:
                    if not seen:
                        raise DimervizError(f"{path}: the file is empty")
                    return
                head = Lines([line.rstrip("\r\n")] + [ln.rstrip("\r\n") for ln in itertools.islice(f, 8)])
                ts, natoms = frame_header(path, head, 0, line0)
                if rows:
                    body = list(itertools.islice(f, natoms))
                    head.cut_short = bool(body) and not body[-1].endswith(("\n", "\r"))
                    head.extend(ln.rstrip("\r\n") for ln in body)
                else:
                    got = sum(1 for _ in itertools.islice(f, natoms))
                    if got < natoms:
                        raise line_error(
                            path, line0 + 9 + got, f"the file ends after {got} of {natoms} atom rows: truncated"
                        )
                yield line0, head, ts, natoms
                seen, line0 = True, line0 + 9 + natoms
    except (OSError, EOFError) as e:
        raise DimervizError(f"{path}: cannot be read ({e}); the file is damaged or truncated") from None


def iter_dump_frames(path: Path | str) -> Iterator[DumpFrame]:
    """The frames of a LAMMPS text dump one at a time, holding one frame's lines at a time (for
    trajectories too long to hold: ``dimerviz animate``). Errors as read_dump_frame's."""
    path = Path(path)
    for line0, lines, ts, natoms in _streamed(path, rows=True):
        yield _parse_frame(path, lines, ts, 0, natoms, line0)


def dump_headers(path: Path | str) -> list[tuple[int, int, np.ndarray]]:
    """(timestep, number of atoms, (3, 2) box bounds lo hi) of every frame of a dump, from the frame
    headers alone (the atom rows are skipped, not parsed): a trajectory's index."""
    path = Path(path)
    out = []
    for line0, head, ts, natoms in _streamed(path, rows=False):
        try:
            bounds = np.array([[float(v) for v in head[5 + k].split()[:2]] for k in range(3)])
        except ValueError:
            raise line_error(path, line0 + 6, "BOX BOUNDS needs three lines of 'lo hi'") from None
        out.append((ts, natoms, bounds))
    return out


def _parse_frame(path: Path, lines: list[str], ts: int, i: int, natoms: int, line0: int = 0) -> DumpFrame:
    """The frame whose header starts at ``lines[i]``; ``line0``: file lines before ``lines[0]`` (streaming)."""

    def err(n: int, msg: str) -> DimervizError:
        return line_error(path, line0 + n, msg)

    try:
        bounds = np.array([[float(v) for v in lines[i + 5 + k].split()[:2]] for k in range(3)])
        assert bounds.shape == (3, 2)
    except (ValueError, AssertionError):
        raise err(i + 6, "BOX BOUNDS needs three lines of 'lo hi'") from None
    for k in range(3):
        lo, hi = bounds[k]
        if not (np.isfinite(lo) and np.isfinite(hi) and hi > lo):
            raise err(i + 6 + k, f"the box has {'xyz'[k]} bounds {lo:g} {hi:g}: its width must be positive and finite")
    cols = lines[i + 8].split()[2:]
    if not cols:
        raise err(i + 9, "ITEM: ATOMS names no columns")
    if len(set(cols)) != len(cols):
        raise err(i + 9, f"repeated column names in {cols}")
    start = i + 9
    body = lines[start : start + natoms]
    if len(body) < natoms:
        raise err(start + len(body), f"the file ends after {len(body)} of {natoms} atom rows: truncated")
    # numpy's C parser reads the numbers; the raw strings are kept only of the columns the precision
    # checks read (positions, and the last column for the cut-short check), and only of the first
    # TOKEN_ROWS rows unless a check needs them all: the most digits of a column's first rows settle
    # its precision check whenever they are enough (a file written with %.17g), and cost nothing.
    keep = sorted({j for j, c in enumerate(cols) if c in POSITION_COLUMNS} | {len(cols) - 1})

    def tokens_of(rows) -> np.ndarray:
        if not len(rows):
            return np.empty((0, len(keep)), str)
        return np.loadtxt(rows, dtype=str, usecols=keep, ndmin=2, comments=None)

    try:
        vals = np.loadtxt(body, dtype=float, ndmin=2, comments=None) if natoms else np.empty((0, len(cols)))
        if vals.shape[1] != len(cols):
            raise ValueError
        cut = bool(natoms and lines.cut_short and start + natoms == len(lines))
        tok = tokens_of(body if cut else body[:TOKEN_ROWS])
    except ValueError:
        raise _row_error(path, body, line0 + start, cols) from None
    last = tok[:, -1]
    if cut and significant_digits(last[-1:]) < significant_digits(last):
        raise err(
            start + natoms,
            "the file ends in the middle of this row (no line break, and its last "
            "number is shorter than the rest of its column): it was cut short, so that number is "
            "incomplete. Rewrite the file, or remove its last row and particle",
        )
    columns = {c: vals[:, j] for j, c in enumerate(cols)}
    tokens = {cols[j]: tok[:, k] for k, j in enumerate(keep)}

    def all_tokens() -> dict:
        every = tokens_of(body)
        return {cols[j]: every[:, k] for k, j in enumerate(keep)}

    whole = len(tok) == natoms
    return DumpFrame(str(path), ts, bounds, columns, tokens, line0 + start + 1, None if whole else all_tokens)


def _row_error(path: Path, body: list[str], start: int, cols: list[str]) -> DimervizError:
    """The first bad atom row, named (only on the error path: a Python loop over rows is fine here)."""
    for k, line in enumerate(body):
        r = line.split()
        if len(r) != len(cols):
            return line_error(
                path, start + k + 1, f"row has {len(r)} values, the header names {len(cols)} columns {cols}"
            )
        try:
            [float(v) for v in r]
        except ValueError:
            return line_error(path, start + k + 1, f"non-numeric value in row {' '.join(r)[:80]!r}")
    return line_error(path, start + 1, "the atom rows cannot be read as numbers")


def read_dump_local(path: Path | str) -> dict[str, np.ndarray]:
    """The entries of a LAMMPS local dump (``dump local``, ``compute rigid/local``) by column name."""
    path = Path(path)
    lines = read_lines(path)
    try:
        hdr = next(i for i, l in enumerate(lines) if l.startswith("ITEM: ENTRIES"))
        n = int(lines[lines.index("ITEM: NUMBER OF ENTRIES") + 1])
    except (StopIteration, ValueError, IndexError):
        raise DimervizError(f"{path}: not a LAMMPS local dump (no ITEM: ENTRIES header)") from None
    cols = lines[hdr].split()[2:]
    try:
        vals = np.loadtxt(lines[hdr + 1 : hdr + 1 + n], dtype=float, ndmin=2, comments=None).reshape(n, len(cols))
    except ValueError:
        raise line_error(path, hdr + 2, "malformed or truncated entries") from None
    return {c: vals[:, j] for j, c in enumerate(cols)}
