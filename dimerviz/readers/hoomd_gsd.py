"""GSD files (HOOMD-blue's format, written by HOOMD, OVITO, freud users and ``dimerviz export --gsd``).

A frame is read in one of two layouts:

- sphere centres with a body id (``particles/body``: the same id on the spheres of one dimer, below
  -1 as HOOMD marks a floppy body, or any id >= 0; -1, a free particle, is a sphere of its
  own: alpha = 1);
- HOOMD's rigid bodies: a central particle per body (its ``body`` is its own index) at the
  centre of mass with the body's ``orientation``, and the body's constituent spheres, whose
  ``body`` is the index of their central particle (a group of three per dimer, which tells it from
  the first layout). Central particles are not spheres of the packing; their orientations give the
  long axes (as ``bodies.dump`` does for our pours).

GSD's schema stores positions as float32, which resolves ~1e-6 d at 10 d: too coarse for the
1e-5 d overlaps of contacts, so such a file is refused unless ``allow_low_precision`` (as for a
dump written with ``%g``). Files that dimerviz wrote carry float64 centres in their log
(``particles/dimerviz/position``, see :mod:`dimerviz.exchange`) and read back exactly, with the
pour's state (settled, resumed, ...): a doubtful pour stays doubtful.

Particles of a type named ``floor`` are the frozen spheres of a rough floor (kept apart, as for
our pours). The box is ``configuration/box``, centred on the origin (HOOMD's convention), tilt
factors 0; x and y periodic. The floor is ``log/dimerviz/floor_z`` where present, else the plane the lowest
sphere rests on (min z - 0.5 d).
"""

from __future__ import annotations

import warnings
from pathlib import Path

import numpy as np

from dimerbase.errors import DimervizError, DoubtfulInputWarning
from dimerbase.rundir import RunDirectory

from ..packing import Packing
from .frame import (
    OVERLAP_TOLERANCE,
    axes_from_quaternions,
    free_spheres,
    group_spheres,
    lowest_floor,
    refuse_axes_off_the_spheres,
)
from .precision import MAX_RESOLUTION

__all__ = ["read_gsd", "is_gsd", "GSD_MAGIC"]

GSD_MAGIC = 0x65DF65DF65DF65DF  # the first 8 bytes of every GSD file (little-endian uint64)


def is_gsd(path: Path) -> bool:
    """Does ``path`` start with GSD's magic number?"""
    with open(path, "rb") as f:
        head = f.read(8)
    return len(head) == 8 and int.from_bytes(head, "little") == GSD_MAGIC


