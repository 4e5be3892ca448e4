"""Other people's packings in, ours out: tables, LIGGGHTS/LAMMPS dumps, GSD, extended XYZ.

Each reader is fed a file made the way the other tool writes it; each writer is read back by the
other tool's own library (gsd, OVITO) or checked by freud, and a pour exported to GSD reads back to
the same analysis.
"""

import gzip
import json
import math
import subprocess
import sys

import numpy as np
import pytest
from conftest import hoomd_rigid_gsd, lattice_dimers

from dimerbase.errors import DimervizError
from dimerviz.analysis import analyze
from dimerviz.exchange import sphere_fields, write_gsd, write_xyz
from dimerviz.readers import read_packing
from dimerviz.readers.table import parse_box, parse_columns


def table_rows(p, fmt="%.10g", sep=","):
    """Rows body, x, y, z, radius, voronoi volume (an extra column), as a DEM post-processor writes them."""
    pos = p.sphere_positions
    body = np.repeat(p.body_id, 2)
    vol = np.random.default_rng(5).uniform(0.6, 0.9, len(pos))
    return [
        sep.join([str(b), *(format(v, fmt[1:]) for v in xyz), "0.5", format(w, ".6g")])
        for b, xyz, w in zip(body, pos, vol)
    ]


# --------------------------------------------------------------------------- tables
def test_csv_with_bom_no_header_and_an_extra_column(tmp_path):
    p = lattice_dimers()
    f = tmp_path / "dem.csv"
    f.write_bytes(b"\xef\xbb\xbf" + ("\r\n".join(table_rows(p)) + "\r\n").encode())  # BOM, Windows lines
    q = read_packing(f, columns=parse_columns("body,x,y,z,radius"), box=parse_box("12"))
    assert q.n == p.n and q.alpha == pytest.approx(1.5, abs=1e-8)
    assert np.array_equal(q.body_id, p.body_id)
    np.testing.assert_allclose(q.spheres, p.spheres, atol=1e-8)  # 10 significant digits
    assert q.floor_z == pytest.approx(p.sphere_positions[:, 2].min() - 0.5)


def test_whitespace_table_whose_header_names_the_columns(tmp_path):
    p = lattice_dimers(alpha=1.2)
    f = tmp_path / "liggghts_post.txt"
    # the columns in another order, named as LIGGGHTS post-processing names them, tab separated
    lines = ["x\ty\tz\tid_multisphere\tradius\tvol"]
    lines += ["\t".join([*r.split(",")[1:4], r.split(",")[0], *r.split(",")[4:]]) for r in table_rows(p)]
    f.write_text("\n".join(lines) + "\n\n")
    q = read_packing(f, box=(12.0, 12.0))
    assert q.n == p.n and np.array_equal(q.body_id, p.body_id)
    np.testing.assert_allclose(q.spheres, p.spheres, atol=1e-8)


def test_a_table_of_spheres_needs_no_body_column(tmp_path):
    pts = lattice_dimers().centres
    f = tmp_path / "spheres.csv"
    f.write_text("x,y,z\n" + "\n".join(",".join(format(v, ".12g") for v in r) for r in pts) + "\n")
    q = read_packing(f, box=(12.0, 12.0))
    assert q.alpha == 1.0 and q.n == len(pts)
    np.testing.assert_allclose(q.spheres[:, 0], pts, atol=1e-10)


def test_eight_digits_are_refused_as_for_dumps(tmp_path):
    p = lattice_dimers()
    f = tmp_path / "coarse.csv"
    f.write_text("\n".join(table_rows(p, fmt="%.8g")) + "\n")
    with pytest.raises(DimervizError, match=r"coarse.csv.*column x has at most 8 significant digits"):
        read_packing(f, columns=parse_columns("body,x,y,z"), box=(12.0, 12.0))
    q = read_packing(f, columns=parse_columns("body,x,y,z"), box=(12.0, 12.0), allow_low_precision=True)
    assert q.n == p.n


