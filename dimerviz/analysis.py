"""From a packing to the paper's numbers: bulk, phi_j, contacts and types (sections 3.1-3.2),
orientational and translational order (section 3.3, appendix D).

:func:`analyze` wires the kernels of :mod:`~dimerviz.voronoi`, :mod:`~dimerviz.contacts` and
:mod:`~dimerviz.order` to a packing and returns a :class:`PackingAnalysis`. Each metric is declared
once, on the field of ``PackingAnalysis`` that holds it (``Metric``: its key, kind, label, unit,
format); ``analysis.json``, the study's columns, the CLI's rows, the report's table, the meshes'
arrays and the viewer's colours are all derived from those declarations (:func:`metrics`).

Definitions are those of ``docs/metrics.md``; averages are over bulk
particles, their neighbours may lie outside the bulk.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field, fields, replace

import numpy as np

from dimerbase.processes import BackgroundCall

from . import __version__, order
from .contacts import Contacts, contact_tolerance, find_contacts, neighbour_bonds
from .packing import Packing, bulk_mask
from .voronoi import ONE_GENERATOR_BELOW, VoronoiJob

__all__ = ["analyze", "PackingAnalysis", "Metric", "metrics", "particle_fields", "PARTICLE_FIELDS", "KINDS"]

KINDS = ("scalar", "particle", "curve")


@dataclass(frozen=True)
class Metric:
    """One quantity the analysis reports, declared on the ``PackingAnalysis`` field that holds it.

    key : its name in ``analysis.json``, the study's summary (``{key}_se`` for its error), the
        meshes' arrays and the viewer's menu.
    kind : "scalar" (one number: analysis.json, study columns, CLI rows, report table), "particle"
        (an (N,) array: meshes, dumps, the viewer's colours) or "curve" (a function or a
        distribution, written whole to analysis.json).
    label : what a reader of a table or a colour bar sees. unit : its unit ("" for a pure number).
    fmt : how a scalar is printed (Python format spec). value : the function of a PackingAnalysis
        that gives it (JSON-ready for a curve). docs : the section of docs/metrics.md that defines it.
    table : a scalar in the study report's table (the paper's headline numbers; counts and l = 4 not).
    menu : a per-particle field the viewer colours by.
    """

    key: str
    kind: str
    label: str
    unit: str
    value: Callable
    docs: str
    fmt: str = ".4f"
    table: bool = True
    menu: bool = False

    def __post_init__(self):
        if self.kind not in KINDS:
            raise ValueError(f"Metric {self.key}: kind {self.kind!r} is not one of {', '.join(KINDS)}")


def _declares(*ms: Metric, per_degree: tuple = ()) -> dict:
    """A field's declarations: its metrics, and ``per_degree`` makers l -> Metric for each degree l."""
    return field(metadata={"metrics": ms, "per_degree": per_degree})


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


PER_POINT = "contact points per particle"
PER_NEIGHBOUR = "neighbours per particle"
PER_PAIR = "of neighbour pairs"


