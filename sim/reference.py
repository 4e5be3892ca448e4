"""LAMMPS as a reference for dimerviz's own numbers (tests and bench only; LAMMPS stays inside sim)."""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from . import lammps_env

__all__ = ["lammps_voronoi_volumes"]


def lammps_voronoi_volumes(points: np.ndarray, box_xy: ArrayLike, zlo: float, zhi: float) -> np.ndarray:
    """(n,) Voronoi cell volumes of ``points`` from LAMMPS' ``compute voronoi/atom`` (voro++).

    Box periodic in x and y over [0, Lx) x [0, Ly), walled in z at ``zlo`` and ``zhi``.
    """
    points = np.asarray(points, float)
    n = len(points)
    lmp = lammps_env.import_lammps()(cmdargs=["-log", "none", "-screen", "none", "-nocite"])
    try:
        lmp.commands_string(f"""units lj
atom_style atomic
boundary p p f
region box block 0 {float(box_xy[0])!r} 0 {float(box_xy[1])!r} {float(zlo)!r} {float(zhi)!r}
create_box 1 box
mass 1 1.0
comm_modify cutoff 3.0""")
        lmp.create_atoms(n, list(range(1, n + 1)), [1] * n, points.ravel().tolist())
        lmp.commands_string("compute v all voronoi/atom\nrun 0")
        ids = lmp.numpy.extract_atom("id")[:n].copy()
        vol = lmp.numpy.extract_compute("v", 1, 2)[:n, 0].copy()  # copied: freed with LAMMPS
    finally:
        lmp.close()
    out = np.empty(n)
    out[ids - 1] = vol
    return out
