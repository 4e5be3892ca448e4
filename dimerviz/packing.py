"""The data model: one poured packing of dimers (or spheres at alpha = 1).

Spheres are stored per particle, ``spheres[i, k]`` is sphere k of particle i
(k = 0, 1 for dimers; k = 0 at alpha = 1), so every kernel works on plain
arrays. Lateral directions x, y are periodic with box (Lx, Ly); z is bounded by
the floor plane ``floor_z`` (docs/metrics.md, "Box and bulk").
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike

from dimerbase.errors import DimervizError
from dimerbase.geometry import dimer_volume

__all__ = [
    "Packing",
    "distance_tolerance",
    "intra_dimer_distances",
    "check_array",
    "minimum_image",
    "wrap_xy",
    "perpendicular_frame",
    "cusp_circles",
    "bulk_mask",
]


def distance_tolerance(l: float, tol: float) -> float:
    """Allowed |intra-dimer distance - l| in d: the source's ``tol`` plus 1e-9 l of rounding."""
    return tol + 1e-9 * l


def intra_dimer_distances(spheres: np.ndarray, box_xy: ArrayLike) -> np.ndarray:
    """(N,) distance between the two spheres of each dimer (N, 2, 3), minimum image in x and y (d)."""
    return np.linalg.norm(minimum_image(spheres[:, 1] - spheres[:, 0], box_xy), axis=1)


def check_array(name: str, a: ArrayLike, shape: tuple, dtype: type = np.float64) -> np.ndarray:
    """Return ``a`` as a contiguous array of ``dtype``; -1 in ``shape`` matches any length.

    Raises DimervizError naming the shape it got and the shape it wanted.
    """
    arr = np.ascontiguousarray(a, dtype=dtype)
    ok = arr.ndim == len(shape) and all(w in (-1, g) for w, g in zip(shape, arr.shape))
    if not ok:
        want = "(" + ", ".join("N" if w == -1 else str(w) for w in shape) + ")"
        raise DimervizError(f"{name} has shape {arr.shape}, expected {want}")
    return arr


def wrap_xy(points: np.ndarray, box_xy: ArrayLike) -> np.ndarray:
    """A copy of ``points`` (..., 3) with x and y wrapped into the periodic box [0, L) (z unchanged)."""
    out = np.array(points, dtype=float, copy=True)
    L = np.asarray(box_xy, dtype=float)
    out[..., :2] = np.mod(out[..., :2], L)
    out[..., :2] = np.where(out[..., :2] >= L, 0.0, out[..., :2])  # mod of a tiny negative rounds up to L
    return out


