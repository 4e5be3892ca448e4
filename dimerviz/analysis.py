"""From a packing to the paper's numbers: bulk, phi_j, contacts and types (sections 3.1-3.2),
orientational and translational order (section 3.3, appendix D; kernels in :mod:`dimerviz.order`).

Definitions are those of ``docs/metrics.md``; averages are over bulk
particles, their neighbours may lie outside the bulk.
"""

from __future__ import annotations

import time
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

from dimerbase.errors import DimervizError

from . import __version__, order
from .contacts import Contacts, find_contacts
from .packing import Packing, minimum_image
from .voronoi import VoronoiCells, voronoi_volumes

__all__ = [
    "bulk_mask",
    "voronoi_phi",
    "analyze",
    "PackingAnalysis",
    "particle_fields",
    "Metric",
    "scalar_metrics",
    "PARTICLE_FIELDS",
]


@dataclass(frozen=True)
class Metric:
    """One number the analysis reports, declared once: ``analysis.json``, the study's summary, the
    CLI's rows, the report's table and the viewer's colours all take it from here.

    key : its name in ``analysis.json`` and the study's summary (``{key}_se`` for its error).
    label : what a reader of a table or a colour bar sees. unit : its unit ("" for a pure number).
    fmt : how it is printed (Python format spec). value : the function of a PackingAnalysis that gives it.
    docs : the section of docs/metrics.md that defines it.
    table : in the study report's table (the paper's headline numbers; counts and the l = 4 order not).
    """

    key: str
    label: str
    unit: str
    fmt: str
    value: object  # Callable[[PackingAnalysis], float]
    docs: str
    table: bool = True


def scalar_metrics(degrees=(4, 6)) -> tuple[Metric, ...]:
    """The scalar metrics of an analysis with Steinhardt degrees ``degrees``, in the order they are shown."""
    out = [
        Metric("phi_j", "phi_j", "", ".4f", lambda r: r.phi_j, "Packing fraction"),
        Metric("z", "z", "contact points per particle", ".3f", lambda r: r.z, "Contacts"),
        Metric("z_c", "z_c", "neighbours per particle", ".3f", lambda r: r.z_c, "Contacts"),
        Metric("z_adjusted", "z adjusted", "contact points per particle", ".3f", lambda r: r.z_adjusted, "Table 3"),
        Metric("double_fraction", "double", "of neighbour pairs", ".4f", lambda r: r.double_fraction, "Contacts"),
        Metric("cusp_fraction", "cusp", "of neighbour pairs", ".4f", lambda r: r.cusp_fraction, "Contacts"),
        Metric("S", "S", "", ".4f", lambda r: r.nematic.S, "Nematic order"),
        Metric("chi", "chi", "", ".4f", lambda r: r.nematic.chi, "Nematic order"),
    ]
    ls = sorted(degrees)  # grouped by kind: Q4, Q6, then the qbar means, then the q means
    out += [
        Metric(f"Q{l}", f"Q{l}", "", ".4f", lambda r, l=l: r.bond_order[l].order, "Bond order", table=l == 6)
        for l in ls
    ]
    out += [
        Metric(
            f"q{l}bar_mean", f"q{l}bar", "", ".4f", lambda r, l=l: r.bond_order[l].qbar_tilde_mean, "Bond order", l == 6
        )
        for l in ls
    ]
    out += [
        Metric(f"q{l}_mean", f"q{l} mean", "", ".4f", lambda r, l=l: r.bond_order[l].order_mean, "Bond order", False)
        for l in ls
    ]
    out += [
        Metric("n_bulk", "particles in the bulk", "", "d", lambda r: r.n_bulk, "Box and bulk", False),
        Metric(
            "n_rattlers", "rattlers", "bulk particles without contact", "d", lambda r: r.n_rattlers, "Contacts", False
        ),
    ]
    return tuple(out)


