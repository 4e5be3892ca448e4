"""A frame's columns as every reader hands them on: the one type below the readers and frame.py."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

__all__ = ["DumpFrame"]


@dataclass(frozen=True)
class DumpFrame:
    """One frame of a LAMMPS text dump: columns as float arrays, raw position tokens kept.

    ``tokens``: column name -> raw strings of the position columns and the last (the precision
    checks), of every row, or of the first rows only when ``all_tokens`` is given: then it returns
    them for every row, for a check that the first rows cannot settle (precision.checked_positions).
    """

    path: str
    timestep: int
    bounds: np.ndarray  # (3, 2) lo, hi
    columns: dict
    tokens: dict
    line_of_first_atom: int
    all_tokens: Callable[[], dict] | None = None