def perpendicular_frame(axes: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Unit vectors (e1, e2) normal to each unit axis u ((N, 3) or (3,)), with (e1, e2, u) right-handed.

    e1 is the unit projection of the global z axis on the plane normal to u (of x where u is
    parallel to z), e2 = u x e1: the frame of the bond angles (paper, Fig. 13), the canonical
    configurations and the cusp circles.
    """
    u = np.asarray(axes, dtype=float)
    single = u.ndim == 1
    u = np.atleast_2d(u)
    e1 = np.array([0.0, 0.0, 1.0]) - u[:, 2:3] * u
    along_z = np.linalg.norm(e1, axis=1) < 1e-12
    e1[along_z] = np.array([1.0, 0.0, 0.0]) - u[along_z, 0:1] * u[along_z]
    e1 /= np.linalg.norm(e1, axis=1, keepdims=True)
    e2 = np.cross(u, e1)
    return (e1[0], e2[0]) if single else (e1, e2)


def minimum_image(vec: np.ndarray, box_xy: ArrayLike) -> np.ndarray:
    """Apply the minimum-image convention in x and y to difference vectors (..., 3)."""
    out = np.array(vec, dtype=float, copy=True)
    L = np.asarray(box_xy, dtype=float)
    out[..., :2] -= L * np.round(out[..., :2] / L)
    return out


@dataclass(frozen=True)
class Packing:
    """A packing of N particles of aspect ratio alpha.

    Attributes
    ----------
    spheres : (N, s, 3) float64
        Sphere centres in d, s = 2 for dimers, 1 at alpha = 1; x, y wrapped into the box.
    alpha : float
        Aspect ratio 1 + l/d.
    box : (2,) float64
        Lateral box (Lx, Ly) in d, periodic.
    body_id : (N,) int64
        The source's id of each particle (LAMMPS mol, or atom id for spheres).
    floor_z : float
        Height of the floor plane (d).
    floor_rule : str
        How ``floor_z`` was chosen, for messages and analysis.json: "the pour's wall" (a run
        directory), "the lowest sphere's bottom" (any other file), "--floor-z" (the caller's),
        "given" (built in memory).
    quaternion_axes : (N, 3) float64 or None
        Long axes from the rigid-body orientation where the source had it.
    floor_spheres : (K, 3) float64
        Frozen rough-floor spheres, kept apart (not particles).
    source : str
        Where the packing came from, for messages.
    distance_tolerance : float
        Allowed |intra-dimer distance - l| in d (coarser only for low-precision input).
    source_state : dict
        What the source says of itself. For a run directory: ``finished`` (run.json
        exists), ``settled``, ``resumed``, ``resume_exact`` (None where unknown); empty
        for a plain file, which says nothing.
    """

    spheres: np.ndarray
    alpha: float
    box: np.ndarray
    body_id: np.ndarray
    floor_z: float = 0.0
    floor_rule: str = "given"
    quaternion_axes: np.ndarray | None = None
    floor_spheres: np.ndarray = field(default_factory=lambda: np.empty((0, 3)))
    source: str = "<memory>"
    distance_tolerance: float = 1e-6
    source_state: dict = field(default_factory=dict)

    def __post_init__(self):
        self.validate()

    def validate(self) -> None:
        """Fix dtypes and shapes; raise DimervizError naming the offending body."""

        def set_(k, v):
            return object.__setattr__(self, k, v)

        if not (isinstance(self.alpha, (int, float, np.floating)) and 1.0 <= float(self.alpha) <= 2.0):
            raise DimervizError(f"{self.source}: alpha = {self.alpha!r} is outside [1, 2]")
        set_("alpha", float(self.alpha))
        s = 1 if self.alpha == 1.0 else 2
        sp = check_array("spheres", self.spheres, (-1, s, 3))
        box = check_array("box", self.box, (2,))
        if not np.all(np.isfinite(box)) or np.any(box <= 0):
            raise DimervizError(f"{self.source}: box {box} must be positive and finite")
        bid = check_array("body_id", self.body_id, (sp.shape[0],), np.int64)
        bad = ~np.isfinite(sp).all(axis=(1, 2))
        if bad.any():
            raise DimervizError(f"{self.source}: body {bid[bad.argmax()]} has NaN or infinite coordinates")
        set_("spheres", wrap_xy(sp, box))
        set_("box", box)
        set_("body_id", bid)
        set_("floor_spheres", check_array("floor_spheres", self.floor_spheres, (-1, 3)))
        if self.quaternion_axes is not None:
            set_("quaternion_axes", check_array("quaternion_axes", self.quaternion_axes, (sp.shape[0], 3)))
        if s == 2:
            l = self.alpha - 1.0
            sep = intra_dimer_distances(sp, box)
            tol = distance_tolerance(l, self.distance_tolerance)
            off = np.abs(sep - l) > tol
            if off.any():
                i = off.argmax()
                raise DimervizError(
                    f"{self.source}: body {bid[i]} has intra-dimer distance {sep[i]:.9g} d, but alpha = "
                    f"{self.alpha:g} means l = {l:.9g} d (tolerance {tol:.1e}); give the right alpha or fix the file"
                )
        if len(np.unique(bid)) != len(bid):
            raise DimervizError(f"{self.source}: body ids are not unique")

    # -- derived geometry ------------------------------------------------------
    @property
    def n(self) -> int:
        return self.spheres.shape[0]

    @property
    def spheres_per_particle(self) -> int:
        return self.spheres.shape[1]

    @property
    def l(self) -> float:
        return self.alpha - 1.0

    @property
    def sphere_positions(self) -> np.ndarray:
        """(N*s, 3) all sphere centres; sphere k belongs to particle k // s."""
        return self.spheres.reshape(-1, 3)

    @property
    def centres(self) -> np.ndarray:
        """(N, 3) particle centres (midpoint of the two spheres), wrapped into the box."""
        if self.spheres_per_particle == 1:
            return self.spheres[:, 0].copy()
        return wrap_xy(
            self.spheres[:, 0] + 0.5 * minimum_image(self.spheres[:, 1] - self.spheres[:, 0], self.box), self.box
        )

    @property
    def whole_spheres(self) -> np.ndarray:
        """(N, s, 3) sphere centres with each dimer drawn whole: its second sphere at the nearest
        periodic image of its first (the first stays wrapped into the box)."""
        whole = self.spheres.copy()
        if self.spheres_per_particle == 2:
            whole[:, 1] = whole[:, 0] + minimum_image(whole[:, 1] - whole[:, 0], self.box)
        return whole

    @property
    def axes(self) -> np.ndarray:
        """(N, 3) unit long axes u (sphere 0 -> sphere 1); NaN at alpha = 1 (undefined).

        Taken from the rigid-body orientation where the source had it (exact as
        l -> 0), else from the sphere positions.
        """
        if self.spheres_per_particle == 1:
            return np.full((self.n, 3), np.nan)
        if self.quaternion_axes is not None:
            return self.quaternion_axes
        d = minimum_image(self.spheres[:, 1] - self.spheres[:, 0], self.box)
        return d / np.linalg.norm(d, axis=1, keepdims=True)

    @property
    def volume(self) -> float:
        """Particle volume V(alpha) in d^3."""
        return float(dimer_volume(self.alpha))

    def replace(self, **kw) -> Packing:
        return dataclasses.replace(self, **kw)


def cusp_circles(packing: Packing, segments: int = 32) -> np.ndarray:
    """(N, segments, 3) points of each dimer's cusp circle: centre, normal u, radius sqrt(R^2 - (l/2)^2)."""
    e1, e2 = perpendicular_frame(packing.axes)
    r_c = np.sqrt(max(0.25 - (packing.l / 2) ** 2, 0.0))
    t = 2 * np.pi * np.arange(segments) / segments
    c = packing.centres
    return c[:, None, :] + r_c * (np.cos(t)[None, :, None] * e1[:, None, :] + np.sin(t)[None, :, None] * e2[:, None, :])


def bulk_mask(packing: Packing, floor_cut: float = 5.0, top_cut: float = 5.0) -> np.ndarray:
    """(N,) bool: both sphere centres' heights h above the floor satisfy floor_cut <= h <= h_top - top_cut.

    h_top is the highest sphere centre (docs/metrics.md, "Box and bulk"); cuts in d.
    """
    if not (np.isfinite(floor_cut) and np.isfinite(top_cut)) or floor_cut < 0 or top_cut < 0:
        raise DimervizError(
            f"floor_cut = {floor_cut} and top_cut = {top_cut} must be finite distances >= 0 in d "
            "(--floor-cut, --top-cut; the paper's are 5)"
        )
    height = packing.spheres[..., 2] - packing.floor_z
    return np.all((height >= floor_cut) & (height <= height.max() - top_cut), axis=1)