@pytest.mark.parametrize(
    "mangle, kw, match",
    [
        (lambda L: L, dict(box=None), r"t.csv: a table has no box; give the periodic x-y box with --box"),
        (lambda L: L, dict(columns=None), r"t.csv, line 1: no header row names the columns; .*--columns"),
        (lambda L: L[:7] + [L[7].replace(",", ",abc,", 1)] + L[8:], {}, r"t.csv, line 8: column 2 \(x\) is 'abc'"),
        (lambda L: L[:4] + [L[4].split(",")[0]] + L[5:], {}, r"t.csv, line 5: row has 1 values; column 2 \(x\)"),
        (lambda L: L[:3] + [""] + L[3:], {}, r"t.csv, line 4: blank line among the rows"),
        (lambda L: ["a,b,c"] + L, dict(columns=None), r"t.csv, line 1 \(header\): names \['a', 'b', 'c'\]"),
        (lambda L: L[:1] + [L[1].replace("0.5", "0.7", 1)] + L[2:], {}, r"t.csv, line 2: atom 2 has diameter 1.4"),
    ],
)
def test_table_errors_name_file_line_and_column(tmp_path, mangle, kw, match):
    f = tmp_path / "t.csv"
    f.write_text("\n".join(mangle(table_rows(lattice_dimers()))) + "\n")
    args = {"columns": parse_columns("body,x,y,z,radius"), "box": (12.0, 12.0), **kw}
    with pytest.raises(DimervizError, match=match):
        read_packing(f, **args)


def test_columns_and_box_options_are_checked():
    with pytest.raises(DimervizError, match="names no z column"):
        parse_columns("body,x,y")
    with pytest.raises(DimervizError, match="names x twice"):
        parse_columns("x,x,y,z")
    assert parse_box("20") == (20.0, 20.0) and parse_box("20,15") == (20.0, 15.0)
    for bad in ("0", "-3", "a", "1,2,3"):
        with pytest.raises(DimervizError, match="--box"):
            parse_box(bad)


def test_the_cli_reads_a_table_and_refuses_box_for_a_dump(tmp_path):
    f = tmp_path / "dem.csv"
    f.write_text("\n".join(table_rows(lattice_dimers())) + "\n")
    dz = [sys.executable, "-m", "dimerviz.cli"]
    r = subprocess.run([*dz, "analyze", str(f), "--box", "12", "--columns", "body,x,y,z,radius",
                        "--floor-cut", "3", "--top-cut", "3", "--json", str(tmp_path / "a.json")],
                       capture_output=True, text=True)  # fmt: skip
    assert r.returncode == 0, r.stderr
    assert json.loads((tmp_path / "a.json").read_text())["n_particles"] == 64
    r = subprocess.run([*dz, "analyze", str(f), "--box", "12"], capture_output=True, text=True)
    assert r.returncode == 1 and "no header row names the columns" in r.stderr and "Traceback" not in r.stderr
    dump = tmp_path / "d.dump"
    _liggghts_dump(dump, lattice_dimers(), frames=(0,))
    r = subprocess.run([*dz, "analyze", str(dump), "--box", "12"], capture_output=True, text=True)
    assert r.returncode == 1 and "is a dump file with its own box" in r.stderr


