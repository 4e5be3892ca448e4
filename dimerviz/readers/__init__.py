"""Readers: sim run directories, LAMMPS and LIGGGHTS dumps (plain or gzip), LAMMPS data files, GSD
files and tables of sphere rows; :func:`read_packing` tells them apart by content.

One module per format, each ending in :mod:`~dimerviz.readers.frame` (grouping and checks):

- ``run.py``          run directories (final.dump, bodies.dump, run.json's state)
- ``lammps_dump.py``  LAMMPS text dumps, one frame or all, and local dumps
- ``lammps_data.py``  LAMMPS data files
- ``hoomd_gsd.py``    GSD files (HOOMD-blue's format), both of its layouts of rigid bodies
- ``table.py``        CSV or whitespace tables of sphere rows (DEM codes, analysis packages)
- ``frame.py``        columns of sphere rows -> Packing (shared by every format)
- ``precision.py``    the digits check; ``text.py`` opening files and naming lines

Every malformed input ends in one DimervizError naming the file and line (and column, for tables).

Precision: overlaps in a Kn = 2e5 packing are ~1e-5 d, so coordinates must
resolve 1e-6 d with a margin. A file whose coordinate columns resolve no better
than ``MAX_RESOLUTION`` = 1e-7 d (e.g. LAMMPS' default 6-digit ``%g``) is refused
unless ``allow_low_precision=True``. Resolution of a column = 10^(e - k + 1),
e = decimal exponent of its largest value, k = the most significant digits of
any of its entries (``%g`` drops trailing zeros, so single entries understate it).
"""

from __future__ import annotations

import re
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from dimerbase.errors import DimervizError, DoubtfulInputWarning  # the warning's home: below every reader

from ..packing import Packing
from .columns import DumpFrame
from .frame import packing_from_frame
from .hoomd_gsd import is_gsd, read_gsd
from .lammps_data import read_data
from .lammps_dump import dump_headers, iter_dump_frames, read_dump_frame, read_dump_frames, read_dump_local
from .precision import MAX_RESOLUTION
from .run import read_run, run_state
from .table import looks_like_table, read_table
from .text import open_text

__all__ = [
    "read_packing",
    "read_run",
    "read_data",
    "read_gsd",
    "read_table",
    "read_dump_frame",
    "read_dump_frames",
    "iter_dump_frames",
    "dump_headers",
    "read_dump_local",
    "run_state",
    "DumpFrame",
    "MAX_RESOLUTION",
    "DoubtfulInputWarning",
]


def _run_frame(path: Path, alpha: float | None, timestep: int) -> Packing:
    """Frame ``timestep`` of run directory ``path``'s trajectory: a moving pile, said with a warning."""
    import warnings

    from dimerbase.rundir import RunDirectory

    from .frame import trajectory_packing

    rd = RunDirectory(path)
    if not rd.trajectory.exists():
        raise DimervizError(
            f"{path}: --timestep {timestep} reads a frame of the pour's trajectory, and this run has no "
            f"{rd.TRAJECTORY} (pour with --traj-every K); without --timestep its final packing is read"
        )
    params = rd.params or {}
    a = alpha if alpha is not None else params.get("alpha")
    if a is None:
        raise DimervizError(f"{path}: no params.json to say alpha; give --alpha")
    p = trajectory_packing(read_dump_frame(rd.trajectory, timestep), float(a))
    if p is None:
        raise DimervizError(f"{rd.trajectory}: frame {timestep} holds no particle yet")
    warnings.warn(
        f"{path}: frame {timestep} of the pour's trajectory, not its final packing: a pile that may still move",
        DoubtfulInputWarning,
        stacklevel=3,
    )
    return p.replace(source=f"{rd.trajectory}@{timestep}", source_state={"finished": False, "settled": False})


