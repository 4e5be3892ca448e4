"""Tables of sphere rows (CSV or whitespace text), as DEM codes and analysis packages write them.

One row per sphere; the columns dimerviz reads are the body id, x, y, z and, when present, the
radius or diameter. Which column is which comes from ``columns`` (``--columns
body,x,y,z,radius``: names for the file's columns in order; columns past the list, and names
dimerviz does not use, are ignored; ``-`` skips a column) or else from a header row (the first
line, when it is not all numbers; a leading ``#`` is allowed). Names are matched without case,
with the usual aliases (``BODY_NAMES``, ``DIAMETER_NAMES``, ...).

Decisions, for files that do not say:

- The lateral box is periodic with side ``box`` = (Lx, Ly), given by the caller (``--box``): a
  table has none. The origin does not matter (positions are wrapped into the box).
- The floor is the plane the lowest sphere rests on: ``floor_z`` = min z - 0.5 d, the rule of every
  file (``frame.lowest_floor``).
- No body column: every row is its own particle (spheres, alpha = 1).
- A body id below 1 marks a sphere that is no particle (LAMMPS' molecule 0, LIGGGHTS' -1).

A byte-order mark and blank lines at the start and end are allowed; commas, semicolons, tabs or
spaces separate values. The precision check is the dumps' (readers/precision.py).
"""

from __future__ import annotations

import re
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from dimerbase.errors import DimervizError

from ..packing import Packing
from .columns import DumpFrame
from .frame import packing_from_frame
from .text import line_error, read_lines

__all__ = [
    "read_table",
    "looks_like_table",
    "parse_columns",
    "parse_box",
    "BODY_NAMES",
    "DIAMETER_NAMES",
    "RADIUS_NAMES",
]

BODY_NAMES = ("body", "mol", "molecule", "id_multisphere", "body_id", "bodyid", "clump", "cluster", "particle")
RADIUS_NAMES = ("radius", "r", "rad")
DIAMETER_NAMES = ("diameter", "d", "diam")
POSITION_NAMES = {"x": ("x", "px", "pos_x", "position_x"), "y": ("y", "py", "pos_y", "position_y"),
                  "z": ("z", "pz", "pos_z", "position_z")}  # fmt: skip
SKIP = ("-", "_", "")


def _canonical(name: str) -> str | None:
    """dimerviz's name for a column name ("body", "x", "y", "z", "radius", "diameter"), or None."""
    n = name.strip().strip("\"'").lower()
    if n in BODY_NAMES:
        return "body"
    if n in RADIUS_NAMES:
        return "radius"
    if n in DIAMETER_NAMES:
        return "diameter"
    return next((k for k, names in POSITION_NAMES.items() if n in names), None)


def parse_columns(text: str) -> list[str]:
    """``"body,x,y,z,radius"`` -> the list of names (``--columns``); DimervizError if x, y or z is missing."""
    names = [t.strip() for t in re.split(r"[,\s]+", text.strip())]
    known = [_canonical(n) for n in names]
    missing = [k for k in ("x", "y", "z") if k not in known]
    if missing:
        raise DimervizError(
            f"--columns {text!r} names no {', '.join(missing)} column; list the file's columns in order, "
            "e.g. --columns body,x,y,z,radius (- skips a column)"
        )
    dup = sorted({k for k in known if k and known.count(k) > 1})
    if dup:
        raise DimervizError(f"--columns {text!r} names {', '.join(dup)} twice")
    return names


def parse_box(text: str) -> tuple[float, float]:
    """``"20"`` or ``"20,15"`` -> (Lx, Ly) in d (``--box``); DimervizError unless both are positive numbers."""
    parts = [t for t in re.split(r"[,\s]+", text.strip()) if t]
    try:
        vals = [float(t) for t in parts]
    except ValueError:
        vals = []
    if len(vals) not in (1, 2) or not all(np.isfinite(v) and v > 0 for v in vals):
        raise DimervizError(f"--box {text!r}: expected LX or LX,LY, positive lengths in d (e.g. --box 20)")
    return (vals[0], vals[-1])


def looks_like_table(first_line: str) -> bool:
    """Could a file whose first non-blank line is this be a table of sphere rows: all numbers, or a
    header naming x, y and z?"""
    line = first_line.lstrip("\ufeff")
    sep = ";" if ";" in line else ("," if "," in line else None)
    tokens = [t for t in _split(line.lstrip("#"), sep) if t]
    names = {_canonical(t) for t in tokens}
    return bool(tokens) and (all(_is_number(t) for t in tokens) or {"x", "y", "z"} <= names)


def _split(line: str, sep: str | None) -> list[str]:
    return [t.strip() for t in line.split(sep)] if sep else line.split()