# --------------------------------------------------------------------------- LIGGGHTS and LAMMPS dumps
def _liggghts_dump(path, p, frames=(1000, 2000), body="id_multisphere", fmt="%.10g", walls=0):
    """A multi-frame dump as LIGGGHTS' `dump custom` writes it: id type id_multisphere x y z ... radius
    (id_multisphere -1 for spheres outside any body, e.g. wall particles); later frames fall by dz."""
    pos = p.sphere_positions
    n = len(pos) + walls
    with open(path, "w") as f:
        for k, ts in enumerate(frames):
            f.write(f"ITEM: TIMESTEP\n{ts}\nITEM: NUMBER OF ATOMS\n{n}\nITEM: BOX BOUNDS pp pp ff\n")
            f.write(f"0 {p.box[0]:g}\n0 {p.box[1]:g}\n-0.5 {pos[:, 2].max() + 5:g}\n")
            f.write(f"ITEM: ATOMS id type {body} x y z vx vy vz radius\n")
            for i in range(walls):
                f.write(f"{len(pos) + i + 1} 2 -1 {0.5 + i} 0.5 -0.5 0 0 0 0.5\n")
            for i, (b, xyz) in enumerate(zip(np.repeat(p.body_id, 2), pos - [0, 0, 0.1 * (len(frames) - 1 - k)])):
                f.write(f"{i + 1} 1 {b} " + " ".join(format(v, fmt[1:]) for v in xyz) + " 0 0 0 0.5\n")


@pytest.mark.parametrize("body", ["id_multisphere", "mol"])
def test_liggghts_and_lammps_multiframe_dumps_read_with_their_body_column(tmp_path, body):
    p = lattice_dimers()
    f = tmp_path / f"post_{body}.dump"
    _liggghts_dump(f, p, body=body, walls=3 if body == "id_multisphere" else 0)
    if body == "id_multisphere":  # the wall spheres (-1: no body) are left out, and said so
        from dimerviz.readers import DoubtfulInputWarning

        with pytest.warns(DoubtfulInputWarning, match=r"3 of 131 spheres have no body"):
            last, first = read_packing(f), read_packing(f, timestep=1000)
    else:
        last, first = read_packing(f), read_packing(f, timestep=1000)
    assert last.n == first.n == p.n and np.array_equal(last.body_id, p.body_id)
    np.testing.assert_allclose(last.spheres, p.spheres, atol=1e-8)
    np.testing.assert_allclose(first.spheres[..., 2], p.spheres[..., 2] - 0.1, atol=1e-8)


def test_liggghts_default_g_format_is_refused_with_the_fix(tmp_path):
    f = tmp_path / "post.dump"
    _liggghts_dump(f, lattice_dimers(), fmt="%g")  # LIGGGHTS' default float format
    with pytest.raises(DimervizError, match=r"at most 6 significant digits.*%\.17g"):
        read_packing(f)


# --------------------------------------------------------------------------- GSD
def test_gsd_as_hoomd_writes_rigid_bodies(tmp_path):
    """HOOMD's layout: central particles (body = own index, at the centre, with the orientation)
    then the constituents (body = their central's index), float32 positions in a centred box."""
    pytest.importorskip("gsd.hoomd")
    from scipy.spatial.transform import Rotation

    p = lattice_dimers(alpha=1.6)
    n = p.n
    u = p.axes
    # each body's frame: body x along u (a rotation from x onto u, then a spin about u)
    x = np.array([1.0, 0, 0])
    ax = np.cross(x, u)
    ang = np.arctan2(np.linalg.norm(ax, axis=1), u @ x)
    r = Rotation.from_rotvec(np.random.default_rng(2).uniform(0, 6, n)[:, None] * u) * Rotation.from_rotvec(
        ang[:, None] * ax / np.linalg.norm(ax, axis=1, keepdims=True)
    )
    path = hoomd_rigid_gsd(tmp_path / "hoomd.gsd", p, r.as_quat(scalar_first=True))
    with pytest.raises(DimervizError, match=r"hoomd.gsd.*float32.*--allow-low-precision"):
        read_packing(path)
    q = read_packing(path, allow_low_precision=True)
    assert q.n == n and q.alpha == pytest.approx(1.6, abs=1e-5)
    np.testing.assert_allclose(q.spheres, p.spheres, atol=1e-5)
    assert q.quaternion_axes is not None
    np.testing.assert_allclose(q.axes, u, atol=1e-6)  # from the orientations, signed along the pair


