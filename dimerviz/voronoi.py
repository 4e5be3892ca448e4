"""Voronoi cell volumes of points, periodic in x and y, computed by voro++.

Engine: voro++ (Rycroft 2009), the library behind LAMMPS' ``compute voronoi/atom``
and OVITO's VoronoiAnalysisModifier. The volumes come from dimerviz's own compiled
call (:func:`dimerviz.native.voro_volumes`: voro++ vendored in ``csrc/voro++``, on
threads, without the GIL); the cells' vertices and faces, for drawing and export, from
the compiled core of ``pyvoro2``, which vendors the same voro++: both give the same
volumes bit for bit (tests/test_native.py). We call ``pyvoro2._core.compute_box_standard``
directly instead of ``pyvoro2.compute``: the public function spends most of its time
in pure-Python duplicate scanning and argument validation that this module does itself
with a cKDTree. That is why ``pyproject.toml`` pins pyvoro2 to 0.8.x;
``tests/test_analysis.py`` checks the volumes against LAMMPS to 1e-12. (The first
engine here was scipy's qhull Delaunay with an exact facet decomposition: correct, but
3.7x slower than OVITO because qhull alone costs 0.8 s for 33,000 points.)

Periodicity: voro++'s periodic container in x and y (and z with ``periodic_z``).
Otherwise z is closed by container walls ``wall_gap`` below the lowest and above
the highest point. A wall changes a cell only if it cuts it; such cells are
flagged inexact, never silently returned (see :func:`_touch_open_walls`), so
exact cells are the cells of the point set itself and cannot depend on where
the container ends above the pile.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike
from pyvoro2 import _core as voro
from scipy.spatial import cKDTree

from dimerbase.errors import DimervizError

from . import native
from .packing import Packing, minimum_image

__all__ = [
    "VoronoiCells",
    "voronoi_volumes",
    "voronoi_phi",
    "VoronoiJob",
    "voro_container",
    "CellGeometry",
    "voronoi_cell_geometry",
    "dimer_cells",
    "dimer_polyhedron",
    "bulk_cell_geometry",
    "bulk_cell_polyhedra",
]

# Points per block of voro++'s grid. voro++ advises about 5 for random points; a packing's spheres
# (a dimer's two overlap) run faster with smaller blocks: at 3, 0.94x, 0.92x and 0.82x the time of 5
# for 2,000, 18,000 and 72,000 dimers of alpha 1.4 (medians of 5, 5 and 3; docs/performance.md), the
# volumes the same to 2e-14 relative.
POINTS_PER_BLOCK = 3.0
# pyvoro2's core, which gives the exported cells' shapes, refuses generators closer than 1e-5 (its
# BACKEND_SAFETY_DISTANCE, in d here); the volumes keep to its rule, so that the measured cells are the
# drawn ones. A dimer whose spheres are closer than twice that (alpha < 1.00002) gets the cell of one generator at its
# centre, the limit of the union of its two cells as l -> 0. Measured on the 24,000-sphere paper-scale
# packing made dimers of random axes (bulk, 17,980 dimers): at alpha 1.0001 one generator misses the
# two cells' union by 3.7e-5 at most per dimer (median 6.4e-6) and phi_j by 1e-8 (relative); at
# 1.0005, 1.9e-4 and 5e-8: linear in l, so below 1.00002 under 7.4e-6 per dimer and 2e-9 in phi_j.
# The analysis says when it did this (PackingAnalysis.voronoi_one_generator, analysis.json inputs).
ONE_GENERATOR_BELOW = 2e-5


@dataclass(frozen=True)
class VoronoiCells:
    """Per-point cell volumes and whether each is exact.

    Attributes
    ----------
    volume : (n,) cell volumes (length^3); NaN if voro++ could not build the cell.
    exact : (n,) bool, True where the cell is the Voronoi cell of the (periodic)
        point set, untouched by the container walls.
    container_z : (zlo, zhi) of the container in z; all volumes sum to
        Lx * Ly * (zhi - zlo).
    """

    volume: np.ndarray
    exact: np.ndarray
    container_z: tuple[float, float]


def _touch_open_walls(tree: cKDTree, L: np.ndarray, walls: tuple[float, float], spacing: float) -> np.ndarray:
    """(n,) bool: points whose true Voronoi cell may reach a wall plane z = walls[0] or walls[1].

    If the cell of p reaches a wall at x, p is a nearest point of x. Sample each
    wall on a grid of pitch s with nearest-point distances d_g; any wall point x
    lies within e = s / sqrt(2) of a grid point g, so |g - p| <= d_g + 2 e.
    Every point within that distance of a grid point is flagged: conservative
    (a few cells of the top layer that are in fact closed get flagged too),
    never the other way round.
    """
    s = 0.5 * spacing
    gx = np.arange(0.0, L[0], s)
    gy = np.arange(0.0, L[1], s)
    flagged = np.zeros(tree.n, bool)
    for zw in walls:
        g = np.stack(np.meshgrid(gx, gy, [zw], indexing="ij"), -1).reshape(-1, 3)
        dist, _ = tree.query(g)
        reach = dist + 2 * s / np.sqrt(2) + 1e-9 * spacing
        # every (grid point, point) pair within the largest reach, as arrays; then each grid point's own
        near = cKDTree(g, boxsize=tree.boxsize).sparse_distance_matrix(tree, reach.max(), output_type="ndarray")
        flagged[near["j"][near["v"] <= reach[near["i"]]]] = True
    return flagged


def voro_container(points: np.ndarray, box: ArrayLike, periodic_z: float | None = None, wall_gap: float = 1.0):
    """The container voro++ is given: (points wrapped, L, z_lo, z_hi, blocks).

    ``points`` (n, 3) float array, wrapped in place into [0, Lx) x [0, Ly) (and [0, Lz) with
    ``periodic_z``); ``L`` (Lx, Ly, Lz or inf); z from ``wall_gap`` below the lowest point to as far above
    the highest (0 to Lz if periodic); ``blocks`` the grid of about ``POINTS_PER_BLOCK`` points a block.
    """
    n = len(points)
    L = np.array([box[0], box[1], periodic_z if periodic_z is not None else np.inf], float)
    per = np.isfinite(L)
    points[:, per] = np.mod(points[:, per], L[per])  # x, y (and z if periodic): wrap_xy's rule in 2 or 3 axes
    points[:, per] = np.where(points[:, per] >= L[per], 0.0, points[:, per])  # mod can round up to L
    if periodic_z is None:
        lo, hi = points[:, 2].min() - wall_gap, points[:, 2].max() + wall_gap
    else:
        lo, hi = 0.0, float(periodic_z)
    edge = (POINTS_PER_BLOCK * L[0] * L[1] * (hi - lo) / n) ** (1 / 3)  # blocks of ~POINTS_PER_BLOCK points
    blocks = tuple(max(1, int(round(v / edge))) for v in (L[0], L[1], hi - lo))
    return points, L, lo, hi, blocks


def _checked_container(points, box, periodic_z, wall_gap):
    """Checked, wrapped points and their container: (points, L, lo, hi, blocks, tree, spacing)."""
    points = np.array(points, float)
    if points.ndim != 2 or points.shape[1] != 3 or len(points) < 2:
        raise DimervizError(f"Voronoi needs points of shape (n >= 2, 3), got {points.shape}")
    if not np.isfinite(points).all():
        raise DimervizError(
            f"Voronoi: point {int(np.flatnonzero(~np.isfinite(points).all(axis=1))[0])} "
            "has a NaN or infinite coordinate"
        )
    n = len(points)
    points, L, lo, hi, blocks = voro_container(points, box, periodic_z, wall_gap)
    spacing = (L[0] * L[1] * (hi - lo) / n) ** (1 / 3)

    tree = cKDTree(
        np.column_stack([points[:, :2], points[:, 2] - lo]),
        boxsize=[L[0], L[1], (hi - lo) if periodic_z is not None else 4 * (hi - lo) + 1],
    )
    dup = tree.query_pairs(1e-9 * spacing, output_type="ndarray")
    if len(dup):
        i, j = dup[0]
        raise DimervizError(
            f"Voronoi: points {i} and {j} coincide ({points[i].tolist()}); a packing has no two particles at one place"
        )
    return points, L, lo, hi, blocks, tree, spacing


def voronoi_volumes(
    points: np.ndarray,
    box: ArrayLike,
    *,
    periodic_z: float | None = None,
    wall_gap: float = 1.0,
    threads: int = 1,
    exact_only: bool = False,
) -> VoronoiCells:
    """Voronoi cell volume of each point, periodic in x and y.

    Parameters
    ----------
    points : (n, 3) positions (length units, d in dimerviz); x and y are wrapped
        into [0, Lx) x [0, Ly).
    box : (Lx, Ly) lateral periodic box.
    periodic_z : box length in z to make z periodic too (z wrapped into [0, Lz)),
        or None: z closed by walls ``wall_gap`` beyond the extreme points, and the
        cells those walls cut (the top and bottom layers) flagged inexact.
    wall_gap : distance of the z walls from the extreme points (length units).
    threads : threads computing cells at once (:func:`dimerviz.native.voro_volumes`); the volumes are
        the same bit for bit on any number.
    exact_only : compute only the exact cells; the others' volumes are NaN instead of their cells cut
        by the walls (about a tenth of a packing's cells, its top layer, not computed).

    Returns
    -------
    VoronoiCells
    """
    points, L, lo, hi, blocks, tree, spacing = _checked_container(points, box, periodic_z, wall_gap)
    walls = _touch_open_walls(tree, L, (0.0, hi - lo), spacing) if periodic_z is None else np.zeros(len(points), bool)
    volume = native.voro_volumes(points, L[:2], (lo, hi), blocks, periodic_z=periodic_z is not None,
                                 skip=walls if exact_only else None, threads=threads)  # fmt: skip
    exact = np.isfinite(volume) & ~walls
    return VoronoiCells(volume=volume, exact=exact, container_z=(float(lo), float(hi)))


@dataclass(frozen=True)
class CellGeometry:
    """One Voronoi cell: vertices (k, 3) around the (wrapped) site, faces as vertex-index lists
    (voro++ orders them clockwise seen from outside), the point on the other side of each
    face (negative: a container wall), and the volume."""

    site: np.ndarray
    vertices: np.ndarray
    faces: list
    neighbours: np.ndarray
    volume: float


def voronoi_cell_geometry(points: np.ndarray, box: ArrayLike, *, wall_gap: float = 1.0) -> dict[int, CellGeometry]:
    """Vertices and faces of the Voronoi cells of ``points`` (same container as :func:`voronoi_volumes`).

    For drawing and export: slower than the volumes alone (about 5x), so the
    analysis never calls it. Returns {point index: CellGeometry}.
    """
    points, L, lo, hi, blocks, *_ = _checked_container(points, box, None, wall_gap)
    bounds = [[0.0, float(L[0])], [0.0, float(L[1])], [float(lo), float(hi)]]
    cells = voro.compute_box_standard(
        np.ascontiguousarray(points),
        np.arange(len(points), dtype=np.int32),
        bounds,
        blocks,
        (True, True, False),
        8,
        (True, False, True),
    )
    out = {}
    for c in cells:  # a loop over cells to unpack voro++'s lists (export only)
        out[c["id"]] = CellGeometry(
            site=points[c["id"]],
            vertices=np.asarray(c["vertices"], float),
            faces=[f["vertices"] for f in c["faces"]],
            neighbours=np.array([f["adjacent_cell"] for f in c["faces"]], int),
            volume=float(c["volume"]),
        )
    return out


def dimer_cells(
    cells: Sequence[CellGeometry], s: Sequence[int], box: ArrayLike
) -> tuple[np.ndarray, list[list], list[list]]:
    """One dimer's sphere cells on one periodic image: merged vertices, and faces per sphere cell.

    The second cell is moved to the first one's periodic image and vertices closer
    than 1e-9 d are merged, so the two cells share the points of their common face
    (a conforming mesh: that face is interior to the dimer). Faces turn
    anticlockwise seen from outside (voro++ turns them clockwise). Returns
    (vertices, faces of each sphere cell, partner flags: True for the shared face).
    """
    first = cells[0]
    verts = [first.vertices]
    for cg in cells[1:]:
        d = minimum_image(cg.site - first.site, box) - (cg.site - first.site)
        verts.append(cg.vertices + d)
    v = np.vstack(verts)
    key = np.round(v / 1e-9).astype(np.int64)
    _, first_idx, inv = np.unique(key, axis=0, return_index=True, return_inverse=True)
    inv = inv.ravel()
    per_cell, shared, offset = [], [], 0
    for k, cg in enumerate(cells):
        partners = set(s) - {s[k]}
        per_cell.append([[int(inv[i + offset]) for i in reversed(f)] for f in cg.faces])
        shared.append([nb in partners for nb in cg.neighbours])
        offset += len(cg.vertices)
    return v[first_idx], per_cell, shared


def dimer_polyhedron(cells: Sequence[CellGeometry], s: Sequence[int], box: ArrayLike) -> tuple[np.ndarray, list]:
    """Union of one dimer's sphere cells (vertices, faces): its Voronoi cell as one polyhedron.

    Not convex: VTK's cell size, clip and slice filters assume convex polyhedra and
    get it wrong (+7.6% in volume, median). For drawing its surface and for
    ``voronoi_union.vtu``; ``voronoi.vtu`` holds the convex sphere cells instead.
    """
    v, per_cell, shared = dimer_cells(cells, s, box)
    faces = [f for fs, sh in zip(per_cell, shared) for f, inside in zip(fs, sh) if not inside]
    return v, faces


def bulk_cell_geometry(packing: Packing, exact_bulk: np.ndarray) -> tuple[dict, np.ndarray]:
    """Voronoi cell geometry of every sphere ({sphere: CellGeometry}) and the indices of the dimers of
    ``exact_bulk`` ((N,) bool: the bulk dimers with an exact cell, ``PackingAnalysis.exact_bulk``)."""
    pos = packing.sphere_positions
    gens = np.vstack([pos, packing.floor_spheres]) if len(packing.floor_spheres) else pos
    geo = voronoi_cell_geometry(gens, packing.box)
    bulk = np.flatnonzero(exact_bulk)
    if not len(bulk):
        raise DimervizError(f"{packing.source}: no bulk dimer has an exact Voronoi cell to export")
    return geo, bulk


def bulk_cell_polyhedra(
    packing: Packing, exact_bulk: np.ndarray, dimers: ArrayLike | None = None
) -> list[tuple[int, np.ndarray, list[list[int]]]]:
    """Each bulk dimer's Voronoi cell as one polyhedron: (dimer, vertices (k, 3), faces as vertex lists).

    ``dimers``: only these (indices); None: every bulk dimer with an exact cell. The union of the
    dimer's sphere cells is not convex (see ``export.voronoi_grid``): for drawing, not for measuring.
    """
    geo, bulk = bulk_cell_geometry(packing, exact_bulk)
    if dimers is not None:
        bulk = bulk[np.isin(bulk, np.asarray(dimers, int))]
    s = packing.spheres_per_particle
    out = []
    for i in bulk:  # a loop over the drawn dimers: each cell is a ragged list of faces
        sph = [s * i + k for k in range(s)]
        v, faces = dimer_polyhedron([geo[k] for k in sph], sph, packing.box)
        out.append((int(i), v, faces))
    return out


def _check_bulk(packing: Packing, bulk: np.ndarray) -> None:
    if not bulk.any():
        raise DimervizError(
            f"{packing.source}: no particle is in the bulk; the packing is too shallow for "
            "the floor and top cuts (lower --floor-cut / --top-cut)"
        )


def voronoi_phi(packing: Packing, bulk: np.ndarray, threads: int = 1) -> tuple[np.ndarray, float, np.ndarray]:
    """Per-particle Voronoi volume W_i (d^3, NaN where not exact) and bulk phi_j = N_b V / sum W_i.

    Cells of all sphere centres and rough-floor spheres, periodic in x and y
    (docs/metrics.md, "Packing fraction"); a dimer's cell is the union of its two sphere
    cells, exact for equal spheres. Returns (W, phi_j, per-sphere volumes, NaN where not exact).
    Dimers with l < ONE_GENERATOR_BELOW get one generator at their centre (measured error there).
    ``threads``: voro++'s threads (:func:`voronoi_volumes`), the same numbers on any number.
    """
    one = packing.spheres_per_particle == 2 and packing.l < ONE_GENERATOR_BELOW  # see ONE_GENERATOR_BELOW
    pos = packing.centres if one else packing.sphere_positions
    s = 1 if one else packing.spheres_per_particle
    gens = np.vstack([pos, packing.floor_spheres]) if len(packing.floor_spheres) else pos
    _check_bulk(packing, bulk)
    cells = voronoi_volumes(gens, packing.box, threads=threads, exact_only=True)  # the rest are NaN below
    vol = cells.volume[: len(pos)].reshape(-1, s).sum(axis=1)
    exact = cells.exact[: len(pos)].reshape(-1, s).all(axis=1)
    if not exact[bulk].all():
        k = int(np.flatnonzero(bulk & ~exact)[0])
        raise DimervizError(
            f"{packing.source}: the Voronoi cell of bulk body {packing.body_id[k]} reaches the "
            "top or bottom of the packing; raise --top-cut / --floor-cut"
        )
    W = np.where(exact, vol, np.nan)
    phi = bulk.sum() * packing.volume / W[bulk].sum()
    sphere_volume = np.where(cells.exact[: len(pos)], cells.volume[: len(pos)], np.nan)
    if one:  # each sphere of a dimer of one generator: half its cell
        sphere_volume = np.repeat(sphere_volume / 2, 2)
    return W, float(phi), sphere_volume


class VoronoiJob:
    """:func:`voronoi_phi` of a packing, computed in a thread beside the caller's own work.

    voro++ (:func:`dimerviz.native.voro_volumes`) runs without the GIL, so the cells, the costliest
    step of an analysis (docs/performance.md), are computed while the caller finds the contacts and
    sums the shells. ``threads``: voro++'s threads; None, the cores this process may use (the
    caller's threads share them: on two cores, one voro++ thread instead of two made the
    18,000-dimer analysis about 1.3x slower, 2026-12-24). The numbers are those of :func:`voronoi_phi`.

    ``result()`` waits and returns (W, phi_j, sphere volumes, seconds the computation took); an error
    of the computation (DimervizError) is raised there. A caller that fails before it asks simply
    drops the job: a voro++ call cannot be stopped, and its daemonic thread ends with the process.
    The bulk is checked at construction, as voronoi_phi's first step.
    """

    def __init__(self, packing: Packing, bulk: np.ndarray, threads: int | None = None) -> None:
        from dimerbase.processes import BackgroundCall, usable_cores

        _check_bulk(packing, bulk)
        n = usable_cores() if threads is None else max(1, int(threads))
        self._call = BackgroundCall(voronoi_phi, packing, bulk, n, name="voronoi")

    def result(self) -> tuple[np.ndarray, float, np.ndarray, float]:
        (W, phi, sphere_volume), seconds = self._call.result()
        return W, phi, sphere_volume, seconds
