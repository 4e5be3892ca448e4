"""A frame's columns as every reader hands them on: the one type below the readers and frame.py."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["DumpFrame"]


@dataclass(frozen=True)
class DumpFrame:
    """One frame of a LAMMPS text dump: columns as float arrays, raw position tokens kept."""

    path: str
    timestep: int
    bounds: np.ndarray  # (3, 2) lo, hi
    columns: dict
    tokens: dict  # column name -> raw strings, of the position columns and the last (the precision checks)
    line_of_first_atom: int