@dataclass(frozen=True)
class PackingAnalysis:
    """Results of :func:`analyze`: global numbers and per-particle arrays.

    Every average is over the bulk (docs/metrics.md, "Box and bulk"); definitions in docs/metrics.md.
    Each field declares the metrics it holds (``dataclasses.fields(PackingAnalysis)[k].metadata``;
    :func:`metrics` lists them); their order here is the order every table and file shows them in.

    Attributes
    ----------
    alpha : aspect ratio of the packing's particles.
    n_particles : number of particles (dimers, or spheres at alpha = 1).
    floor_cut, top_cut : the bulk's limits, d above the floor and below the top sphere centre.
    bulk : (N,) bool, the bulk particles; n_bulk : their number.
    phi_j : packing fraction of the bulk from its Voronoi cells ("Packing fraction").
    z, z_c : mean contact number (contact points) and coordination number (neighbours) ("Contacts").
    z_adjusted, type_fractions_adjusted : z and the type fractions counted with the re-assignment of Table 3.
    double_fraction, cusp_fraction : fractions of the ordered bulk neighbour pairs holding a double / a cusp contact.
    particle_voronoi_volume : (N,) d^3, a particle's Voronoi cell (NaN outside the bulk).
    particle_local_phi : (N,) V(alpha) / particle_voronoi_volume (NaN outside the bulk).
    particle_angle_to_gravity : (N,) degrees between each axis and z (NaN at alpha = 1).
    contacts : :class:`~dimerviz.contacts.Contacts`, every contact and per-particle counts.
    nematic : :class:`~dimerviz.order.NematicOrder` of the bulk (S, chi, director).
    bond_order : {degree: :class:`~dimerviz.order.BondOrder`} (per-particle q_l and qbar-tilde_l inside).
    P_z, P_zc : histograms of z and z_c, {value: fraction of bulk particles}.
    type_fractions : fractions of the ordered bulk neighbour pairs of Types 1-5 (list of 5).
    radial : :class:`~dimerviz.order.RadialProfiles`, g(r) and S2(r).
    bond_angles : theta and phi PDFs of the bulk's bonds, overall and per contact type.
    axis_angles : P(|cos theta|) of the bulk's axes to gravity and to the director (order.axis_angle_distribution).
    timings : seconds per stage of the analysis.
    source, source_state : where the packing came from, and what that source says of itself.
    contact_gap, contact_tolerance : the gap asked for, and the one used: r <= d + contact_tolerance (d).
    voronoi_one_generator : True where the dimers' cells came from one generator each (alpha < 1.00002;
        voronoi.ONE_GENERATOR_BELOW, with its measured error).
    floor_z, floor_rule : the floor the bulk was measured from (d) and how it was chosen (Packing.floor_rule).
    """

    alpha: float
    n_particles: int
    floor_cut: float
    top_cut: float
    bulk: np.ndarray = _declares(
        Metric("bulk", "particle", "in the bulk", "", lambda r: r.bulk.astype(np.uint8), "Box and bulk", menu=True)
    )
    phi_j: float = _declares(Metric("phi_j", "scalar", "phi_j", "", lambda r: r.phi_j, "Packing fraction"))
    z: float = _declares(
        Metric("z", "scalar", "z", PER_POINT, lambda r: r.z, "Contacts", ".3f"),
        Metric("z", "particle", "contact points z", "", lambda r: r.contacts.particle_z, "Contacts", menu=True),
    )
    z_c: float = _declares(
        Metric("z_c", "scalar", "z_c", PER_NEIGHBOUR, lambda r: r.z_c, "Contacts", ".3f"),
        Metric("z_c", "particle", "neighbours z_c", "", lambda r: r.contacts.particle_zc, "Contacts", menu=True),
    )
    z_adjusted: float = _declares(
        Metric(
            "z_adjusted", "scalar", "z adjusted", PER_POINT, lambda r: r.z_adjusted, "Double and cusp contacts", ".3f"
        ),
        Metric(
            "z_adjusted",
            "particle",
            "z adjusted",
            "",
            lambda r: r.contacts.particle_z_adjusted,
            "Double and cusp contacts",
        ),
    )
    double_fraction: float = _declares(
        Metric("double_fraction", "scalar", "double", PER_PAIR, lambda r: r.double_fraction, "Contacts")
    )
    cusp_fraction: float = _declares(
        Metric("cusp_fraction", "scalar", "cusp", PER_PAIR, lambda r: r.cusp_fraction, "Contacts")
    )
    particle_voronoi_volume: np.ndarray = _declares(
        Metric(
            "voronoi_volume",
            "particle",
            "Voronoi volume",
            "d^3",
            lambda r: r.particle_voronoi_volume,
            "Packing fraction",
        )
    )
    particle_local_phi: np.ndarray = _declares(
        Metric(
            "local_phi",
            "particle",
            "local packing fraction",
            "",
            lambda r: r.particle_local_phi,
            "Packing fraction",
            menu=True,
        )
    )
    particle_angle_to_gravity: np.ndarray = _declares(
        Metric(
            "angle_to_gravity",
            "particle",
            "angle to gravity",
            "deg",
            lambda r: r.particle_angle_to_gravity,
            "Orientational order",
            menu=True,
        )
    )
    contacts: Contacts = _declares(
        Metric(
            "cusp_touched",
            "particle",
            "cusp touched",
            "",
            lambda r: r.contacts.particle_cusp_touched.astype(np.uint8),
            "Double and cusp contacts",
        )
    )
    nematic: order.NematicOrder = _declares(
        Metric("S", "scalar", "S", "", lambda r: r.nematic.S, "Orientational order"),
        Metric("chi", "scalar", "chi", "", lambda r: r.nematic.chi, "Orientational order"),
    )
    bond_order: dict = _declares(
        per_degree=(
            lambda l: Metric(
                f"Q{l}", "scalar", f"Q{l}", "", lambda r: r.bond_order[l].order, "Translational order", table=l == 6
            ),
            lambda l: Metric(
                f"q{l}bar_mean",
                "scalar",
                f"q{l}bar",
                "",
                lambda r: r.bond_order[l].qbar_tilde_mean,
                "Translational order",
                table=l == 6,
            ),
            lambda l: Metric(
                f"q{l}_mean",
                "scalar",
                f"q{l} mean",
                "",
                lambda r: r.bond_order[l].order_mean,
                "Translational order",
                table=False,
            ),
            lambda l: Metric(
                f"q{l}", "particle", f"q_{l}", "", lambda r: r.bond_order[l].particle_order, "Translational order"
            ),
            lambda l: Metric(
                f"q{l}bar",
                "particle",
                f"qbar-tilde_{l}",
                "",
                lambda r: r.bond_order[l].particle_qbar_tilde,
                "Translational order",
                menu=True,
            ),
        )
    )
    n_bulk: int = _declares(
        Metric("n_bulk", "scalar", "particles in the bulk", "", lambda r: r.n_bulk, "Box and bulk", "d", table=False),
        Metric(
            "n_rattlers",
            "scalar",
            "rattlers",
            "bulk particles without contact",
            lambda r: r.n_rattlers,
            "Contacts",
            "d",
            table=False,
        ),
    )
    P_z: dict = _declares(Metric("P_z", "curve", "P(z)", "fraction of bulk particles", lambda r: r.P_z, "Contacts"))
    P_zc: dict = _declares(
        Metric("P_zc", "curve", "P(z_c)", "fraction of bulk particles", lambda r: r.P_zc, "Contacts")
    )
    type_fractions: list = _declares(
        Metric("type_fractions", "curve", "Types 1-5", PER_PAIR, lambda r: r.type_fractions, "Contacts")
    )
    type_fractions_adjusted: list = _declares(
        Metric(
            "type_fractions_adjusted",
            "curve",
            "Types 1-5 adjusted",
            PER_PAIR,
            lambda r: r.type_fractions_adjusted,
            "Double and cusp contacts",
        )
    )
    radial: order.RadialProfiles = _declares(
        Metric("g_r", "curve", "g(r)", "", lambda r: _profile(r.radial.r, r.radial.g), "Translational order"),
        Metric("S2_r", "curve", "S2(r)", "", lambda r: _profile(r.radial.r, r.radial.S2), "Translational order"),
    )
    axis_angles: dict = _declares(
        Metric(
            "P_cos_theta",
            "curve",
            "P(|cos theta|)",
            "density",
            lambda r: r.axis_angles,
            "Orientational order",
        )
    )
    bond_angles: dict = _declares(
        Metric("bond_angles", "curve", "bond angle PDFs", "1/deg", lambda r: r.bond_angles, "Bond angles")
    )
    timings: dict = field(default_factory=dict)
    source: str = ""
    source_state: dict = field(default_factory=dict)
    contact_gap: float = 0.0
    contact_tolerance: float = 0.0
    floor_z: float = 0.0
    floor_rule: str = "given"
    voronoi_one_generator: bool = False

    @property
    def exact_bulk(self) -> np.ndarray:
        """(N,) bool: the bulk particles whose Voronoi cell is exact (all of them, once analysed)."""
        return self.bulk & np.isfinite(self.particle_voronoi_volume)

    @property
    def n_rattlers(self) -> int:
        """Bulk particles without any contact (their bond order is NaN)."""
        return int((self.bulk & (self.contacts.particle_zc == 0)).sum())

    def scalars(self) -> dict[str, float]:
        """Every scalar metric of this analysis, by key, in declaration order."""
        return {m.key: m.value(self) for m in metrics(tuple(self.bond_order))}

    def to_dict(self) -> dict:
        """``analysis.json``: the scalars and curves as declared, then the director, the bulk's qbar
        pairs, the inputs, the source's state and the timings. NaN is written as null."""
        out = {"alpha": self.alpha, "n_particles": self.n_particles}
        degrees = tuple(self.bond_order)
        out.update({m.key: m.value(self) for kind in ("scalar", "curve") for m in metrics(degrees, kind)})
        out["director"] = self.nematic.director.tolist()
        # per bulk dimer, for the (qbar-tilde_4, qbar-tilde_6) scatter; null for rattlers
        out["bulk_qbar"] = {str(deg): bo.particle_qbar_tilde[self.bulk].tolist() for deg, bo in self.bond_order.items()}
        out["inputs"] = {
            "source": self.source,
            "floor_cut": self.floor_cut,
            "top_cut": self.top_cut,
            "dr": float(self.radial.edges[1] - self.radial.edges[0]),
            "r_max": float(self.radial.edges[-1]),
            "l": sorted(self.bond_order),
            "voronoi_one_generator": self.voronoi_one_generator,
            "floor_z": self.floor_z,
            "floor_rule": self.floor_rule,
            "contact_gap": self.contact_gap,
            "contact_tolerance": self.contact_tolerance,
        }
        for k in ("finished", "settled", "resumed", "resume_exact"):  # of a run directory; null for files
            out[k] = self.source_state.get(k)
        out["dimerviz_version"] = __version__
        out["timings_seconds"] = self.timings
        return _json_safe(out)


