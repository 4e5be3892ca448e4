"""Off-screen rendering of packings (``dimerviz render``), through pyvista/VTK, no X server.

What is drawn is what the scene needs, in as few actors as possible:

- Spheres (the dimers) as one actor. ``spheres="impostor"`` (default) draws each
  sphere as a ray-cast impostor (VTK's vtkOpenGLSphereMapper: one point per
  sphere, exact silhouette and per-pixel depth, so overlapping spheres of a
  dimer intersect correctly). ``spheres="mesh"`` draws one merged triangle mesh
  of sphere glyphs whose tessellation follows the projected size in pixels
  (:func:`mesh_resolution`); ``resolution=`` fixes it.
- Culling (``cull=True``): spheres that the others hide in this view are not
  drawn (:func:`visible_spheres`, conservative: it never drops a sphere any of
  whose pixels could be seen).
- Contacts as lines coloured by pair type 1-5, cusp circles as rings, Voronoi
  cells of chosen dimers as translucent polyhedra, the bulk region as a box.

``bench/run.py --only render`` measures each choice against a finely
tessellated unculled reference (foreground PSNR, time).

The scene builder: :func:`set_camera`, :func:`add_spheres`, :func:`add_contacts`,
:func:`add_cusp_rings`, :func:`add_scalar_bar` add one part each to a pyvista plotter;
:func:`render` composes them into an image, ``dimerviz.viewer`` into a live view, from
the GL-free contents of ``dimerviz.scene``.

Off-screen: when no DISPLAY is set, VTK is told to use its EGL window (Mesa's
llvmpipe here) before the first plotter is made (:func:`plotter`), so no X connection is tried.
"""

from __future__ import annotations

import os
from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike

from dimerbase.errors import DimervizError

from .analysis import particle_fields
from .images import write_image
from .packing import Packing, cusp_circles
from .scene import CAMERAS, TYPE_COLOURS, Scene
from .voronoi import bulk_cell_polyhedra

if TYPE_CHECKING:  # annotations only: pyvista (and VTK) are imported where drawing happens
    import pyvista as pv
    import vtk

    from .analysis import PackingAnalysis
    from .configurations import PosedPair

__all__ = [
    "render",
    "render_figure",
    "render_pair",
    "plotter",
    "set_camera",
    "add_spheres",
    "add_contacts",
    "add_cusp_rings",
    "add_scalar_bar",
    "project",
    "pixel_radius",
    "visible_spheres",
    "mesh_resolution",
]


def _pv():
    if not os.environ.get("DISPLAY"):  # before VTK makes its first window: EGL, no X connection
        os.environ.setdefault("VTK_DEFAULT_OPENGL_WINDOW", "vtkEGLRenderWindow")
    import pyvista as pv

    return pv


def plotter(size: tuple[int, int], **kw) -> pv.Plotter:
    """An off-screen pyvista plotter of ``size`` (w, h) pixels (EGL when there is no display)."""
    return _pv().Plotter(off_screen=True, window_size=list(size), **kw)


def _merged_spheres(centres: np.ndarray, resolution: int, scalars=None):
    """One PolyData of sphere glyphs at ``centres`` (radius 0.5), tiled with numpy.

    float32 points and normals and 32-bit cell arrays (when they fit): a 48 x 48
    tessellation of 30,000 spheres is 130 million triangles, about 4 GB this way
    against 15 GB with pyvista's default 64-bit arrays.
    """
    import vtk
    from vtk.util.numpy_support import numpy_to_vtk

    pv = _pv()
    s = pv.Sphere(radius=0.5, theta_resolution=resolution, phi_resolution=resolution).triangulate()
    v = np.asarray(s.points, np.float32)
    tri = np.asarray(s.faces).reshape(-1, 4)[:, 1:]
    n, nv = len(centres), len(v)
    idx = np.int32 if n * nv < 2**31 else np.int64
    pts = (np.asarray(centres, np.float32)[:, None, :] + v[None]).reshape(-1, 3)
    conn = (tri[None].astype(idx) + (nv * np.arange(n, dtype=idx))[:, None, None]).reshape(-1)
    offsets = np.arange(0, len(conn) + 1, 3, dtype=idx)
    cells = vtk.vtkCellArray()
    cells.SetData(numpy_to_vtk(offsets, deep=True), numpy_to_vtk(conn, deep=True))
    mesh = pv.PolyData()  # (PolyData(points) would add a vertex cell per point)
    mesh.points = pts
    mesh.SetPolys(cells)
    mesh.point_data["Normals"] = np.tile(np.asarray(s.point_normals, np.float32), (n, 1))
    mesh.point_data.active_normals_name = "Normals"
    if scalars is not None:
        mesh.point_data["scalars"] = np.repeat(np.asarray(scalars, np.float32), nv)
    return mesh


