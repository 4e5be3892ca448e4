"""Readers: every supported form gives the same packing; every malformed file one clear error."""

import gzip
import string
import warnings

import numpy as np
import pytest
from conftest import lattice_dimers, write_dump
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from dimerbase.errors import DimervizError
from dimerviz.readers import read_packing


@pytest.fixture(scope="module")
def packing():
    """64 dimers of alpha 1.4 with many-digit coordinates: what a reader must carry through (no pour needed)."""
    return lattice_dimers(alpha=1.4, n_side=4, seed=3)


@pytest.mark.parametrize(
    "cols",
    [
        ("id", "mol", "type", "x", "y", "z"),
        ("z", "x", "mol", "y", "id"),
        ("id", "mol", "xu", "yu", "zu"),
        ("id", "mol", "xs", "ys", "zs", "radius"),
        ("id", "mol", "x", "y", "z", "ix", "iy", "iz"),
    ],
)
def test_dump_column_forms_agree(tmp_path, packing, cols):
    f = tmp_path / "a.dump"
    write_dump(f, packing, cols)
    q = read_packing(f)
    assert q.alpha == pytest.approx(packing.alpha, abs=1e-12)
    assert np.allclose(q.spheres, packing.spheres, atol=1e-12, rtol=0)


def test_gzip_and_frames(tmp_path, packing):
    f = tmp_path / "t.dump.gz"
    write_dump(f, packing, frames=((0, 3.0), (500, 0.0)), opener=gzip.open)
    last = read_packing(f)
    first = read_packing(f, timestep=0)
    assert np.allclose(last.spheres, packing.spheres, atol=1e-12)
    assert np.allclose(first.spheres[..., 2], packing.spheres[..., 2] + 3.0, atol=1e-12)
    with pytest.raises(DimervizError, match="no frame at timestep 7; it has 0, 500"):
        read_packing(f, timestep=7)


def test_default_g_format_is_refused_with_the_fix(tmp_path, packing):
    f = tmp_path / "g.dump"
    write_dump(f, packing, fmt="%g")
    with pytest.raises(DimervizError, match=r"format float %\.17g"):
        read_packing(f)
    q = read_packing(f, allow_low_precision=True, alpha=1.4)
    assert q.n == packing.n


def test_alpha_inferred_and_checked(tmp_path, packing):
    f = tmp_path / "a.dump"
    write_dump(f, packing)
    assert read_packing(f).alpha == pytest.approx(1.4, abs=1e-12)
    with pytest.raises(DimervizError, match="intra-dimer distance .* alpha = 1.3"):
        read_packing(f, alpha=1.3)
    with pytest.raises(DimervizError, match="alpha = 2.5 is outside"):
        read_packing(f, alpha=2.5)


def test_one_sphere_body_and_missing_columns(tmp_path, packing):
    f = tmp_path / "a.dump"
    write_dump(f, packing)
    lines = f.read_text().splitlines()
    n = int(lines[3])
    lines[3] = str(n - 1)
    (tmp_path / "b.dump").write_text("\n".join(lines[:-1]) + "\n")
    with pytest.raises(DimervizError, match="has one sphere"):
        read_packing(tmp_path / "b.dump")
    write_dump(tmp_path / "c.dump", packing, cols=("id", "type", "x", "y", "z"))
    with pytest.raises(DimervizError, match="no body-id column 'mol'"):
        read_packing(tmp_path / "c.dump")
    write_dump(tmp_path / "d.dump", packing, cols=("id", "mol", "x", "y"))
    with pytest.raises(DimervizError, match="no position columns"):
        read_packing(tmp_path / "d.dump")


@pytest.mark.parametrize(
    "mangle,match",
    [
        (lambda L: L[:20], "truncated"),
        (lambda L: L[1:], "line 1: neither a LAMMPS dump"),
        (lambda L: L + ["garbage"], "expected 'ITEM: TIMESTEP'"),
        (lambda L: L[:12] + [L[12] + " 7"] + L[13:], r"line 13: row has 7 values"),
        (lambda L: L[:12] + ["1 2 3 x 5 6"] + L[13:], r"line 13: non-numeric"),
        (lambda L: [], "empty"),
        (lambda L: L[:5], "line 1: the last frame.s header is cut off"),
    ],
)
def test_malformed_dumps_name_file_and_line(tmp_path, packing, mangle, match):
    f = tmp_path / "a.dump"
    write_dump(f, packing)
    lines = f.read_text().splitlines()
    (tmp_path / "m.dump").write_text("\n".join(mangle(lines)) + "\n")
    with pytest.raises(DimervizError, match=match) as e:
        read_packing(tmp_path / "m.dump")
    assert "m.dump" in str(e.value)


