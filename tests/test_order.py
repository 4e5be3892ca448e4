"""Orientational and translational order against exact answers, brute force and freud."""

import itertools

import numpy as np
import pytest
from scipy.spatial import cKDTree
from scipy.spatial.transform import Rotation
from scipy.special import sph_harm_y

from dimerbase.errors import DimervizError
from dimerviz import order
from dimerviz.analysis import analyze
from dimerviz.contacts import neighbour_bonds
from dimerviz.packing import bulk_mask, minimum_image
from dimerviz.readers import read_packing

GOLDEN = (1 + 5**0.5) / 2
SHELLS = {
    "fcc": np.array([v for v in itertools.product((-1, 0, 1), repeat=3) if sum(map(abs, v)) == 2], float),
    "bcc": np.array(list(itertools.product((-1, 1), repeat=3)), float),
    "sc": np.vstack([np.eye(3), -np.eye(3)]),
    "ico": np.array(
        [
            p
            for s1 in (-1, 1)
            for s2 in (-1, 1)
            for p in ([0, s1, s2 * GOLDEN], [s1, s2 * GOLDEN, 0], [s2 * GOLDEN, 0, s1])
        ],
        float,
    ),
}
_a = np.array([[np.cos(t), np.sin(t), 0] for t in np.arange(6) * np.pi / 3])
_tri = np.array(
    [[np.cos(t) / np.sqrt(3), np.sin(t) / np.sqrt(3), np.sqrt(2 / 3)] for t in np.pi / 6 + np.arange(3) * 2 * np.pi / 3]
)
SHELLS["hcp"] = np.vstack([_a, _tri, _tri * [1, 1, -1]])  # mirror-symmetric about the plane: hcp
SPEC_Q = {
    "fcc": (0.19094, 0.57452),
    "hcp": (0.09722, 0.48476),
    "bcc": (0.50918, 0.62854),
    "sc": (0.76376, 0.35355),
    "ico": (0.0, 0.66332),
}


def _one_shell(vectors):
    k = len(vectors)
    return np.zeros(k, int), np.arange(1, k + 1), vectors, k + 1


@pytest.mark.parametrize("lattice", list(SPEC_Q))
def test_first_shell_q4_q6_of_perfect_lattices(lattice):
    v = SHELLS[lattice]
    assert np.allclose(np.linalg.norm(v, axis=1), np.linalg.norm(v[0]))
    i, j, b, n = _one_shell(v)
    for l, want in zip((4, 6), SPEC_Q[lattice]):
        q = order.bond_order(l, i, j, b, n).particle_order[0]
        assert q == pytest.approx(want, abs=1e-5)


@pytest.mark.parametrize("lattice", list(SPEC_Q))
def test_bond_order_is_invariant_under_a_global_rotation(lattice):
    i, j, b, n = _one_shell(SHELLS[lattice])
    R = Rotation.random(random_state=7).as_matrix()
    for l in (2, 4, 6, 8, 10):
        q0 = order.bond_order(l, i, j, b, n).particle_order[0]
        q1 = order.bond_order(l, i, j, b @ R.T, n).particle_order[0]
        assert q1 == pytest.approx(q0, abs=1e-12)


def test_harmonics_match_scipy_and_handle_bonds_along_z():
    rng = np.random.default_rng(2)
    b = np.vstack([rng.normal(size=(200, 3)), [[0, 0, 2.0], [0, 0, -1.0]]])
    r = np.linalg.norm(b, axis=1)
    theta, phi = np.arccos(b[:, 2] / r), np.arctan2(b[:, 1], b[:, 0])
    for l in (0, 1, 4, 6, 12):
        Y = order.spherical_harmonics(l, b)
        ref = np.stack([sph_harm_y(l, m, theta, phi) for m in range(l + 1)], axis=1)
        assert np.abs(Y - ref).max() < 1e-12