def set_camera(
    pl: pv.Plotter,
    direction: ArrayLike,
    up: ArrayLike,
    bounds: ArrayLike,
    size: tuple[int, int],
    zoom: float = 1.0,
    parallel: bool = False,
) -> None:
    """Look along -``direction`` at the bounding box so that it fills the image."""
    lo, hi = np.array(bounds[0::2]), np.array(bounds[1::2])
    focus = 0.5 * (lo + hi)
    d = np.asarray(direction, float)
    d /= np.linalg.norm(d)
    upv = np.asarray(up, float)
    right = np.cross(d, upv)
    right /= np.linalg.norm(right)
    upv = np.cross(right, d)
    corners = np.array([[x, y, z] for x in (lo[0], hi[0]) for y in (lo[1], hi[1]) for z in (lo[2], hi[2])]) - focus
    hx, hy, hz = (np.abs(corners @ right).max(), np.abs(corners @ upv).max(), np.abs(corners @ d).max())
    aspect = size[0] / size[1]
    half = 1.04 * max(hy, hx / aspect) / zoom  # half the visible height at the focal plane
    pl.camera.focal_point = focus
    pl.camera.up = upv
    pl.camera.view_angle = 30.0
    pl.camera.position = focus + (half / np.tan(np.radians(15.0)) + hz) * d
    if parallel:
        pl.camera.enable_parallel_projection()
        pl.camera.parallel_scale = half
    pl.renderer.ResetCameraClippingRange()


