"""Voronoi cell volumes of points, periodic in x and y, computed by voro++.

Engine: voro++ (Rycroft 2009), the library behind LAMMPS' ``compute voronoi/atom``
and OVITO's VoronoiAnalysisModifier, through the compiled core of ``pyvoro2``.
We call ``pyvoro2._core.compute_box_standard`` directly instead of
``pyvoro2.compute``: the public function spends about 1.4 s of its 1.9 s on
30,000 points in pure-Python duplicate scanning and argument validation that
this module does itself with a cKDTree (the native call takes 0.5 s). That is
why ``pyproject.toml`` pins pyvoro2 to 0.8.x; ``tests/test_analysis.py`` checks
the volumes against LAMMPS to 1e-12. (The first engine here was scipy's qhull
Delaunay with an exact facet decomposition: correct, but 3.7x slower than OVITO
because qhull alone costs 0.8 s for 33,000 points.)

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
# pyvoro2's core refuses generators closer than 1e-5 (its BACKEND_SAFETY_DISTANCE, in d here). A dimer
# whose spheres are closer than twice that (alpha < 1.00002) gets the cell of one generator at its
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
        hits = tree.query_ball_point(g, dist + 2 * s / np.sqrt(2) + 1e-9 * spacing, return_sorted=False)
        idx = np.concatenate([np.asarray(h, int) for h in hits])
        flagged[idx] = True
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


def _voro(points, box, periodic_z, wall_gap, geometry: bool):
    """Run voro++ on checked, wrapped points: (cells, wrapped points, L, lo, hi, tree, spacing)."""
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

    bounds = [[0.0, float(L[0])], [0.0, float(L[1])], [float(lo), float(hi)]]
    cells = voro.compute_box_standard(
        np.ascontiguousarray(points),
        np.arange(n, dtype=np.int32),
        bounds,
        blocks,
        (True, True, periodic_z is not None),
        8,
        (geometry, False, geometry),
    )
    return cells, points, L, lo, hi, tree, spacing


def voronoi_volumes(
    points: np.ndarray, box: ArrayLike, *, periodic_z: float | None = None, wall_gap: float = 1.0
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

    Returns
    -------
    VoronoiCells
    """
    cells, points, L, lo, hi, tree, spacing = _voro(points, box, periodic_z, wall_gap, geometry=False)
    n = len(points)
    volume = np.full(n, np.nan)
    volume[np.fromiter((c["id"] for c in cells), int, len(cells))] = np.fromiter(
        (c["volume"] for c in cells), float, len(cells)
    )
    exact = np.isfinite(volume)
    if periodic_z is None:
        exact &= ~_touch_open_walls(tree, L, (0.0, hi - lo), spacing)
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
    cells, points, *_ = _voro(points, box, None, wall_gap, geometry=True)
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


def voronoi_phi(packing: Packing, bulk: np.ndarray) -> tuple[np.ndarray, float, np.ndarray]:
    """Per-particle Voronoi volume W_i (d^3, NaN where not exact) and bulk phi_j = N_b V / sum W_i.

    Cells of all sphere centres and rough-floor spheres, periodic in x and y
    (docs/metrics.md, "Packing fraction"); a dimer's cell is the union of its two sphere
    cells, exact for equal spheres. Returns (W, phi_j, per-sphere volumes, NaN where not exact).
    Dimers with l < ONE_GENERATOR_BELOW get one generator at their centre (measured error there).
    """
    one = packing.spheres_per_particle == 2 and packing.l < ONE_GENERATOR_BELOW  # see ONE_GENERATOR_BELOW
    pos = packing.centres if one else packing.sphere_positions
    s = 1 if one else packing.spheres_per_particle
    gens = np.vstack([pos, packing.floor_spheres]) if len(packing.floor_spheres) else pos
    _check_bulk(packing, bulk)
    cells = voronoi_volumes(gens, packing.box)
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
    """:func:`voronoi_phi` of a packing, computed beside the caller's own work.

    voro++ (pyvoro2) holds the GIL, so a thread cannot run it beside other Python work; a forked
    child process can, and it is the costliest step of an analysis (docs/performance.md). The child
    runs on Linux where this process may use two cores and runs a single thread (forking a process
    with threads may deadlock the child; on macOS forking after numpy's Accelerate is unsafe);
    otherwise, or where a process cannot start one (a daemonic worker), :func:`voronoi_phi` runs at
    once in this process. Either way the numbers are those of :func:`voronoi_phi`: the child runs
    the same code on the same arrays (inherited, not copied).

    ``result()`` waits and returns (W, phi_j, sphere volumes, seconds the computation took); an error
    of the computation (DimervizError) is raised there. ``cancel()`` ends the child (the caller
    failed before it needed the result). The bulk is checked at construction, as voronoi_phi's
    first step.
    """

    def __init__(self, packing: Packing, bulk: np.ndarray) -> None:
        import multiprocessing as mp
        import sys
        import threading
        import time

        from dimerbase.processes import usable_cores

        _check_bulk(packing, bulk)
        self._proc = self._recv = self._done = None
        if usable_cores() >= 2 and threading.active_count() == 1 and sys.platform.startswith("linux"):
            ctx = mp.get_context("fork")
            self._recv, send = ctx.Pipe(duplex=False)
            try:
                self._proc = ctx.Process(target=_voronoi_child, args=(send, packing, bulk), daemon=True)
                self._proc.start()
            except (AssertionError, OSError):  # a daemonic process may not start one; or no process left
                self._proc = None
                self._recv.close()
            send.close()
        if self._proc is None:
            t0 = time.perf_counter()
            self._done = (*voronoi_phi(packing, bulk), time.perf_counter() - t0)

    @property
    def beside(self) -> bool:
        """Whether the cells are computed in a child process (one core taken), not in this one."""
        return self._proc is not None

    def result(self) -> tuple[np.ndarray, float, np.ndarray, float]:
        if self._done is None:
            try:
                ok, value = self._recv.recv()
            except EOFError:
                raise DimervizError("the Voronoi step's process ended without a result (killed?); rerun") from None
            finally:
                self._recv.close()
                self._proc.join()
            if not ok:
                raise value
            self._done = value
        return self._done

    def cancel(self) -> None:
        if self._proc is not None and self._done is None:
            self._proc.terminate()
            self._proc.join()
            self._recv.close()
            self._done = ()


def _voronoi_child(send, packing: Packing, bulk: np.ndarray) -> None:
    """VoronoiJob's child: voronoi_phi, sent back with its time, or the error it raised. Ctrl-C and
    kill are the parent's to handle: it ends this daemonic child when it exits."""
    import signal
    import time

    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGTERM, signal.SIG_DFL)
    try:
        t0 = time.perf_counter()
        out = (True, (*voronoi_phi(packing, bulk), time.perf_counter() - t0))
    except Exception as e:  # sent back whole where it pickles (DimervizError does), else as its message
        out = (False, e if isinstance(e, DimervizError) else DimervizError(f"Voronoi: {type(e).__name__}: {e}"))
    send.send(out)
    send.close()