def test_truncated_gzip(tmp_path, packing):
    f = tmp_path / "a.dump.gz"
    write_dump(f, packing, opener=gzip.open)
    data = f.read_bytes()
    (tmp_path / "t.dump.gz").write_bytes(data[: len(data) // 2])
    with pytest.raises(DimervizError, match="t.dump.gz"):
        read_packing(tmp_path / "t.dump.gz")


def test_lammps_data_file_from_write_data(poured, tmp_path):
    from sim import lammps_env

    out, _, _ = poured
    lammps = lammps_env.import_lammps()
    lmp = lammps(cmdargs=["-log", "none", "-screen", "none", "-nocite"])
    lmp.commands_string(f"""
read_restart {out / "checkpoint.restart"}
fix prop all property/atom mol ghost yes
write_data {tmp_path / "p.data"} nocoeff
""")
    lmp.close()
    from dimerviz.readers import DoubtfulInputWarning

    with pytest.warns(DoubtfulInputWarning, match=r"spheres have no body .* left out"):  # the rough floor, mol 0
        q = read_packing(tmp_path / "p.data")
    assert q.n == 150 and q.alpha == pytest.approx(1.4, abs=1e-9)
    assert len(q.floor_spheres) > 0


_dump_text = None


@settings(max_examples=150, deadline=None, suppress_health_check=list(HealthCheck))
@given(data=st.data())
def test_mangled_dumps_never_escape_as_numpy_errors(tmp_path_factory, packing, data):
    global _dump_text
    if _dump_text is None:
        f = tmp_path_factory.mktemp("h") / "a.dump"
        write_dump(f, packing)
        _dump_text = f.read_text()
    text = _dump_text
    ops = data.draw(
        st.lists(
            st.tuples(
                st.sampled_from(["cut", "delete", "insert", "replace"]),
                st.integers(0, len(text) - 1),
                st.text(alphabet=string.printable, max_size=8),
            ),
            min_size=1,
            max_size=4,
        )
    )
    for op, i, s in ops:
        i = min(i, len(text))
        if op == "cut":
            text = text[:i]
        elif op == "delete":
            text = text[:i] + text[i + 1 + len(s) :]
        elif op == "insert":
            text = text[:i] + s + text[i:]
        else:
            text = text[:i] + s + text[i + len(s) :]
    f = tmp_path_factory.mktemp("m") / "m.dump"
    f.write_text(text)
    try:
        read_packing(f)
    except DimervizError as e:
        assert "m.dump" in str(e)


# --------------------------------------------------------------------------- alpha at the edges,
# damaged rows, run states
@pytest.mark.parametrize("alpha", [1.0, 1.0005, 2.0])
@pytest.mark.parametrize("fmt", ["%.17g", "%.9g"])
def test_alpha_is_inferred_at_the_ends_of_its_range(tmp_path, alpha, fmt):
    # a real alpha = 2 pour's separations come out a few ulps long (2.000000000000002 inferred);
    # 9 significant digits add ~1e-8 more (2.0000000000054): both are within the tolerance of 2
    p = lattice_dimers(alpha, excess=3e-15 if fmt == "%.17g" else 3e-8, body_step=1)
    f = tmp_path / "edge.dump"
    write_dump(f, p, fmt=fmt)
    q = read_packing(f)
    assert 1.0 <= q.alpha <= 2.0  # 2.000000000000002 (rounding) is snapped onto the range
    assert q.alpha == pytest.approx(alpha, abs=1e-7 if fmt == "%.9g" else 1e-12)
    assert q.n == p.n


def test_duplicate_atom_ids_name_the_atom_and_line(tmp_path, packing):
    f = tmp_path / "a.dump"
    write_dump(f, packing)
    lines = f.read_text().splitlines()
    first = lines[9].split()
    lines[20] = " ".join([first[0]] + lines[20].split()[1:])  # line 21 reuses the id of line 10
    (tmp_path / "dup.dump").write_text("\n".join(lines) + "\n")
    with pytest.raises(DimervizError, match=rf"dup.dump, line 21: atom id {first[0]} appears again \(first line 10\)"):
        read_packing(tmp_path / "dup.dump")


def test_a_last_row_cut_short_is_named_as_truncation(tmp_path, packing):
    f = tmp_path / "a.dump"
    write_dump(f, packing)
    text = f.read_text().rstrip("\n")
    cut = text[: len(text) - 14]  # the last z loses its last 14 digits
    (tmp_path / "cut.dump").write_text(cut)
    n_lines = cut.count("\n") + 1
    with pytest.raises(DimervizError, match=rf"cut.dump, line {n_lines}: the file ends in the middle of this row"):
        read_packing(tmp_path / "cut.dump")
    # the same short number with a line break is a real wrong distance, and says so with both lines
    (tmp_path / "short.dump").write_text(cut + "\n")
    with pytest.raises(DimervizError, match=rf"lines \d+ and {n_lines}: body \d+ has intra-dimer distance"):
        read_packing(tmp_path / "short.dump")


@pytest.mark.parametrize("value", ["nan", "inf", "-inf"])
def test_non_finite_coordinates_name_the_atom(tmp_path, packing, value):
    f = tmp_path / "a.dump"
    write_dump(f, packing)
    lines = f.read_text().splitlines()
    row = lines[15].split()
    row[4] = value  # y of the atom on line 16
    lines[15] = " ".join(row)
    (tmp_path / "nan.dump").write_text("\n".join(lines) + "\n")
    with pytest.raises(
        DimervizError,
        match=rf"line 16: atom {row[0]} has y = {value.replace('+', '')}: "
        "coordinates must be finite",
    ):
        read_packing(tmp_path / "nan.dump")


def test_zero_width_box_is_named(tmp_path, packing):
    f = tmp_path / "a.dump"
    write_dump(f, packing)
    lines = f.read_text().splitlines()
    lines[6] = "3 3"  # y bounds
    (tmp_path / "box.dump").write_text("\n".join(lines) + "\n")
    with pytest.raises(DimervizError, match="box.dump, line 7: the box has y bounds 3 3: its width must be positive"):
        read_packing(tmp_path / "box.dump")


def _copy_run(poured, tmp_path):
    import shutil

    dst = tmp_path / "run"
    shutil.copytree(poured[0], dst)
    return dst


def test_unfinished_and_unsettled_runs_are_analysed_with_a_warning(poured, tmp_path):
    import json

    from dimerviz.readers import DoubtfulInputWarning

    run = _copy_run(poured, tmp_path)
    with warnings.catch_warnings(record=True) as w:
        warnings.simplefilter("always")  # nothing may hide behind a once-per-place filter
        p = read_packing(run)
    assert not w and p.source_state == {"finished": True, "settled": True, "resumed": False, "resume_exact": True}
    meta = json.loads((run / "run.json").read_text())
    (run / "run.json").write_text(json.dumps({**meta, "settled": False}))
    with pytest.warns(DoubtfulInputWarning, match="NOT settled"):
        p = read_packing(run)
    assert p.source_state["settled"] is False
    (run / "run.json").unlink()
    with pytest.warns(DoubtfulInputWarning, match="no run.json: the pour did not finish"):
        p = read_packing(run)
    assert p.source_state["finished"] is False


@pytest.mark.parametrize("template", ["x", "z"])
def test_run_directory_axes_come_from_the_body_quaternions(tmp_path, template):
    # bodies.dump as compute rigid/local writes it (mol x y z quatw quati quatj quatk, rows in any
    # order, quaternions not exactly unit): the long axis is the template axis rotated, signed along
    # the sphere pair; rotations built independently of the reader, as matrices from axis-angle
    from scipy.spatial.transform import Rotation

    p = lattice_dimers(1.6, seed=3, body_step=1)
    run = tmp_path / "run"
    run.mkdir()
    write_dump(run / "final.dump", p, cols=("id", "mol", "type", "x", "y", "z", "radius"))
    (run / "params.json").write_text('{"alpha": 1.6}')
    (run / "run.json").write_text('{"settled": true}')
    u = p.sphere_positions.reshape(-1, 2, 3)
    u = (u[:, 1] - u[:, 0]) / 0.6
    e = np.eye(3)["xyz".index(template)]
    # a rotation taking e onto u, then a random spin about u: the body frame is fully general
    ax = np.cross(e, u)
    ang = np.arctan2(np.linalg.norm(ax, axis=1), u @ e)
    spin = np.random.default_rng(1).uniform(0, 2 * np.pi, len(u))
    rot = Rotation.from_rotvec(spin[:, None] * u) * Rotation.from_rotvec(
        ang[:, None] * ax / np.linalg.norm(ax, axis=1, keepdims=True)
    )
    q = rot.as_quat(scalar_first=True) * 1.0000001  # LAMMPS' quaternions drift off unit length
    flip = np.arange(len(q)) % 2 == 1
    q[flip] *= -1  # q and -q are the same rotation
    order = np.random.default_rng(2).permutation(len(q))
    with open(run / "bodies.dump", "w") as f:
        f.write(f"ITEM: TIMESTEP\n100\nITEM: NUMBER OF ENTRIES\n{len(q)}\nITEM: BOX BOUNDS pp pp ff\n")
        f.write(f"0 {p.box[0]!r}\n0 {p.box[1]!r}\n-1 40\nITEM: ENTRIES mol x y z quatw quati quatj quatk\n")
        for k in order:
            f.write(f"{p.body_id[k]} 0 0 0 " + " ".join(f"{v:.17g}" for v in q[k]) + "\n")
    got = read_packing(run)
    assert got.quaternion_axes is not None
    np.testing.assert_allclose(got.axes, u, atol=1e-12)


def test_a_dump_with_a_byte_order_mark_reads(tmp_path):
    from conftest import lattice_dimers

    from dimerviz.exchange import write_dump

    p = lattice_dimers()
    f = write_dump(p, tmp_path / "p.dump")
    bom = tmp_path / "bom.dump"
    bom.write_bytes(b"\xef\xbb\xbf" + f.read_bytes())
    q = read_packing(bom)
    assert q.n == p.n and np.array_equal(q.spheres, read_packing(f).spheres)


def test_a_trajectory_cut_inside_its_last_header_keeps_its_complete_frames(tmp_path):
    from conftest import lattice_dimers

    from dimerviz.exchange import write_dump

    one = write_dump(lattice_dimers(), tmp_path / "one.dump").read_text()
    two = one.replace("ITEM: TIMESTEP\n0\n", "ITEM: TIMESTEP\n1000\n", 1)
    f = tmp_path / "traj.dump"
    f.write_text(one + two + "ITEM: TIMESTEP\n2000\nITEM: NUMBER OF ATOMS\n")  # cut while the header was written
    assert read_packing(f, timestep=1000).n == read_packing(f, timestep=0).n
    with pytest.raises(DimervizError, match=r"line \d+: the last frame's header is cut off.*--timestep 1000 reads"):
        read_packing(f)


def test_a_folder_with_only_a_compressed_final_dump_is_refused_naming_the_file_to_give(tmp_path):
    # bench/paper's committed runs keep final.dump.gz beside run.json: the folder is not a run
    # directory, and the error says which file to read instead; that file reads as a dump
    p = lattice_dimers(1.6, seed=3, body_step=1)
    run = tmp_path / "committed"
    run.mkdir()
    write_dump(tmp_path / "final.dump", p, cols=("id", "mol", "type", "x", "y", "z", "radius"))
    with open(tmp_path / "final.dump", "rb") as src, gzip.open(run / "final.dump.gz", "wb") as dst:
        dst.write(src.read())
    with pytest.raises(DimervizError, match=r"no final\.dump\); it holds final\.dump\.gz, which is read as a file"):
        read_packing(run)
    q = read_packing(run / "final.dump.gz", alpha=1.6)
    assert q.n == p.n


def test_the_precision_check_reads_every_row_when_the_first_rows_fall_short(tmp_path):
    # a dump's raw strings are read for the first TOKEN_ROWS rows; when their digits do not settle the
    # check, every row's are: the most digits of a column decide, wherever the row that has them is
    from dimerviz.packing import Packing
    from dimerviz.readers.lammps_dump import TOKEN_ROWS

    q = lattice_dimers(alpha=1.4, n_side=9, seed=4)  # 1458 spheres
    u = q.axes * [0, 1, 1]  # axes normal to x: a dimer's two spheres share x, so rounding x keeps l
    u /= np.linalg.norm(u, axis=1, keepdims=True)
    spheres = q.centres[:, None] + np.array([-0.2, 0.2])[None, :, None] * u[:, None]
    p = Packing(spheres=spheres, alpha=1.4, box=q.box, body_id=q.body_id, floor_spheres=q.floor_spheres)
    assert 2 * p.n > TOKEN_ROWS
    full = tmp_path / "full.dump"
    write_dump(full, p)
    lines = full.read_text().splitlines(keepends=True)
    first = next(k for k, line in enumerate(lines) if line.startswith("ITEM: ATOMS")) + 1

    def rounded(rows):  # x of those rows printed with %g's 6 digits
        out = list(lines)
        for k in rows:
            v = out[k].split()
            v[3] = f"{float(v[3]):g}"
            out[k] = " ".join(v) + "\n"
        return "".join(out)

    late = tmp_path / "late.dump"  # the first TOKEN_ROWS rows short, the rest with 17 digits: fine
    late.write_text(rounded(range(first, first + TOKEN_ROWS)))
    assert read_packing(late).n == p.n
    coarse = tmp_path / "coarse.dump"  # every row short: refused, naming the column's digits
    coarse.write_text(rounded(range(first, len(lines))))
    with pytest.raises(DimervizError, match="column x has at most 6 significant digits"):
        read_packing(coarse)