def test_harmonics_are_exact_for_every_accepted_degree():
    # the monomial form lost every digit past l ~ 45 (Q60 came out 9892); the recurrence must not
    rng = np.random.default_rng(8)
    b = np.vstack([rng.normal(size=(300, 3)), [[0, 0, 1.0], [0, 0, -3.0], [1.0, 1.0, 0.0], [1e-9, 0, 1.0]]])
    theta = np.arctan2(np.hypot(b[:, 0], b[:, 1]), b[:, 2])  # exact near the poles, unlike arccos
    phi = np.arctan2(b[:, 1], b[:, 0])
    for l in range(order.L_MAX + 1):
        Y = order.spherical_harmonics(l, b)
        ref = np.stack([sph_harm_y(l, m, theta, phi) for m in range(l + 1)], axis=1)
        assert np.abs(Y - ref).max() < 1e-10, l
    # every degree from one recurrence: the same numbers bit for bit as each degree's own
    every = order.spherical_harmonics_of_degrees(range(0, order.L_MAX + 1, 7), b)
    for l, Y in every.items():
        assert np.array_equal(Y, order.spherical_harmonics(l, b)), l


@pytest.mark.parametrize("l", [48, 60, 100])
def test_high_degree_bond_order_is_at_most_one(l):
    rng = np.random.default_rng(3)
    b = rng.normal(size=(12, 3))
    i, j = np.zeros(12, int), np.arange(1, 13)
    bo = order.bond_order(l, np.r_[i, j], np.r_[j, i], np.r_[b, -b], 13)
    q = bo.particle_order
    assert np.all(q[np.isfinite(q)] <= 1 + 1e-12) and 0 < bo.order <= 1 + 1e-12
    # particle 0's q_l exactly, by the addition theorem: q_l^2 = (1/N^2) sum_ab P_l(u_a . u_b)
    from scipy.special import eval_legendre

    u = b / np.linalg.norm(b, axis=1, keepdims=True)
    want = np.sqrt(eval_legendre(l, np.clip(u @ u.T, -1, 1)).sum()) / len(u)
    assert q[0] == pytest.approx(want, rel=1e-9, abs=1e-12)


@pytest.mark.parametrize("l", [-1, 101, 2.5, True, "6"])
def test_degrees_outside_the_verified_range_are_refused(l):
    with pytest.raises(DimervizError, match="integer from 0 to 100"):
        order.bond_order(l, np.array([0]), np.array([1]), np.array([[0, 0, 1.0]]), 2)


