"""Readers: sim run directories, LAMMPS text dumps (plain or gzip), LAMMPS data files.

One module per format, each ending in :func:`~dimerviz.readers.frame.packing_from_frame`:

- ``run.py``          run directories (final.dump, bodies.dump, run.json's state)
- ``lammps_dump.py``  LAMMPS text dumps, one frame or all, and local dumps
- ``lammps_data.py``  LAMMPS data files
- ``frame.py``        columns of sphere rows -> Packing (shared by every format)
- ``precision.py``    the digits check; ``text.py`` opening files and naming lines

Every malformed input ends in one DimervizError naming the file and line.

Precision: overlaps in a Kn = 2e5 packing are ~1e-5 d, so coordinates must
resolve 1e-6 d with a margin. A file whose coordinate columns resolve no better
than ``MAX_RESOLUTION`` = 1e-7 d (e.g. LAMMPS' default 6-digit ``%g``) is refused
unless ``allow_low_precision=True``. Resolution of a column = 10^(e - k + 1),
e = decimal exponent of its largest value, k = the most significant digits of
any of its entries (``%g`` drops trailing zeros, so single entries understate it).
"""

from __future__ import annotations

import re
from pathlib import Path

from dimerbase.errors import DimervizError

from ..packing import Packing
from .frame import DumpFrame, packing_from_frame
from .lammps_data import read_data
from .lammps_dump import read_dump_frame, read_dump_frames, read_dump_local
from .precision import MAX_RESOLUTION
from .run import DoubtfulInputWarning, read_run, run_state
from .text import open_text

__all__ = [
    "read_packing",
    "read_run",
    "read_data",
    "read_dump_frame",
    "read_dump_frames",
    "read_dump_local",
    "run_state",
    "DumpFrame",
    "MAX_RESOLUTION",
    "DoubtfulInputWarning",
]


def read_packing(
    source: Path | str,
    alpha: float | None = None,
    timestep: int | None = None,
    body_column: str = "mol",
    allow_low_precision: bool = False,
) -> Packing:
    """Read a packing from a run directory, a LAMMPS dump (plain/gzip) or a data file.

    Parameters
    ----------
    source : path
    alpha : aspect ratio; inferred from the intra-dimer distance when None, checked when given.
    timestep : dump frame to read (default: the last).
    body_column : dump column holding the body id (default ``mol``; mol 0 = not a particle).
    allow_low_precision : accept coordinates coarser than MAX_RESOLUTION.
    """
    path = Path(source)
    if not path.exists():
        raise DimervizError(f"{path}: no such file or directory")
    if path.is_dir():
        return read_run(path, alpha, allow_low_precision)
    with open_text(path) as f:
        try:
            head = f.read(4096)
        except (OSError, EOFError) as e:
            raise DimervizError(f"{path}: cannot be read ({e}); damaged or truncated") from None
    if head.lstrip().startswith("ITEM: TIMESTEP"):
        return packing_from_frame(read_dump_frame(path, timestep), alpha, body_column, allow_low_precision)
    if re.search(r"^\s*\d+\s+atoms\s*$", head, re.M):
        return read_data(path, alpha, allow_low_precision)
    if not head.strip():
        raise DimervizError(f"{path}: the file is empty")
    raise DimervizError(f"{path}, line 1: neither a LAMMPS dump (ITEM: TIMESTEP) nor a data file ('N atoms')")