def test_gsd_of_free_spheres_is_a_sphere_packing(tmp_path):
    gsd_hoomd = pytest.importorskip("gsd.hoomd")
    pts = lattice_dimers().centres
    f = gsd_hoomd.Frame()
    f.configuration.box = [12.0, 12.0, 20.0, 0, 0, 0]
    f.particles.N = len(pts)
    f.particles.position = (pts - [6, 6, 0]).astype(np.float32)
    with gsd_hoomd.open(tmp_path / "s.gsd", "w") as t:
        t.append(f)
    q = read_packing(tmp_path / "s.gsd", allow_low_precision=True)
    assert q.alpha == 1.0 and q.n == len(pts)


def test_gsd_with_body_ids_on_the_spheres_alone(tmp_path):
    """As other tools write it: body = the dimer's index on its two spheres, no central particles
    (sphere 0 of dimer 0 has body 0 = its own index: not a central particle)."""
    gsd_hoomd = pytest.importorskip("gsd.hoomd")
    p = lattice_dimers()
    f = gsd_hoomd.Frame()
    f.configuration.box = [12.0, 12.0, 20.0, 0, 0, 0]
    f.particles.N = 2 * p.n
    f.particles.position = (p.sphere_positions - [6, 6, 0]).astype(np.float32)
    f.particles.body = np.repeat(np.arange(p.n), 2).astype(np.int32)
    with gsd_hoomd.open(tmp_path / "b.gsd", "w") as t:
        t.append(f)
    q = read_packing(tmp_path / "b.gsd", allow_low_precision=True)
    assert q.n == p.n and q.alpha == pytest.approx(1.5, abs=1e-5) and q.quaternion_axes is None
    np.testing.assert_allclose(q.spheres, p.spheres, atol=1e-5)


def _flat(d, p=""):
    if isinstance(d, dict):
        for k, v in d.items():
            yield from _flat(v, f"{p}/{k}")
    elif isinstance(d, list):
        for i, v in enumerate(d):
            yield from _flat(v, f"{p}[{i}]")
    else:
        yield p, d


def test_a_pour_exported_to_gsd_reads_back_to_the_same_analysis(poured, tmp_path):
    out, _, _ = poured  # a rough floor: its spheres go through the file too (the Voronoi cells need them)
    p = read_packing(out)
    res = analyze(p, floor_cut=2.0, top_cut=2.0)
    write_gsd(p, res, tmp_path / "p.gsd")
    q = read_packing(tmp_path / "p.gsd")
    assert len(q.floor_spheres) == len(p.floor_spheres) > 0
    a = dict(_flat(res.to_dict()))
    b = dict(_flat(analyze(q, floor_cut=2.0, top_cut=2.0).to_dict()))
    assert a.keys() == b.keys()
    for k in a:
        if "timings" in k or k.endswith("/source") or k.endswith("/floor_rule"):  # the GSD says where it came from
            continue
        x, y = a[k], b[k]
        if isinstance(x, float) and not (math.isnan(x) and math.isnan(y)):
            assert abs(x - y) <= 1e-12 * max(1.0, abs(x)), k
        elif not isinstance(x, float):
            assert x == y, k


