"""ParaView-ready VTU meshes of a packing and its analysis (``dimerviz export``).

Files (all binary, zlib-compressed VTK XML, written atomically):

``spheres.vtu``   a vertex per sphere: radius, body id, sphere index, bulk flag and the per-dimer fields
``dimers.vtu``    a vertex per dimer at its centre: vector ``axis`` (for glyphs) and the per-dimer fields
``contacts.vtu``  a line per contact point between sphere centres, to the nearest periodic image;
                  cell data: pair type (1-5), adjusted type, overlap, double and cusp flags
``cusps.vtu``     each dimer's cusp circle (docs/metrics.md, "Geometry") as a polygon; cell data: dimer, body id,
                  whether a cusp contact touches it (not written at alpha = 1: spheres have no cusp)
``voronoi.vtu``   the bulk dimers' Voronoi cells as their two convex sphere cells (VTK_POLYHEDRON each,
                  exact under every VTK filter); cell data: dimer, body id, sphere, sphere_volume,
                  the dimer's volume (d^3) and local packing fraction. A dimer's cell is the two
                  cells with its ``dimer`` id (their union is not convex: see :func:`voronoi_grid`)
``voronoi_union.vtu``  only when asked (``--voronoi-union``): each dimer's cell as one non-convex
                  polyhedron, for looking at
``floor.vtu``     the frozen rough-floor spheres, where the pour has them
``pour.pvd``      the pour's trajectory (``traj.dump``) as a time series of sphere VTUs, where the run has one

Per-dimer fields: ``z``, ``z_c``, ``z_adjusted``, ``voronoi_volume``, ``local_phi``,
``q4``/``q6`` and ``q4bar``/``q6bar`` (Eslami's qbar-tilde; one pair per analysed l),
``angle_to_gravity`` (degrees), ``cusp_touched``, ``bulk``, ``body_id``. NaN where a
value is undefined (rattlers' bond order, non-bulk Voronoi volumes, axes at alpha = 1).

Writers: VTK's own XML writer (through pyvista's grids) for every file but the Voronoi
cells: it is what ParaView reads, and it compresses. ``voronoi.vtu`` and
``voronoi_union.vtu`` are written by meshio in the classic ``faces``/``faceoffsets``
polyhedron layout, because VTK >= 9.4 writes polyhedra as VTU 2.3, which ParaView
before 5.13 cannot read (see :func:`voronoi_grid`). meshio also reads every file back in
the tests, as an independent reader.
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from dimerbase.errors import DimervizError
from dimerbase.progress import progress_bar
from dimerbase.rundir import RunDirectory

from .analysis import PackingAnalysis, particle_fields
from .packing import Packing, cusp_circles
from .voronoi import bulk_cell_geometry, bulk_cell_polyhedra, dimer_cells

if TYPE_CHECKING:  # annotations only: VTK is imported where meshes are built
    import meshio
    import pyvista as pv


__all__ = [
    "spheres_grid",
    "dimers_grid",
    "contacts_grid",
    "cusps_grid",
    "voronoi_grid",
    "write_vtu",
    "export_all",
    "write_trajectory_pvd",
]


def _pv():
    import pyvista as pv  # VTK is heavy: imported where meshes are built

    return pv


def _vertices_grid(points: np.ndarray, fields: dict) -> pv.UnstructuredGrid:
    pv = _pv()
    n = len(points)
    cells = np.column_stack([np.ones(n, np.int64), np.arange(n)]).ravel()
    g = pv.UnstructuredGrid(cells, np.full(n, pv.CellType.VERTEX, np.uint8), np.asarray(points, float))
    for k, v in fields.items():
        g.point_data[k] = np.asarray(v)
    return g


def spheres_grid(packing: Packing, res: PackingAnalysis) -> pv.UnstructuredGrid:
    s = packing.spheres_per_particle
    fields = {k: np.repeat(v, s, axis=0) for k, v in particle_fields(packing, res).items()}
    fields["radius"] = np.full(packing.n * s, 0.5)
    fields["sphere_index"] = np.tile(np.arange(s, dtype=np.uint8), packing.n)
    return _vertices_grid(packing.sphere_positions, fields)


def dimers_grid(packing: Packing, res: PackingAnalysis) -> pv.UnstructuredGrid:
    g = _vertices_grid(packing.centres, particle_fields(packing, res))
    g.point_data["axis"] = packing.axes
    return g


def contacts_grid(packing: Packing, res: PackingAnalysis) -> pv.UnstructuredGrid:
    pv = _pv()
    c = res.contacts
    a = packing.sphere_positions[c.sphere_i]
    pts = np.empty((2 * len(a), 3))
    pts[0::2], pts[1::2] = a, a + c.vector  # the partner's nearest image
    m = len(a)
    cells = np.column_stack([np.full(m, 2, np.int64), 2 * np.arange(m), 2 * np.arange(m) + 1]).ravel()
    g = pv.UnstructuredGrid(cells, np.full(m, pv.CellType.LINE, np.uint8), pts)
    p = c.contact_pair
    g.cell_data["type"] = c.type[p].astype(np.uint8)
    g.cell_data["adjusted_type"] = c.adjusted_type[p].astype(np.uint8)
    g.cell_data["overlap"] = c.overlap
    g.cell_data["double"] = c.double[p].astype(np.uint8)
    g.cell_data["cusp"] = c.cusp[p].astype(np.uint8)
    g.cell_data["bulk_pair"] = (res.bulk[c.pair_a[p]] | res.bulk[c.pair_b[p]]).astype(np.uint8)
    return g


def cusps_grid(packing: Packing, res: PackingAnalysis) -> pv.UnstructuredGrid:
    if packing.spheres_per_particle == 1:
        return None
    pv = _pv()
    ring = cusp_circles(packing)
    n, k = ring.shape[:2]
    conn = np.column_stack([np.full(n, k, np.int64), np.arange(n * k).reshape(n, k)]).ravel()
    g = pv.UnstructuredGrid(conn, np.full(n, pv.CellType.POLYGON, np.uint8), ring.reshape(-1, 3))
    g.cell_data["dimer"] = np.arange(n)
    g.cell_data["body_id"] = packing.body_id
    g.cell_data["cusp_touched"] = res.contacts.particle_cusp_touched.astype(np.uint8)
    g.cell_data["bulk"] = res.bulk.astype(np.uint8)
    return g


def _polyhedra_mesh(points, items, data_of):
    """A meshio.Mesh of polyhedra ``items`` = [(row, faces)], blocked by vertex count; cell data from
    ``data_of(rows)`` -> {name: array}. Vertices are those of the cell's own faces (meshio's
    polyhedron blocks are keyed by the number of distinct vertices a cell uses)."""
    import meshio

    blocks = {}
    for row, faces in items:
        nv = len({i for f in faces for i in f})
        blocks.setdefault(nv, []).append((row, faces))
    cells, data = [], {}
    for nv, group in sorted(blocks.items()):
        rows = np.array([r for r, _ in group])
        cells.append((f"polyhedron{nv}", [[np.asarray(f, np.int64) for f in faces] for _, faces in group]))
        for name, values in data_of(rows).items():
            data.setdefault(name, []).append(values)
    return meshio.Mesh(np.vstack(points), cells, cell_data=data)


def voronoi_grid(packing: Packing, res: PackingAnalysis) -> meshio.Mesh:
    """The bulk dimers' Voronoi cells as their convex sphere cells, a ``meshio.Mesh``.

    A dimer's cell is the union of its two sphere cells, which is not convex; VTK's
    cell size filter, clip and slice (ParaView's Cell Size, Clip, Slice) assume
    convex polyhedra. So each sphere cell is its own VTK_POLYHEDRON, exact for every
    filter, and the two of a dimer share the points of their common face. Cell
    data: ``dimer`` (row in the packing), ``body_id``, ``sphere`` (0 or 1),
    ``sphere_volume`` (this cell, d^3), ``volume`` (the dimer's whole cell W, d^3)
    and ``local_phi`` (V / W). The union is :func:`voronoi_union_grid`.

    Written by meshio, not VTK: VTK >= 9.4 stores polyhedra in VTU version 2.3,
    which ParaView before 5.13 and meshio cannot read; meshio writes the classic
    ``faces``/``faceoffsets`` layout that every ParaView and VTK reads. meshio
    groups polyhedra by vertex count, so cells come in blocks; ``dimer`` says
    which dimer each cell is.
    """
    s = packing.spheres_per_particle
    geo, bulk = bulk_cell_geometry(packing, res.exact_bulk)
    points, items, offset, rows = [], [], 0, []
    for i in bulk:  # a loop over exported dimers: voro++ hands back one list per cell
        sph = [s * i + k for k in range(s)]
        v, per_cell, _ = dimer_cells([geo[k] for k in sph], sph, packing.box)
        points.append(v)
        for k, faces in enumerate(per_cell):
            items.append((len(rows), [[j + offset for j in f] for f in faces]))
            rows.append((i, k, geo[sph[k]].volume))
        offset += len(v)
    table = np.array(rows, dtype=[("dimer", np.int64), ("sphere", np.int64), ("sphere_volume", float)])

    def data_of(r):
        t = table[r]
        return {
            "dimer": t["dimer"],
            "body_id": packing.body_id[t["dimer"]],
            "sphere": t["sphere"],
            "sphere_volume": t["sphere_volume"],
            "volume": res.particle_voronoi_volume[t["dimer"]],
            "local_phi": res.particle_local_phi[t["dimer"]],
        }

    return _polyhedra_mesh(points, items, data_of)


def voronoi_union_grid(packing: Packing, res: PackingAnalysis) -> meshio.Mesh:
    """The bulk dimers' Voronoi cells as one (non-convex) polyhedron each, a ``meshio.Mesh``.

    For looking at, not for VTK's cell size, clip or slice filters (they assume
    convex cells; see :func:`voronoi_grid`). Cell data: dimer, body_id, volume, local_phi.
    """
    points, items, offset = [], [], 0
    for i, v, faces in bulk_cell_polyhedra(packing, res.exact_bulk):
        points.append(v)
        items.append((i, [[j + offset for j in f] for f in faces]))
        offset += len(v)
    return _polyhedra_mesh(
        points,
        items,
        lambda r: {
            "dimer": r,
            "body_id": packing.body_id[r],
            "volume": res.particle_voronoi_volume[r],
            "local_phi": res.particle_local_phi[r],
        },
    )


def write_vtu(path: Path | str, grid: pv.UnstructuredGrid | meshio.Mesh, compress: bool = True) -> Path:
    """Write a pyvista grid (by VTK) or a meshio.Mesh (by meshio) as binary VTU, zlib-compressed unless
    ``compress`` is False, atomically (temporary name, then rename)."""
    import vtk

    from dimerbase.atomic import atomic_path

    path = Path(path)
    with atomic_path(path, ".vtu.tmp") as tmp:
        if not hasattr(grid, "GetNumberOfCells"):  # a meshio.Mesh
            grid.write(tmp, file_format="vtu", binary=True, compression="zlib" if compress else None)
            return path
        w = vtk.vtkXMLUnstructuredGridWriter()
        w.SetFileName(tmp)
        w.SetInputData(grid)
        w.SetDataModeToBinary()
        if compress:
            w.SetCompressorTypeToZLib()
        else:
            w.SetCompressorTypeToNone()
        if w.Write() != 1:
            raise DimervizError(f"{path}: VTK could not write the file (disk full or not writable?)")
    return path


def write_trajectory_pvd(traj_dump: Path, out_dir: Path, dt: float = 1.0, progress: bool = False) -> Path:
    """``pour.pvd`` and ``pour/frame_<step>.vtu``: each trajectory frame's spheres (id, mol, radius).

    Time in the PVD is step * dt (sqrt(d/g)). Frames are written first and the
    PVD last, so an interrupted export never leaves a PVD pointing at missing frames.
    """
    from dimerbase.atomic import write_text

    from .readers import read_dump_frames

    frames = read_dump_frames(traj_dump)
    sub = Path(out_dir) / "pour"
    sub.mkdir(parents=True, exist_ok=True)
    entries = []
    bar = progress_bar(total=len(frames), desc="trajectory", unit="frame") if progress else None
    for fr in frames:
        cols = fr.columns
        missing = [c for c in ("x", "y", "z") if c not in cols]
        if missing:
            raise DimervizError(f"{traj_dump}: trajectory frame at step {fr.timestep} lacks columns {missing}")
        pts = np.column_stack([cols["x"], cols["y"], cols["z"]])
        fields = {"id": cols.get("id", np.arange(len(pts))).astype(np.int64), "radius": np.full(len(pts), 0.5)}
        if "mol" in cols:
            fields["body_id"] = cols["mol"].astype(np.int64)
        name = f"frame_{fr.timestep:010d}.vtu"
        write_vtu(sub / name, _vertices_grid(pts, fields))
        entries.append(f'    <DataSet timestep="{fr.timestep * dt!r}" part="0" file="pour/{name}"/>')
        if bar is not None:
            bar.update()
    if bar is not None:
        bar.close()
    xml = (
        '<?xml version="1.0"?>\n<VTKFile type="Collection" version="0.1" byte_order="LittleEndian">\n'
        "  <Collection>\n" + "\n".join(entries) + "\n  </Collection>\n</VTKFile>\n"
    )
    path = Path(out_dir) / "pour.pvd"
    write_text(path, xml)
    return path


def export_all(
    packing: Packing,
    res: PackingAnalysis,
    out_dir: Path | str,
    run_dir: Path | None = None,
    progress: bool = False,
    voronoi_union: bool = False,
) -> dict[str, Path]:
    """Write every mesh of the module docs into ``out_dir``; returns {name: path}.

    voronoi_union : also write ``voronoi_union.vtu`` (each dimer's cell as one non-convex polyhedron).
    """
    out = Path(out_dir)
    if out.exists() and not out.is_dir():
        raise DimervizError(f"{out} is an existing file; export writes a folder of VTU files: give a folder name")
    out.mkdir(parents=True, exist_ok=True)
    written = {}
    builders = [
        ("spheres", spheres_grid),
        ("dimers", dimers_grid),
        ("contacts", contacts_grid),
        ("cusps", cusps_grid),
        ("voronoi", voronoi_grid),
    ]
    if voronoi_union:
        builders.append(("voronoi_union", voronoi_union_grid))
    for name, build in builders:
        g = build(packing, res)
        if g is not None:
            written[name] = write_vtu(out / f"{name}.vtu", g)
    if len(packing.floor_spheres):
        written["floor"] = write_vtu(
            out / "floor.vtu",
            _vertices_grid(packing.floor_spheres, {"radius": np.full(len(packing.floor_spheres), 0.5)}),
        )
    rd = RunDirectory(run_dir) if run_dir is not None else None
    if rd is not None and rd.trajectory.exists():
        dt = rd.dt or 1.0  # neither run.json nor the deck says: the PVD's time is the step
        written["pour"] = write_trajectory_pvd(rd.trajectory, out, dt=dt, progress=progress)
    return written