# The per-particle fields (``particle_fields``) a viewer colours by, with their labels, in menu order.
PARTICLE_FIELDS = {
    "z_c": "neighbours z_c",
    "z": "contact points z",
    "q6bar": "qbar-tilde_6",
    "q4bar": "qbar-tilde_4",
    "local_phi": "local packing fraction",
    "angle_to_gravity": "angle to gravity / deg",
    "bulk": "in the bulk",
}


def bulk_mask(packing: Packing, floor_cut: float = 5.0, top_cut: float = 5.0) -> np.ndarray:
    """(N,) bool: both sphere centres' heights h above the floor satisfy floor_cut <= h <= h_top - top_cut.

    h_top is the highest sphere centre (docs/metrics.md, "Box and bulk"); cuts in d.
    """
    if floor_cut < 0 or top_cut < 0:
        raise DimervizError(f"floor_cut = {floor_cut} and top_cut = {top_cut} must be >= 0 (in d)")
    height = packing.spheres[..., 2] - packing.floor_z
    return np.all((height >= floor_cut) & (height <= height.max() - top_cut), axis=1)


def voronoi_phi(packing: Packing, bulk: np.ndarray) -> tuple[np.ndarray, float, VoronoiCells]:
    """Per-particle Voronoi volume W_i (d^3, NaN where not exact) and bulk phi_j = N_b V / sum W_i.

    Cells of all sphere centres and rough-floor spheres, periodic in x and y
    (docs/metrics.md, "Packing fraction"); a dimer's cell is the union of its two sphere
    cells, exact for equal spheres. Returns (W, phi_j, per-sphere volumes).
    """
    pos = packing.sphere_positions
    s = packing.spheres_per_particle
    gens = np.vstack([pos, packing.floor_spheres]) if len(packing.floor_spheres) else pos
    if not bulk.any():
        raise DimervizError(
            f"{packing.source}: no particle is in the bulk; the packing is too shallow for "
            "the floor and top cuts (lower --floor-cut / --top-cut)"
        )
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
    return W, float(phi), sphere_volume


def _hist(values: np.ndarray) -> dict:
    if not len(values):
        return {"value": [], "p": []}
    c = np.bincount(values)
    return {"value": list(range(len(c))), "p": (c / c.sum()).tolist()}


def _profile(x: np.ndarray, y: np.ndarray) -> dict:
    return {"r": x.tolist(), "value": y.tolist()}


def _nan_to_none(v):
    return None if isinstance(v, float) and not np.isfinite(v) else v


