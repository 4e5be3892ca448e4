"""Voronoi, phi_j and contact statistics on real pours and perfect lattices."""

import json
import subprocess
import sys

import numpy as np
import pytest

from dimerbase.errors import DimervizError
from dimerviz.analysis import analyze
from dimerviz.packing import bulk_mask
from dimerviz.readers import read_packing
from dimerviz.voronoi import voronoi_phi, voronoi_volumes

P_K = np.array([1, 2, 2, 3, 4])


def fcc(n, a=1.0, nz=None):
    b = np.array([[0, 0, 0], [0.5, 0.5, 0], [0.5, 0, 0.5], [0, 0.5, 0.5]])
    g = np.stack(np.meshgrid(np.arange(n), np.arange(n), np.arange(nz or n), indexing="ij"), -1).reshape(-1, 1, 3)
    return ((g + b).reshape(-1, 3) + 0.123) * a


def test_voronoi_perfect_fcc_interior_cells_are_a3_over_4():
    a = 1.3
    pts = fcc(5, a, nz=8)
    pts[:, :2] %= 5 * a
    vc = voronoi_volumes(pts, (5 * a, 5 * a))
    inner = (pts[:, 2] > 2.5 * a) & (pts[:, 2] < 5.5 * a)
    assert vc.exact[inner].all()
    assert np.abs(vc.volume[inner] - a**3 / 4).max() < 1e-12


def test_voronoi_volumes_sum_to_the_box():
    rng = np.random.default_rng(3)
    pts = rng.uniform(0, 1, (4000, 3)) * [7, 9, 11]
    vc = voronoi_volumes(pts, (7, 9), periodic_z=11)
    assert vc.exact.all()
    assert vc.volume.sum() == pytest.approx(7 * 9 * 11, rel=1e-12)
    # open in z: the walled container is tessellated whole, its top and bottom cells flagged
    vc = voronoi_volumes(pts, (7, 9), wall_gap=0.7)
    lo, hi = vc.container_z
    assert (lo, hi) == pytest.approx((pts[:, 2].min() - 0.7, pts[:, 2].max() + 0.7))
    assert vc.volume.sum() == pytest.approx(7 * 9 * (hi - lo), rel=1e-12)


def test_exact_cells_do_not_depend_on_where_the_container_ends():
    rng = np.random.default_rng(5)
    pts = rng.uniform(0, 1, (3000, 3)) * [8, 8, 10]
    near, far = voronoi_volumes(pts, (8, 8), wall_gap=0.2), voronoi_volumes(pts, (8, 8), wall_gap=25.0)
    both = near.exact & far.exact
    assert both.sum() > 0.8 * len(pts)
    assert np.abs(near.volume[both] / far.volume[both] - 1).max() < 1e-13
    # a cell that the near wall cuts is never called exact
    cut = np.abs(near.volume / far.volume - 1) > 1e-12
    assert cut.any() and not near.exact[cut].any()
    # the exact cells alone (voronoi_phi's call): the same volumes bit for bit, NaN for the rest
    only = voronoi_volumes(pts, (8, 8), wall_gap=0.2, exact_only=True)
    assert np.array_equal(only.exact, near.exact) and np.isnan(only.volume[~near.exact]).all()
    assert np.array_equal(only.volume[near.exact], near.volume[near.exact])


def test_coincident_points_are_a_clear_error():
    pts = np.random.default_rng(0).uniform(0, 5, (50, 3))
    pts[7] = pts[3]
    with pytest.raises(DimervizError, match="points 3 and 7 coincide"):
        voronoi_volumes(pts, (5, 5))


def test_open_top_cells_are_flagged_not_returned_as_exact():
    rng = np.random.default_rng(4)
    pts = rng.uniform(0, 1, (2000, 3)) * [8, 8, 8]
    vc = voronoi_volumes(pts, (8, 8))
    top = pts[:, 2] > 7.9
    assert not vc.exact[top].any()
    mid = (pts[:, 2] > 3) & (pts[:, 2] < 5)
    assert vc.exact[mid].all()


def test_identity_z_equals_zc_sum_fk_pk_on_a_real_pour(poured):
    out, params, _ = poured
    res = analyze(read_packing(out), floor_cut=2.0, top_cut=2.0)
    assert res.n_bulk > 20
    assert res.z == pytest.approx(res.z_c * float(np.dot(res.type_fractions, P_K)), rel=1e-12)
    # the type fractions against an independent count: contact points per pair of particles from the
    # raw sphere contacts, each pair counted once for each of its particles in the bulk (ordered pairs);
    # Types 1, 2 or 3, 4, 5 hold 1, 2, 3, 4 points
    c = res.contacts
    a, b = c.sphere_i // 2, c.sphere_j // 2
    pairs, points = np.unique(np.sort(np.column_stack([a, b]), axis=1), axis=0, return_counts=True)
    w = res.bulk[pairs[:, 0]].astype(int) + res.bulk[pairs[:, 1]]
    by_points = np.array([w[points == k].sum() for k in (1, 2, 3, 4)]) / w.sum()
    f = res.type_fractions
    np.testing.assert_allclose([f[0], f[1] + f[2], f[3], f[4]], by_points, rtol=1e-12, atol=1e-15)
    assert by_points[0] > 0.5 and by_points[1] > 0.05  # a dimer packing: mostly single-point pairs
    # P(z) against the per-particle contact numbers of the bulk
    z_bulk = c.particle_z[res.bulk]
    for z, p in zip(res.P_z["value"], res.P_z["p"]):
        assert p == pytest.approx(np.mean(z_bulk == z), rel=1e-12)
    assert 0.55 < res.phi_j < 0.75