def render(
    packing: Packing,
    analysis: PackingAnalysis | None = None,
    path: Path | str | None = None,
    scene: Scene | None = None,
    **kw,
) -> np.ndarray:
    """Render ``packing`` off-screen; write a PNG to ``path`` (atomically) if given; return the image.

    ``scene`` or keyword arguments of :class:`Scene`. ``analysis`` (a PackingAnalysis)
    is needed for colouring by a field, contacts, cusps, Voronoi cells and the bulk box.
    Returns the (H, W, 3) uint8 image.
    """
    pv = _pv()
    scene = scene or Scene(**kw)
    needs = {"contacts", "cusps", "voronoi", "bulk"} & set(scene.show)
    if (needs or scene.color_by) and analysis is None:
        raise DimervizError(
            f"showing {sorted(needs) or ['colour by ' + str(scene.color_by)]} needs the analysis "
            "of the packing: pass analysis=analyze(packing)"
        )
    s = packing.spheres_per_particle
    keep = np.ones(packing.n, bool)
    z0 = packing.floor_z
    if scene.slab is not None:
        ax = "xyz".index(scene.slab[0])
        c = packing.centres[:, ax] - (z0 if ax == 2 else 0.0)
        keep = (c >= scene.slab[1]) & (c <= scene.slab[2])
        if not keep.any():
            raise DimervizError(f"slab {scene.slab} holds no dimer")
    whole = packing.whole_spheres  # dimers drawn whole, across the periodic boundary
    sel = np.flatnonzero(keep)
    centres = whole[sel].reshape(-1, 3)
    scalars = None
    if scene.color_by:
        fields = particle_fields(packing, analysis)
        if scene.color_by not in fields:
            raise DimervizError(f"cannot colour by {scene.color_by!r}; fields are {sorted(fields)}")
        scalars = np.repeat(np.asarray(fields[scene.color_by], float)[sel], s)

    pl = plotter(scene.size)
    pl.set_background(scene.background)
    aa = scene.anti_aliasing
    if aa == "auto":  # MSAA cannot smooth impostor silhouettes (one fragment a pixel); SSAA can
        aa = "ssaa" if scene.spheres == "impostor" else "msaa"
    if aa == "none":
        pl.disable_anti_aliasing()
    elif aa != "msaa":
        pl.enable_anti_aliasing(aa)
    cells = _voronoi_surface(packing, analysis, scene) if "voronoi" in scene.show else None
    los, his = [], []
    if set(scene.show) - {"voronoi"}:
        los.append(centres.min(axis=0) - 0.5)
        his.append(centres.max(axis=0) + 0.5)
    if cells is not None and cells.n_points:
        los.append(np.array(cells.bounds[0::2]))
        his.append(np.array(cells.bounds[1::2]))
    if not los:
        raise DimervizError("nothing to draw: the chosen Voronoi cells are not bulk cells")
    lo, hi = np.min(los, axis=0), np.max(his, axis=0)
    set_camera(
        pl, *CAMERAS[scene.camera], [lo[0], hi[0], lo[1], hi[1], lo[2], hi[2]], scene.size, scene.zoom, scene.parallel
    )
    px, depth = project(pl.camera, centres, scene.size)
    rpix = pixel_radius(pl.camera, centres, depth, scene.size)
    if "dimers" in scene.show:
        vis = visible_spheres(px, depth, rpix, scene.size) if scene.cull else np.ones(len(centres), bool)
        if len(scene.highlight):
            hl = np.isin(np.repeat(sel, s), np.asarray(scene.highlight))
        else:
            hl = np.zeros(len(centres), bool)
        clim = None if scalars is None else [np.nanmin(scalars), np.nanmax(scalars)]
        for part, colour in ((vis & ~hl, "tan"), (vis & hl, "crimson")):
            if not part.any():
                continue
            sc = None if scalars is None or colour == "crimson" else scalars[part]
            add_spheres(
                pl,
                centres[part],
                sc,
                scene,
                colour,
                clim,
                mesh_resolution(rpix[part].max()) if scene.resolution is None else scene.resolution,
            )
        if scalars is not None:
            add_scalar_bar(pl, scene, clim)
    if "floor" in scene.show and len(packing.floor_spheres):
        add_spheres(pl, packing.floor_spheres, None, scene, "lightgray", None, 12)
    if "contacts" in scene.show:
        add_contacts(pl, packing, analysis, keep, whole)
    if "cusps" in scene.show and s == 2:
        add_cusp_rings(pl, packing, sel, whole)
    if cells is not None and cells.n_points:
        pl.add_mesh(cells, color="steelblue", opacity=0.35, show_edges=True, edge_color="navy")
    if "bulk" in scene.show:
        zb = packing.spheres[analysis.bulk][..., 2]
        box = pv.Box([0, packing.box[0], 0, packing.box[1], zb.min(), zb.max()])
        pl.add_mesh(box, style="wireframe", color="black", line_width=2)
    img = pl.screenshot(return_img=True)
    pl.close()
    if path is not None:
        write_image(Path(path), img)
    return img


def add_scalar_bar(pl: pv.Plotter, scene: Scene, clim: tuple[float, float]) -> vtk.vtkScalarBarActor:
    import vtk

    pv = _pv()
    lut = pv.LookupTable(cmap=scene.cmap)
    lut.scalar_range = clim
    bar = vtk.vtkScalarBarActor()
    bar.SetLookupTable(lut)
    bar.SetTitle(scene.color_by)
    bar.SetNumberOfLabels(5)
    # the title sits above the bar, clear of the top label, and may be wider than the bar: the
    # actor is sized for it ("angle to g / deg" was clipped to its first letters)
    bar.SetVerticalTitleSeparation(max(4, int(0.015 * scene.size[1])))
    bar.SetBarRatio(0.25)
    bar.SetMaximumWidthInPixels(int(0.16 * scene.size[0]))
    bar.SetMaximumHeightInPixels(int(0.6 * scene.size[1]))
    bar.SetPosition(0.82, 0.2)
    bar.SetWidth(0.16)
    bar.UnconstrainedFontSizeOn()
    for tp, size in ((bar.GetTitleTextProperty(), 0.022), (bar.GetLabelTextProperty(), 0.018)):
        tp.SetColor(0, 0, 0)
        tp.ShadowOff()
        tp.ItalicOff()
        tp.SetFontSize(max(10, int(size * scene.size[1])))
    pl.add_actor(bar, reset_camera=False)
    return bar