def read_table(
    path: Path | str,
    box: Sequence[float] | None,
    columns: Sequence[str] | None = None,
    alpha: float | None = None,
    allow_low_precision: bool = False,
    allow_overlaps: bool = False,
) -> Packing:
    """Read a table of sphere rows into a Packing (module docs: the columns, the box, the floor).

    Parameters
    ----------
    path : CSV or whitespace text, plain or gzip.
    box : (Lx, Ly) of the periodic lateral box in d; required (a table has none).
    columns : names of the file's columns in order; None: the file's header row names them.
    alpha : aspect ratio; inferred from the intra-dimer distance when None, checked when given.
    allow_low_precision : accept coordinates coarser than ``MAX_RESOLUTION``.
    """
    path = Path(path)
    lines = read_lines(path)
    if lines and lines[0].startswith("\ufeff"):  # a byte-order mark, as spreadsheet exports write
        lines[0] = lines[0][1:]
    while lines and not lines[-1].strip():
        lines.pop()
    start = next((k for k, ln in enumerate(lines) if ln.strip()), None)
    if start is None:
        raise DimervizError(f"{path}: the file is empty")
    rows = list(enumerate(lines[start:], start=start + 1))  # (line number, text)
    blank = next((k for k, ln in rows if not ln.strip()), None)
    if blank is not None:
        raise line_error(path, blank, "blank line among the rows; remove it (rows follow line by line)")
    first_no, first = rows[0]
    sep = ";" if ";" in first else ("," if "," in first else None)
    head = _split(first.lstrip("#"), sep)
    has_header = first.lstrip().startswith("#") or not all(_is_number(t) for t in head if t)
    if has_header:
        rows = rows[1:]
    if columns is None:
        if not has_header:
            raise DimervizError(
                f"{path}, line {first_no}: no header row names the columns; give them in order, "
                "e.g. --columns body,x,y,z,radius (- skips a column)"
            )
        columns = head
        where = f"{path}, line {first_no} (header)"
        if any(k not in [_canonical(n) for n in columns] for k in ("x", "y", "z")):
            raise DimervizError(
                f"{where}: names {head}, with no x, y or z among them; give the columns with --columns "
                "body,x,y,z,radius"
            )
    if box is None:
        raise DimervizError(f"{path}: a table has no box; give the periodic x-y box with --box LX[,LY] (in d)")
    if not rows:
        raise DimervizError(f"{path}: no data rows after the header")
    use = {}  # dimerviz name -> column index
    for j, name in enumerate(columns):
        k = _canonical(name) if name.strip() not in SKIP else None
        if k is not None:
            use.setdefault(k, j)
    n_cols = len(_split(rows[0][1], sep))
    need = max(use.values()) + 1
    if n_cols < need:
        raise line_error(path, rows[0][0], f"row has {n_cols} values, but the columns {list(columns)} need {need}")
    body_lines = [ln for _, ln in rows]
    line_no = np.array([k for k, _ in rows])
    order = sorted(use, key=use.get)
    cols = [use[k] for k in order]
    try:
        tok = np.loadtxt(body_lines, dtype=str, delimiter=sep, usecols=cols, ndmin=2, comments=None)
        vals = np.char.strip(tok).astype(float)
    except ValueError:
        raise _row_error(path, rows, sep, use) from None
    c = {k: vals[:, i] for i, k in enumerate(order)}
    bad = ~np.isfinite(vals)
    if bad.any():
        r, i = np.argwhere(bad)[0]
        raise line_error(
            path, int(line_no[r]), f"column {cols[i] + 1} ({order[i]}) is {tok[r, i]!r}: values must be finite"
        )
    c["id"] = np.arange(1, len(vals) + 1, dtype=float)
    if "body" in c:
        c["mol"] = c.pop("body")
    elif alpha not in (None, 1.0):
        raise DimervizError(
            f"{path}: alpha = {alpha:g} but no body column; name the column holding the body id (--columns body,x,y,z)"
        )
    else:
        alpha = 1.0
    L = np.asarray(box, float)
    z = c["z"]
    bounds = np.array([[0.0, L[0]], [0.0, L[1]], [z.min() - 1.0, z.max() + 1.0]])
    tokens = {k: np.char.strip(tok[:, i]) for i, k in enumerate(order) if k in ("x", "y", "z")}
    # rows are consecutive lines from line_no[0] (blank lines are only skipped at the end): messages name lines
    frame = DumpFrame(str(path), 0, bounds, c, tokens, int(line_no[0]))
    return packing_from_frame(frame, alpha, "mol", allow_low_precision, allow_overlaps=allow_overlaps)


def _is_number(t: str) -> bool:
    try:
        float(t)
    except ValueError:
        return False
    return True


def _row_error(path: Path, rows: list, sep: str | None, use: dict) -> DimervizError:
    """The first row that cannot be read, naming its line and column (the error path only)."""
    for k, ln in rows:
        t = _split(ln, sep)
        for name, j in use.items():
            if j >= len(t):
                return line_error(path, k, f"row has {len(t)} values; column {j + 1} ({name}) is missing")
            if not _is_number(t[j]):
                return line_error(path, k, f"column {j + 1} ({name}) is {t[j]!r}, not a number")
    return DimervizError(f"{path}: the rows cannot be read as numbers")
