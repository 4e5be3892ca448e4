"""Packings for other tools: GSD (HOOMD-blue's format; OVITO, freud, HOOMD read it) and extended
XYZ (OVITO, ASE, VMD read it).

Both hold one row per sphere: its centre, its body (the dimer it belongs to), its diameter
(1 d) and the per-dimer fields of :func:`dimerviz.analysis.particle_fields` repeated on each of the
dimer's spheres; then the frozen spheres of a rough floor (GSD type ``floor``, XYZ species ``F``;
NaN, or -1 in integer fields), which the Voronoi cells need. ``z``, the contact number, is
written as ``contact_number`` (in these files z is a coordinate).

GSD (one frame, HOOMD schema): ``configuration/box`` = [Lx, Ly, Lz, 0, 0, 0], centred on the
origin as HOOMD wants it, Lz spanning the pile with 1 d to spare; ``particles/position`` (float32,
the schema's type) = the sphere centre less ``log/dimerviz/origin`` = (Lx/2, Ly/2, mid-height);
``particles/types`` = [sphere, floor]; ``particles/body`` = -2 - the dimer's row (HOOMD's mark of
a floppy body: the spheres of one dimer, no central particle; -1 for free particles: spheres and
floor); ``particles/diameter`` = 1. The log keeps what float32 and the schema lose, so that
:func:`dimerviz.readers.read_packing` reads the file back exactly: ``particles/dimerviz/position``
(float64 centres in dimerviz's box [0, L)), ``particles/dimerviz/body_id`` (the source's body
ids), ``dimerviz/alpha``, ``dimerviz/floor_z``, ``dimerviz/origin``,
``dimerviz/source_state/<key>`` (the pour's finished, settled, resumed, resume_exact: 1, 0, or -1
for unknown) and, when the source had rigid-body orientations, ``dimerviz/quaternion_axes`` (one
row per dimer). The per-sphere fields are ``particles/dimerviz/<name>`` (OVITO shows
``log/particles/...`` as particle properties).

Extended XYZ: line 1 the sphere count; line 2 ``Lattice``, ``Origin``, ``Properties``
(``species:S:1:pos:R:3:radius:R:1:body_id:I:1:...``), ``pbc="T T F"`` and ``alpha``; then one row
per sphere, numbers written with 17 significant digits (NaN as ``nan``).
"""

from __future__ import annotations

import io
from pathlib import Path

import numpy as np

from dimerbase.atomic import atomic_path, write_text

from .analysis import PackingAnalysis, particle_fields
from .packing import Packing

__all__ = ["sphere_fields", "all_spheres", "write_gsd", "write_xyz", "write_dump", "RENAMED"]

RENAMED = {"z": "contact_number"}  # dimerviz's field name -> its name in GSD and XYZ files


def all_spheres(packing: Packing) -> tuple[np.ndarray, np.ndarray]:
    """(M, 3) centres of the packing's spheres, then of its floor spheres; (M,) True on the floor ones."""
    pos = np.vstack([packing.sphere_positions, packing.floor_spheres])
    return pos, np.arange(len(pos)) >= packing.n * packing.spheres_per_particle


def sphere_fields(packing: Packing, res: PackingAnalysis) -> dict[str, np.ndarray]:
    """The per-dimer fields (analysis.particle_fields), ``z`` renamed (RENAMED), one row per sphere of
    :func:`all_spheres`: integer fields as int64 (-1 on the floor), the others float64 (NaN there)."""
    s, k = packing.spheres_per_particle, len(packing.floor_spheres)
    out = {}
    for name, v in particle_fields(packing, res).items():
        v = np.repeat(np.asarray(v), s, axis=0)
        integer = v.dtype.kind in "iub"
        fill = np.full(k, -1 if integer else np.nan)
        out[RENAMED.get(name, name)] = np.concatenate([v, fill]).astype(np.int64 if integer else float)
    return out


def _origin_and_lz(pos: np.ndarray, packing: Packing) -> tuple[np.ndarray, float]:
    lo, hi = min(float(pos[:, 2].min()), packing.floor_z) - 1.0, float(pos[:, 2].max()) + 1.0
    return np.array([packing.box[0] / 2, packing.box[1] / 2, (lo + hi) / 2]), hi - lo