def add_spheres(
    pl: pv.Plotter,
    centres: np.ndarray,
    scalars: np.ndarray | None,
    scene: Scene,
    colour: str,
    clim: tuple[float, float] | None,
    resolution: int,
) -> vtk.vtkActor:
    pv = _pv()
    if scene.spheres == "mesh":
        mesh = _merged_spheres(centres, resolution, scalars)
        kw = (
            dict(scalars="scalars", cmap=scene.cmap, clim=clim, show_scalar_bar=False)
            if scalars is not None
            else dict(color=colour)
        )
        return pl.add_mesh(mesh, smooth_shading=True, **kw)
    import vtk

    poly = pv.PolyData(np.asarray(centres, float))
    mapper = vtk.vtkOpenGLSphereMapper()
    mapper.SetInputData(poly)
    mapper.SetRadius(0.5)
    actor = vtk.vtkActor()
    actor.SetMapper(mapper)
    if scalars is not None:
        poly.point_data["scalars"] = scalars
        lut = pv.LookupTable(cmap=scene.cmap)
        lut.scalar_range = clim
        mapper.SetLookupTable(lut)
        mapper.SetScalarModeToUsePointFieldData()
        mapper.SelectColorArray("scalars")
        mapper.SetScalarRange(*clim)
        mapper.ScalarVisibilityOn()
    else:
        mapper.ScalarVisibilityOff()
        actor.GetProperty().SetColor(pv.Color(colour).float_rgb)
    pl.add_actor(actor, reset_camera=False)
    return actor


def add_cusp_rings(pl: pv.Plotter, packing: Packing, sel: np.ndarray, whole: np.ndarray) -> pv.Actor:
    """Cusp circles of dimers ``sel`` as closed black lines, around the dimers as drawn (``whole``)."""
    pv = _pv()
    ring = cusp_circles(packing)[sel]
    ring = whole[sel].mean(axis=1)[:, None, :] + (ring - ring.mean(axis=1, keepdims=True))
    n, k = ring.shape[:2]
    lines = np.column_stack([np.full(n, k + 1), np.arange(n * k).reshape(n, k), np.arange(n) * k]).ravel()
    return pl.add_mesh(pv.PolyData(ring.reshape(-1, 3), lines=lines), color="black", line_width=2, render=False)


