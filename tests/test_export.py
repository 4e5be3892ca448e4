"""VTU export read back by VTK's own XML reader and by meshio, compared with the analysis."""

import subprocess
import sys
import xml.etree.ElementTree as ET

import meshio
import numpy as np
import pytest
import vtk
from vtk.util.numpy_support import vtk_to_numpy

import sim
from dimerviz.analysis import analyze
from dimerviz.export import export_all
from dimerviz.packing import minimum_image
from dimerviz.readers import read_dump_frames, read_packing


@pytest.fixture(scope="module")
def exported(poured, tmp_path_factory):
    out, _, _ = poured
    p = read_packing(out)
    res = analyze(p, 2.0, 2.0)
    d = tmp_path_factory.mktemp("export")
    return p, res, export_all(p, res, d, run_dir=out), d


def _vtk_read(path):
    r = vtk.vtkXMLUnstructuredGridReader()
    r.SetFileName(str(path))
    r.Update()
    g = r.GetOutput()
    assert g.GetNumberOfPoints() > 0, path
    return g


def _pt(g, name):
    return vtk_to_numpy(g.GetPointData().GetArray(name))


def _cell(g, name):
    return vtk_to_numpy(g.GetCellData().GetArray(name))


def test_every_file_is_binary_compressed_vtu(exported):
    _, _, written, d = exported
    assert set(written) >= {"spheres", "dimers", "contacts", "cusps", "voronoi", "floor"}
    for path in written.values():
        head = path.read_bytes()[:400].decode("latin-1")
        assert 'compressor="vtkZLibDataCompressor"' in head and 'format="ascii"' not in head
        assert path.stat().st_mode & 0o044, "readable by colleagues, not 0600"
    assert not list(d.glob(".*tmp")), "no temporary files left behind"


def test_spheres_and_dimers_round_trip_through_vtk_and_meshio(exported):
    p, res, written, _ = exported
    g = _vtk_read(written["spheres"])
    m = meshio.read(written["spheres"])
    pos = p.sphere_positions
    assert np.array_equal(vtk_to_numpy(g.GetPoints().GetData()), pos)
    assert np.array_equal(m.points, pos)
    assert np.array_equal(_pt(g, "body_id"), np.repeat(p.body_id, 2))
    assert np.array_equal(m.point_data["q6bar"], np.repeat(res.bond_order[6].particle_qbar_tilde, 2), equal_nan=True)
    assert np.all(_pt(g, "radius") == 0.5)
    gd = _vtk_read(written["dimers"])
    md = meshio.read(written["dimers"])
    assert np.allclose(_pt(gd, "axis"), p.axes, atol=0, rtol=0)
    for k, want in (
        ("z_c", res.contacts.particle_zc),
        ("local_phi", res.particle_local_phi),
        ("angle_to_gravity", res.particle_angle_to_gravity),
        ("bulk", res.bulk.astype(np.uint8)),
        ("q4", res.bond_order[4].particle_order),
    ):
        assert np.array_equal(_pt(gd, k), want, equal_nan=True), k
        assert np.array_equal(md.point_data[k], want, equal_nan=True), k


def test_contacts_are_lines_to_the_nearest_image(exported):
    p, res, written, _ = exported
    g = _vtk_read(written["contacts"])
    m = meshio.read(written["contacts"])
    c = res.contacts
    pts = vtk_to_numpy(g.GetPoints().GetData()).reshape(-1, 2, 3)
    length = np.linalg.norm(pts[:, 1] - pts[:, 0], axis=1)
    assert np.allclose(length, 1 - c.overlap, atol=1e-12) and length.max() <= 1.0
    assert np.array_equal(_cell(g, "type"), c.type[c.contact_pair])
    assert np.array_equal(m.cell_data["overlap"][0], c.overlap)
    assert set(np.unique(_cell(g, "type"))) <= {1, 2, 3, 4, 5}


