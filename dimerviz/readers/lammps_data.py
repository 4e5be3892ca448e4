"""LAMMPS data files (``write_data``) of atom_style sphere with molecule ids."""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np

from dimerbase.errors import DimervizError

from ..packing import Packing
from .columns import DumpFrame
from .frame import packing_from_frame
from .text import line_error, read_lines

__all__ = ["read_data"]


def read_data(
    path: Path | str, alpha: float | None = None, allow_low_precision: bool = False, allow_overlaps: bool = False
) -> Packing:
    """Read a LAMMPS data file (``write_data``) of atom_style sphere with molecule ids.

    Molecule ids come from a ``Molecules`` section (fix property/atom mol) or from
    the Atoms section of atom_style hybrid sphere molecular / bond / full.
    """
    path = Path(path)
    lines = read_lines(path)
    if not lines:
        raise DimervizError(f"{path}: the file is empty")
    bounds = np.zeros((3, 2))
    got = set()
    natoms = None
    for k, l in enumerate(lines[1:200], start=2):
        m = re.match(r"\s*(\S+)\s+(\S+)\s+([xyz])lo\s+[xyz]hi", l)
        if m:
            ax = m.group(3)
            try:
                lo, hi = float(m.group(1)), float(m.group(2))
            except ValueError:
                raise line_error(
                    path, k, f"{ax}lo {ax}hi must be two numbers, not {m.group(1)!r} {m.group(2)!r}"
                ) from None
            if not (np.isfinite(lo) and np.isfinite(hi) and hi > lo):
                raise line_error(
                    path, k, f"the box has {ax} bounds {lo:g} {hi:g}: its width must be positive and finite"
                )
            bounds["xyz".index(ax)] = lo, hi
            got.add(ax)
        m2 = re.match(r"\s*(\d+)\s+atoms\s*$", l)
        if m2:
            natoms = int(m2.group(1))
    if natoms is None or got != {"x", "y", "z"}:
        raise DimervizError(f"{path}: not a LAMMPS data file (header needs 'N atoms' and xlo xhi / ylo yhi / zlo zhi)")
    sections = {}
    for k, l in enumerate(lines):
        s = l.split("#")[0].strip()
        if s in ("Atoms", "Molecules", "Velocities"):
            sections[s] = (k, l)
    if "Atoms" not in sections:
        raise DimervizError(f"{path}: no Atoms section")

    def block(name):
        k0 = sections[name][0] + 2
        rows = [l.split("#")[0].split() for l in lines[k0 : k0 + natoms]]
        if len(rows) < natoms or any(not r for r in rows):
            raise line_error(
                path, k0 + len([r for r in rows if r]) + 1, f"{name} section ends before {natoms} rows: truncated"
            )
        lens = {len(r) for r in rows}
        if len(lens) != 1:
            raise line_error(path, k0 + 1, f"{name} rows have different lengths {sorted(lens)}")
        try:
            return np.array(rows, dtype=object).astype(str), k0
        except ValueError:
            raise line_error(path, k0 + 1, f"malformed {name} section") from None

    style = sections["Atoms"][1].split("#")[1].split() if "#" in sections["Atoms"][1] else ["sphere"]
    tok, k0 = block("Atoms")
    try:
        vals = tok.astype(float)
    except ValueError:
        raise line_error(path, k0 + 1, "non-numeric value in the Atoms section") from None
    if style[0] == "sphere":
        cols = ["id", "type", "diameter", "density", "x", "y", "z"]
    elif style[:3] == ["hybrid", "sphere", "molecular"]:
        cols = ["id", "type", "x", "y", "z", "diameter", "density", "mol"]
    else:
        raise DimervizError(
            f"{path}: Atoms section style {' '.join(style)!r} not supported; use atom_style sphere "
            "with fix property/atom mol (a Molecules section), or hybrid sphere molecular"
        )
    if vals.shape[1] < len(cols):
        raise line_error(
            path, k0 + 1, f"Atoms rows have {vals.shape[1]} values; style {' '.join(style)} needs {len(cols)}"
        )
    c = {n: vals[:, j] for j, n in enumerate(cols)}
    if vals.shape[1] >= len(cols) + 3:
        for j, n in enumerate(("ix", "iy", "iz")):
            c[n] = vals[:, len(cols) + j]
    tokens = {n: tok[:, j] for j, n in enumerate(cols)}
    if "mol" not in c and "Molecules" in sections:
        mt, mk = block("Molecules")
        mv = mt.astype(float)
        order = np.argsort(mv[:, 0])
        mol_by_id = dict(zip(mv[order, 0].astype(int), mv[order, 1].astype(int)))
        c["mol"] = np.array([mol_by_id.get(int(i), 0) for i in c["id"]], float)
    frame = DumpFrame(str(path), 0, bounds, c, tokens, k0 + 1)
    return packing_from_frame(frame, alpha, "mol", allow_low_precision, allow_overlaps=allow_overlaps)
