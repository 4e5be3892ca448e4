"""Voronoi cell volumes of points, periodic in x and y, from scipy's Delaunay (qhull).

Method: the cell of p is a union of pyramids with apex p over its facets, and
each facet (dual to a Delaunay edge pq) is fanned from the edge midpoint M over
the Voronoi edges C1-C2 dual to the Delaunay faces around pq. With sigma the
orientation of the face, one face and edge contribute sigma det(C1-M, C2-M, q-p)/12
to both cells p and q: exact in real arithmetic, no loop over cells, and
degenerate (co-spherical, e.g. perfect fcc) faces contribute zero.

Periodicity: images of the points within ``margin`` of the box faces are added
(x and y; z too with ``periodic_z``). z is otherwise open: no container walls are
modelled, since the bulk cells never reach them (mirror images would make qhull
produce degenerate symmetric simplices); cells of the top and floor layers are
reported as inexact and the bulk cut excludes them, so bulk results cannot
depend on how far a container reaches above the pile.

Exactness check: a cell is exact when every Delaunay circumsphere incident to
its point lies inside the region covered by the points (box plus margin); any
point left out lies outside, so it cannot be a Voronoi neighbour. Cells that fail
(the top layer, cells near a z window) are flagged, never silently returned.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.spatial import Delaunay

from .errors import DimervizError

__all__ = ["VoronoiCells", "voronoi_volumes"]


@dataclass(frozen=True)
class VoronoiCells:
    """Per-point cell volumes (d^3) and whether each one is exact (see module docs)."""

    volume: np.ndarray
    exact: np.ndarray
    n_generators: int


def _circumcentres(P: np.ndarray) -> np.ndarray:
    """Circumcentres of tetrahedra P (T, 4, 3).

    A flat tetrahedron (four co-circular, co-planar points, which qhull's
    triangulated output produces for symmetric inputs such as mirror images)
    has no circumcentre; any point on the axis of its circle gives the same
    facet areas (its neighbours' circumcentres lie on that axis too), so it gets
    the circumcentre of its first three vertices.
    """
    a, b, c = P[:, 1] - P[:, 0], P[:, 2] - P[:, 0], P[:, 3] - P[:, 0]
    bc, ca, ab = np.cross(b, c), np.cross(c, a), np.cross(a, b)
    den = 2.0 * np.einsum("ij,ij->i", a, bc)
    num = (np.einsum("ij,ij->i", a, a)[:, None] * bc + np.einsum("ij,ij->i", b, b)[:, None] * ca
           + np.einsum("ij,ij->i", c, c)[:, None] * ab)
    scale = np.maximum.reduce([np.einsum("ij,ij->i", v, v) for v in (a, b, c)]) ** 1.5
    flat = np.abs(den) <= 1e-10 * scale
    out = np.empty((len(P), 3))
    out[~flat] = P[~flat, 0] + num[~flat] / den[~flat, None]
    if flat.any():  # circumcentre of triangle (p0, p1, p2)
        a2, b2 = a[flat], b[flat]
        n = np.cross(a2, b2)
        nn = np.einsum("ij,ij->i", n, n)
        tri = (np.einsum("ij,ij->i", a2, a2)[:, None] * np.cross(b2, n)
               + np.einsum("ij,ij->i", b2, b2)[:, None] * np.cross(n, a2)) / (2 * nn[:, None])
        out[flat] = P[flat, 0] + tri
    return out


def _with_images(points, L, margin):
    """Points plus their periodic images within ``margin`` of the box, along the periodic axes.

    L : (3,) box lengths, inf along a non-periodic axis.
    """
    shifts = [np.array([sx, sy, sz]) for sx in (-1, 0, 1) for sy in (-1, 0, 1) for sz in (-1, 0, 1)
              if any((sx, sy, sz)) and all(np.isfinite(L[i]) or v == 0 for i, v in enumerate((sx, sy, sz)))]
    pts = [points]
    per = np.isfinite(L)
    for sh in shifts:
        shifted = points + np.where(per, sh * np.where(per, L, 0.0), 0.0)
        keep = np.all((shifted[:, per] > -margin) & (shifted[:, per] < L[per] + margin), axis=1)
        pts.append(shifted[keep])
    return np.concatenate(pts)


def voronoi_volumes(points, box, *, periodic_z: float | None = None, zwindow=None,
                    margin: float = 2.0) -> VoronoiCells:
    """Voronoi cell volume of each point, periodic in x and y.

    Parameters
    ----------
    points : (n, 3) positions in d, x and y within [0, Lx) x [0, Ly).
    box : (Lx, Ly) lateral periodic box in d.
    periodic_z : box length in z to make z periodic too (points in [0, Lz)), or None:
        z open, so cells at the top and bottom of the point cloud are unbounded and
        flagged inexact (the bulk cut excludes them).
    zwindow : (zmin, zmax): tessellate only the points in this slab (cells outside
        it get NaN); bulk cells need only their neighbourhood. None: all points.
    margin : thickness (d) of the periodic and mirror image layers.

    Returns
    -------
    VoronoiCells with ``volume`` (n,) (NaN outside ``zwindow``) and ``exact`` (n,) bool.
    """
    points = np.asarray(points, float)
    n = len(points)
    sel = np.arange(n)
    if zwindow is not None:
        sel = np.flatnonzero((points[:, 2] >= zwindow[0]) & (points[:, 2] <= zwindow[1]))
    sub = points[sel]
    if len(sub) < 5:
        raise DimervizError(f"Voronoi needs at least 5 points, got {len(sub)}")
    L = np.array([box[0], box[1], periodic_z if periodic_z is not None else np.inf], float)
    allp = _with_images(sub, L, margin)
    tri = Delaunay(allp, qhull_options="Qbb Qc Qz Q12 Qt")
    S, NB = tri.simplices, tri.neighbors
    C = _circumcentres(allp[S])
    R = np.linalg.norm(C - allp[S[:, 0]], axis=1)

    # region the points cover: lateral box +- margin, z between the covered limits
    lo = np.where(np.isfinite(L), -margin, sub.min(axis=0))
    hi = np.where(np.isfinite(L), L + margin, sub.max(axis=0))
    with np.errstate(invalid="ignore"):
        ok = np.all(C - R[:, None] >= lo, axis=1) & np.all(C + R[:, None] <= hi, axis=1) & np.isfinite(R)

    # each interior face once: (tet t, opposite vertex k) with neighbour u > t
    t, k = np.nonzero(NB > np.arange(len(S))[:, None])
    u = NB[t, k]
    face = S[t][np.arange(4)[None, :] != k[:, None]].reshape(-1, 3)
    s1 = S[t, k]
    s2 = S[u, np.argmax(NB[u] == t[:, None], axis=1)]  # vertex of u opposite the shared face
    C1, C2 = C[t], C[u]
    vol = np.zeros(len(allp))
    for (i, j, r) in ((0, 1, 2), (1, 2, 0), (2, 0, 1)):
        p, q, rr = allp[face[:, i]], allp[face[:, j]], allp[face[:, r]]
        M = 0.5 * (p + q)
        nf = np.cross(q - p, rr - p)
        sigma = np.sign(np.einsum("ij,ij->i", nf, allp[s2] - p))
        sigma = np.where(sigma == 0, -np.sign(np.einsum("ij,ij->i", nf, allp[s1] - p)), sigma)
        dv = sigma * np.einsum("ij,ij->i", np.cross(C1 - M, C2 - M), q - p) / 12.0
        dv = np.nan_to_num(dv)
        vol += np.bincount(face[:, i], dv, len(allp)) + np.bincount(face[:, j], dv, len(allp))

    bad_vertex = np.bincount(S[~ok].ravel(), minlength=len(allp)) > 0
    # hull-adjacent points have missing faces: never exact
    hull = np.zeros(len(allp), bool)
    hull[np.unique(S[(NB == -1).any(axis=1)])] = True
    m = len(sub)
    volume = np.full(n, np.nan)
    exact = np.zeros(n, bool)
    volume[sel] = vol[:m]
    exact[sel] = ~(bad_vertex[:m] | hull[:m])
    return VoronoiCells(volume=volume, exact=exact, n_generators=len(allp))
