"""Contacts, contact configuration types 1-5, double and cusp contacts (spec: "Contacts",
"Double and cusp contacts"; paper, section 3.2 and appendices B, C).

Neighbour pair (A, B): C[a, b] = sphere a of A touches sphere b of B (r <= d).
It is coded as 4 bits, bit 2a + b. Types: 1 contact -> 1; two in a row or a
column (a shared sphere) -> 2; two on a diagonal -> 3; three -> 4; four -> 5.

Incidence: a sphere s touching both spheres of another dimer D (a full row or
column of C). Each is classified against D's cusp circle as cusp, double, or a
genuine Type 2 (spec). Tangent and l -> 0 cases are definite: cusp iff
d_cs <= r_s and |c_p - c_c| < r_c + r_p with r_p = sqrt(max(r_s^2 - d_cs^2, 0));
otherwise double iff (v1.w)(v2.w) > 0 (a zero projection counts as genuine).

Adjusted counting (appendix C, Table 3): the two contact points of a double
incidence count as one; those of a cusp or genuine incidence stay two. The
adjusted number of contact points of a pair is the number of groups of contacts
joined by double incidences, which reproduces every row of Table 3; the pair's
adjusted type is 1, 2, 4, 5 for 1, 2, 3, 4 adjusted points, and unchanged where
no double incidence merges anything.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from . import native
from .packing import Packing, minimum_image

__all__ = [
    "Contacts",
    "check_gap",
    "find_contacts",
    "neighbour_bonds",
    "contact_tolerance",
    "TYPE_OF_MASK",
    "CONTACT_ULPS",
]

# The contact test r <= d + tol, tol = CONTACT_ULPS ulp of the largest coordinate: a distance between
# two positions given to the last bit is uncertain by about two of their ulp, so spheres that touch
# exactly (a lattice at its exact spacing, a hard-particle packing) come out at r = d + a few 1e-16 d
# and must still touch. An overlapping soft packing's pairs are 1e-5 d inside d: unchanged.
CONTACT_ULPS = 4

# bits: 0 = (0,0), 1 = (0,1), 2 = (1,0), 3 = (1,1)
TYPE_OF_MASK = np.zeros(16, np.int8)
for _m in range(1, 16):
    _n = bin(_m).count("1")
    TYPE_OF_MASK[_m] = {1: 1, 3: 4, 4: 5}.get(_n, 2 if _m in (3, 12, 5, 10) else 3)
# incidence lines: row a (sphere a of A touches both of B), column b (sphere b of B touches both of A)
LINES = np.array([0b0011, 0b1100, 0b0101, 0b1010])


def _adjusted_table() -> np.ndarray:
    """ADJ[mask, double_lines] = adjusted number of contact points (16 x 16, built once)."""
    adj = np.zeros((16, 16), np.int8)
    for mask in range(16):
        for dl in range(16):
            parent = list(range(4))

            def find(x):
                while parent[x] != x:
                    x = parent[x]
                return x

            for li in range(4):
                if dl >> li & 1 and (mask & LINES[li]) == LINES[li]:
                    b0, b1 = [k for k in range(4) if LINES[li] >> k & 1]
                    parent[find(b0)] = find(b1)
            adj[mask, dl] = len({find(k) for k in range(4) if mask >> k & 1})
    return adj


ADJUSTED_POINTS = _adjusted_table()
ADJUSTED_TYPE_OF_POINTS = np.array([0, 1, 2, 4, 5])


@dataclass(frozen=True)
class Contacts:
    """Contacts of a packing.

    Per contact point (sphere pair): ``sphere_i``, ``sphere_j`` (flat sphere indices,
    particle = index // s), ``overlap`` (d - r, in d), ``vector`` (minimum-image
    r_j - r_i), ``contact_pair`` (index of its neighbour pair). Per neighbour pair
    (A < B): ``pair_a``, ``pair_b``, ``mask`` (4 bits),
    ``type`` (1-5), ``n_points``, ``double``/``cusp`` (holds at least one double / cusp
    incidence), ``adjusted_points``, ``adjusted_type``. Per particle:
    ``particle_z`` (contact points), ``particle_zc`` (neighbours),
    ``particle_z_adjusted``, ``particle_cusp_touched`` (a sphere makes a cusp contact
    in this dimer's cusp circle).
    """

    sphere_i: np.ndarray
    sphere_j: np.ndarray
    overlap: np.ndarray
    vector: np.ndarray
    contact_pair: np.ndarray
    pair_a: np.ndarray
    pair_b: np.ndarray
    mask: np.ndarray
    type: np.ndarray
    n_points: np.ndarray
    double: np.ndarray
    cusp: np.ndarray
    adjusted_points: np.ndarray
    adjusted_type: np.ndarray
    particle_z: np.ndarray
    particle_zc: np.ndarray
    particle_z_adjusted: np.ndarray
    particle_cusp_touched: np.ndarray


def check_gap(gap: object) -> float:
    """``gap`` as a float if it is a distance >= 0 (d), else DimervizError naming --contact-gap."""
    if isinstance(gap, bool) or not (isinstance(gap, (int, float)) and np.isfinite(gap) and gap >= 0):
        from dimerbase.errors import DimervizError

        raise DimervizError(f"contact gap = {gap!r}: expected a distance >= 0 in d (--contact-gap)")
    return float(gap)


def contact_tolerance(packing: Packing) -> float:
    """The rounding allowance of the contact test (d): CONTACT_ULPS ulp of the largest |coordinate|."""
    pos = packing.sphere_positions
    return float(CONTACT_ULPS * np.spacing(np.abs(pos).max())) if pos.size else 0.0


def sphere_pairs(packing: Packing, cutoff: float = 1.0) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """All sphere pairs of different particles with r <= cutoff, minimum image in x, y."""
    pos = packing.sphere_positions
    s = packing.spheres_per_particle
    pairs = native.pairs_within(pos, packing.box, cutoff * (1 + 1e-9) + 1e-12)  # a superset, cut exactly below
    pairs = pairs[pairs[:, 0] // s != pairs[:, 1] // s]
    vec = minimum_image(pos[pairs[:, 1]] - pos[pairs[:, 0]], packing.box)
    r = np.sqrt(np.einsum("ij,ij->i", vec, vec))
    keep = r <= cutoff  # the caller's cutoff holds the contact test's tolerance (find_contacts)
    return pairs[keep], vec[keep], r[keep]


def _classify_incidences(packing, sphere_idx, dimer_idx, axes, centres):
    """cusp, double flags of sphere ``sphere_idx`` touching both spheres of dimer ``dimer_idx``.

    ``axes``, ``centres``: the packing's (N, 3) long axes and centres, computed once by the caller.
    """
    R = 0.5
    h = packing.l / 2
    r_c = np.sqrt(max(R * R - h * h, 0.0))
    c_s = packing.sphere_positions[sphere_idx]
    w = axes[dimer_idx]
    c_c = c_s + minimum_image(centres[dimer_idx] - c_s, packing.box)  # nearest image of D
    proj = np.einsum("ij,ij->i", w, c_c - c_s)
    d_cs = np.abs(proj)
    c_p = c_s + proj[:, None] * w
    r_p = np.sqrt(np.maximum(R * R - d_cs * d_cs, 0.0))
    cusp = (d_cs <= R) & (np.linalg.norm(c_p - c_c, axis=1) < r_c + r_p)
    # v1, v2 from c_s to D's sphere centres: projections on w are (proj -+ h)
    p1, p2 = proj - h, proj + h
    double = ~cusp & (p1 * p2 > 0)
    return cusp, double


def find_contacts(packing: Packing, gap: float = 0.0) -> Contacts:
    """Contacts, neighbour pairs, types and double/cusp flags of ``packing`` (vectorised).

    Two spheres touch when r <= d + max(gap, contact_tolerance(packing)): ``gap`` (d, >= 0) for
    packings whose contacts have gaps; the tolerance is the positions' own rounding (CONTACT_ULPS).
    """
    check_gap(gap)
    s = packing.spheres_per_particle
    n = packing.n
    pairs, vec, r = sphere_pairs(packing, 1.0 + max(float(gap), contact_tolerance(packing)))
    i, j = pairs[:, 0], pairs[:, 1]
    # orient each contact so that particle(i) < particle(j)
    swap = i // s > j // s
    i, j = np.where(swap, j, i), np.where(swap, i, j)
    vec = np.where(swap[:, None], -vec, vec)
    A, B = i // s, j // s
    bit = (2 * (i % s) + (j % s)) if s == 2 else np.zeros_like(i)
    key = A.astype(np.int64) * n + B
    ukey, inv = np.unique(key, return_inverse=True)
    mask = np.zeros(len(ukey), np.int64)
    np.bitwise_or.at(mask, inv, 1 << bit)
    pa, pb = ukey // n, ukey % n
    if s == 2:
        ptype = TYPE_OF_MASK[mask].astype(np.int64)
    else:
        ptype = np.ones(len(ukey), np.int64)
    npts = np.bincount(inv, minlength=len(ukey))

    cusp = np.zeros(len(ukey), bool)
    double = np.zeros(len(ukey), bool)
    double_lines = np.zeros(len(ukey), np.int64)
    cusp_touched = np.zeros(n, bool)
    if s == 2:
        axes, centres = packing.axes, packing.centres
        for li, line in enumerate(LINES):
            hit = np.flatnonzero((mask & line) == line)
            if not len(hit):
                continue
            if li < 2:  # row a: sphere a of A against dimer B
                sph, dim = 2 * pa[hit] + li, pb[hit]
            else:  # column b: sphere b of B against dimer A
                sph, dim = 2 * pb[hit] + (li - 2), pa[hit]
            c, d = _classify_incidences(packing, sph, dim, axes, centres)
            cusp[hit] |= c
            cusp_touched[dim[c]] = True
            double[hit] |= d
            double_lines[hit] |= d.astype(np.int64) << li
        adj_pts = ADJUSTED_POINTS[mask, double_lines].astype(np.int64)
        adj_type = np.where(double_lines > 0, ADJUSTED_TYPE_OF_POINTS[adj_pts], ptype)
    else:
        adj_pts, adj_type = npts.copy(), ptype.copy()

    z = np.bincount(A, minlength=n) + np.bincount(B, minlength=n)
    zc = np.bincount(pa, minlength=n) + np.bincount(pb, minlength=n)
    z_adj = np.bincount(pa, adj_pts, minlength=n) + np.bincount(pb, adj_pts, minlength=n)
    return Contacts(
        sphere_i=i,
        sphere_j=j,
        overlap=1.0 - r,
        vector=vec,
        contact_pair=inv,
        pair_a=pa,
        pair_b=pb,
        mask=mask,
        type=ptype,
        n_points=npts,
        double=double,
        cusp=cusp,
        adjusted_points=adj_pts,
        adjusted_type=adj_type,
        particle_z=z,
        particle_zc=zc,
        particle_z_adjusted=z_adj.astype(np.int64),
        particle_cusp_touched=cusp_touched,
    )


def neighbour_bonds(packing: Packing, contacts: Contacts) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Directed contact-network bonds: i, j, r_j - r_i between centres (minimum image), pair type."""
    c = packing.centres
    i = np.concatenate([contacts.pair_a, contacts.pair_b])
    j = np.concatenate([contacts.pair_b, contacts.pair_a])
    bonds = minimum_image(c[j] - c[i], packing.box)
    return i, j, bonds, np.concatenate([contacts.type, contacts.type])
