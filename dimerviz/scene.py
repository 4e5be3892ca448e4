"""What a scene of a packing is made of: what to draw and how (:class:`Scene`), the parts that can be
shown, the contact Types' colours and the camera presets. No OpenGL here; the geometry a scene
draws lives with what it is of (cusp circles in ``packing``, Voronoi polyhedra in ``voronoi``,
per-particle fields in ``analysis``), the culling maths in ``render``.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from dimerbase.errors import DimervizError

__all__ = ["Scene", "SHOWABLE", "CAMERAS", "TYPE_COLOURS", "CIRCLE_SEGMENTS", "bulk_slab_view"]

TYPE_COLOURS = {1: "#1f77b4", 2: "#ff7f0e", 3: "#2ca02c", 4: "#d62728", 5: "#9467bd"}
# camera presets: (direction from the focal point to the camera, view up)
CAMERAS = {
    "iso": ((1.0, -1.3, 0.9), (0, 0, 1)),
    "front": ((0, -1.0, 0), (0, 0, 1)),
    "side": ((1.0, 0, 0), (0, 0, 1)),
    "top": ((0, 0, 1.0), (0, 1, 0)),
}
SHOWABLE = ("dimers", "contacts", "cusps", "voronoi", "bulk", "floor")
CIRCLE_SEGMENTS = 32  # points of a drawn cusp circle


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


def bulk_slab_view(box_x: float) -> dict:
    """The bulk/boundary view of the demo and the gallery: a 1.5 d slab through the box's middle
    (normal y), seen from the front in parallel projection, bulk dimers coloured apart, nothing culled
    (``render(..., **bulk_slab_view(L))``)."""
    return dict(show=("dimers", "bulk"), color_by="bulk", slab=("y", box_x / 2 - 0.75, box_x / 2 + 0.75),
                camera="front", parallel=True, cull=False)  # fmt: skip
