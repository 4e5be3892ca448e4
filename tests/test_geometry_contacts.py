"""Exact answers for dimer volume, contact types, double and cusp contacts."""

import numpy as np
import pytest

from dimerbase.errors import DimervizError
from dimerbase.geometry import dimer_volume
from dimerviz.contacts import ADJUSTED_POINTS, TYPE_OF_MASK, find_contacts
from dimerviz.packing import Packing


@pytest.mark.parametrize("alpha", [1.0, 1.0005, 1.05, 1.4, 2.0])
def test_dimer_volume_closed_form_cap_formula_and_monte_carlo(alpha):
    R, l = 0.5, alpha - 1
    h = R - l / 2
    cap = np.pi / 3 * h**2 * (3 * R - h)
    assert dimer_volume(alpha) == pytest.approx(2 * (4 / 3 * np.pi * R**3) - 2 * cap, rel=1e-12)
    rng = np.random.default_rng(0)
    n = 400_000
    pts = rng.uniform([-0.5 - l / 2, -0.5, -0.5], [0.5 + l / 2, 0.5, 0.5], size=(n, 3))
    inside = (np.linalg.norm(pts - [-l / 2, 0, 0], axis=1) <= R) | (np.linalg.norm(pts - [l / 2, 0, 0], axis=1) <= R)
    box = (1 + l) * 1 * 1
    est = inside.mean() * box
    err = box * np.sqrt(inside.mean() * (1 - inside.mean()) / n)
    assert abs(est - dimer_volume(alpha)) < 4 * err


def _pair(alpha, sA, sB, box=10.0, shift=(0.0, 0.0)):
    """Two dimers from sphere centres (2, 3) each, optionally shifted across the periodic boundary."""
    sp = np.array([sA, sB], float) + [shift[0], shift[1], 0.0]
    return Packing(spheres=sp, alpha=alpha, box=[box, box], body_id=[1, 2])


def _configs(alpha):
    l = alpha - 1
    e = 0.999  # contact distance just below d
    A = [[-l / 2, 0, 5], [l / 2, 0, 5]]
    x = np.array([1.0, 0, 0])
    y = np.array([0, 1.0, 0])
    a0, a1 = np.array(A[0]), np.array(A[1])
    cfg = {}
    # Type 1: end to end along x
    cfg[1] = [a1 + e * x, a1 + e * x + l * x]
    # Type 3: parallel side by side (two contacts, diagonal? no: (0,0) and (1,1))
    cfg[3] = [a0 + e * y, a1 + e * y]
    # Type 2: sphere b0 of B touches both a0 and a1 (sits over the waist), b1 away
    hgt = np.sqrt(e**2 - (l / 2) ** 2)
    b0 = np.array([0, hgt, 5])
    cfg[2] = [b0, b0 + l * y]
    # Type 4: b0 over the waist (touches a0 and a1), B along x so that b1 touches a1 only
    z = np.array([0, 0, 1.0])
    b0 = np.array([0, 0, 5]) + np.sqrt(e**2 - (l / 2) ** 2) * z
    cfg[4] = [b0, b0 + l * x]
    return A, cfg


@pytest.mark.parametrize("alpha", [1.2, 2.0])
@pytest.mark.parametrize("shift", [(0.0, 0.0), (9.9, 9.95)])
def test_types_1_to_4_hand_built_also_across_the_periodic_boundary(alpha, shift):
    A, cfg = _configs(alpha)
    for t, B in cfg.items():
        c = find_contacts(_pair(alpha, A, B, shift=shift))
        assert list(c.type) == [t], (t, c.mask)
        assert c.particle_z.tolist() == [c.n_points[0]] * 2


def test_type_4_and_5_masks():
    assert TYPE_OF_MASK[0b0111] == 4 and TYPE_OF_MASK[0b1111] == 5
    assert [TYPE_OF_MASK[m] for m in (3, 12, 5, 10)] == [2] * 4
    assert [TYPE_OF_MASK[m] for m in (9, 6)] == [3, 3]
    # Table 3: Type 2 with a double -> 1 point; Type 4 with two overlapping doubles -> 1;
    # Type 5 with two distinct doubles -> 2; Type 5 with one double -> 3
    assert ADJUSTED_POINTS[0b0011, 0b0001] == 1
    assert ADJUSTED_POINTS[0b0111, 0b0101] == 1
    assert ADJUSTED_POINTS[0b0111, 0b0001] == 2
    assert ADJUSTED_POINTS[0b1111, 0b0011] == 2
    assert ADJUSTED_POINTS[0b1111, 0b0001] == 3
    assert ADJUSTED_POINTS[0b1111, 0b0000] == 4


@pytest.mark.parametrize("alpha", [1.2, 2.0])
def test_type_4_and_5_real_geometry(alpha):
    l = alpha - 1
    A = [[-l / 2, 0, 5], [l / 2, 0, 5]]
    # Type 4: B's first sphere sits in A's waist touching both of A's spheres; B lies parallel
    # to A, so its second sphere touches only A's first: three contact points
    h = np.sqrt(0.999**2 - (l / 2) ** 2)
    B4 = [[0, 0, 5 + h], [-l, 0, 5 + h]]
    assert np.linalg.norm(np.subtract(B4[1], A[1])) > 1.0  # the fourth pair really is apart
    c = find_contacts(_pair(alpha, A, B4))
    assert list(c.type) == [4] and c.n_points.tolist() == [3]
    # Type 5: B crossed above A's waist, each of its spheres at the same distance from both of A's
    # (l^2 / 2 + hb^2 = 0.999^2, possible up to alpha = 2): four contact points
    hb = np.sqrt(0.999**2 - (l / 2) ** 2 - (l / 2) ** 2)
    B5 = [[0, -l / 2, 5 + hb], [0, l / 2, 5 + hb]]
    c = find_contacts(_pair(alpha, A, B5))
    assert list(c.type) == [5] and c.n_points.tolist() == [4]