def read_packing(
    source: Path | str,
    alpha: float | None = None,
    timestep: int | None = None,
    body_column: str | None = None,
    allow_low_precision: bool = False,
    columns: Sequence[str] | None = None,
    box: Sequence[float] | None = None,
    allow_overlaps: bool = False,
    floor_z: float | None = None,
) -> Packing:
    """Read a packing from a run directory, a LAMMPS dump (plain/gzip), a data file, a GSD file or a table.

    Parameters
    ----------
    source : path. What it is comes from its content: a directory is a run directory, ``ITEM:
        TIMESTEP`` a dump, ``N atoms`` a data file, GSD's magic number a GSD file; anything else, and
        any file given ``columns`` or ``box``, a table of sphere rows (readers/table.py).
    alpha : aspect ratio; inferred from the intra-dimer distance when None, checked when given.
    timestep : dump or GSD frame to read (default: the last).
    body_column : dump column holding the body id (default: ``mol``, else ``id_multisphere``;
        ids below 1 are not particles).
    allow_low_precision : accept coordinates coarser than MAX_RESOLUTION.
    columns : a table's column names in order (``--columns body,x,y,z,radius``); default: its header.
    box : a table's periodic (Lx, Ly) in d (``--box``); files with a box of their own refuse it.
    allow_overlaps : accept spheres of different particles that overlap by more than
        ``OVERLAP_TOLERANCE`` (0.05 d). Refused by default in every format: such a file was read
        with a wrong box, without its body column or in other units (the message says which).
    floor_z : the floor's height (d), overriding the one rule for the floor: a run directory's is its
        pour's wall (z = 0); every other file's the plane its lowest sphere rests on (a GSD file that
        dimerviz wrote: the floor it logged). ``Packing.floor_rule`` says which was used.
    """
    if floor_z is not None:
        if isinstance(floor_z, bool) or not (isinstance(floor_z, (int, float)) and np.isfinite(floor_z)):
            raise DimervizError(f"--floor-z {floor_z!r}: expected a height in d (a finite number)")
        p = read_packing(source, alpha, timestep, body_column, allow_low_precision, columns, box, allow_overlaps)
        low = float(p.spheres[..., 2].min())
        if floor_z > low:
            raise DimervizError(
                f"--floor-z {floor_z:g}: above the lowest sphere's centre (z = {low:.6g} d) of {source}; "
                "the floor lies below the packing"
            )
        return p.replace(floor_z=float(floor_z), floor_rule="--floor-z")
    path = Path(source)
    if not path.exists():
        raise DimervizError(f"{path}: no such file or directory")
    table = columns is not None or box is not None
    if path.is_dir():
        kind = "run"
    elif is_gsd(path):
        kind = "gsd"
    else:
        with open_text(path) as f:
            try:
                head = f.read(4096)
            except (OSError, EOFError) as e:
                raise DimervizError(f"{path}: cannot be read ({e}); damaged or truncated") from None
        if not head.strip():
            raise DimervizError(f"{path}: the file is empty")
        if head.lstrip().startswith("ITEM: TIMESTEP"):
            kind = "dump"
        elif re.search(r"^\s*\d+\s+atoms\s*$", head, re.M):
            kind = "data"
        else:
            kind = "table"
            first = next(ln for ln in head.splitlines() if ln.strip())
            if not table and ("ITEM:" in head or not looks_like_table(first)):
                raise DimervizError(
                    f"{path}, line 1: neither a LAMMPS dump (ITEM: TIMESTEP), a data file ('N atoms'), a GSD file "
                    "nor a table of sphere rows; for a table, give --columns body,x,y,z,radius and --box LX[,LY]"
                )
    if kind != "table" and table:
        given = " and ".join(f for f, v in (("--columns", columns), ("--box", box)) if v is not None)
        raise DimervizError(
            f"{path} is a {kind} {'directory' if kind == 'run' else 'file'} with its own box and "
            f"columns; {given} {'are' if ' and ' in given else 'is'} for tables of sphere rows"
        )
    if kind == "run" and timestep is not None:
        return _run_frame(path, alpha, timestep)
    if kind == "run":
        return read_run(path, alpha, allow_low_precision, allow_overlaps)
    if kind == "gsd":
        return read_gsd(path, timestep, alpha, allow_low_precision, allow_overlaps)
    if kind == "dump":
        frame = read_dump_frame(path, timestep)
        return packing_from_frame(frame, alpha, body_column, allow_low_precision, allow_overlaps=allow_overlaps)
    if kind == "data":
        return read_data(path, alpha, allow_low_precision, allow_overlaps)
    if timestep is not None:
        raise DimervizError(f"{path}: a table holds one packing; --timestep is for dumps and GSD files")
    return read_table(path, box, columns, alpha, allow_low_precision, allow_overlaps)