def test_gsd_export_as_gsd_and_freud_see_it(poured, tmp_path):
    """Read back with the gsd package (box, bodies, diameters, the fields in the log), and freud's g(r)
    from the file's float32 positions has dimerviz's shell counts (pairs within 1e-5 d of a shell
    edge may fall either side in float32)."""
    gsd_hoomd = pytest.importorskip("gsd.hoomd")
    freud = pytest.importorskip("freud")
    from dimerviz import order
    from dimerviz.packing import minimum_image

    out, _, _ = poured
    p = read_packing(out)
    res = analyze(p, floor_cut=2.0, top_cut=2.0)
    write_gsd(p, res, tmp_path / "p.gsd")
    with gsd_hoomd.open(tmp_path / "p.gsd") as t:
        f = t[0]
    s = 2 * p.n
    assert f.particles.N == s + len(p.floor_spheres)
    assert np.allclose(f.configuration.box[:2], p.box) and np.all(f.configuration.box[3:] == 0)
    assert np.all(f.particles.diameter == 1) and np.all(f.particles.body[:s] == np.repeat(-2 - np.arange(p.n), 2))
    lo, hi = -np.asarray(f.configuration.box[:3]) / 2, np.asarray(f.configuration.box[:3]) / 2
    assert np.all((f.particles.position >= lo) & (f.particles.position < hi))  # inside HOOMD's box
    fields = sphere_fields(p, res)
    for k in ("z_c", "contact_number", "local_phi", "q6bar"):
        np.testing.assert_array_equal(f.log[f"particles/dimerviz/{k}"], fields[k])
    assert np.array_equal(f.log["particles/dimerviz/z_c"][:s:2], res.contacts.particle_zc)
    # freud: dimer centres from the file's own float32 spheres and bodies, bulk from its log
    pos = f.particles.position[:s].astype(float).reshape(-1, 2, 3)
    c = pos[:, 0] + minimum_image(pos[:, 1] - pos[:, 0], p.box) / 2
    bulk = f.log["particles/dimerviz/bulk"][:s:2].astype(bool)
    H = 2 * f.configuration.box[2] + 10  # z is not periodic: no image within r_max
    box = freud.box.Box(p.box[0], p.box[1], H)
    pts = box.wrap(c.astype(np.float32))
    dr, r_max = 0.025, 2.9
    nq = freud.locality.AABBQuery(box, pts).query(pts[bulk], {"r_max": r_max}).toNeighborList()
    nq.filter(nq.distances > 0)
    rdf = freud.density.RDF(bins=int(round(r_max / dr)), r_max=r_max)
    rdf.compute((box, pts), query_points=pts[bulk], neighbors=nq)
    rp = order.radial_profiles(p.centres, p.box, res.bulk, 1.0, dr=dr, r_max=r_max)
    r = np.linalg.norm(minimum_image(p.centres[None, :] - p.centres[res.bulk][:, None], p.box), axis=-1).ravel()
    near = np.abs(r / dr - np.round(r / dr)) * dr < 1e-5
    tol = np.bincount(np.minimum((r[near] / dr).astype(int), len(rp.r) - 1), minlength=len(rp.r)) * 2
    assert rp.counts.sum() > 1000 and np.all(np.abs(rdf.bin_counts - rp.counts) <= tol)


# --------------------------------------------------------------------------- extended XYZ
def test_extended_xyz_reads_back_in_ovito(poured, tmp_path):
    ovito_io = pytest.importorskip("ovito.io")
    out, _, _ = poured
    p = read_packing(out)
    res = analyze(p, floor_cut=2.0, top_cut=2.0)
    write_xyz(p, res, tmp_path / "p.xyz")
    data = ovito_io.import_file(str(tmp_path / "p.xyz")).compute()
    s = 2 * p.n
    assert data.particles.count == s + len(p.floor_spheres)
    # %.17g round-trips; OVITO's parser may move the last bit
    np.testing.assert_allclose(np.asarray(data.particles.positions)[:s], p.sphere_positions, rtol=0, atol=1e-13)
    np.testing.assert_array_equal(np.asarray(data.particles["z_c"])[:s:2], res.contacts.particle_zc)
    np.testing.assert_array_equal(np.asarray(data.particles["body_id"])[:s:2], p.body_id)
    phi = np.asarray(data.particles["local_phi"])[:s:2]
    ok = np.isfinite(res.particle_local_phi)
    np.testing.assert_allclose(phi[ok], res.particle_local_phi[ok], rtol=4e-16, atol=0)  # OVITO's last bit too
    assert np.isnan(phi[~ok]).all()
    np.testing.assert_allclose(np.diag(np.asarray(data.cell)[:, :3])[:2], p.box)
    assert tuple(data.cell.pbc) == (True, True, False)


