"""From a packing to the paper's numbers: bulk, phi_j, contacts and types (sections 3.1-3.2).

Definitions are those of ``shared/spec/metrics.md``; averages are over bulk
particles, their neighbours may lie outside the bulk.
"""
from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np

from . import __version__
from .contacts import Contacts, find_contacts
from .errors import DimervizError
from .packing import Packing
from .voronoi import voronoi_volumes

__all__ = ["bulk_mask", "voronoi_phi", "analyze", "PackingAnalysis"]


def bulk_mask(packing: Packing, floor_cut: float = 5.0, top_cut: float = 5.0) -> np.ndarray:
    """(N,) bool: both sphere centres satisfy floor_cut <= z - floor_z <= z_top - top_cut (spec, "Bulk")."""
    if floor_cut < 0 or top_cut < 0:
        raise DimervizError(f"floor_cut = {floor_cut} and top_cut = {top_cut} must be >= 0 (in d)")
    z = packing.spheres[..., 2] - packing.floor_z
    z_top = z.max()
    return np.all((z >= floor_cut) & (z <= z_top - top_cut), axis=1)


def voronoi_phi(packing: Packing, bulk: np.ndarray):
    """Per-particle Voronoi volume W_i (d^3, NaN where not exact) and bulk phi_j = N_b V / sum W_i.

    Cells of all sphere centres and rough-floor spheres, periodic in x and y
    (spec, "Packing fraction"); a dimer's cell is the union of its two sphere
    cells, exact for equal spheres. Returns (W, phi_j, per-sphere volumes).
    """
    pos = packing.sphere_positions
    s = packing.spheres_per_particle
    gens = np.vstack([pos, packing.floor_spheres]) if len(packing.floor_spheres) else pos
    if not bulk.any():
        raise DimervizError(f"{packing.source}: no particle is in the bulk; the packing is too shallow for "
                            "the floor and top cuts (lower --floor-cut / --top-cut)")
    cells = voronoi_volumes(gens, packing.box)
    vol = cells.volume[: len(pos)].reshape(-1, s).sum(axis=1)
    exact = cells.exact[: len(pos)].reshape(-1, s).all(axis=1)
    if not exact[bulk].all():
        k = int(np.flatnonzero(bulk & ~exact)[0])
        raise DimervizError(f"{packing.source}: the Voronoi cell of bulk body {packing.body_id[k]} reaches the "
                            "top or bottom of the packing; raise --top-cut / --floor-cut")
    W = np.where(exact, vol, np.nan)
    phi = bulk.sum() * packing.volume / W[bulk].sum()
    sphere_volume = np.where(cells.exact[: len(pos)], cells.volume[: len(pos)], np.nan)
    return W, float(phi), sphere_volume


def _hist(values: np.ndarray) -> dict:
    if not len(values):
        return {"value": [], "p": []}
    c = np.bincount(values)
    return {"value": list(range(len(c))), "p": (c / c.sum()).tolist()}


@dataclass(frozen=True)
class PackingAnalysis:
    """Results of :func:`analyze`: global numbers and per-particle arrays (``particle_*``)."""

    alpha: float
    n_dimers: int
    n_bulk: int
    floor_cut: float
    top_cut: float
    phi_j: float
    z: float
    z_c: float
    P_z: dict
    P_zc: dict
    type_fractions: list
    double_fraction: float
    cusp_fraction: float
    z_adjusted: float
    type_fractions_adjusted: list
    bulk: np.ndarray
    particle_voronoi_volume: np.ndarray
    particle_local_phi: np.ndarray
    contacts: Contacts
    timings: dict = field(default_factory=dict)
    source: str = ""

    def to_dict(self) -> dict:
        keys = ["alpha", "n_dimers", "n_bulk", "phi_j", "z", "z_c", "P_z", "P_zc", "type_fractions",
                "double_fraction", "cusp_fraction", "z_adjusted", "type_fractions_adjusted"]
        out = {k: getattr(self, k) for k in keys}
        out["inputs"] = {"source": self.source, "floor_cut": self.floor_cut, "top_cut": self.top_cut}
        out["dimerviz_version"] = __version__
        out["timings_seconds"] = self.timings
        return out


def analyze(packing: Packing, floor_cut: float = 5.0, top_cut: float = 5.0) -> PackingAnalysis:
    """phi_j, z, z_c, P(z), P(z_c), type fractions, double/cusp fractions, adjusted counts."""
    t = {}
    t0 = time.perf_counter()
    bulk = bulk_mask(packing, floor_cut, top_cut)
    W, phi, _ = voronoi_phi(packing, bulk)
    t["voronoi"] = time.perf_counter() - t0
    t0 = time.perf_counter()
    c = find_contacts(packing)
    t["contacts"] = time.perf_counter() - t0
    nb = int(bulk.sum())
    w = bulk[c.pair_a].astype(np.int64) + bulk[c.pair_b]  # ordered pairs with A in bulk
    total = w.sum()

    def fractions(types):
        return [float((w * (types == k)).sum() / total) if total else float("nan") for k in range(1, 6)]

    return PackingAnalysis(
        alpha=packing.alpha, n_dimers=packing.n, n_bulk=nb, floor_cut=floor_cut, top_cut=top_cut,
        phi_j=phi,
        z=float(c.particle_z[bulk].mean()), z_c=float(c.particle_zc[bulk].mean()),
        P_z=_hist(c.particle_z[bulk]), P_zc=_hist(c.particle_zc[bulk]),
        type_fractions=fractions(c.type),
        double_fraction=float((w * c.double).sum() / total) if total else float("nan"),
        cusp_fraction=float((w * c.cusp).sum() / total) if total else float("nan"),
        z_adjusted=float(c.particle_z_adjusted[bulk].mean()),
        type_fractions_adjusted=fractions(c.adjusted_type),
        bulk=bulk, particle_voronoi_volume=W, particle_local_phi=packing.volume / W,
        contacts=c, timings=t, source=packing.source,
    )
