"""What every reader refuses: overlapping particles (a wrong box, a lost body column, other units),
and orientations that are not the line through a dimer's spheres. Built from lattice packings."""

import re
import shutil

import numpy as np
import pytest
from conftest import hoomd_rigid_gsd, lattice_dimers

from dimerbase.errors import DimervizError
from dimerviz.packing import Packing
from dimerviz.readers import read_packing

A = 1.05  # lattice spacing, d: no two spheres touch


def simple_cubic(n_side=6, pair=False, shift=0.0, seed=0):
    """Spheres on a simple cubic lattice of spacing A, each moved by up to 0.01 d (so coordinates carry
    many digits; none overlap), box n_side A; ``pair``: neighbours along x joined into dimers of alpha 2
    (moved as a whole, l = 1 exactly). ``shift`` moves everything along x, wrapped into the box."""
    rng = np.random.default_rng(seed)
    L = n_side * A
    g = np.stack(np.meshgrid(*[np.arange(n_side)] * 3, indexing="ij"), -1).reshape(-1, 3) * A
    g[:, 2] += 0.5
    if not pair:
        g = g + rng.uniform(-0.01, 0.01, g.shape)
        g[:, 0] = (g[:, 0] + shift) % L
        return Packing(spheres=g[:, None], alpha=1.0, box=[L, L], body_id=np.arange(1, len(g) + 1))
    left = g[np.round(g[:, 0] / A) % 2 == 0] + rng.uniform(-0.01, 0.01, (len(g) // 2, 3))
    s = np.stack([left, left + [1.0, 0, 0]], 1)
    s[..., 0] = (s[..., 0] + shift) % L
    return Packing(spheres=s, alpha=2.0, box=[L, L], body_id=np.arange(1, len(s) + 1))


def write_table(path, p, body=True, scale=1.0):
    pos = p.spheres.reshape(-1, 3) * scale
    pos[:, :2] %= np.asarray(p.box) * scale
    cols = ["x", "y", "z"]
    rows = pos
    if body:
        cols = ["body", *cols]
        rows = np.column_stack([np.repeat(p.body_id, p.spheres.shape[1]), pos])
    path.write_text(",".join(cols) + "\n" + "\n".join(",".join(f"{v:.17g}" for v in r) for r in rows) + "\n")
    return path


def test_the_lattices_read_with_their_own_box(tmp_path):
    for p in (simple_cubic(), simple_cubic(pair=True), simple_cubic(pair=True, shift=1.5)):
        q = read_packing(write_table(tmp_path / "ok.csv", p), box=(6 * A, 6 * A))
        assert q.n == p.n and q.alpha == p.alpha


@pytest.mark.parametrize("box", [5.5, 5.9, 3.0])
def test_spheres_in_a_box_too_small_name_the_box(tmp_path, box):
    f = write_table(tmp_path / "sc.csv", simple_cubic())
    with pytest.raises(
        DimervizError, match=r"sc.csv, lines \d+ and \d+: spheres of bodies \d+ and \d+ overlap by"
    ) as e:
        read_packing(f, box=(box, box))
    assert "100% of them across the periodic boundary" in str(e.value)
    assert f"the box ({box:g} x {box:g} d) is smaller than the packing" in str(e.value)
    assert re.search(r"positions span 6\.\d+ x 6\.\d+ d", str(e.value)) and "--allow-overlaps" in str(e.value)
    q = read_packing(f, box=(box, box), allow_overlaps=True)  # knowingly
    assert q.n == 216


def test_dimers_cut_by_a_wrong_box_name_the_box_not_alpha(tmp_path):
    # the lattice shifted by 1.5 d: one column of dimers straddles x = 0, their spheres 5.3 d apart in the
    # file and l = 1 d apart across the 6.3 d box; a 5.5 d box puts them 0.2 d apart
    f = write_table(tmp_path / "cut.csv", simple_cubic(pair=True, shift=1.5))
    with pytest.raises(DimervizError, match=r"cut by the box's boundary, so the box is not the packing's") as e:
        read_packing(f, box=(5.5, 5.5), alpha=2.0)
    assert "alpha" not in str(e.value).split("give")[-1] and "give the right --box" in str(e.value)
    # spheres (no dimer to cut): the overlaps across the boundary say it
    g = write_table(tmp_path / "sc2.csv", simple_cubic())
    with pytest.raises(DimervizError, match=r"across the periodic boundary: the box \(5.5 x 5.5 d\)"):
        read_packing(g, box=(5.5, 5.5))


def test_a_lost_body_column_is_named(tmp_path):
    p = lattice_dimers(alpha=1.5)
    f = write_table(tmp_path / "nobody.csv", p, body=False)
    with pytest.raises(
        DimervizError, match=r"pair up at one distance, 0.5 d, as the two spheres of a dimer of alpha = 1.5"
    ):
        read_packing(f, box=(12.0, 12.0))
    q = read_packing(write_table(tmp_path / "body.csv", p), box=(12.0, 12.0))
    assert q.alpha == pytest.approx(1.5)


def test_a_lost_body_column_in_gsd_is_named(tmp_path):
    gsd_hoomd = pytest.importorskip("gsd.hoomd")
    p = lattice_dimers(alpha=1.3)
    f = gsd_hoomd.Frame()
    f.configuration.box = [12.0, 12.0, 20.0, 0, 0, 0]
    f.particles.N = 2 * p.n
    f.particles.position = (p.sphere_positions - [6, 6, 0]).astype(np.float32)
    with gsd_hoomd.open(tmp_path / "nobody.gsd", "w") as t:
        t.append(f)
    with pytest.raises(DimervizError, match=r"nobody.gsd.*pair up at one distance, 0.3\d* d.*body column is missing"):
        read_packing(tmp_path / "nobody.gsd", allow_low_precision=True)


def test_positions_in_other_units_are_named(tmp_path):
    f = write_table(tmp_path / "mm.csv", simple_cubic(), scale=0.85)  # 0.89 d spacing: contacts 0.1 d deep
    with pytest.raises(DimervizError, match=r"overlap by 0\.1\d* d.*not in units of the sphere diameter"):
        read_packing(f, box=(6 * A * 0.85, 6 * A * 0.85))


def test_a_dump_is_checked_as_a_table_is(tmp_path):
    from conftest import write_dump

    p = simple_cubic()
    squeezed = Packing(spheres=p.spheres * 0.85, alpha=1.0, box=[6 * A * 0.85] * 2, body_id=p.body_id)
    write_dump(tmp_path / "s.dump", squeezed)
    with pytest.raises(DimervizError, match=r"s.dump, lines \d+ and \d+: spheres .* overlap by 0\.1\d* d"):
        read_packing(tmp_path / "s.dump")
    assert read_packing(tmp_path / "s.dump", allow_overlaps=True).n == 216


def test_the_cli_says_it_and_reads_it_knowingly(tmp_path):
    import subprocess
    import sys

    f = write_table(tmp_path / "sc.csv", simple_cubic())
    cmd = [
        sys.executable,
        "-m",
        "dimerviz.cli",
        "analyze",
        str(f),
        "--box",
        "5.5",
        "--floor-cut",
        "1",
        "--top-cut",
        "1",
    ]
    r = subprocess.run(cmd, capture_output=True, text=True)
    assert r.returncode == 1 and r.stderr.startswith("Error: ") and "the box (5.5 x 5.5 d)" in r.stderr
    assert "Traceback" not in r.stderr
    r = subprocess.run([*cmd, "--allow-overlaps"], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr


# ---------------------------------------------------------------- orientations against the spheres
@pytest.mark.parametrize("kind", ["identity", "random"])
def test_hoomd_orientations_that_are_not_the_bodies_are_refused(tmp_path, kind):
    from scipy.spatial.transform import Rotation

    p = lattice_dimers(alpha=1.6)
    q = (
        np.tile([1.0, 0, 0, 0], (p.n, 1))
        if kind == "identity"
        else Rotation.random(p.n, random_state=3).as_quat(scalar_first=True)
    )
    f = hoomd_rigid_gsd(tmp_path / f"{kind}.gsd", p, q)
    with pytest.raises(
        DimervizError, match=r"particles/orientation.*the orientation of body \d+ puts its long axis"
    ) as e:
        read_packing(f, allow_low_precision=True)
    assert f"{kind}.gsd" in str(e.value) and "64 of 64 bodies" in str(e.value)


@pytest.mark.lammps
def test_a_run_directory_with_orientations_of_another_step_is_refused(poured, tmp_path):
    out, _, _ = poured
    run = tmp_path / "run"
    shutil.copytree(out, run, ignore=shutil.ignore_patterns("*.restart*", "traj.dump", ".dimerviz.lock"))
    lines = (run / "bodies.dump").read_text().split("\n")
    step = lines[1]
    lines[1] = "1000"
    (run / "bodies.dump").write_text("\n".join(lines))
    with pytest.raises(DimervizError, match=rf"bodies.dump is of step 1000 and final.dump of step {step}"):
        read_packing(run)
    # the right step, but each body's quaternion is another body's: the axes miss the spheres
    hdr = next(i for i, ln in enumerate(lines) if ln.startswith("ITEM: ENTRIES"))
    rows = [ln for ln in lines[hdr + 1 :] if ln.strip()]
    cols = lines[hdr].split()[2:]
    k = [cols.index(c) for c in ("quatw", "quati", "quatj", "quatk")]
    table = [r.split() for r in rows]
    rolled = [[*t] for t in table]
    for a, b in zip(rolled, table[1:] + table[:1]):
        for j in k:
            a[j] = b[j]
    lines[1] = step
    (run / "bodies.dump").write_text("\n".join(lines[: hdr + 1] + [" ".join(r) for r in rolled]) + "\n")
    with pytest.raises(DimervizError, match=r"final.dump and .*bodies.dump: the orientation of body \d+ puts"):
        read_packing(run)
    (run / "bodies.dump").unlink()  # without orientations, the sphere axes
    assert read_packing(run).quaternion_axes is None


# ---------------------------------------------------------------- spheres without a body
def _liggghts(path, p, free):
    """id type id_multisphere x y z radius, as LIGGGHTS writes it; ``free`` rows carry -1 (no body)."""
    pos = p.sphere_positions
    body = np.repeat(p.body_id, p.spheres_per_particle)
    body = np.where(free, -1, body)
    with open(path, "w") as f:
        f.write(f"ITEM: TIMESTEP\n100\nITEM: NUMBER OF ATOMS\n{len(pos)}\nITEM: BOX BOUNDS pp pp ff\n")
        f.write(f"0 {p.box[0]:.17g}\n0 {p.box[1]:.17g}\n-1 40\nITEM: ATOMS id type id_multisphere x y z radius\n")
        f.writelines(
            f"{i + 1} 1 {b} {x:.17g} {y:.17g} {z:.17g} 0.5\n" for i, (b, (x, y, z)) in enumerate(zip(body, pos))
        )
    return path


def test_no_sphere_with_a_body_is_a_sphere_packing_in_every_reader(tmp_path):
    p = simple_cubic()
    f = _liggghts(tmp_path / "spheres.dump", p, np.ones(216, bool))
    for alpha in (None, 1.0):
        q = read_packing(f, alpha=alpha)
        assert q.alpha == 1.0 and q.n == 216  # each sphere its own particle, whatever alpha says of it
    with pytest.raises(DimervizError, match=r"no sphere has a body .* not dimers of alpha = 1.5"):
        read_packing(f, alpha=1.5)


def test_spheres_without_a_body_among_dimers_are_left_out_and_counted(tmp_path):
    from dimerviz.readers import DoubtfulInputWarning

    p = lattice_dimers(alpha=1.5)
    free = np.zeros(2 * p.n, bool)
    free[[0, 1]] = True  # the first dimer's two spheres lost their body
    f = _liggghts(tmp_path / "mixed.dump", p, free)
    with pytest.warns(DoubtfulInputWarning, match=r"mixed.dump: 2 of 128 spheres have no body .* left out"):
        q = read_packing(f)
    assert q.n == p.n - 1 and q.alpha == pytest.approx(1.5)
    # GSD: body -1 is HOOMD's free particle, the same rule
    gsd_hoomd = pytest.importorskip("gsd.hoomd")
    g = gsd_hoomd.Frame()
    g.configuration.box = [12.0, 12.0, 20.0, 0, 0, 0]
    g.particles.N = 2 * p.n
    g.particles.position = (p.sphere_positions - [6, 6, 0]).astype(np.float32)
    g.particles.body = np.where(free, -1, np.repeat(np.arange(p.n), 2)).astype(np.int32)
    with gsd_hoomd.open(tmp_path / "mixed.gsd", "w") as t:
        t.append(g)
    with pytest.warns(DoubtfulInputWarning, match=r"2 of 128 spheres have no body"):
        assert read_packing(tmp_path / "mixed.gsd", allow_low_precision=True).n == p.n - 1


# ---------------------------------------------------------------- data files' boxes
def _data_file(path, p, bounds):
    """A LAMMPS data file as write_data writes one for atom_style sphere + fix property/atom mol."""
    pos = p.sphere_positions
    body = np.repeat(p.body_id, p.spheres_per_particle)
    lines = ["LAMMPS data file via write_data", "", f"{len(pos)} atoms", "1 atom types", ""]
    lines += [f"{lo!r} {hi!r} {a}lo {a}hi" for a, (lo, hi) in zip("xyz", bounds)]
    lines += ["", "Atoms # sphere", ""]
    lines += [f"{i + 1} 1 1 1 {x:.17g} {y:.17g} {z:.17g} 0 0 0" for i, (x, y, z) in enumerate(pos)]
    lines += ["", "Molecules", ""] + [f"{i + 1} {b}" for i, b in enumerate(body)]
    path.write_text("\n".join(lines) + "\n")
    return path


def test_a_data_file_box_must_have_a_width(tmp_path):
    p = lattice_dimers()
    ok = _data_file(tmp_path / "ok.data", p, [(0.0, 12.0), (0.0, 12.0), (-1.0, 40.0)])
    assert read_packing(ok).n == p.n
    flat = _data_file(tmp_path / "flat.data", p, [(0.0, 0.0), (0.0, 12.0), (-1.0, 40.0)])
    with pytest.raises(DimervizError, match=r"flat.data, line 6: the box has x bounds 0 0: its width must be positive"):
        read_packing(flat)
    thin = _data_file(tmp_path / "thin.data", p, [(0.0, 12.0), (0.0, 12.0), (5.0, 5.0)])
    with pytest.raises(DimervizError, match=r"thin.data, line 8: the box has z bounds 5 5"):
        read_packing(thin)
