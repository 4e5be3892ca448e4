"""The compiled kernels (dimerviz.native) against outside references: pyvoro2's voro++ for the cell
volumes, a cKDTree search from each reference point for the shell sums."""

import numpy as np
import pytest
from pyvoro2 import _core as pyvoro2_core
from scipy.spatial import cKDTree

from dimerviz import native
from dimerviz.packing import wrap_xy
from dimerviz.voronoi import voro_container


def _packing_like(n, box, height, seed):
    """Random points with a dimer's pairs of overlapping spheres among them, as a packing has."""
    rng = np.random.default_rng(seed)
    c = rng.uniform([0, 0, 0], [box, box, height], (n, 3))
    u = rng.normal(size=(n, 3))
    u /= np.linalg.norm(u, axis=1, keepdims=True)
    return np.vstack([c - 0.2 * u, c + 0.2 * u]), u


@pytest.mark.parametrize("periodic_z", [False, True])
def test_voro_volumes_are_pyvoro2s_bit_for_bit_on_any_threads(periodic_z):
    pts, _ = _packing_like(1500, 12.0, 9.0, seed=1)
    pts, L, lo, hi, blocks = voro_container(pts, (12.0, 12.0), 9.0 if periodic_z else None)
    cells = pyvoro2_core.compute_box_standard(
        pts, np.arange(len(pts), dtype=np.int32), [[0, L[0]], [0, L[1]], [lo, hi]], blocks,
        (True, True, periodic_z), 8, (False, False, False),
    )  # fmt: skip
    ref = np.full(len(pts), np.nan)
    ref[[c["id"] for c in cells]] = [c["volume"] for c in cells]
    for threads in (1, 2, 5):
        vol = native.voro_volumes(pts, L[:2], (lo, hi), blocks, periodic_z=periodic_z, threads=threads)
        assert np.array_equal(vol, ref, equal_nan=True), threads
    assert np.isfinite(ref).all()
    assert vol.sum() == pytest.approx(L[0] * L[1] * (hi - lo), rel=1e-12)  # the cells tile the container


def _shells_from_each_reference(pts, L, ref, u, dr, r_max, K):
    """The reference: a cKDTree search from each reference point (ordered pairs), binned in numpy."""
    tree = cKDTree(pts, boxsize=[L[0], L[1], 4 * (pts[:, 2].max() + r_max) + 1])
    counts, p2 = np.zeros(K), np.zeros(K)
    for a in np.flatnonzero(ref):  # a loop over reference points: a test's independent reference
        b = np.array([j for j in tree.query_ball_point(pts[a], r_max) if j != a], int)
        d = pts[b] - pts[a]
        for k in range(2):
            d[d[:, k] > 0.5 * L[k], k] -= L[k]
            d[d[:, k] < -0.5 * L[k], k] += L[k]
        r = np.sqrt(d[:, 0] * d[:, 0] + d[:, 1] * d[:, 1] + d[:, 2] * d[:, 2])
        k = np.floor(r / dr).astype(int)
        keep = k < K
        np.add.at(counts, k[keep], 1)
        np.add.at(p2, k[keep], 1.5 * (u[b[keep]] @ u[a]) ** 2 - 0.5)
    return counts, p2


@pytest.mark.parametrize("box", [6.1, 23.0])  # fewer than five cells a side (all of them scanned), and more
def test_shell_sums_are_those_of_a_search_from_each_reference(box):
    rng = np.random.default_rng(2)
    n = 900
    pts = wrap_xy(rng.uniform([-1, -1, 0], [box + 1, box + 1, 8.0], (n, 3)), (box, box))
    u = rng.normal(size=(n, 3))
    u /= np.linalg.norm(u, axis=1, keepdims=True)
    ref = rng.random(n) < 0.6
    dr, r_max = 0.05, 3.0
    K = int(np.ceil(r_max / dr))
    counts, p2 = native.shell_sums(pts, (box, box), ref, u, dr, r_max, K)
    want_counts, want_p2 = _shells_from_each_reference(pts, (box, box), ref, u, dr, r_max, K)
    assert np.array_equal(counts, want_counts) and counts.sum() > 1000
    assert np.allclose(p2, want_p2, rtol=0, atol=1e-10)
    counts2, none = native.shell_sums(pts, (box, box), ref, None, dr, r_max, K)
    assert none is None and np.array_equal(counts2, counts)
    # no references, no pairs counted
    assert not native.shell_sums(pts, (box, box), np.zeros(n, bool), u, dr, r_max, K)[0].any()


@pytest.mark.lammps
def test_voro_volumes_after_lammps_is_loaded_in_the_same_process():
    # LAMMPS' library carries a voro++ of its own; ours must not bind to it (setup.py: hidden symbols).
    # A fresh interpreter, so that LAMMPS is loaded first, as in `dimerviz pour` followed by an analysis.
    import subprocess
    import sys

    code = """
import numpy as np
from sim import lammps_env
lmp = lammps_env.import_lammps()(cmdargs=["-log", "none", "-screen", "none", "-nocite"])
from dimerviz import native
from dimerviz.voronoi import voro_container
pts = np.random.default_rng(0).uniform(0, 8, (3000, 3))
pts, L, lo, hi, blocks = voro_container(pts, (8.0, 8.0))
v = native.voro_volumes(pts, L[:2], (lo, hi), blocks, threads=2)
assert abs(v.sum() / (64 * (hi - lo)) - 1) < 1e-12, v.sum()
print("ok")
"""
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=300)
    assert r.returncode == 0 and r.stdout.strip().endswith("ok"), r.stderr[-3000:]


@pytest.mark.parametrize("box", [1.5, 4.0, 17.0])  # a box below 2 r (pairs near at two images), and larger
def test_pairs_within_are_cKDTree_query_pairs(box):
    rng = np.random.default_rng(3)
    pts = rng.uniform([0, 0, 0], [box, box, 6.0], (1200, 3))
    pts[::7] = pts[1::7] + rng.normal(scale=0.3, size=pts[::7].shape)  # close pairs, some across the boundary
    pts = wrap_xy(pts, (box, box))
    pts[:, 2] -= pts[:, 2].min()
    for r in (0.05, 0.7, 1.0):
        got = native.pairs_within(pts, (box, box), r)
        want = cKDTree(pts, boxsize=[box, box, 100.0]).query_pairs(r, output_type="ndarray")
        key = lambda q: set(map(tuple, np.sort(q, axis=1)))  # noqa: E731
        assert len(got) == len(want) and key(got) == key(want) and (got[:, 0] < got[:, 1]).all(), r
