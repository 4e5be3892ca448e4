"""What a scene of a packing is made of, without OpenGL: fields, rings, cells, cameras, culling.

``render`` (off-screen images), ``viewer`` (the browser view), ``export`` (VTU files), the
gallery and the bench draw from here; nothing in this module imports VTK or pyvista, so it
runs where no GL is (the tests of the culling maths, say).

- :class:`Scene`: what to draw and how, checked at construction.
- :func:`particle_fields`: the per-dimer fields a scene can colour by (and export writes).
- :func:`cusp_circles`: each dimer's cusp circle as points (docs/metrics.md, "Geometry").
- :func:`dimer_polyhedron`: a dimer's Voronoi cell as one polyhedron, from its sphere cells.
- ``TYPE_COLOURS``, ``CAMERAS``, ``SHOWABLE``: the contact Types' colours, camera presets, parts.
- :func:`project`, :func:`pixel_radius`, :func:`visible_spheres`, :func:`mesh_resolution`:
  the culling maths (which spheres can show a pixel, how fine a glyph must be).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike

from dimerbase.errors import DimervizError

from .analysis import PackingAnalysis
from .packing import Packing, minimum_image, perpendicular_frame
from .voronoi import voronoi_cell_geometry

if TYPE_CHECKING:  # annotations only: this module never imports VTK
    import vtk

    from .voronoi import CellGeometry

__all__ = [
    "Scene",
    "SHOWABLE",
    "CAMERAS",
    "TYPE_COLOURS",
    "CIRCLE_SEGMENTS",
    "particle_fields",
    "cusp_circles",
    "dimer_polyhedron",
    "dimer_cells",
    "bulk_cell_geometry",
    "bulk_cell_polyhedra",
    "project",
    "pixel_radius",
    "visible_spheres",
    "mesh_resolution",
]

TYPE_COLOURS = {1: "#1f77b4", 2: "#ff7f0e", 3: "#2ca02c", 4: "#d62728", 5: "#9467bd"}
# camera presets: (direction from the focal point to the camera, view up)
CAMERAS = {
    "iso": ((1.0, -1.3, 0.9), (0, 0, 1)),
    "front": ((0, -1.0, 0), (0, 0, 1)),
    "side": ((1.0, 0, 0), (0, 0, 1)),
    "top": ((0, 0, 1.0), (0, 1, 0)),
}
SHOWABLE = ("dimers", "contacts", "cusps", "voronoi", "bulk", "floor")
CIRCLE_SEGMENTS = 32


@dataclass(frozen=True)
class Scene:
    """What to draw and how (checked at construction; messages name the valid values).

    show : parts among ``SHOWABLE``.
    color_by : per-dimer field (see :func:`particle_fields` below) or None (one colour).
    slab : (axis, lo, hi), keep dimers whose centre has lo <= coordinate <= hi (d; z above the floor).
    camera : a ``CAMERAS`` preset; ``parallel`` for orthographic projection.
    size : image (width, height) in pixels.
    spheres : "impostor" or "mesh"; resolution : mesh segments (None: from the pixel size).
    cull : drop spheres hidden by others in this view.
    anti_aliasing : "auto" (SSAA for impostors, pyvista's MSAA for meshes), "ssaa", "msaa", "fxaa", "none".
    voronoi_dimers : dimer indices whose Voronoi cells ``voronoi`` draws (None: all bulk).
    """

    show: tuple = ("dimers",)
    color_by: str | None = None
    slab: tuple | None = None
    camera: str = "iso"
    parallel: bool = False
    size: tuple = (1920, 1080)
    spheres: str = "impostor"
    resolution: int | None = None
    cull: bool = True
    voronoi_dimers: tuple | None = None
    cmap: str = "viridis"
    background: str = "white"
    zoom: float = 1.0
    highlight: tuple = field(default_factory=tuple)
    anti_aliasing: str = "auto"

    def __post_init__(self):
        bad = [s for s in self.show if s not in SHOWABLE]
        if bad:
            raise DimervizError(f"cannot show {bad}; choose from {list(SHOWABLE)}")
        if self.camera not in CAMERAS:
            raise DimervizError(f"camera {self.camera!r} is not a preset; choose from {list(CAMERAS)}")
        if self.anti_aliasing not in ("auto", "ssaa", "msaa", "fxaa", "none"):
            raise DimervizError(f"anti_aliasing = {self.anti_aliasing!r}: choose auto, ssaa, msaa, fxaa or none")
        if self.spheres not in ("impostor", "mesh"):
            raise DimervizError(f"spheres = {self.spheres!r}: choose 'impostor' or 'mesh'")
        if len(self.size) != 2 or min(self.size) < 16 or max(self.size) > 16384:
            raise DimervizError(f"image size {self.size} must be two integers in [16, 16384]")
        if not (isinstance(self.zoom, (int, float)) and np.isfinite(self.zoom) and self.zoom > 0):
            raise DimervizError(f"zoom = {self.zoom!r} must be a positive number (1: the packing fills the image)")
        if self.resolution is not None and not 4 <= self.resolution <= 256:
            raise DimervizError(f"resolution {self.resolution} must be in [4, 256] segments")
        if self.slab is not None:
            if len(self.slab) != 3 or self.slab[0] not in ("x", "y", "z") or not self.slab[1] < self.slab[2]:
                raise DimervizError(f"slab {self.slab} must be (axis in x/y/z, lo, hi) with lo < hi")


def particle_fields(packing: Packing, res: PackingAnalysis) -> dict[str, np.ndarray]:
    """The per-dimer arrays every mesh carries (module docs)."""
    c = res.contacts
    f = {
        "body_id": packing.body_id,
        "bulk": res.bulk.astype(np.uint8),
        "z": c.particle_z,
        "z_c": c.particle_zc,
        "z_adjusted": c.particle_z_adjusted,
        "voronoi_volume": res.particle_voronoi_volume,
        "local_phi": res.particle_local_phi,
        "angle_to_gravity": res.particle_angle_to_gravity,
        "cusp_touched": c.particle_cusp_touched.astype(np.uint8),
    }
    for l, bo in res.bond_order.items():
        f[f"q{l}"] = bo.particle_order
        f[f"q{l}bar"] = bo.particle_qbar_tilde
    return f


def cusp_circles(packing: Packing, segments: int = CIRCLE_SEGMENTS) -> np.ndarray:
    """(N, segments, 3) points of each dimer's cusp circle: centre, normal u, radius sqrt(R^2 - (l/2)^2)."""
    e1, e2 = perpendicular_frame(packing.axes)
    r_c = np.sqrt(max(0.25 - (packing.l / 2) ** 2, 0.0))
    t = 2 * np.pi * np.arange(segments) / segments
    c = packing.centres
    return c[:, None, :] + r_c * (np.cos(t)[None, :, None] * e1[:, None, :] + np.sin(t)[None, :, None] * e2[:, None, :])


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


def project(camera: vtk.vtkCamera, points: np.ndarray, size: tuple[int, int]) -> tuple[np.ndarray, np.ndarray]:
    """Pixel coordinates (n, 2) and view depth (n,) of world points under a vtkCamera."""
    w, h = size
    M = np.array(
        [
            [camera.GetCompositeProjectionTransformMatrix(w / h, -1, 1).GetElement(i, j) for j in range(4)]
            for i in range(4)
        ]
    )
    hom = np.column_stack([points, np.ones(len(points))]) @ M.T
    ndc = hom[:, :3] / hom[:, 3:4]
    px = np.column_stack([(ndc[:, 0] + 1) * 0.5 * w, (ndc[:, 1] + 1) * 0.5 * h])
    V = np.array([[camera.GetViewTransformMatrix().GetElement(i, j) for j in range(4)] for i in range(4)])
    depth = -(np.column_stack([points, np.ones(len(points))]) @ V.T)[:, 2]  # distance in front of the camera
    return px, depth


def pixel_radius(
    camera: vtk.vtkCamera, points: np.ndarray, depth: np.ndarray, size: tuple[int, int], radius: float = 0.5
) -> np.ndarray:
    """Projected radius in pixels of spheres of ``radius`` at ``points``."""
    w, h = size
    if camera.GetParallelProjection():
        return np.full(len(points), radius * h / (2 * camera.GetParallelScale()))
    half_angle = np.radians(camera.GetViewAngle() / 2)
    return radius * h / (2 * np.tan(half_angle) * np.maximum(depth, 1e-9))


def visible_spheres(
    px: np.ndarray,
    depth: np.ndarray,
    rpix: np.ndarray,
    size: tuple[int, int],
    cell: float = 4.0,
    radius: float = 0.5,
) -> np.ndarray:
    """(n,) bool: spheres that may show at least one pixel, from a coarse depth buffer.

    A cell of ``cell`` pixels is covered by sphere k if the whole cell lies within
    its disc; sphere k's surface there is no deeper than its centre depth, so
    the cell's occluder depth is the smallest covering centre depth. Sphere j is
    hidden if every cell its disc touches has an occluder nearer than j's front
    (centre depth - radius). Conservative: a sphere is dropped only if none of
    its pixels can be seen (up to the perspective bend of the front surface).
    """
    w, h = size
    nx, ny = int(np.ceil(w / cell)), int(np.ceil(h / cell))
    k = int(np.ceil(rpix.max() / cell)) + 1
    off = np.arange(-k, k + 1)
    ox, oy = np.meshgrid(off, off, indexing="ij")
    ox, oy = ox.ravel(), oy.ravel()
    cx = np.floor(px[:, 0] / cell).astype(np.int64)[:, None] + ox
    cy = np.floor(px[:, 1] / cell).astype(np.int64)[:, None] + oy
    # distance from the sphere centre to the cell's nearest and farthest points
    centre_x, centre_y = (cx + 0.5) * cell, (cy + 0.5) * cell
    dx, dy = np.abs(centre_x - px[:, 0:1]), np.abs(centre_y - px[:, 1:2])
    half = cell / 2
    far = np.hypot(dx + half, dy + half)
    near = np.hypot(np.maximum(dx - half, 0), np.maximum(dy - half, 0))
    inside = (cx >= 0) & (cx < nx) & (cy >= 0) & (cy < ny)
    flat = cx * ny + cy
    covers = inside & (far <= rpix[:, None])
    touches = inside & (near <= rpix[:, None])
    Z = np.full(nx * ny, np.inf)
    sph = np.broadcast_to(np.arange(len(px))[:, None], flat.shape)
    np.minimum.at(Z, flat[covers], np.broadcast_to(depth[:, None], flat.shape)[covers])
    front = depth - radius
    seen = Z[flat[touches]] >= front[sph[touches]]
    return np.bincount(sph[touches], seen, minlength=len(px)) > 0


def mesh_resolution(rpix_max: float, tolerance_px: float = 0.5) -> int:
    """Segments around a sphere glyph so its silhouette is within ``tolerance_px`` of a circle of
    radius ``rpix_max`` pixels: r (1 - cos(pi / n)) <= tolerance; clamped to [6, 64]."""
    if rpix_max <= tolerance_px:
        return 6
    n = np.pi / np.arccos(1.0 - tolerance_px / rpix_max)
    return int(np.clip(np.ceil(n), 6, 64))


def bulk_cell_geometry(packing: Packing, res: PackingAnalysis) -> tuple[dict, np.ndarray]:
    """Voronoi cell geometry of every sphere ({sphere: CellGeometry}) and the bulk dimers that have an exact cell."""
    pos = packing.sphere_positions
    gens = np.vstack([pos, packing.floor_spheres]) if len(packing.floor_spheres) else pos
    geo = voronoi_cell_geometry(gens, packing.box)
    bulk = np.flatnonzero(res.bulk & np.isfinite(res.particle_voronoi_volume))
    if not len(bulk):
        raise DimervizError(f"{packing.source}: no bulk dimer has an exact Voronoi cell to export")
    return geo, bulk


def bulk_cell_polyhedra(
    packing: Packing, res: PackingAnalysis, dimers: ArrayLike | None = None
) -> list[tuple[int, np.ndarray, list[list[int]]]]:
    """Each bulk dimer's Voronoi cell as one polyhedron: (dimer, vertices (k, 3), faces as vertex lists).

    ``dimers``: only these (indices); None: every bulk dimer with an exact cell. The union of the
    dimer's sphere cells is not convex (see ``export.voronoi_grid``): for drawing, not for measuring.
    """
    geo, bulk = bulk_cell_geometry(packing, res)
    if dimers is not None:
        bulk = bulk[np.isin(bulk, np.asarray(dimers, int))]
    s = packing.spheres_per_particle
    out = []
    for i in bulk:  # a loop over the drawn dimers: each cell is a ragged list of faces
        sph = [s * i + k for k in range(s)]
        v, faces = dimer_polyhedron([geo[k] for k in sph], sph, packing.box)
        out.append((int(i), v, faces))
    return out