def add_contacts(
    pl: pv.Plotter, packing: Packing, analysis: PackingAnalysis, keep: np.ndarray, whole: np.ndarray
) -> vtk.vtkActor | None:
    """Contact lines between sphere centres, from the drawn (unwrapped) sphere to its partner's nearest image."""
    pv = _pv()
    c = analysis.contacts
    s = packing.spheres_per_particle
    on = keep[c.sphere_i // s] | keep[c.sphere_j // s]
    a = whole.reshape(-1, 3)[c.sphere_i[on]]
    b = a + c.vector[on]
    t = c.type[c.contact_pair[on]]
    m = len(a)
    if not m:
        return None
    pts = np.empty((2 * m, 3))
    pts[0::2], pts[1::2] = a, b
    lines = np.column_stack([np.full(m, 2), 2 * np.arange(m), 2 * np.arange(m) + 1]).ravel()
    poly = pv.PolyData(pts, lines=lines)
    lut = np.array([pv.Color(TYPE_COLOURS[k]).int_rgb for k in range(1, 6)], np.uint8)  # Type k -> row k - 1
    poly.cell_data["rgb"] = lut[np.asarray(t, int) - 1]
    actor = pl.add_mesh(poly, scalars="rgb", rgb=True, line_width=3, render=False)
    present = sorted(set(int(k) for k in np.unique(t)))
    pl.add_legend(
        [[f"Type {k}", TYPE_COLOURS[k]] for k in present],
        bcolor="white",
        border=True,
        loc="upper left",
        size=(0.14, 0.04 * len(present)),
        face="line",
    )
    return actor


def _voronoi_surface(packing, analysis, scene):
    """Surfaces of the chosen bulk dimers' Voronoi cells (all bulk cells if none chosen)."""
    pv = _pv()
    cells = bulk_cell_polyhedra(packing, analysis.exact_bulk, scene.voronoi_dimers)
    if not cells:
        return pv.PolyData()
    offsets = np.cumsum([0] + [len(v) for _, v, _ in cells[:-1]])
    faces = [[len(f), *(np.asarray(f) + o)] for (_, _, fs), o in zip(cells, offsets) for f in fs]
    return pv.PolyData(np.vstack([v for _, v, _ in cells]), faces=np.concatenate(faces))


def render_figure(
    spheres: Sequence[tuple] = (),
    markers: Sequence[tuple] = (),
    rings: Sequence[tuple] = (),
    size: tuple[int, int] = (480, 480),
    view: ArrayLike = (0.35, -1.0, 0.45),
    up: ArrayLike = (0, 0, 1),
    path: Path | str | None = None,
    parallel: bool = True,
    zoom: float = 1.0,
    bounds: ArrayLike | None = None,
) -> np.ndarray:
    """A small explanatory scene (gallery figures): a few spheres, marker points and rings.

    spheres : [(centres (k, 3), colour, opacity)], radius 0.5 d, smooth 48-segment meshes
        (a handful of spheres: quality over speed).
    markers : [(points (k, 3), colour, radius)].
    rings : [(closed polyline points (k, 3), colour, line width)].
    view, up : camera direction (from the focus towards the camera) and view up.
    bounds : (xmin, xmax, ymin, ymax, zmin, zmax) to frame (default: the spheres), e.g. to draw
        several figures at one scale.
    """
    pv = _pv()
    pl = plotter(size)
    pl.set_background("white")
    pl.enable_anti_aliasing("ssaa")  # depth peeling under pyvista's default MSAA draws nothing on llvmpipe
    pl.enable_depth_peeling()
    allp = [np.asarray(c, float).reshape(-1, 3) for c, _, _ in spheres]
    for c, colour, opacity in spheres:
        pl.add_mesh(
            _merged_spheres(np.asarray(c, float).reshape(-1, 3), 48),
            color=colour,
            opacity=opacity,
            smooth_shading=True,
            specular=0.3,
        )
    for p, colour, r in markers:
        p = np.asarray(p, float).reshape(-1, 3)
        if len(p):
            m = _merged_spheres(p / (2 * r), 16)  # unit-diameter glyphs, then scaled to radius r
            m.points = m.points * (2 * r)
            pl.add_mesh(m, color=colour, smooth_shading=True)
    for p, colour, width in rings:
        p = np.asarray(p, float)
        k = len(p)
        pl.add_mesh(pv.PolyData(p, lines=np.r_[k + 1, np.arange(k), 0]), color=colour, line_width=width)
    if bounds is None:
        pts = np.vstack(allp) if allp else np.zeros((1, 3))
        lo, hi = pts.min(axis=0) - 0.55, pts.max(axis=0) + 0.55
        bounds = [lo[0], hi[0], lo[1], hi[1], lo[2], hi[2]]
    set_camera(pl, view, up, list(bounds), size, zoom, parallel)
    img = pl.screenshot(return_img=True)
    pl.close()
    if path is not None:
        write_image(Path(path), img)
    return img


def render_pair(
    posed: PosedPair,
    size: tuple[int, int] = (360, 360),
    rings: Sequence[tuple] = (),
    extra_spheres: Sequence[tuple] = (),
) -> np.ndarray:
    """A posed neighbour pair (:func:`dimerviz.configurations.pose_pair`): reference dimer tan,
    neighbour blue, both translucent so the contact points (black dots) show."""
    return render_figure(
        spheres=[(posed.a, "tan", 0.55), (posed.b, "steelblue", 0.55), *extra_spheres],
        markers=[(posed.contact_points, "black", 0.07)],
        rings=rings,
        size=size,
    )


# ---------------------------------------------------------------- culling maths (numpy only)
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
