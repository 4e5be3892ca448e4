"""Exactly touching spheres touch: lattices at their exact spacing, written to the last digit (issue 32.1)."""

import json

import numpy as np
import pytest
from conftest import cli

from dimerviz.analysis import analyze
from dimerviz.readers import read_packing


def _lattice(kind: str, reps=(6, 6, 8)):
    """Unit spheres of an FCC (a = sqrt 2), HCP or SC (a = 1) lattice, every nearest pair at r = 1 exactly."""
    nx, ny, nz = reps
    if kind == "sc":
        g = np.stack(np.meshgrid(*[np.arange(k) for k in reps], indexing="ij"), -1).reshape(-1, 3).astype(float)
        return g + 0.5, (float(nx), float(ny))
    if kind == "fcc":
        a = np.sqrt(2.0)
        basis = np.array([[0, 0, 0], [0.5, 0.5, 0], [0.5, 0, 0.5], [0, 0.5, 0.5]])
        g = np.stack(np.meshgrid(*[np.arange(k) for k in reps], indexing="ij"), -1).reshape(-1, 1, 3)
        return ((g + basis).reshape(-1, 3) + 0.25) * a, (nx * a, ny * a)
    # hcp: triangular layers A B A B, spacing sqrt(2/3); an orthorhombic cell of 2 rows
    c = np.sqrt(2.0 / 3.0)
    pts = []
    for k in range(nz):
        shift = (0.5, np.sqrt(3) / 6) if k % 2 else (0.0, 0.0)
        for j in range(2 * ny):
            for i in range(nx):
                pts.append((i + 0.5 * (j % 2) + shift[0], j * np.sqrt(3) / 2 + shift[1], k * c))
    return np.array(pts) + 0.25, (float(nx), 2 * ny * np.sqrt(3) / 2)


@pytest.mark.parametrize("kind, z", [("fcc", 12), ("hcp", 12), ("sc", 6)])
def test_a_lattice_at_its_exact_spacing_has_every_contact(tmp_path, kind, z):
    pts, box = _lattice(kind)
    f = tmp_path / f"{kind}.csv"
    f.write_text("x,y,z\n" + "".join(f"{x:.17g},{y:.17g},{w:.17g}\n" for x, y, w in pts))
    p = read_packing(f, box=box)
    res = analyze(p, floor_cut=2.0, top_cut=2.0)
    assert res.n_bulk > 20
    assert res.z == z and res.z_c == z and res.n_rattlers == 0
    assert np.all(res.contacts.particle_z[res.bulk] == z)
    assert 0 < res.contact_tolerance < 1e-13  # a few ulp of the coordinates, nothing more


def test_the_tolerance_catches_no_pair_of_a_real_overlapping_packing(poured):
    from dimerviz.contacts import find_contacts

    run, _, _ = poured
    p = read_packing(run)
    c = find_contacts(p)
    assert (c.overlap > 1e-9).all()  # every contact of a soft pour is a real overlap, none a rounding
    strict = (c.overlap >= 0).all()  # the test r <= d exactly gives the same contacts, to the bit
    assert strict and np.array_equal(find_contacts(p, gap=0.0).sphere_j, c.sphere_j)


def test_a_contact_gap_joins_spheres_that_gap_and_is_recorded(tmp_path):
    pts, box = _lattice("sc")
    pts = pts * 1.001  # every neighbour 0.001 d apart
    f = tmp_path / "sc.csv"
    f.write_text("x,y,z\n" + "".join(f"{x:.17g},{y:.17g},{w:.17g}\n" for x, y, w in pts))
    box = (box[0] * 1.001, box[1] * 1.001)
    box_arg = f"{box[0]!r},{box[1]!r}"
    r = cli(
        "analyze", str(f), "--box", box_arg, "--floor-cut", "2", "--top-cut", "2", "--json", str(tmp_path / "a.json")
    )
    assert r.returncode == 0 and json.loads((tmp_path / "a.json").read_text())["z"] == 0
    r = cli("analyze", str(f), "--box", box_arg, "--floor-cut", "2", "--top-cut", "2", "--contact-gap", "0.002",
            "--json", str(tmp_path / "b.json"))  # fmt: skip
    d = json.loads((tmp_path / "b.json").read_text())
    assert r.returncode == 0 and d["z"] == 6 and d["inputs"]["contact_gap"] == 0.002
    assert d["inputs"]["contact_tolerance"] == 0.002
    r = cli("analyze", str(f), "--box", box_arg, "--contact-gap", "-1")
    assert r.returncode == 1 and "Error: contact gap = -1.0: expected a distance >= 0" in r.stderr


def test_short_exact_decimals_are_not_low_precision_but_rounded_ones_are(tmp_path):
    from dimerbase.errors import DimervizError

    pts, box = _lattice("sc")
    f = tmp_path / "short.csv"  # 0.25 + 1.5 i: exactly what it prints
    f.write_text("x,y,z\n" + "".join(f"{x * 1.5 - 0.5:g},{y * 1.5 - 0.5:g},{w * 1.5 - 0.5:g}\n" for x, y, w in pts))
    assert read_packing(f, box=(box[0] * 1.5, box[1] * 1.5)).n == len(pts)
    g = tmp_path / "rounded.csv"  # the same lattice shifted by an irrational step, printed with %g's 6 digits
    g.write_text("x,y,z\n" + "".join(f"{x + 0.123456789:g},{y:g},{w:g}\n" for x, y, w in pts))
    with pytest.raises(DimervizError, match="column x has at most 6 significant digits"):
        read_packing(g, box=box)


@pytest.mark.parametrize("alpha", [1.00001, 1.000005])
def test_dimers_closer_than_voro_allows_get_one_generator_and_say_so(tmp_path, alpha):
    from conftest import lattice_dimers

    from dimerviz.exchange import write_dump

    p = lattice_dimers(alpha=alpha, n_side=6)
    ref = lattice_dimers(alpha=1.0001, n_side=6)  # the same centres and axes, two generators each
    res, exact = analyze(p, floor_cut=4.0, top_cut=4.0), analyze(ref, floor_cut=4.0, top_cut=4.0)
    assert res.voronoi_one_generator and not exact.voronoi_one_generator
    w, w0 = res.particle_voronoi_volume[res.bulk], exact.particle_voronoi_volume[exact.bulk]
    assert np.max(np.abs(w - w0) / w0) < 4e-5  # the error measured at 1.0001 (voronoi.ONE_GENERATOR_BELOW)
    write_dump(p, tmp_path / "p.dump")
    r = cli(
        "analyze", str(tmp_path / "p.dump"), "--floor-cut", "4", "--top-cut", "4", "--json", str(tmp_path / "a.json")
    )
    assert r.returncode == 0 and json.loads((tmp_path / "a.json").read_text())["inputs"]["voronoi_one_generator"]