def test_export_cli_writes_gsd_and_xyz(poured, tmp_path):
    out, _, _ = poured
    dz = [sys.executable, "-m", "dimerviz.cli", "export", str(out), "--floor-cut", "2", "--top-cut", "2"]
    r = subprocess.run([*dz, "--gsd", str(tmp_path / "p.gsd"), "--xyz", str(tmp_path / "p.xyz")],
                       capture_output=True, text=True)  # fmt: skip
    assert r.returncode == 0, r.stderr
    assert read_packing(tmp_path / "p.gsd").n == read_packing(out).n
    p = read_packing(out)
    assert (tmp_path / "p.xyz").read_text().split("\n", 1)[0] == str(2 * p.n + len(p.floor_spheres))
    r = subprocess.run([*dz, "--gsd", str(tmp_path / "p.txt")], capture_output=True, text=True)
    assert r.returncode == 1 and "must end in .gsd" in r.stderr
    r = subprocess.run(dz, capture_output=True, text=True)
    assert r.returncode == 1 and "export needs -o FOLDER" in r.stderr


def test_a_gzipped_table_reads(tmp_path):
    f = tmp_path / "dem.csv.gz"
    with gzip.open(f, "wt") as g:
        g.write("body,x,y,z,radius,vol\n" + "\n".join(table_rows(lattice_dimers())) + "\n")
    assert read_packing(f, box=(12.0, 12.0)).n == 64


def test_streaming_frames_equal_the_whole_file_read(tmp_path):
    from dimerviz.readers import iter_dump_frames, read_dump_frames

    f = tmp_path / "traj.dump"
    _liggghts_dump(f, lattice_dimers(), frames=(0, 500, 1000), walls=2)
    whole, streamed = read_dump_frames(f), list(iter_dump_frames(f))
    assert [fr.timestep for fr in streamed] == [0, 500, 1000]
    for a, b in zip(whole, streamed):
        assert a.line_of_first_atom == b.line_of_first_atom
        assert all(np.array_equal(a.columns[k], b.columns[k]) for k in a.columns)
    text = f.read_text()
    (tmp_path / "cut.dump").write_text(text[: text.rindex("ITEM: TIMESTEP") + 200])  # the last frame cut
    with pytest.raises(DimervizError, match="truncated") as whole_error:
        read_dump_frames(tmp_path / "cut.dump")
    with pytest.raises(DimervizError) as streamed_error:
        list(iter_dump_frames(tmp_path / "cut.dump"))
    assert str(streamed_error.value) == str(whole_error.value)  # the same file line named


def test_a_lammps_dump_written_by_dimerviz_reads_back_bitwise(tmp_path):
    from dimerviz.exchange import write_dump

    for p in (lattice_dimers(alpha=1.35), lattice_dimers(alpha=1.0)):
        f = write_dump(p, tmp_path / f"a{p.alpha:g}.dump")
        q = read_packing(f)
        assert np.array_equal(q.spheres, p.spheres) and np.array_equal(q.body_id, p.body_id)
        assert q.alpha == pytest.approx(p.alpha, abs=1e-12)
    from conftest import cli
    from conftest import write_dump as helper_dump

    helper_dump(tmp_path / "src.dump", lattice_dimers(n_side=6))
    r = cli("export", tmp_path / "src.dump", "--dump", tmp_path / "out.dump", "--floor-cut", "3", "--top-cut", "3")
    assert r.returncode == 0, r.stderr
    assert np.array_equal(read_packing(tmp_path / "out.dump").spheres, read_packing(tmp_path / "src.dump").spheres)
    r = cli("export", tmp_path / "src.dump", "--dump", tmp_path / "out.txt")
    assert r.returncode == 1 and "must end in .dump" in r.stderr