def read_gsd(
    path: Path | str,
    timestep: int | None = None,
    alpha: float | None = None,
    allow_low_precision: bool = False,
    allow_overlaps: bool = False,
) -> Packing:
    """The packing in one frame of a GSD file (module docs): the last, or the one at ``timestep``."""
    import gsd.hoomd

    path = Path(path)
    try:
        traj = gsd.hoomd.open(path, "r")
    except (RuntimeError, OSError, ValueError, KeyError) as e:  # what gsd raises on damaged files
        raise DimervizError(f"{path}: not a readable GSD file ({e})") from None
    with traj:
        if len(traj) == 0:
            raise DimervizError(f"{path}: the GSD file has no frames")
        if timestep is None:
            frame = traj[len(traj) - 1]
        else:
            steps = [int(traj[i].configuration.step) for i in range(len(traj))]  # plain ints, not np.uint64
            if timestep not in steps:
                raise DimervizError(f"{path}: no frame at timestep {timestep}; it has {steps[:10]}")
            frame = traj[steps.index(timestep)]
        log = dict(frame.log)
    where = f"{path} (frame at step {frame.configuration.step})"
    box = np.asarray(frame.configuration.box, float)
    if np.any(box[3:] != 0):
        raise DimervizError(
            f"{where}: the box is tilted (xy, xz, yz = {box[3:].tolist()}); dimerviz needs an orthogonal box"
        )
    n = int(frame.particles.N)
    if n == 0:
        raise DimervizError(f"{where}: no particles")
    body = np.asarray(frame.particles.body, np.int64) if frame.particles.body is not None else np.full(n, -1)
    # HOOMD: a rigid body's central particle has its own index as body, with its constituents: a
    # group of three for a dimer. Other tools write body = the dimer's index on its two spheres alone,
    # where the first sphere of a dimer may have its own index too: a group of two, no central.
    members = np.bincount(np.where(body >= 0, body, n), minlength=n + 1)[np.clip(body, 0, n)]
    central = (body >= 0) & (body == np.arange(n)) & (members % 2 == 1) & (members > 1)
    types = list(frame.particles.types or [])
    typeid = np.asarray(frame.particles.typeid, np.int64) if frame.particles.typeid is not None else np.zeros(n, int)
    floor = typeid == types.index("floor") if "floor" in types else np.zeros(n, bool)
    spheres = ~central & ~floor
    if "particles/dimerviz/position" in log:
        pos = np.asarray(log["particles/dimerviz/position"], float)
    else:
        pos32 = np.asarray(frame.particles.position, np.float32)
        res = float(np.spacing(np.abs(pos32[spheres]).max())) if spheres.any() else 0.0
        if res > MAX_RESOLUTION and not allow_low_precision:
            raise DimervizError(
                f"{where}: particles/position is float32 (GSD's schema), resolving {res:.0e} d; contact "
                f"overlaps (~1e-5 d) need better than {MAX_RESOLUTION:.0e} d. Pass allow_low_precision=True "
                "(--allow-low-precision) knowingly, or export with dimerviz (it keeps float64 centres)"
            )
        pos = pos32.astype(float) + [box[0] / 2, box[1] / 2, 0.0]  # HOOMD's box is centred: to [0, L)
    diameter = np.asarray(frame.particles.diameter, float)
    bad = spheres & (np.abs(diameter - 1.0) > 1e-6)
    if bad.any():
        k = int(bad.argmax())
        raise DimervizError(
            f"{where}: particle {k} has diameter {diameter[k]:g}; dimerviz works in units of the sphere diameter d = 1"
        )
    if "particles/dimerviz/body_id" in log:
        body_id = np.asarray(log["particles/dimerviz/body_id"], np.int64)
    else:
        free = body == -1  # HOOMD's free particle; rigid (>= 0) and floppy (< -1) ids group their spheres
        key = np.column_stack([free, np.where(free, np.arange(n), body)])
        body_id = np.unique(key, axis=0, return_inverse=True)[1].ravel() + 1  # ids 1, 2, ...
        # the rule of every reader (frame.free_spheres): all free, spheres; some, left out and counted
        body_id, not_spheres = free_spheres(where, body_id, free, ~spheres, np.arange(1, n + 1), alpha)
        spheres = ~not_spheres
    if alpha is None and "dimerviz/alpha" in log:
        alpha = float(np.asarray(log["dimerviz/alpha"]).ravel()[0])
    idx = np.flatnonzero(spheres)
    p = group_spheres(
        where,
        idx + 1,
        body_id[idx],
        pos[idx],
        box[:2],
        alpha,
        np.zeros(len(idx), bool),
        tol=1e-3 if allow_low_precision and "particles/dimerviz/position" not in log else 1e-6,
        overlap_tolerance=None if allow_overlaps else OVERLAP_TOLERANCE,
    )
    p = lowest_floor(p)
    floor_z, rule = (
        (float(np.asarray(log["dimerviz/floor_z"]).ravel()[0]), "the GSD file's dimerviz/floor_z")
        if "dimerviz/floor_z" in log
        else (p.floor_z, p.floor_rule)
    )
    state = {
        k.rsplit("/", 1)[1]: (None if int(np.asarray(v).ravel()[0]) < 0 else bool(np.asarray(v).ravel()[0]))
        for k, v in log.items()
        if k.startswith("dimerviz/source_state/")
    }  # what the pour said of itself, carried by dimerviz's export
    p = p.replace(floor_z=floor_z, floor_rule=rule, source=str(path), source_state=state, floor_spheres=pos[floor])
    doubts = RunDirectory.doubts_of_state(state)
    for why in doubts:
        warnings.warn(f"{path}: exported by dimerviz from a doubtful pour: {why}", DoubtfulInputWarning, stacklevel=3)
    if "dimerviz/quaternion_axes" in log:
        qa = np.asarray(log["dimerviz/quaternion_axes"], float)
        refuse_axes_off_the_spheres(p, qa, f"{where}: log dimerviz/quaternion_axes")
        p = p.replace(quaternion_axes=qa)
    elif central.any() and p.spheres_per_particle == 2:
        q = np.asarray(frame.particles.orientation, float)[central]  # HOOMD: (w, x, y, z)
        mols = body_id[central]
        axes = axes_from_quaternions(p, mols, q, where=f"{where}: particles/orientation of the central particles")
        if axes is not None:
            p = p.replace(quaternion_axes=axes)
    return p