def test_cusp_circles_lie_in_the_waist_plane(exported):
    p, res, written, _ = exported
    g = _vtk_read(written["cusps"])
    ring = vtk_to_numpy(g.GetPoints().GetData()).reshape(p.n, -1, 3)
    # against the dimers' own geometry, not the writer's helper: centred on the waist (the midpoint of
    # the two sphere centres, wrapped like the ring), radius r_c = sqrt(1/4 - (l/2)^2), perpendicular
    # to the axis from the sphere positions, points evenly spaced round the circle
    a, b = p.spheres[:, 0], p.spheres[:, 1]
    waist = a + minimum_image(b - a, p.box) / 2
    centre = ring.mean(axis=1)
    assert np.abs(minimum_image(centre - waist, p.box)).max() < 1e-12
    r_c = np.sqrt(0.25 - (p.l / 2) ** 2)
    assert np.allclose(np.linalg.norm(ring - centre[:, None], axis=2), r_c, atol=1e-12)
    u = minimum_image(b - a, p.box) / p.l
    assert np.abs(np.einsum("nkj,nj->nk", ring - centre[:, None], u)).max() < 1e-12
    chords = np.linalg.norm(np.diff(ring, axis=1), axis=2)
    assert np.allclose(chords, chords[:, :1], atol=1e-12)
    assert np.array_equal(_cell(g, "cusp_touched"), res.contacts.particle_cusp_touched.astype(np.uint8))


def _convex_section_area(points, faces, z0) -> float:
    """Area of the plane z = z0 inside a convex polyhedron (exact reference: edge crossings, shoelace)."""
    edges = {tuple(sorted((int(f[k]), int(f[(k + 1) % len(f)])))) for f in faces for k in range(len(f))}
    e = np.array(sorted(edges))
    za, zb = points[e[:, 0], 2] - z0, points[e[:, 1], 2] - z0
    cross = za * zb < 0
    if cross.sum() < 3:
        return 0.0
    a, b = points[e[cross, 0]], points[e[cross, 1]]
    t = (za[cross] / (za[cross] - zb[cross]))[:, None]
    q = (a + t * (b - a))[:, :2]
    q = q[np.argsort(np.arctan2(*(q - q.mean(axis=0)).T[::-1]))]
    x, y = q.T
    return 0.5 * abs(np.dot(x, np.roll(y, -1)) - np.dot(y, np.roll(x, -1)))


def _cell_sizes(grid):
    f = vtk.vtkCellSizeFilter()
    f.SetInputData(grid)
    f.ComputeVolumeOn()
    f.Update()
    return vtk_to_numpy(f.GetOutput().GetCellData().GetArray("Volume"))


def test_voronoi_cells_are_measured_exactly_by_vtks_own_filters(exported):
    """ParaView's Cell Size, Clip and Slice assume convex polyhedra: voronoi.vtu's convex sphere
    cells must give the exact volumes and areas (the non-convex union gave +7.6% volumes)."""
    import pyvista as pv

    p, res, written, _ = exported
    g = _vtk_read(written["voronoi"])
    m = meshio.read(written["voronoi"])
    dimer, sphere = _cell(g, "dimer"), _cell(g, "sphere")
    assert sum(len(b.data) for b in m.cells) == len(dimer) == 2 * res.bulk.sum()
    assert np.array_equal(np.unique(dimer), np.flatnonzero(res.bulk))
    assert all(g.GetCellType(k) == vtk.VTK_POLYHEDRON for k in range(g.GetNumberOfCells()))
    # vtkCellSizeFilter: each sphere cell, and per dimer their sum, as voro++ and the analysis say
    size = _cell_sizes(g)
    assert np.abs(size / _cell(g, "sphere_volume") - 1).max() < 1e-9
    per_dimer = np.bincount(dimer, weights=size, minlength=p.n)[res.bulk]
    assert np.abs(per_dimer / res.particle_voronoi_volume[res.bulk] - 1).max() < 1e-9
    assert np.array_equal(_cell(g, "volume"), res.particle_voronoi_volume[dimer])
    assert set(np.unique(sphere)) == {0, 1}
    # a horizontal slice through the middle of the bulk, against the exact cross-sections of the cells
    grid = pv.wrap(g)
    zs = p.spheres[res.bulk][..., 2]
    zmid = 0.5 * (zs.min() + zs.max())
    cut = grid.slice(normal="z", origin=(0, 0, zmid))
    area = cut.compute_cell_sizes(length=False, volume=False).cell_data["Area"].sum()
    want = sum(_convex_section_area(m.points, faces, zmid) for block in m.cells for faces in block.data)
    assert want > 0.5 * p.box[0] * p.box[1]
    assert area == pytest.approx(want, rel=1e-9)
    # clipping at the same plane splits the volume into its two halves: to 1e-5, not 1e-9, because
    # VTK's own polyhedron clip is not exact for every convex cell (in the shared test pour, at this
    # plane one of 78 cells, its faces planar, convex and in order, loses 4e-4 of its volume, 5e-6 of
    # the total; the other 77 split to 1e-15)
    below = grid.clip(normal="z", origin=(0, 0, zmid), invert=True)
    above = grid.clip(normal="z", origin=(0, 0, zmid), invert=False)

    def v(part):
        return part.compute_cell_sizes(length=False, area=False).cell_data["Volume"].sum()

    assert v(below) + v(above) == pytest.approx(size.sum(), rel=1e-5)
    assert v(below) > 0 and v(above) > 0