def test_every_qbar_tilde_is_one_in_a_perfect_fcc_crystal():
    n = 4
    cells = np.stack(np.meshgrid(*[np.arange(n)] * 3, indexing="ij"), -1).reshape(-1, 1, 3)
    basis = np.array([[0, 0, 0], [0.5, 0.5, 0], [0.5, 0, 0.5], [0, 0.5, 0.5]])
    pts = (cells + basis).reshape(-1, 3)
    tree = cKDTree(pts, boxsize=n)
    pairs = tree.query_pairs(0.75, output_type="ndarray")
    i, j = np.concatenate([pairs[:, 0], pairs[:, 1]]), np.concatenate([pairs[:, 1], pairs[:, 0]])
    d = pts[j] - pts[i]
    d -= n * np.round(d / n)
    assert np.all(np.bincount(i) == 12)
    for l in (4, 6):
        bo = order.bond_order(l, i, j, d, len(pts))
        assert np.abs(bo.particle_qbar_tilde - 1).max() < 1e-12
        assert bo.order == pytest.approx(SPEC_Q["fcc"][l // 2 - 2], abs=1e-5)


def test_rattlers_get_nan_are_counted_and_skipped():
    i, j, b, n = _one_shell(SHELLS["fcc"])
    i = np.concatenate([i, j])
    j2 = np.concatenate([j, np.zeros_like(j)])
    b = np.vstack([b, -b])
    n_all = n + 2  # two isolated particles
    bo = order.bond_order(6, i, j2, b, n_all)
    assert np.isnan(bo.particle_order[-2:]).all() and np.isnan(bo.particle_qbar_tilde[-2:]).all()
    assert bo.n_rattlers == 2
    assert np.isfinite(bo.order) and bo.order_mean == pytest.approx(np.mean(bo.particle_order[:n]))


def test_nematic_limits_and_chi():
    N = 3000
    rng = np.random.default_rng(1)
    along_z = np.tile([0, 0, 1.0], (N, 1))
    nz = order.nematic_order(along_z)
    assert nz.S == pytest.approx(1.0, abs=1e-12) and nz.chi == pytest.approx(-2.0, abs=1e-12)
    assert np.allclose(nz.director, [0, 0, 1])
    t = 2 * np.pi * np.arange(N) / N
    planar = np.column_stack([np.cos(t), np.sin(t), np.zeros(N)])
    npl = order.nematic_order(planar)
    assert npl.S == pytest.approx(-0.5, abs=1e-12) and npl.chi == pytest.approx(1.0, abs=1e-12)
    assert np.allclose(np.abs(npl.director), [0, 0, 1])
    # near-degenerate in-plane eigenvalues (1/4 +- eps): S stays -1/2, not a flipped +1/4
    noisy = planar + rng.normal(scale=1e-3, size=planar.shape) * [1, 1, 0]
    noisy /= np.linalg.norm(noisy, axis=1, keepdims=True)
    assert order.nematic_order(noisy).S == pytest.approx(-0.5, abs=1e-4)
    for n in (1000, 16000):
        iso = rng.normal(size=(n, 3))
        iso /= np.linalg.norm(iso, axis=1, keepdims=True)
        ni = order.nematic_order(iso)
        assert abs(ni.S) < 5 / np.sqrt(n) and abs(ni.chi) < 5 / np.sqrt(n)
        S_z = ni.Q[2, 2]
        assert ni.chi == pytest.approx(-2 * S_z, abs=1e-12)
    assert np.isnan(order.nematic_order(np.full((4, 3), np.nan)).S)


def test_bond_frame_angles():
    u = np.array([[0, 0, 1.0], [0, 0, 1.0], [1.0, 0, 0], [1.0, 0, 0], [0, 1.0, 0]])
    b = np.array([[0, 0, 3.0], [1.0, 0, 0], [0, 0, 1.0], [0, -1.0, 0], [2.0, 0, 0]])
    theta, phi = order.bond_frame_angles(b, u)
    assert np.isfinite(theta).all() and np.isfinite(phi).all()
    # u || z: e1 = x, so a bond along x is (90, 0); a bond along u is theta 0
    assert theta[0] == 0 and theta[1] == 90 and phi[1] == 0
    # u = x: e1 = z, e2 = x cross z = -y
    assert (theta[2], phi[2]) == (90, 0) and theta[3] == 90 and phi[3] == pytest.approx(90)
    assert theta[4] == pytest.approx(90) and phi[4] == pytest.approx(90)  # u = y: e1 = z, e2 = y x z = x
    p = order.pdf(np.array([10.0, 20.0, 20.0]), 0, 180, 36)
    assert sum(np.array(p["pdf"]) * 5.0) == pytest.approx(1.0)


def test_g_of_an_ideal_gas_is_one():
    rng = np.random.default_rng(11)
    L, H, N = 16.0, 16.0, 40000
    pts = rng.uniform(0, 1, (N, 3)) * [L, L, H]
    sel = (pts[:, 2] > 5) & (pts[:, 2] < 11)
    rp = order.radial_profiles(pts, (L, L), sel, N / (L * L * H), dr=0.25, r_max=4.0)
    expected = sel.sum() * N / (L * L * H) * 4 / 3 * np.pi * np.diff(rp.edges**3)
    sigma = 1 / np.sqrt(expected)
    ok = rp.r > 0.5
    assert np.all(np.abs(rp.g[ok] - 1) < 5 * sigma[ok])
    assert np.isnan(rp.S2).all()


def test_radial_profiles_agree_with_brute_force(poured):
    out, _, _ = poured
    p = read_packing(out)
    bulk = bulk_mask(p, 2.0, 2.0)
    c, u = p.centres, p.axes
    dr, r_max = 0.1, 2.9
    rp = order.radial_profiles(c, p.box, bulk, 0.8, axes=u, dr=dr, r_max=r_max)
    counts = np.zeros(len(rp.r))
    p2 = np.zeros(len(rp.r))
    for a in np.flatnonzero(bulk):  # the independent double loop
        for b in range(p.n):
            if a == b:
                continue
            r = np.linalg.norm(minimum_image(c[b] - c[a], p.box))
            if r < r_max:
                k = int(r // dr)
                counts[k] += 1
                p2[k] += 1.5 * np.dot(u[a], u[b]) ** 2 - 0.5
    assert np.array_equal(rp.counts, counts)
    full = counts > 0
    assert np.allclose(rp.S2[full], p2[full] / counts[full], rtol=0, atol=1e-12)
    assert np.isnan(rp.S2[~full]).all()
    shell = 4 / 3 * np.pi * np.diff(rp.edges**3)
    assert np.allclose(rp.g, counts / (bulk.sum() * 0.8 * shell), rtol=1e-12)


def test_radial_parameters_are_checked():
    pts = np.random.default_rng(0).uniform(0, 6, (100, 3))
    with pytest.raises(DimervizError, match="exceeds half the lateral box"):
        order.radial_profiles(pts, (6, 6), np.ones(100, bool), 1.0, r_max=3.5)
    with pytest.raises(DimervizError, match="0 < dr < r_max"):
        order.radial_profiles(pts, (6, 6), np.ones(100, bool), 1.0, dr=0.0)


def _freud_box_points(p):
    import freud

    c = p.centres
    H = c[:, 2].max() - c[:, 2].min() + 20
    shifted = np.column_stack([np.mod(c[:, :2], p.box), c[:, 2] - c[:, 2].min() + 10])
    return freud.box.Box(p.box[0], p.box[1], H), shifted - [p.box[0] / 2, p.box[1] / 2, H / 2]


def test_g_r_and_q_l_agree_with_freud(poured):
    """freud (float32) as a reference: shell counts equal but for pairs within 1e-5 d of a shell
    edge; q_l on the same neighbour list equal to float32 precision. (Our own float64 check
    of the harmonics against scipy, to 1e-12, is test_harmonics_match_scipy...)."""
    freud = pytest.importorskip("freud")
    freud.parallel.set_num_threads(1)
    out, _, _ = poured
    p = read_packing(out)
    bulk = bulk_mask(p, 2.0, 2.0)
    box, pts = _freud_box_points(p)
    dr, r_max = 0.025, 2.9
    rp = order.radial_profiles(p.centres, p.box, bulk, 1.0, dr=dr, r_max=r_max)
    # freud's own neighbour query, minus the self pairs (the query points are a subset of the points)
    nq = (
        freud.locality.AABBQuery(box, pts.astype(np.float32))
        .query(pts[bulk].astype(np.float32), {"r_max": r_max})
        .toNeighborList()
    )
    nq.filter(nq.distances > 0)
    rdf = freud.density.RDF(bins=len(rp.r), r_max=r_max)
    rdf.compute((box, pts.astype(np.float32)), query_points=pts[bulk].astype(np.float32), neighbors=nq)
    assert np.allclose(rdf.bin_edges, rp.edges, atol=1e-6)
    # pairs within 1e-5 of an edge may fall either side in float32
    r = np.linalg.norm(minimum_image(p.centres[None, :] - p.centres[bulk][:, None], p.box), axis=-1).ravel()
    near = np.abs(r / dr - np.round(r / dr)) * dr < 1e-5
    tol = np.bincount(np.minimum((r[near] / dr).astype(int), len(rp.r) - 1), minlength=len(rp.r)) * 2
    assert np.all(np.abs(rdf.bin_counts - rp.counts) <= tol)

    c = analyze(p, 2.0, 2.0).contacts
    i, j, bonds, _ = neighbour_bonds(p, c)
    keep = np.argsort(i, kind="stable")
    nl = freud.locality.NeighborList.from_arrays(p.n, p.n, i[keep], j[keep], bonds[keep].astype(np.float32))
    for l in (4, 6):
        ours = order.bond_order(l, i, j, bonds, p.n).particle_order
        st = freud.order.Steinhardt(l)
        st.compute((box, pts.astype(np.float32)), neighbors=nl)
        has = np.isfinite(ours)
        assert np.abs(st.particle_order[has] - ours[has]).max() < 1e-5  # float32: ~2e-6 seen


def test_whole_analysis_of_a_perfect_fcc_sphere_packing():
    """alpha = 1, fcc with nearest neighbours just inside contact: every number is known."""
    from dimerviz.packing import Packing

    n, nz, s = 4, 12, 0.999999
    a = s * np.sqrt(2)
    cells = np.stack(np.meshgrid(np.arange(n), np.arange(n), np.arange(nz), indexing="ij"), -1).reshape(-1, 1, 3)
    basis = np.array([[0, 0, 0], [0.5, 0.5, 0], [0.5, 0, 0.5], [0, 0.5, 0.5]])
    pts = ((cells + basis).reshape(-1, 3) + [0.1, 0.2, 0.5]) * a
    p = Packing(spheres=pts[:, None, :], alpha=1.0, box=[n * a, n * a], body_id=np.arange(len(pts)))
    res = analyze(p, floor_cut=3.0, top_cut=3.0, dr=0.05, r_max=2.5)
    assert res.phi_j == pytest.approx(np.pi / (3 * np.sqrt(2)) / s**3, rel=1e-12)
    assert res.z == 12 and res.n_rattlers == 0
    assert res.bond_order[4].order == pytest.approx(0.19094, abs=1e-5)
    assert res.bond_order[6].order == pytest.approx(0.57452, abs=1e-5)
    assert np.abs(res.bond_order[6].particle_qbar_tilde[res.bulk] - 1).max() < 1e-12
    # orientational order is undefined for spheres: NaN, not 0
    assert np.isnan(res.nematic.S) and np.isnan(res.radial.S2).all() and res.bond_angles == {}
    d = res.to_dict()
    assert d["S"] is None and d["chi"] is None
    # g(r): the first shell holds exactly 12 neighbours
    k = int(s // 0.05)
    assert res.radial.counts[k] == 12 * res.n_bulk and res.radial.counts[:k].sum() == 0


def test_the_axis_angle_distribution_of_known_orientations():
    from dimerviz.order import AXIS_BINS, axis_angle_distribution

    rng = np.random.default_rng(5)
    flat = np.c_[np.cos(t := rng.uniform(0, 2 * np.pi, 1000)), np.sin(t), np.zeros(1000)]
    h = axis_angle_distribution(flat, director=np.array([1.0, 0, 0]))
    assert h["counts"][0] == 1000 and sum(h["counts"]) == 1000 and h["density"][0] == AXIS_BINS
    assert h["n"] == 1000 and len(h["edges"]) == AXIS_BINS + 1 and sum(h["director_counts"]) == 1000
    up = np.tile([0.0, 0.0, -1.0], (500, 1))  # the sign of an axis means nothing: |cos theta| = 1, last bin
    assert axis_angle_distribution(up)["counts"][-1] == 500 and "director_counts" not in axis_angle_distribution(up)
    n = 200_000  # uniform on the sphere: |cos theta| uniform, density 1 in every bin within counting error
    u = rng.normal(size=(n, 3))
    u /= np.linalg.norm(u, axis=1)[:, None]
    h = axis_angle_distribution(u, director=np.array([0.0, 0.6, 0.8]))
    sigma = np.sqrt(AXIS_BINS / n)  # Poisson error of one bin's density
    assert np.max(np.abs(np.array(h["density"]) - 1)) < 5 * sigma
    assert np.max(np.abs(np.array(h["director_density"]) - 1)) < 5 * sigma
    assert np.isnan(axis_angle_distribution(np.zeros((0, 3)))["density"]).all()


def test_the_analysis_declares_the_axis_angle_distribution_of_its_bulk():
    from conftest import lattice_dimers

    from dimerviz.analysis import analyze

    packing = lattice_dimers(alpha=1.5, n_side=6)
    res = analyze(packing, floor_cut=4.0, top_cut=4.0)
    d = res.to_dict()["P_cos_theta"]
    assert d["n"] == res.n_bulk and sum(d["counts"]) == res.n_bulk
    assert 0 < res.n_bulk < packing.n
    cos = np.abs(packing.axes[res.bulk][:, 2])
    assert d["counts"] == np.histogram(cos, bins=np.linspace(0, 1, 21))[0].tolist()
