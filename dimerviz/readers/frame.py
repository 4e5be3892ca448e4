"""Columns of sphere rows -> a Packing: the step every format's reader ends with.

A reader turns its file into a :class:`DumpFrame` (named columns as float arrays, the raw
position tokens for the precision check, the box bounds and the file line of row 0);
:func:`packing_from_frame` checks positions and diameters, unwraps image flags, picks the
body ids, and :func:`group_spheres` groups the spheres into particles, checking counts and
intra-dimer distances against alpha.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from dimerbase.errors import DimervizError

from ..packing import Packing, distance_tolerance, intra_dimer_distances, minimum_image
from .precision import checked_positions
from .text import line_error

# the columns that hold a sphere's body id: LAMMPS' molecule id, LIGGGHTS' multisphere body
BODY_COLUMNS = ("mol", "id_multisphere")

__all__ = [
    "BODY_COLUMNS",
    "DumpFrame",
    "trajectory_packing",
    "packing_from_frame",
    "group_spheres",
    "axes_from_rotations",
    "axes_from_quaternions",
]


@dataclass(frozen=True)
class DumpFrame:
    """One frame of a LAMMPS text dump: columns as float arrays, raw position tokens kept."""

    path: str
    timestep: int
    bounds: np.ndarray  # (3, 2) lo, hi
    columns: dict
    tokens: dict  # column name -> raw strings, of the position columns and the last (the precision checks)
    line_of_first_atom: int


def packing_from_frame(
    frame: DumpFrame,
    alpha: float | None,
    body_column: str | None,
    allow_low_precision: bool,
    floor_types: tuple[int, ...] = (),
) -> Packing:
    """The packing in ``frame``'s rows: spheres grouped by ``body_column`` (floor types and bodies below 1
    left out: LAMMPS' molecule 0, LIGGGHTS' id_multisphere -1). ``body_column`` None: the first of
    ``BODY_COLUMNS`` the frame has."""
    c, path = frame.columns, frame.path
    if body_column is None:
        body_column = next((k for k in BODY_COLUMNS if k in c), BODY_COLUMNS[0])
    if "id" not in c:
        raise DimervizError(f"{path}, line {frame.line_of_first_atom - 1}: no 'id' column (found {list(c)})")
    pos = checked_positions(frame, allow_low_precision)
    atom_id = c["id"].astype(np.int64)
    if "x" in c:  # wrapped coordinates: image flags unwrap them (z is not periodic: iz = 0)
        for ax, k in enumerate(("ix", "iy", "iz")):
            if k in c:
                pos[:, ax] += c[k] * (frame.bounds[ax, 1] - frame.bounds[ax, 0])
    box = frame.bounds[:2, 1] - frame.bounds[:2, 0]
    pos[:, :2] -= frame.bounds[:2, 0]
    if body_column in c:
        body = c[body_column].astype(np.int64)
    elif body_column in BODY_COLUMNS and alpha == 1.0:
        body = atom_id
    else:
        raise DimervizError(
            f"{path}, line {frame.line_of_first_atom - 1}: no body-id column {body_column!r} "
            f"(found {list(c)}); dumps name it {' or '.join(BODY_COLUMNS)}; or pass alpha = 1 for spheres"
        )
    floor_mask = np.zeros(len(atom_id), bool)
    if "type" in c and floor_types:
        floor_mask |= np.isin(c["type"].astype(int), floor_types)
    if body_column in c and alpha != 1.0:
        floor_mask |= body < 1  # LAMMPS: molecule 0 = no molecule; LIGGGHTS: id_multisphere -1 = no body
    if "radius" in c or "diameter" in c:
        d = c["radius"] * 2 if "radius" in c else c["diameter"]
        bad = ~floor_mask & (np.abs(d - 1.0) > 1e-9)
        if bad.any():
            k = int(bad.argmax())
            raise line_error(
                path,
                frame.line_of_first_atom + k,
                f"atom {atom_id[k]} has diameter {d[k]:g}; dimerviz works in units of the sphere diameter d = 1",
            )
    # low-precision input (accepted knowingly) gets a tolerance that its digits can meet
    return group_spheres(
        path,
        atom_id,
        body,
        pos,
        box,
        alpha,
        floor_mask,
        tol=1e-3 if allow_low_precision else 1e-6,
        first_line=frame.line_of_first_atom,
    )


def group_spheres(
    path: str | Path,
    atom_id: np.ndarray,
    body: np.ndarray,
    pos: np.ndarray,
    box: np.ndarray,
    alpha: float | None,
    floor_mask: np.ndarray,
    tol: float = 1e-6,
    first_line: int | None = None,
) -> Packing:
    """Group spheres into particles by body id, validating counts and distances per body.

    ``first_line`` is the file line of row 0 (rows follow line by line), so that
    messages name lines.
    An inferred alpha within the distance tolerance above 2 (rounding of the file's
    digits) is snapped to 2.
    """
    rows = np.arange(len(pos))
    line_of = (lambda r: f", line {first_line + int(r)}") if first_line is not None else (lambda r: "")
    uid, first, cnt = np.unique(atom_id, return_index=True, return_counts=True)
    if (cnt > 1).any():
        k = int(np.argmax(cnt > 1))
        again = int(np.flatnonzero(atom_id == uid[k])[1])
        raise DimervizError(
            f"{path}{line_of(again)}: atom id {uid[k]} appears again (first{line_of(first[k])[1:]}); "
            "atom ids must be unique: the file mixes two frames or was edited"
        )
    floor = pos[floor_mask]
    atom_id, body, pos, rows = atom_id[~floor_mask], body[~floor_mask], pos[~floor_mask], rows[~floor_mask]
    if len(pos) == 0:
        raise DimervizError(f"{path}: no particles (only floor or no atoms)")
    order = np.lexsort((atom_id, body))
    body, pos, rows, atom_id = body[order], pos[order], rows[order], atom_id[order]
    ub, start, count = np.unique(body, return_index=True, return_counts=True)
    if alpha is not None and not 1.0 <= alpha <= 2.0:
        raise DimervizError(f"{path}: alpha = {alpha!r} is outside [1, 2]")
    want = 1 if alpha == 1.0 else (2 if alpha is not None else (2 if count.max() >= 2 else 1))
    bad = count != want
    if bad.any():
        k = int(np.argmax(bad))
        what = {0: "no spheres", 1: "one sphere"}.get(int(count[k]), f"{count[k]} spheres")
        hint = (
            " (a dimer with one sphere: the file is incomplete, or pass --alpha 1 for spheres)" if count[k] == 1 else ""
        )
        raise DimervizError(
            f"{path}{line_of(rows[start[k]])}: body {ub[k]} has {what}, expected {want} per particle{hint}"
        )
    spheres = pos.reshape(len(ub), want, 3)
    if want == 1:
        return Packing(
            spheres=spheres,
            alpha=1.0,
            box=box,
            body_id=ub,
            floor_spheres=floor,
            source=str(path),
            distance_tolerance=tol,
        )
    sep = intra_dimer_distances(spheres, box)
    given = alpha is not None
    if not given:
        alpha = 1.0 + float(np.median(sep))
        if 2.0 < alpha <= 2.0 + distance_tolerance(1.0, tol):
            alpha = 2.0  # the file's rounding, not a longer dimer
    l = alpha - 1.0
    off = np.abs(sep - l) > distance_tolerance(l, tol)
    if off.any():
        k = int(np.argmax(off))
        pair = rows.reshape(-1, 2)[k]
        where = (
            f"{path}, lines {first_line + pair[0]} and {first_line + pair[1]}" if first_line is not None else str(path)
        )
        raise DimervizError(
            f"{where}: body {ub[k]} has intra-dimer distance {sep[k]:.9g} d, but alpha = {alpha:.9g} "
            f"{'(given)' if given else '(inferred from the median distance)'} means l = {l:.9g} d "
            f"(tolerance {distance_tolerance(l, tol):.1e}); give the right --alpha or fix the file"
        )
    return Packing(
        spheres=spheres, alpha=alpha, box=box, body_id=ub, floor_spheres=floor, source=str(path), distance_tolerance=tol
    )


def axes_from_rotations(packing: Packing, mols: np.ndarray, R: np.ndarray) -> np.ndarray | None:
    """Long axes from rigid-body rotations: the body axis most parallel to the sphere pair, signed like it.

    ``mols`` (M,) sorted body ids, ``R`` (M, 3, 3) rotation matrices (columns: body axes in the lab
    frame). None when the bodies are not the packing's.
    """
    idx = np.searchsorted(mols, packing.body_id)
    if not (np.all(idx < len(mols)) and np.array_equal(mols[np.minimum(idx, len(mols) - 1)], packing.body_id)):
        return None
    R = R[idx]
    d = minimum_image(packing.spheres[:, 1] - packing.spheres[:, 0], packing.box)
    proj = np.einsum("nij,ni->nj", R, d)  # component of d along each body axis
    k = np.abs(proj).argmax(axis=1)
    u = R[np.arange(len(k)), :, k]
    return u * np.sign(proj[np.arange(len(k)), k])[:, None]


def trajectory_packing(frame: DumpFrame, alpha: float, floor_z: float = 0.0) -> Packing | None:
    """The particles of one frame of a pour's trajectory (``traj.dump``), read as ``final.dump`` is
    (floor type 2 and molecule 0 left out, every check kept); None when the frame holds none yet
    (the first frames of a pour)."""
    c = frame.columns
    floor = np.isin(c["type"], (2,)) if "type" in c else np.zeros(len(c["id"]), bool)
    if "mol" in c:
        floor |= c["mol"] < 1
    if floor.all():
        return None
    return packing_from_frame(frame, alpha, "mol", False, floor_types=(2,)).replace(floor_z=floor_z)


def axes_from_quaternions(packing: Packing, body_ids: np.ndarray, quaternions: np.ndarray) -> np.ndarray | None:
    """Long axes from rigid-body orientations: quaternions (M, 4) as (w, x, y, z), any norm, of bodies
    ``body_ids`` (M,), in any order; :func:`axes_from_rotations` of their rotation matrices (scipy's
    Rotation). None when the bodies are not the packing's."""
    from scipy.spatial.transform import Rotation

    order = np.argsort(body_ids)
    R = Rotation.from_quat(np.asarray(quaternions, float)[order], scalar_first=True).as_matrix()
    return axes_from_rotations(packing, np.asarray(body_ids, np.int64)[order], R)