def test_bulk_results_invariant_under_shift_and_relabelling(poured):
    out, _, _ = poured
    p = read_packing(out)
    ref = analyze(p, 2.0, 2.0)
    shifted = p.replace(spheres=p.spheres + [2.7, -1.3, 0.0], floor_spheres=p.floor_spheres + [2.7, -1.3, 0.0])
    perm = np.random.default_rng(0).permutation(p.n)
    relabelled = p.replace(spheres=p.spheres[perm][:, ::-1], body_id=p.body_id[perm] + 1000)
    for q in (shifted, relabelled):
        r = analyze(q, 2.0, 2.0)
        assert r.phi_j == pytest.approx(ref.phi_j, rel=1e-12)
        assert r.z == ref.z and r.z_c == ref.z_c
        assert np.allclose(r.type_fractions, ref.type_fractions, atol=0, rtol=1e-12)


def test_bulk_cells_agree_with_lammps_voronoi_atom(poured):
    """Per-sphere volumes of bulk spheres against LAMMPS' compute voronoi/atom (voro++)."""
    from sim.reference import lammps_voronoi_volumes

    out, params, _ = poured
    p = read_packing(out)
    bulk = bulk_mask(p, 2.0, 2.0)
    _, _, sphere_vol = voronoi_phi(p, bulk)
    gens = np.vstack([p.sphere_positions, p.floor_spheres])
    ref = lammps_voronoi_volumes(gens, p.box, -1.0, gens[:, 2].max() + 5)
    bulk_spheres = np.repeat(bulk, p.spheres_per_particle)
    rel = (
        np.abs(sphere_vol[bulk_spheres] - ref[: len(p.sphere_positions)][bulk_spheres])
        / ref[: len(p.sphere_positions)][bulk_spheres]
    )
    assert rel.max() < 1e-12


def test_analyze_cli_writes_the_json_contract(poured, tmp_path):
    out, _, _ = poured
    j = tmp_path / "a.json"
    r = subprocess.run(
        [
            sys.executable,
            "-m",
            "dimerviz.cli",
            "analyze",
            str(out),
            "--floor-cut",
            "2",
            "--top-cut",
            "2",
            "--json",
            str(j),
        ],
        capture_output=True,
        text=True,
    )
    assert r.returncode == 0, r.stderr
    d = json.loads(j.read_text(), parse_constant=lambda c: pytest.fail(f"{c} is not JSON"))
    for k in (
        "alpha",
        "n_particles",
        "n_bulk",
        "phi_j",
        "z",
        "z_c",
        "P_z",
        "P_zc",
        "type_fractions",
        "double_fraction",
        "cusp_fraction",
        "z_adjusted",
        "type_fractions_adjusted",
        "inputs",
        "dimerviz_version",
        "S",
        "director",
        "chi",
        "Q4",
        "Q6",
        "q4bar_mean",
        "q6bar_mean",
        "n_rattlers",
        "g_r",
        "S2_r",
        "bond_angles",
    ):
        assert k in d
    assert len(d["type_fractions"]) == 5 and "phi_j" in r.stdout
    assert len(d["g_r"]["r"]) == len(d["g_r"]["value"]) == 120  # 0.025 d shells to 3 d (half the box)
    assert set(d["bond_angles"]["by_type"]) == {"1", "2", "3", "4", "5"}
    th = d["bond_angles"]["theta"]
    assert sum(np.array(th["pdf"]) * np.diff(th["edges"])) == pytest.approx(1.0)
    assert -0.5 <= d["S"] <= 1 and len(d["director"]) == 3


def test_no_bulk_is_a_clear_error(poured):
    out, _, _ = poured
    from dimerbase.errors import DimervizError

    with pytest.raises(DimervizError, match="no particle is in the bulk"):
        analyze(read_packing(out), floor_cut=5, top_cut=5)


def test_the_voronoi_step_runs_beside_the_analysis_with_the_same_numbers():
    # analyze() computes voronoi_phi in a thread (dimerviz.voronoi.VoronoiJob: voro++ without the GIL)
    from conftest import lattice_dimers

    from dimerviz.voronoi import VoronoiJob

    p = lattice_dimers(alpha=1.5, n_side=6)
    bulk = bulk_mask(p, 3.0, 3.0)
    W0, phi0, sv0 = voronoi_phi(p, bulk)
    for threads in (None, 1, 3):
        job = VoronoiJob(p, bulk, threads=threads)
        W, phi, sv, seconds = job.result()
        assert phi == phi0 and np.array_equal(W, W0, equal_nan=True) and np.array_equal(sv, sv0, equal_nan=True)
        assert seconds > 0 and job.result()[1] == phi  # a second call returns the same result
    bad = lattice_dimers(alpha=1.5, n_side=6)
    bad.spheres[1] = bad.spheres[0]  # two dimers at one place: voro++'s input is refused, in the caller's thread
    job = VoronoiJob(bad, bulk_mask(bad, 3.0, 3.0))
    with pytest.raises(DimervizError, match="coincide"):
        job.result()