def write_gsd(packing: Packing, res: PackingAnalysis, path: Path | str) -> Path:
    """Write ``packing`` and its per-sphere fields as a one-frame GSD file (module docs); atomic."""
    import gsd.hoomd

    path = Path(path)
    pos, floor = all_spheres(packing)
    origin, lz = _origin_and_lz(pos, packing)
    body = np.full(len(pos), -1, np.int32)  # free: spheres, floor
    if packing.spheres_per_particle == 2:
        body[~floor] = np.repeat(-2 - np.arange(packing.n, dtype=np.int32), 2)  # HOOMD's floppy bodies
    f = gsd.hoomd.Frame()
    f.configuration.step = 0
    f.configuration.dimensions = 3
    f.configuration.box = [float(packing.box[0]), float(packing.box[1]), lz, 0.0, 0.0, 0.0]
    f.particles.N = len(pos)
    f.particles.types = ["sphere", "floor"]
    f.particles.typeid = floor.astype(np.uint32)
    f.particles.position = (pos - origin).astype(np.float32)
    f.particles.diameter = np.ones(len(pos), np.float32)
    f.particles.body = body
    body_id = np.concatenate([np.repeat(packing.body_id, packing.spheres_per_particle), np.zeros(floor.sum(), int)])
    log = {
        "dimerviz/alpha": np.array([packing.alpha], float),
        "dimerviz/floor_z": np.array([packing.floor_z], float),
        "dimerviz/origin": origin,
        "particles/dimerviz/position": pos,
        "particles/dimerviz/body_id": body_id.astype(np.int64),
    }
    for k, v in packing.source_state.items():  # finished, settled, resumed, resume_exact: -1 for unknown
        log[f"dimerviz/source_state/{k}"] = np.array([-1 if v is None else int(bool(v))], np.int8)
    if packing.quaternion_axes is not None:
        log["dimerviz/quaternion_axes"] = np.asarray(packing.quaternion_axes, float)
    for k, v in sphere_fields(packing, res).items():
        log[f"particles/dimerviz/{k}"] = v
    f.log = log
    with atomic_path(path, suffix=".tmp.gsd") as tmp:
        with gsd.hoomd.open(tmp, "w") as traj:
            traj.append(f)
    return path


def write_xyz(packing: Packing, res: PackingAnalysis, path: Path | str) -> Path:
    """Write ``packing`` and its per-sphere fields as extended XYZ (module docs); atomic."""
    pos, floor = all_spheres(packing)
    fields = sphere_fields(packing, res)
    origin, lz = _origin_and_lz(pos, packing)
    zlo = origin[2] - lz / 2
    ints = {k for k, v in fields.items() if v.dtype.kind == "i"}
    props = ["species:S:1", "pos:R:3", "radius:R:1"] + [f"{k}:{'I' if k in ints else 'R'}:1" for k in fields]
    header = (
        f'Lattice="{float(packing.box[0])!r} 0 0 0 {float(packing.box[1])!r} 0 0 0 {float(lz)!r}" '
        f'Origin="0 0 {float(zlo)!r}" Properties={":".join(props)} pbc="T T F" alpha={float(packing.alpha)!r}'
    )
    cols = [np.where(floor, "F", "S"), *(np.char.mod("%.17g", pos[:, k]) for k in range(3)), np.full(len(pos), "0.5")]
    cols += [np.char.mod("%d" if k in ints else "%.17g", v) for k, v in fields.items()]
    rows = cols[0]
    for c in cols[1:]:  # a loop over columns; numpy joins the rows
        rows = np.char.add(np.char.add(rows, " "), c)
    write_text(path, f"{len(pos)}\n{header}\n" + "\n".join(rows.tolist()) + ("\n" if len(pos) else ""))
    return Path(path)


def write_dump(packing: Packing, path: Path | str) -> Path:
    """Write ``packing`` as a LAMMPS text dump, as a pour writes ``final.dump``: columns id mol type
    radius x y z, %.17g, particles' spheres type 1 with their body id as mol, floor spheres type 2
    and mol 0; atomic. Reads back bitwise (``read_packing``: positions, body ids; alpha is inferred
    again from the spheres, to a few ulps); OVITO and VMD open it. A dump keeps no floor plane: it
    reads back on the floor of every file, its lowest sphere's bottom (``readers.frame.lowest_floor``)."""
    sp, fl = packing.sphere_positions, packing.floor_spheres
    n, m = len(sp), len(fl)
    rows = np.vstack(
        [
            np.column_stack(
                [np.arange(1, n + 1), np.repeat(packing.body_id, packing.spheres_per_particle), np.ones(n),
                 np.full(n, 0.5), sp]
            ),
            np.column_stack([np.arange(n + 1, n + m + 1), np.zeros(m), np.full(m, 2), np.full(m, 0.5), fl]),
        ]
    )  # fmt: skip
    top = float(max(sp[:, 2].max(), fl[:, 2].max() if m else -np.inf)) + 2.0
    zlo = min(float(packing.floor_z) - 1.0, float(sp[:, 2].min()) - 1.0)
    head = (
        f"ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n{n + m}\nITEM: BOX BOUNDS pp pp ff\n"
        f"0 {float(packing.box[0])!r}\n0 {float(packing.box[1])!r}\n{zlo!r} {top!r}\n"
        "ITEM: ATOMS id mol type radius x y z\n"
    )
    buf = io.StringIO()
    np.savetxt(buf, rows, fmt=["%d", "%d", "%d", "%.17g", "%.17g", "%.17g", "%.17g"])
    body = buf.getvalue()
    write_text(path, head + body)
    return Path(path)