def metrics(degrees: Sequence[int] = (4, 6), kind: str = "scalar") -> tuple[Metric, ...]:
    """The metrics of ``kind`` (one of KINDS) of an analysis with Steinhardt degrees ``degrees``, in
    the order of the ``PackingAnalysis`` fields that declare them.

    Per-degree scalars come grouped by name, then degree (Q4, Q6, then q4bar, q6bar: the paper's
    tables); per-degree arrays by degree, then name (q4 beside q4bar).
    """
    if kind not in KINDS:
        raise ValueError(f"kind {kind!r} is not one of {', '.join(KINDS)}")
    ls = sorted(degrees)
    out = []
    for f in fields(PackingAnalysis):
        out += f.metadata.get("metrics", ())
        makers = f.metadata.get("per_degree", ())
        if kind == "particle":
            out += [make(l) for l in ls for make in makers]
        else:
            out += [make(l) for make in makers for l in ls]
    return tuple(m for m in out if m.kind == kind)


def particle_fields(packing: Packing, res: PackingAnalysis) -> dict[str, np.ndarray]:
    """The per-particle arrays every mesh and dump carries and the viewer colours by: the body id,
    then each declared per-particle metric (:func:`metrics` of kind "particle")."""
    return {"body_id": packing.body_id, **{m.key: m.value(res) for m in metrics(tuple(res.bond_order), "particle")}}


