"""Pick and pose neighbour pairs for figures (the paper's Tables 2 and 3).

A pair is posed in its reference dimer's frame (docs/metrics.md, "Bond angles"): the
reference dimer A centred at the origin with its axis along x, the global z
(gravity) projected into the x-z plane, so every picture of a type looks the
same way round. "Typical" is defined on three pose features, each standardised
over the pairs of that type: |cos| of the angle between the two axes, and the
axial and radial components of the bond between centres in A's frame. The
typical pair is the one nearest the per-feature median; hand-built pairs never
appear.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from .contacts import LINES, Contacts
from .packing import Packing, minimum_image, perpendicular_frame

if TYPE_CHECKING:
    from .analysis import PackingAnalysis

__all__ = ["PosedPair", "pose_pair", "bulk_pairs_of_type", "typical_pair", "incidence_of", "canonical_rotation"]


@dataclass(frozen=True)
class PosedPair:
    """Two dimers in A's frame: sphere centres (2, 3) each, contact points (k, 3), the pair's index."""

    pair: int
    a: np.ndarray
    b: np.ndarray
    contact_points: np.ndarray
    type: int
    adjusted_type: int


def canonical_rotation(u: np.ndarray) -> np.ndarray:
    """Rotation (rows e1, e2, e3) into Table 3's frame of a dimer with axis u: e1 = u, e3 = unit
    projection of z normal to u (x if u || z), e2 = e3 x u (``packing.perpendicular_frame``)."""
    p1, p2 = perpendicular_frame(u)
    return np.array([u, -p2, p1])


def pose_pair(packing: Packing, contacts: Contacts, k: int) -> PosedPair:
    """Pair ``k`` of ``contacts`` with dimer pair_a as the reference, in its frame (module docs)."""
    A, B = contacts.pair_a[k], contacts.pair_b[k]
    whole = packing.whole_spheres  # dimers whole, then B to A's nearest image
    sa, sb = whole[A], whole[B]
    ca = sa.mean(axis=0)
    sb = sb + minimum_image(sb.mean(axis=0) - ca, packing.box) - (sb.mean(axis=0) - ca)
    R = canonical_rotation(packing.axes[A])
    on = contacts.contact_pair == k
    pi = packing.sphere_positions[contacts.sphere_i[on]]
    pi = ca + minimum_image(pi - ca, packing.box)
    cp = pi + 0.5 * contacts.vector[on]
    return PosedPair(
        pair=int(k),
        a=(sa - ca) @ R.T,
        b=(sb - ca) @ R.T,
        contact_points=(cp - ca) @ R.T,
        type=int(contacts.type[k]),
        adjusted_type=int(contacts.adjusted_type[k]),
    )


def _features(packing: Packing, contacts: Contacts, ks: np.ndarray) -> np.ndarray:
    u = packing.axes
    A, B = contacts.pair_a[ks], contacts.pair_b[ks]
    bond = minimum_image(packing.centres[B] - packing.centres[A], packing.box)
    axial = np.abs(np.einsum("ij,ij->i", bond, u[A]))
    radial = np.linalg.norm(bond - axial[:, None] * u[A], axis=1)
    cos = np.abs(np.einsum("ij,ij->i", u[A], u[B]))
    return np.column_stack([cos, axial, radial])


def bulk_pairs_of_type(analysis: PackingAnalysis, t: int) -> np.ndarray:
    """Indices of the neighbour pairs of contact type ``t`` whose two dimers are both in the bulk."""
    c = analysis.contacts
    return np.flatnonzero((c.type == t) & analysis.bulk[c.pair_a] & analysis.bulk[c.pair_b])


def typical_pair(packing: Packing, contacts: Contacts, candidates: np.ndarray) -> int | None:
    """Index of the most typical pair among ``candidates`` (module docs); None if there are none."""
    ks = np.asarray(candidates)
    if not len(ks):
        return None
    f = _features(packing, contacts, ks)
    scale = f.std(axis=0)
    scale[scale == 0] = 1.0
    d = np.linalg.norm((f - np.median(f, axis=0)) / scale, axis=1)
    return int(ks[np.argmin(d)])


def incidence_of(contacts: Contacts, k: int) -> list[tuple[int, int]]:
    """(sphere index, dimer index) of each incidence of pair ``k``: a sphere touching both spheres of
    the other dimer (a full row or column of its contact matrix)."""
    A, B, m = contacts.pair_a[k], contacts.pair_b[k], contacts.mask[k]
    out = []
    for li, line in enumerate(LINES):
        if (m & line) == line:
            out.append((2 * A + li, B) if li < 2 else (2 * B + li - 2, A))
    return out