def _json_safe(obj):
    """NaN and infinities become null (strict JSON has no NaN); numpy scalars become Python ones."""
    if isinstance(obj, dict):
        return {k: _json_safe(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_json_safe(v) for v in obj]
    if isinstance(obj, np.generic):
        obj = obj.item()
    return _nan_to_none(obj)


@dataclass(frozen=True)
class PackingAnalysis:
    """Results of :func:`analyze`: global numbers and per-particle arrays (``particle_*``).

    Every average is over the bulk (docs/metrics.md, "Box and bulk"); definitions in docs/metrics.md.

    Attributes
    ----------
    alpha : aspect ratio of the packing's particles.
    n_particles : number of particles (dimers, or spheres at alpha = 1); n_bulk : of them in the bulk.
    floor_cut, top_cut : the bulk's limits, d above the floor and below the top sphere centre.
    phi_j : packing fraction of the bulk from its Voronoi cells ("Packing fraction").
    z, z_c : mean contact number (contact points) and coordination number (neighbours) ("Contacts").
    P_z, P_zc : their histograms, {value: fraction of bulk particles}.
    type_fractions : fractions of the ordered bulk neighbour pairs of Types 1-5 (list of 5).
    double_fraction, cusp_fraction : fractions of those pairs holding a double / a cusp contact.
    z_adjusted, type_fractions_adjusted : the same counted with the re-assignment of Table 3.
    bulk : (N,) bool, the bulk particles.
    particle_voronoi_volume : (N,) d^3, a particle's Voronoi cell (NaN outside the bulk).
    particle_local_phi : (N,) V(alpha) / particle_voronoi_volume (NaN outside the bulk).
    contacts : :class:`~dimerviz.contacts.Contacts`, every contact and per-particle counts.
    nematic : :class:`~dimerviz.order.NematicOrder` of the bulk (S, chi, director).
    bond_order : {degree: :class:`~dimerviz.order.BondOrder`} (per-particle q_l and qbar-tilde_l inside).
    radial : :class:`~dimerviz.order.RadialProfiles`, g(r) and S2(r).
    bond_angles : theta and phi PDFs of the bulk's bonds, overall and per contact type.
    particle_angle_to_gravity : (N,) degrees between each axis and z (NaN at alpha = 1).
    timings : seconds per stage of the analysis.
    source, source_state : where the packing came from, and what that source says of itself.
    """

    alpha: float
    n_particles: int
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
    nematic: order.NematicOrder
    bond_order: dict
    radial: order.RadialProfiles
    bond_angles: dict
    particle_angle_to_gravity: np.ndarray
    timings: dict = field(default_factory=dict)
    source: str = ""
    source_state: dict = field(default_factory=dict)

    @property
    def n_rattlers(self) -> int:
        """Bulk particles without any contact (their bond order is NaN)."""
        return int((self.bulk & (self.contacts.particle_zc == 0)).sum())

    def scalars(self) -> dict[str, float]:
        """Every scalar metric (``scalar_metrics``) of this analysis, by key."""
        return {m.key: m.value(self) for m in scalar_metrics(tuple(self.bond_order))}

    def to_dict(self) -> dict:
        keys = [
            "alpha",
            "n_particles",
            "n_bulk",
            "phi_j",
            "z",
            "z_c",
            "P_z",
            "P_zc",
            "type_fractions",
            "double_fraction",
            "cusp_fraction",
            "z_adjusted",
            "type_fractions_adjusted",
        ]
        out = {k: getattr(self, k) for k in keys}
        out.update(self.scalars())
        out["director"] = self.nematic.director.tolist()
        out["g_r"] = _profile(self.radial.r, self.radial.g)
        out["S2_r"] = _profile(self.radial.r, self.radial.S2)
        out["bond_angles"] = self.bond_angles
        # per bulk dimer, for the (qbar-tilde_4, qbar-tilde_6) scatter; null for rattlers
        out["bulk_qbar"] = {str(deg): bo.particle_qbar_tilde[self.bulk].tolist() for deg, bo in self.bond_order.items()}
        out["inputs"] = {
            "source": self.source,
            "floor_cut": self.floor_cut,
            "top_cut": self.top_cut,
            "dr": float(self.radial.edges[1] - self.radial.edges[0]),
            "r_max": float(self.radial.edges[-1]),
            "l": sorted(self.bond_order),
        }
        for k in ("finished", "settled", "resumed", "resume_exact"):  # of a run directory; null for files
            out[k] = self.source_state.get(k)
        out["dimerviz_version"] = __version__
        out["timings_seconds"] = self.timings
        return _json_safe(out)


def neighbour_bonds(packing: Packing, contacts: Contacts) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Directed contact-network bonds: i, j, r_j - r_i between centres (minimum image), pair type."""
    c = packing.centres
    i = np.concatenate([contacts.pair_a, contacts.pair_b])
    j = np.concatenate([contacts.pair_b, contacts.pair_a])
    bonds = minimum_image(c[j] - c[i], packing.box)
    return i, j, bonds, np.concatenate([contacts.type, contacts.type])


def bond_angle_pdfs(
    packing: Packing,
    bulk: np.ndarray,
    i: np.ndarray,
    bonds: np.ndarray,
    types: np.ndarray,
    theta_bins: int = 36,
    phi_bins: int = 72,
) -> dict:
    """theta and phi PDFs of the bonds of bulk particles, overall and per contact type.

    Definitions: docs/metrics.md, "Bond angles".
    """
    if packing.spheres_per_particle == 1:
        return {}
    keep = bulk[i]
    theta, phi = order.bond_frame_angles(bonds[keep], packing.axes[i[keep]])
    t = types[keep]
    out = {
        "theta": order.pdf(theta, 0.0, 180.0, theta_bins),
        "phi": order.pdf(phi, 0.0, 360.0, phi_bins),
        "by_type": {},
    }
    for k in range(1, 6):
        out["by_type"][str(k)] = {
            "theta": order.pdf(theta[t == k], 0.0, 180.0, theta_bins),
            "phi": order.pdf(phi[t == k], 0.0, 360.0, phi_bins),
            "n_bonds": int((t == k).sum()),
        }
    out["n_bonds"] = int(keep.sum())
    return out


def analyze(
    packing: Packing,
    floor_cut: float = 5.0,
    top_cut: float = 5.0,
    *,
    degrees: Sequence[int] = (4, 6),
    dr: float = 0.025,
    r_max: float | None = None,
) -> PackingAnalysis:
    """The paper's structural numbers of a packing, over its bulk.

    Parameters
    ----------
    packing : the packing.
    floor_cut, top_cut : bulk limits above the floor and below the top (d; docs/metrics.md, "Bulk").
    degrees : Steinhardt degrees l (integers 0..order.L_MAX); ``l`` elsewhere is the elongation alpha - 1.
    dr, r_max : shells of g(r) and S2(r) (d). r_max None: 5 d, or half the lateral
        box if that is smaller (minimum image); an explicit r_max beyond half the
        box is an error.
    """
    if r_max is None:
        r_max = min(5.0, 0.5 * float(np.min(packing.box)))
    degrees = [order.check_degree(deg) for deg in degrees]  # every parameter is checked before the first costly step
    order.check_shells(dr, r_max, packing.box)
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

    t0 = time.perf_counter()
    axes = packing.axes
    nematic = order.nematic_order(axes[bulk])
    i, j, bonds, btypes = neighbour_bonds(packing, c)
    bo = {deg: order.bond_order(deg, i, j, bonds, packing.n, select=bulk) for deg in degrees}
    t["bond_order"] = time.perf_counter() - t0
    t0 = time.perf_counter()
    density = nb / W[bulk].sum()
    radial = order.radial_profiles(packing.centres, packing.box, bulk, density, axes=axes, dr=dr, r_max=r_max)
    t["radial"] = time.perf_counter() - t0
    t0 = time.perf_counter()
    angles = bond_angle_pdfs(packing, bulk, i, bonds, btypes)
    t["bond_angles"] = time.perf_counter() - t0

    return PackingAnalysis(
        alpha=packing.alpha,
        n_particles=packing.n,
        n_bulk=nb,
        floor_cut=floor_cut,
        top_cut=top_cut,
        phi_j=phi,
        z=float(c.particle_z[bulk].mean()),
        z_c=float(c.particle_zc[bulk].mean()),
        P_z=_hist(c.particle_z[bulk]),
        P_zc=_hist(c.particle_zc[bulk]),
        type_fractions=fractions(c.type),
        double_fraction=float((w * c.double).sum() / total) if total else float("nan"),
        cusp_fraction=float((w * c.cusp).sum() / total) if total else float("nan"),
        z_adjusted=float(c.particle_z_adjusted[bulk].mean()),
        type_fractions_adjusted=fractions(c.adjusted_type),
        bulk=bulk,
        particle_voronoi_volume=W,
        particle_local_phi=packing.volume / W,
        contacts=c,
        nematic=nematic,
        bond_order=bo,
        radial=radial,
        bond_angles=angles,
        particle_angle_to_gravity=order.angle_to_gravity(axes),
        timings=t,
        source=packing.source,
        source_state=packing.source_state,
    )


def particle_fields(packing: Packing, res: PackingAnalysis) -> dict[str, np.ndarray]:
    """The per-particle arrays every mesh carries and the viewer colours by: body id, bulk flag, z, z_c,
    z adjusted, Voronoi volume, local phi, angle to gravity, cusp touched, q_l and qbar-tilde_l."""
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