# The per-particle fields the viewer's menu offers, with their labels, in declaration order.
PARTICLE_FIELDS = {m.key: m.label + (f" / {m.unit}" if m.unit else "") for m in metrics((4, 6), "particle") if m.menu}


def analyze(
    packing: Packing,
    floor_cut: float = 5.0,
    top_cut: float = 5.0,
    *,
    degrees: Sequence[int] = (4, 6),
    dr: float = 0.025,
    r_max: float | None = None,
    contact_gap: float = 0.0,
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
    contact_gap : spheres closer than d + contact_gap touch (d; contacts.find_contacts); 0: touching or
        overlapping, within the positions' rounding (docs/metrics.md, "Contacts").
    """
    if r_max is None:
        r_max = min(5.0, 0.5 * float(np.min(packing.box)))
    degrees = [order.check_degree(deg) for deg in degrees]  # every parameter is checked before the first costly step
    order.check_shells(dr, r_max, packing.box)
    t = {}
    bulk = bulk_mask(packing, floor_cut, top_cut)
    voronoi = VoronoiJob(packing, bulk)  # the costliest step, in threads beside the others (no GIL)
    # g(r)'s shell sums (compiled, no GIL) in a thread of their own; normalised below, once the Voronoi
    # volumes give the density
    radial_job = BackgroundCall(order.radial_profiles, packing.centres, packing.box, bulk, None,
                                axes=packing.axes, dr=dr, r_max=r_max, name="radial")  # fmt: skip
    t0 = time.perf_counter()
    c = find_contacts(packing, gap=contact_gap)
    t["contacts"] = time.perf_counter() - t0
    t0 = time.perf_counter()
    axes = packing.axes
    nematic = order.nematic_order(axes[bulk])
    i, j, bonds, btypes = neighbour_bonds(packing, c)
    Y = order.spherical_harmonics_of_degrees(degrees, bonds) if degrees else {}  # one recurrence for all
    bo = {deg: order.bond_order(deg, i, j, bonds, packing.n, select=bulk, harmonics=Y[deg]) for deg in degrees}
    t["bond_order"] = time.perf_counter() - t0
    t0 = time.perf_counter()
    angles = order.bond_angle_pdfs(axes, bulk, i, bonds, btypes) if packing.spheres_per_particle > 1 else {}
    t["bond_angles"] = time.perf_counter() - t0
    t0 = time.perf_counter()
    radial, t["radial"] = radial_job.result()
    t["radial_wait"] = time.perf_counter() - t0
    t0 = time.perf_counter()
    W, phi, _, t["voronoi"] = voronoi.result()
    t["voronoi_wait"] = time.perf_counter() - t0  # what the Voronoi step added to the analysis' time
    nb = int(bulk.sum())
    radial = replace(radial, g=order.pair_correlation(radial.counts, radial.edges, nb, nb / W[bulk].sum()))
    w = bulk[c.pair_a].astype(np.int64) + bulk[c.pair_b]  # ordered pairs with A in bulk
    total = w.sum()

    def fractions(types):
        return [float((w * (types == k)).sum() / total) if total else float("nan") for k in range(1, 6)]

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
        axis_angles=order.axis_angle_distribution(axes[bulk], nematic.director)
        if packing.spheres_per_particle > 1
        else order.axis_angle_distribution(np.zeros((0, 3))),
        particle_angle_to_gravity=order.angle_to_gravity(axes),
        timings=t,
        source=packing.source,
        source_state=packing.source_state,
        voronoi_one_generator=bool(packing.spheres_per_particle == 2 and packing.l < ONE_GENERATOR_BELOW),
        floor_z=float(packing.floor_z),
        floor_rule=packing.floor_rule,
        contact_gap=float(contact_gap),
        contact_tolerance=float(max(contact_gap, contact_tolerance(packing))),
    )