def test_voronoi_union_is_written_only_when_asked(exported, tmp_path):
    p, res, written, _ = exported
    assert "voronoi_union" not in written
    w = export_all(p, res, tmp_path / "u", voronoi_union=True)
    g = _vtk_read(w["voronoi_union"])
    assert np.array_equal(np.sort(_cell(g, "dimer")), np.flatnonzero(res.bulk))
    vols = []
    for k in range(g.GetNumberOfCells()):  # its closed surfaces integrate to the dimer volumes
        ex = vtk.vtkExtractCells()
        ex.SetInputData(g)
        ids = vtk.vtkIdList()
        ids.InsertNextId(k)
        ex.SetCellList(ids)
        surf = vtk.vtkDataSetSurfaceFilter()
        surf.SetInputConnection(ex.GetOutputPort())
        tri = vtk.vtkTriangleFilter()
        tri.SetInputConnection(surf.GetOutputPort())
        mp = vtk.vtkMassProperties()
        mp.SetInputConnection(tri.GetOutputPort())
        mp.Update()
        vols.append(mp.GetVolume())
    assert np.abs(np.array(vols) / _cell(g, "volume") - 1).max() < 1e-10


@pytest.mark.lammps
def test_trajectory_becomes_a_pvd_time_series(tmp_path):
    params = sim.PourParams(alpha=1.4, n=60, box=4.5, seed=3, preset="soft", traj_every=2000)
    run = tmp_path / "run"
    sim.pour(params, run, progress=False)
    p = read_packing(run)
    written = export_all(p, analyze(p, 1.5, 1.5), tmp_path / "vtu", run_dir=run)
    root = ET.parse(written["pour"]).getroot()
    sets = root.findall("./Collection/DataSet")
    frames = read_dump_frames(run / "traj.dump")
    assert len(sets) == len(frames) >= 2
    times = [float(s.get("timestep")) for s in sets]
    assert times == sorted(times) and times[1] > times[0]
    last = _vtk_read(tmp_path / "vtu" / sets[-1].get("file"))
    assert last.GetNumberOfPoints() == len(frames[-1].columns["x"])


def test_export_cli_writes_the_files_and_fails_clearly(poured, tmp_path):
    out, _, _ = poured
    r = subprocess.run(
        [
            sys.executable,
            "-m",
            "dimerviz.cli",
            "export",
            str(out),
            "-o",
            str(tmp_path / "e"),
            "--floor-cut",
            "2",
            "--top-cut",
            "2",
            "--quiet",
        ],
        capture_output=True,
        text=True,
    )
    assert r.returncode == 0, r.stderr
    assert (tmp_path / "e" / "voronoi.vtu").exists() and "voronoi" in r.stdout
    r = subprocess.run(
        [sys.executable, "-m", "dimerviz.cli", "export", str(tmp_path / "missing"), "-o", str(tmp_path / "f")],
        capture_output=True,
        text=True,
    )
    assert r.returncode == 1 and r.stderr.startswith("Error:") and "Traceback" not in r.stderr


def test_an_interrupted_write_leaves_the_old_file_and_no_temporary(tmp_path):
    from dimerbase.atomic import atomic_path, write_text

    target = tmp_path / "a.json"
    write_text(target, "old")
    with pytest.raises(KeyboardInterrupt):
        with atomic_path(target) as tmp:
            open(tmp, "w").write("half")
            raise KeyboardInterrupt
    assert target.read_text() == "old" and list(tmp_path.iterdir()) == [target]
