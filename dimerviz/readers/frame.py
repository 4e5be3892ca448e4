"""Columns of sphere rows -> a Packing: the step every format's reader ends with.

A reader turns its file into a :class:`DumpFrame` (named columns as float arrays, the raw
position tokens for the precision check, the box bounds and the file line of row 0);
:func:`packing_from_frame` checks positions and diameters, unwraps image flags, picks the
body ids, and :func:`group_spheres` groups the spheres into particles, checking counts and
intra-dimer distances against alpha.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from dimerbase.errors import DimervizError

from .. import native
from ..packing import Packing, distance_tolerance, intra_dimer_distances, minimum_image
from .columns import DumpFrame
from .precision import checked_positions
from .text import line_error

# the columns that hold a sphere's body id: LAMMPS' molecule id, LIGGGHTS' multisphere body
BODY_COLUMNS = ("mol", "id_multisphere")
# The most two spheres of different particles may overlap in a packing a reader accepts (d). A
# settled pour overlaps by about 1e-3 d (default preset) and 1e-2 d (soft); a collision at the
# speed of a 40 d fall, 0.03 d. A wrong --box, a skipped body column or positions not in d give
# 0.2-1 d. ``allow_overlaps`` reads such a file anyway.
OVERLAP_TOLERANCE = 0.05
# How far (rad) a long axis from an orientation (quaternion) may lie from the axis through the
# dimer's two sphere centres, beyond what the centres' own precision allows (4 x their distance
# tolerance / l). The same step's quaternion and centres agree to 1e-9 rad; a quaternion of another
# step, or identity/random ones, miss by 0.01-1 rad.
AXIS_TOLERANCE = 1e-4

__all__ = [
    "BODY_COLUMNS",
    "OVERLAP_TOLERANCE",
    "refuse_overlaps",
    "free_spheres",
    "trajectory_packing",
    "packing_from_frame",
    "group_spheres",
    "axes_from_rotations",
    "axes_from_quaternions",
    "AXIS_TOLERANCE",
    "refuse_axes_off_the_spheres",
]


LOWEST = "the lowest sphere's bottom"
WALL = "the pour's wall"  # a run directory's floor: the deck's wall at z = 0 (sim/templates/model.in)


def lowest_floor(packing: Packing) -> Packing:
    """``packing`` on the floor every file but a run directory gets: the plane the lowest sphere rests
    on (its centre less 0.5 d), floor spheres included. A file says nothing of a wall, and its box's
    lower bound is where its writer put it, not a floor (LAMMPS puts zlo anywhere below the atoms)."""
    z = [packing.spheres[..., 2].min()] + ([packing.floor_spheres[:, 2].min()] if len(packing.floor_spheres) else [])
    return packing.replace(floor_z=float(min(z) - 0.5), floor_rule=LOWEST)


def packing_from_frame(
    frame: DumpFrame,
    alpha: float | None,
    body_column: str | None,
    allow_low_precision: bool,
    floor_types: tuple[int, ...] = (),
    allow_overlaps: bool = False,
    overlap_tolerance: float = OVERLAP_TOLERANCE,
) -> Packing:
    """The packing in ``frame``'s rows: spheres grouped by ``body_column`` (floor types and bodies below 1
    left out: LAMMPS' molecule 0, LIGGGHTS' id_multisphere -1). ``body_column`` None: the first of
    ``BODY_COLUMNS`` the frame has. Spheres of different bodies overlapping by more than
    ``overlap_tolerance`` are refused (:func:`refuse_overlaps`) unless ``allow_overlaps``."""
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
    if body_column in c and body_column != "id":
        body, floor_mask = free_spheres(path, body, body < 1, floor_mask, atom_id, alpha)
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
    p = group_spheres(
        path,
        atom_id,
        body,
        pos,
        box,
        alpha,
        floor_mask,
        tol=1e-3 if allow_low_precision else 1e-6,
        first_line=frame.line_of_first_atom,
        overlap_tolerance=None if allow_overlaps else overlap_tolerance,
    )
    return lowest_floor(p)


def free_spheres(
    path: str | Path,
    body: np.ndarray,
    free: np.ndarray,
    left_out: np.ndarray,
    own_id: np.ndarray,
    alpha: float | None,
) -> tuple[np.ndarray, np.ndarray]:
    """The one rule for spheres without a body, in every format: ``free`` marks them (a body id below
    1 in a dump, data file or table: LAMMPS' molecule 0, LIGGGHTS' id_multisphere -1; body -1 in GSD,
    HOOMD's free particle). ``left_out`` marks spheres already set aside (the frozen floor).

    - No sphere has a body: a packing of spheres, each its own particle (``own_id`` as body ids);
      an alpha above 1 is refused (there are no dimers).
    - Some have one: the particles are the bodies; the free spheres are left out, and a
      :class:`~dimerviz.readers.run.DoubtfulInputWarning` says how many.

    Returns the body ids and the updated ``left_out``.
    """
    free = free & ~left_out
    if not free.any():
        return body, left_out
    if free.sum() == (~left_out).sum():
        if alpha is not None and alpha != 1.0:
            raise DimervizError(
                f"{path}: no sphere has a body (every body id is below 1, or -1 in GSD), so these are "
                f"single spheres, not dimers of alpha = {alpha:g}: give --alpha 1, or the file's body column"
            )
        return np.where(free, own_id, body), left_out
    import warnings

    from dimerbase.errors import DoubtfulInputWarning

    warnings.warn(
        f"{path}: {int(free.sum())} of {int((~left_out).sum())} spheres have no body (body id below 1, or "
        "-1 in GSD) and are left out: the particles are the spheres that have one",
        DoubtfulInputWarning,
        stacklevel=4,
    )
    return body, left_out | free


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
    overlap_tolerance: float | None = OVERLAP_TOLERANCE,
) -> Packing:
    """Group spheres into particles by body id, validating counts, distances per body and overlaps.

    ``first_line`` is the file line of row 0 (rows follow line by line), so that
    messages name lines. Every reader ends here, so every format gets the same checks: an
    intra-dimer distance that only a wrong box explains is named as the box, and spheres of
    different bodies overlapping by more than ``overlap_tolerance`` d are refused
    (:func:`refuse_overlaps`; None: not checked).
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
    lines = (first_line + rows.reshape(len(ub), want)) if first_line is not None else None
    if want == 1:
        if overlap_tolerance is not None:
            refuse_overlaps(path, spheres, ub, box, overlap_tolerance, lines)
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
        _refuse_a_wrong_box(path, spheres, ub, box, off, l, lines)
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
    if overlap_tolerance is not None:
        refuse_overlaps(path, spheres, ub, box, overlap_tolerance, lines)
    return Packing(
        spheres=spheres, alpha=alpha, box=box, body_id=ub, floor_spheres=floor, source=str(path), distance_tolerance=tol
    )


def _span(spheres: np.ndarray) -> str:
    flat = spheres.reshape(-1, 3)
    return " x ".join(f"{np.ptp(flat[:, k]):.4g}" for k in range(2))


def _refuse_a_wrong_box(path, spheres, body_id, box, off, l, lines) -> None:
    """Raise when the dimers whose two spheres are not l apart are exactly those the box's boundary
    cuts (raw separation more than half the box in x or y): the box, not alpha, is wrong."""
    raw = np.abs(spheres[:, 1, :2] - spheres[:, 0, :2])
    crossing = (raw > np.asarray(box) / 2).any(axis=1)
    if not crossing[off].all():
        return
    k = int(np.argmax(off))
    sep = float(np.linalg.norm(minimum_image(spheres[k, 1] - spheres[k, 0], box)))
    where = f"{path}, lines {lines[k][0]} and {lines[k][1]}" if lines is not None else str(path)
    raise DimervizError(
        f"{where}: body {body_id[k]}'s spheres are {sep:.6g} d apart across the periodic box of "
        f"{box[0]:g} x {box[1]:g} d, where the other bodies' are l = {l:.6g} d; all {int(off.sum())} bodies "
        f"that are not l apart are cut by the box's boundary, so the box is not the packing's (its sphere "
        f"positions span {_span(spheres)} d in x and y): give the right --box"
    )


def refuse_overlaps(
    path: str | Path,
    spheres: np.ndarray,
    body_id: np.ndarray,
    box: np.ndarray,
    tolerance: float = OVERLAP_TOLERANCE,
    lines: np.ndarray | None = None,
) -> None:
    """Raise :class:`DimervizError` when spheres of different particles overlap by more than ``tolerance`` d.

    ``spheres`` (N, s, 3) sphere centres (periodic in x and y, box ``box``), ``body_id`` (N,),
    ``lines`` (N, s) the file lines of the spheres, or None. The message names the worst pair, its
    overlap, how many pairs overlap, and the likely cause: most overlapping pairs across the
    periodic boundary (the box is too small), spheres that pair up at one distance (dimers whose
    body column was lost), or else positions not in units of d.
    """
    n, s = spheres.shape[:2]
    flat = spheres.reshape(-1, 3)
    L = np.asarray(box, float)
    pairs = native.pairs_within(flat, L, 1.0 - tolerance)
    pairs = pairs[pairs[:, 0] // s != pairs[:, 1] // s]
    if not len(pairs):
        return
    d = flat[pairs[:, 1]] - flat[pairs[:, 0]]
    r = np.linalg.norm(minimum_image(d, L), axis=1)
    w = int(np.argmin(r))
    (a, b), (c, e) = divmod(int(pairs[w, 0]), s), divmod(int(pairs[w, 1]), s)
    across = float(np.mean((np.abs(d[:, :2]) > L / 2).any(axis=1)))
    partners = np.bincount(pairs.ravel(), minlength=n * s)
    involved = partners > 0
    if across >= 0.5:
        cause = (
            f"{across:.0%} of them across the periodic boundary: the box ({L[0]:g} x {L[1]:g} d) is smaller "
            f"than the packing (its sphere positions span {_span(spheres)} d in x and y); give the right --box"
        )
    elif s == 1 and np.mean(partners[involved] == 1) >= 0.8 and np.std(r) < 1e-3:
        cause = (
            f"they pair up at one distance, {np.median(r):.6g} d, as the two spheres of a dimer of alpha = "
            f"{1 + np.median(r):.6g} do: the body column is missing or was skipped (name it in --columns, "
            "e.g. --columns body,x,y,z)"
        )
    else:
        cause = "the positions are not in units of the sphere diameter d (scale them), or the file is not a packing"
    where = f"{path}, lines {lines[a][b]} and {lines[c][e]}" if lines is not None else str(path)
    raise DimervizError(
        f"{where}: spheres of bodies {body_id[a]} and {body_id[c]} overlap by {1 - r[w]:.4g} d, more than the "
        f"{tolerance:g} d a packing allows; {len(pairs)} pairs of spheres of different bodies do. Likely: {cause}. "
        "Pass --allow-overlaps (allow_overlaps=True) to read it anyway"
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
    # a sphere pour's spheres have molecule 0 until the deck numbers them at the end (final.dump):
    # in its trajectory every type-1 atom is a particle, its body its atom id
    body_column = "id" if alpha == 1.0 else "mol"
    if "mol" in c and alpha != 1.0:
        floor |= c["mol"] < 1
    if floor.all():
        return None
    # a falling frame may hold a collision (0.03 d at a 40 d fall's speed): the pour's own blow-up limit
    # (PourParams.max_overlap's default, 0.1 d) is the tolerance
    return packing_from_frame(frame, alpha, body_column, False, floor_types=(2,), overlap_tolerance=0.1).replace(
        floor_z=floor_z, floor_rule=WALL
    )


def refuse_axes_off_the_spheres(packing: Packing, axes: np.ndarray, where: str) -> None:
    """Raise :class:`DimervizError` when a long axis from orientations is not the axis through the
    dimer's two spheres (to ``AXIS_TOLERANCE`` plus the centres' precision); ``where`` names the files."""
    l = packing.alpha - 1.0
    sep = minimum_image(packing.spheres[:, 1] - packing.spheres[:, 0], packing.box)
    cos = np.abs(np.einsum("ij,ij->i", axes, sep)) / (np.linalg.norm(axes, axis=1) * np.linalg.norm(sep, axis=1))
    angle = np.arccos(np.clip(cos, -1.0, 1.0))
    limit = AXIS_TOLERANCE + 4 * packing.distance_tolerance / l
    bad = angle > limit
    if bad.any():
        k = int(np.argmax(angle))
        raise DimervizError(
            f"{where}: the orientation of body {packing.body_id[k]} puts its long axis "
            f"{np.degrees(angle[k]):.3g} degrees "
            f"from the line through its two spheres ({int(bad.sum())} of {len(angle)} bodies beyond "
            f"{np.degrees(limit):.2g} degrees): the orientations are not of these positions (another step, "
            "or not the bodies' own); rewrite them from the same step, or remove them to use the sphere axes"
        )


def axes_from_quaternions(
    packing: Packing, body_ids: np.ndarray, quaternions: np.ndarray, where: str | None = None
) -> np.ndarray | None:
    """Long axes from rigid-body orientations: quaternions (M, 4) as (w, x, y, z), any norm, of bodies
    ``body_ids`` (M,), in any order; :func:`axes_from_rotations` of their rotation matrices (scipy's
    Rotation). None when the bodies are not the packing's."""
    from scipy.spatial.transform import Rotation

    order = np.argsort(body_ids)
    R = Rotation.from_quat(np.asarray(quaternions, float)[order], scalar_first=True).as_matrix()
    axes = axes_from_rotations(packing, np.asarray(body_ids, np.int64)[order], R)
    if axes is not None and where is not None:
        refuse_axes_off_the_spheres(packing, axes, where)
    return axes