def test_double_cusp_and_genuine_incidences_small_alpha():
    alpha = 1.05
    l = alpha - 1
    A = np.array([[-l / 2, 0, 5], [l / 2, 0, 5]])
    # sphere beyond the end of A along its axis, touching both: double contact
    B_end = [[l / 2 + 0.95, 0, 5], [l / 2 + 0.95 + l, 0, 5]]
    c = find_contacts(_pair(alpha, A, B_end))
    assert c.double.tolist() == [True] and c.cusp.tolist() == [False]
    assert c.adjusted_points.tolist() == [1] and c.adjusted_type.tolist() == [1]
    # B across A's waist, pressed into the cusp groove: B's spheres make cusp contacts with A,
    # A's spheres (beyond B's cusp plane) make double contacts with B: Type 5 with two
    # distinct doubles, re-assigned to 2 contact points (Table 3)
    B_cusp = [[0, 0.85, 5], [0, 0.85 + l, 5]]
    c = find_contacts(_pair(alpha, A, B_cusp))
    assert c.type.tolist() == [5]
    assert c.cusp.tolist() == [True] and c.double.tolist() == [True]
    assert c.adjusted_points.tolist() == [2] and c.adjusted_type.tolist() == [2]


def test_genuine_type_2_at_large_alpha():
    alpha = 2.0
    A = [[-0.5, 0, 5], [0.5, 0, 5]]
    hgt = np.sqrt(0.999**2 - 0.25)
    B = [[0, hgt, 5], [0, hgt + 1, 5]]
    c = find_contacts(_pair(alpha, A, B))
    assert c.type.tolist() == [2] and not c.double[0] and not c.cusp[0]


def test_tangent_cusp_plane_and_l_to_zero_are_definite():
    from dimerviz.contacts import _classify_incidences

    for alpha in (1.0005, 1.2):
        l = alpha - 1
        A = np.array([[-l / 2, 0, 5], [l / 2, 0, 5]])
        # sphere whose centre lies exactly r_s = 0.5 from the cusp plane (d_cs == r_s)
        hgt = np.sqrt(0.99**2 - (0.5 - l / 2) ** 2)
        s = np.array([0.5, hgt, 5])
        B = np.array([s, s + [0, l, 0]])
        p = _pair(alpha, A, B)
        cusp, double = _classify_incidences(p, np.array([2]), np.array([0]), p.axes, p.centres)
        assert cusp.dtype == bool and cusp.shape == (1,)
        # tangent: r_p = 0, and |c_p - c_c| = hgt > r_c, so not a cusp; both projections positive: double
        assert not cusp[0] and double[0]
        # definite: the exact tangent classifies as a sphere just off the plane does
        off = _pair(alpha, A, B + [1e-9, 0, 0])
        cusp_off, double_off = _classify_incidences(off, np.array([2]), np.array([0]), off.axes, off.centres)
        assert (cusp_off[0], double_off[0]) == (cusp[0], double[0])


def test_validation_names_the_body():
    with pytest.raises(DimervizError, match="body 7 has intra-dimer distance"):
        Packing(spheres=[[[0, 0, 5], [0.3, 0, 5]]], alpha=1.4, box=[10, 10], body_id=[7])
    with pytest.raises(DimervizError, match="body 3 has NaN"):
        Packing(spheres=[[[0, 0, np.nan], [0.4, 0, 5]]], alpha=1.4, box=[10, 10], body_id=[3])
    with pytest.raises(DimervizError, match=r"spheres has shape \(1, 3, 3\), expected \(N, 2, 3\)"):
        Packing(spheres=np.zeros((1, 3, 3)), alpha=1.4, box=[10, 10], body_id=[1])


def test_posed_pairs_touch_also_across_the_periodic_boundary():
    from dimerviz.configurations import pose_pair, typical_pair

    for alpha in (1.2, 2.0):
        A, cfg = _configs(alpha)
        for t, B in cfg.items():
            for shift in ((0.0, 0.0), (9.9, 9.95), (9.5, 0.2)):
                p = _pair(alpha, A, B, shift=shift)
                c = find_contacts(p)
                pp = pose_pair(p, c, typical_pair(p, c, np.arange(len(c.type))))
                d = np.linalg.norm(pp.a[:, None] - pp.b[None], axis=-1)
                assert (d <= 1.0).sum() == c.n_points[0], (alpha, t, shift)
                assert np.allclose(pp.a.mean(axis=0), 0) and np.allclose(np.abs(pp.a[1] - pp.a[0]), [alpha - 1, 0, 0])
                # contact points lie midway between touching sphere centres
                assert np.all(
                    np.min(np.linalg.norm(pp.contact_points[:, None] - pp.a[None], axis=-1), axis=1) < 0.5 + 1e-9
                )
