"""Pour parameters: the protocol's inputs, checked before LAMMPS starts.

Units are the paper's (section 2): sphere diameter d = 1, sphere mass m = pi/6,
g = 1. Time unit sqrt(d/g) = 1, so dt and gamma_n need no conversion; stiffness
given in mg/d is multiplied by pi/6 for LAMMPS lj units (force unit (6/pi) mg).

Damping convention
------------------
The presets pass the paper's table numbers for gamma_n to LAMMPS unchanged.
LAMMPS' gran/hooke/history damps with m_eff * gamma_n * v_n, where m_eff is formed
from the rigid-body masses: 2m * 2m / 4m = m for two dimers, so the damping force
is twice the paper's printed (m/2) gamma_n v_n for the same number. The paper's
packings were made with LAMMPS and these table numbers, so passing them
unchanged reproduces the protocol that produced the paper's results; the printed
formula (Silbert's, for single spheres, where m_eff = m/2) is exact only at
alpha = 1. Set ``gamma_n`` explicitly to use any other value.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field

from dimerbase.errors import DimervizError
from dimerbase.geometry import dimer_volume

__all__ = [
    "Preset",
    "PRESETS",
    "Protocol",
    "PROTOCOLS",
    "PourParams",
    "PourInputError",
    "UNIFORM_TEMPLATES",
]


class PourInputError(DimervizError):
    """A pour parameter is invalid; the message names it and the valid values (a DimervizError:
    the CLI prints it as ``Error: ...``)."""


@dataclass(frozen=True)
class Preset:
    """One row of the paper's Table 1 plus the stopping threshold.

    kn : normal stiffness in mg/d; gamma_n : normal damping (LAMMPS convention,
    see module docs); dt : timestep in sqrt(d/g); ke_threshold : kinetic energy
    per particle in mgd below which the packing counts as settled.
    """

    kn: float
    gamma_n: float
    dt: float
    ke_threshold: float


PRESETS: dict[str, Preset] = {
    "soft": Preset(kn=2e4, gamma_n=15.0, dt=0.003, ke_threshold=1e-8),
    "default": Preset(kn=2e5, gamma_n=50.0, dt=0.001, ke_threshold=1e-8),
    "hard": Preset(kn=2e6, gamma_n=150.0, dt=0.0003, ke_threshold=1e-10),
}

FLOORS = ("wall-hertz", "flat", "rough")
INSERTIONS = ("floor", "pile", "rising")
FRACTIONS = ("lammps", "true")
ORIENTATIONS = ("lammps", "xyz", "uniform")
AXES = ("x", "y", "z")
SETTLE_ON = ("all", "bulk")
INERTIA = ("lammps", "point")
BULK_CUT = 5.0  # d: the analysis' default floor_cut and top_cut (docs/metrics.md, "Bulk")
PHI_LOOSE = 0.55  # lower bound on a poured packing's density, for the "pile" slab (dimerviz-1)
PHI_POURED = 0.60  # below every whole poured pile we measured (0.62-0.65 with its loose top), for the pile's top
UNIFORM_TEMPLATES = 50  # molecule templates of orientation "uniform" (see Protocol)
# The largest deposition rate (sqrt(gd)) fix pour delivers: it places a batch at heights
# h = hi - u^2 H (u uniform), densest at the region's top, and when its attempts there run out
# the batch stops short. Measured (bench/rate_limit.json, seeds 1-5, three batches each): every
# batch full up to 0.247 (alpha 1), 0.252 (1.4), 0.251 (2); short ones from 0.283, 0.294, 0.300.
# The top layer's fill, rate / sqrt(g R_mol) (``PourParams.top_fraction``), is independent of L
# and H, so the limit is one of the rate and the shape alone; the same at the alphas measured.
# It is a statistical limit: insertion is random, and near it a batch may come out short. In the
# box-10 rate sweep (bench/rate/) 2 of the 9 pours at 0.25 had one short batch; in small
# boxes, whose batches are a few dozen particles, fluctuations reach lower rates: at 0.2 (first
# 14,000 steps, 10 seeds) spheres had a short batch in 3 seeds at box 5, 1 at box 6, none at 7
# and 8; alpha 1.4 1 in 10 at box 5, alpha 2 none. A pour with a short batch says so (a Warning
# from `dimerviz pour`; run.json's deposition_rate counts them and gives the realised rate).
RATE_MAX = 0.25


@dataclass(frozen=True)
class Protocol:
    """How particles are poured: the choices of the paper's section 2 that are not numbers of Table 1.

    Each field is one choice; ``PROTOCOLS`` names sets of them. docs/protocol.md,
    "What moves the numbers" measures what each choice changes.

    floor : "wall-hertz", "flat" or "rough".
        "wall-hertz": the paper's "rough surface at the bottom (implemented by the ``fix
        wall/gran hertz/history`` command)": a flat Hertzian wall with the pairs' K_n and
        gamma_n (LAMMPS scales both by sqrt(delta d/2)) and friction ``wall_friction``.
        "flat": a frictionless Hookean wall (K_n, gamma_n). "rough": a frozen random layer
        of unit spheres on the flat wall (dimerviz before 2026-12-15).
    wall_friction : the wall's friction coefficient xmu (wall-hertz only). The paper is
        silent; "paper" takes 0: xmu = 0.5 moved phi_j up by 0.0011 but S, chi and z away from
        the paper's, no closer overall (docs/protocol.md, "What moves the numbers"; the rule there).
    insertion : "floor" or "pile".
        "floor": the paper's "insertion region 30-40d above the bottom": the region spans
        ``insert_lo``..``insert_hi`` d above the floor; where the pile would reach it (its top
        estimated at phi = PHI_POURED, e.g. alpha = 2 at N = 2000 in a 10 d box, or the
        paper's own 12,000 dimers in 20 d, a 49 d pile) the region is raised, keeping its
        thickness, to start one R_mol above the estimated top. "pile": a slab from 2 d
        above the loose-pile estimate, max(4, 4 R_mol) d thick (dimerviz-1). "rising": the other
        reading of the paper's words, a region ``insert_lo``..``insert_hi`` d above the pile's
        current surface, so that every particle falls about the same height (issue 33): one fix
        pour per batch, each in a region raised by the volume already in, N_in V(alpha) /
        (PHI_POURED L^2) (the surface's estimate from the count, so the deck needs no
        measurement and stays deterministic; the batches keep fix pour's period and size).
        fix pour regions cannot move (fix_pour.cpp refuses a dynamic region), hence the stages.
    insert_lo, insert_hi : the region's heights above the floor (insertion = "floor") or above
        the estimated surface (insertion = "rising") (d).
    fraction : "lammps" or "true".
        fix pour's ``vol`` is the volume fraction the region is filled with per batch, but
        fix pour counts each molecule as its bounding sphere (radius alpha d / 2).
        "lammps": ``insert_fraction`` passed as ``vol`` unchanged (the real dimer fraction is
        insert_fraction x V(alpha) / V_bounding: 0.93, 0.57, 0.25 of it at alpha = 1.05, 1.4,
        2). "true": ``vol`` scaled so that the real dimer fraction is ``insert_fraction``
        (fix pour places what fits in its 100 attempts per particle). The paper is silent on
        ``vol``; "paper" takes "true", the choice nearer the paper's numbers: at alpha = 1.4
        (N = 2000, box 10, 3 seeds) it moves phi_j, z, S and chi all towards the paper's
        (+0.0011, +0.010, +0.007, -0.013); at alpha = 2, where fix pour places only about half
        of the asked vol 1.2, it moves S away (-0.006) and phi_j down (-0.0023); summed over
        both it is still the nearer (docs/protocol.md, "What moves the numbers").
    insert_fraction : the fraction above (0.3).
    orientation : "lammps", "xyz" or "uniform".
        fix pour rotates each molecule about an axis drawn uniformly in a cube, then
        normalised, by an angle uniform in [0, 2 pi): not uniform on SO(3), a template axis
        b keeps <P2(u.b)> = +0.156. "lammps": one template along ``template_axis``, fix
        pour's rotation: what the paper ran ("particles are added with random positions and
        orientations" by fix pour). "xyz": three templates along x, y, z, a third each
        (dimerviz-1: <P2> = 0 about every axis, but cos theta is not uniform, KS distance
        0.04). "uniform": UNIFORM_TEMPLATES templates along a Fibonacci lattice of the half
        sphere, equal fractions, each rotated by fix pour: the axis is uniform on the sphere
        within KS distance 0.001 (2e6 samples of fix pour's rotation, numpy; a dimer's spin
        about its own axis does not matter). Tested in tests/test_pour.py with 5,000 dimers.
    template_axis : "x", "y" or "z", the one template's axis (orientation "lammps"). The
        paper is silent; "paper" takes "x": a z template moved S and chi away from the paper's
        (docs/protocol.md, "What moves the numbers").
    rate : the deposition rate: particle volume arriving per d^2 of floor per sqrt(d/g), in
        d sqrt(g/d) = sqrt(gd) (the speed at which the poured volume would rise as a solid; the
        pile's surface rises at rate / phi). 0: no rate, fix pour's batch is ``insert_fraction``
        of the region (then the realised rate is whatever fix pour fits, and it saturates). A rate
        R > 0 sets fix pour's ``vol`` so that a batch of k = round(R L^2 t / V(alpha)) particles
        arrives every t = sqrt(2 H / g) (H: the region's height; fix pour's own schedule), so
        ``fraction`` and ``insert_fraction`` are unused. The paper is silent on ``vol``; volume,
        not number, because what buries a landed particle is the volume that lands on it (the
        surface rises by one d in phi d / R), the same for spheres and dimers. bench/studies/rate.toml
        measures which of the two makes the alphas fall on one curve. Refused above
        RATE_MAX (0.25, more than fix pour places; measured) and where a batch would hold less
        than one particle.
    insert_every : 0: fix pour's own schedule (a batch every F steps, F the time to fall
        through the region: the paper's "particles are only inserted again after the
        previously inserted particles have fallen out of the insertion region"). K > 0: a
        batch at the start of every K-step run as well (dimerviz's first decks, K = 1000).
    """

    floor: str
    wall_friction: float
    insertion: str
    insert_lo: float
    insert_hi: float
    fraction: str
    insert_fraction: float
    orientation: str
    template_axis: str
    rate: float
    insert_every: int


# The paper's section 2; where it is silent, the choice closest to its numbers (docs/protocol.md).
# The rate: one for every alpha, the measured rate nearest the paper's stated numbers that keeps
# the spheres' bulk disordered (the study bench/studies/rate.toml; docs/protocol.md, "The deposition rate").
_PAPER = Protocol(
    floor="wall-hertz",
    wall_friction=0.0,
    insertion="floor",
    insert_lo=30.0,
    insert_hi=40.0,
    fraction="true",
    insert_fraction=0.3,
    orientation="lammps",
    template_axis="x",
    rate=0.2,
    insert_every=0,
)
PROTOCOLS: dict[str, Protocol] = {
    "paper": _PAPER,
    # The paper protocol before the rate was measured (2026-12-15 to 12-17): fix pour's batch of
    # 0.3 of the region's true volume, saturated (realised 0.29-0.36 sqrt(gd)); pours bitwise as then.
    "dimerviz-2": dataclasses.replace(_PAPER, rate=0.0),
    # dimerviz's decks until 2026-12-14: rough floor, a slab just above the pile, three templates.
    "dimerviz-1": dataclasses.replace(
        _PAPER, floor="rough", insertion="pile", fraction="lammps", orientation="xyz", rate=0.0
    ),
}
PROTOCOL_FIELDS = tuple(f.name for f in dataclasses.fields(Protocol))


def _flag(help: str, choices=None, required: bool = False, unit: str = "") -> dict:
    """A field's command-line flag (``--name-with-dashes``): its help, choices, unit (the paper's:
    d, mg/d, sqrt(d/g), mgd; "" for a pure number or a name) and whether it is required.
    ``dimerviz pour`` and ``dimerviz study`` build their flags from these (``PourParams.flags``)."""
    meta = {"help": help, "choices": tuple(choices) if choices is not None else None, "required": required}
    return {"flag": {**meta, "unit": unit}}


@dataclass(frozen=True)
class PourParams:
    """Everything that defines one pour; equal params give the same final file.

    Parameters
    ----------
    alpha : aspect ratio 1 + l/d, in [1, 2]; 1 pours single spheres.
    n : number of particles (dimers, or spheres at alpha = 1).
    box : lateral box side L in d (periodic in x and y).
    seed : random seed of fix pour and of the rough floor.
    preset : "soft", "default" or "hard" (paper's Table 1).
    protocol : "paper" (default), "dimerviz-2" or "dimerviz-1": a named set of the pouring choices below
        (``PROTOCOLS``; each documented in ``Protocol``). Any of them given explicitly
        overrides the protocol's; params.json records the resolved values.
    floor, wall_friction, insertion, insert_lo, insert_hi, fraction, insert_fraction,
    orientation, template_axis, insert_every : the pouring choices, see ``Protocol``
        (None: the protocol's).
    kn, gamma_n, dt, ke_threshold : override the preset's values (mg/d, -, sqrt(d/g), mgd).
    max_steps : step limit; a pour that reaches it records settled = false.
    slab_lo, slab_hi : insertion region's bottom and top in d above the floor, overriding
        the ones ``insertion`` implies.
    max_overlap : overlap (in d) taken as a blow-up. 0.1 by default: a soft-preset
        dimer falling 30 d hits the floor with ~8% overlap, a real blow-up
        (dt too large) goes to ~1.
    traj_every : write a trajectory frame every K steps (0: none).
    settle_on : "all": the pour is settled when the kinetic energy per particle of all
        dimers is below ke_threshold (the paper's rule); "bulk": of the dimers in the
        bulk the analysis measures (atoms 5 d above the floor and 5 d below the top).
        See docs/performance.md, "When a pour may stop", for what each costs and changes.
    quench_below : opt-in quench: settling chunks that start with a KE per particle
        below this (mgd) run with viscous drag on every atom (None: off, the paper's protocol).
    quench_time : the drag's time constant m / gamma in sqrt(d/g) (gamma = (pi/6) / quench_time).
    inertia : "lammps" or "point", the rigid dimer's inertia tensor (``sim.inputs.molecule_text``).
    """

    alpha: float = field(metadata=_flag("aspect ratio 1 + l/d in [1, 2] (1: spheres)", required=True))
    n: int = field(metadata=_flag("number of particles", required=True))
    box: float = field(metadata=_flag("lateral box side L (periodic in x and y)", required=True, unit="d"))
    seed: int = field(default=1, metadata=_flag("random seed of fix pour and of the rough floor (>= 1)"))
    preset: str = field(
        default="default", metadata=_flag("stiffness, damping and timestep of the paper's Table 1", choices=PRESETS)
    )
    protocol: str = field(
        default="paper",
        metadata=_flag(
            "the pouring choices below as a set (sim.params.PROTOCOLS): the paper's section 2, or an earlier "
            "dimerviz default; docs/protocol.md",
            choices=PROTOCOLS,
        ),
    )
    floor: str | None = field(
        default=None,
        metadata=_flag(
            "Hertzian wall (the paper's fix wall/gran hertz/history), flat frictionless Hookean wall, or frozen "
            "random sphere layer",
            choices=FLOORS,
        ),
    )
    wall_friction: float | None = field(default=None, metadata=_flag("friction of the wall-hertz floor"))
    insertion: str | None = field(
        default=None,
        metadata=_flag(
            "region at --insert-lo..--insert-hi above the floor (raised above a taller pile), a slab just "
            "above the estimated pile, or a region --insert-lo..--insert-hi above the pile's rising surface",
            choices=INSERTIONS,
        ),
    )
    insert_lo: float | None = field(default=None, metadata=_flag("region bottom above the floor (paper: 30)", unit="d"))
    insert_hi: float | None = field(default=None, metadata=_flag("region top above the floor (paper: 40)", unit="d"))
    fraction: str | None = field(
        default=None,
        metadata=_flag(
            "fix pour's vol as LAMMPS counts it (bounding spheres), or the true dimer fraction", choices=FRACTIONS
        ),
    )
    insert_fraction: float | None = field(default=None, metadata=_flag("that fraction (default 0.3)"))
    orientation: str | None = field(
        default=None,
        metadata=_flag(
            "one template and fix pour's rotation, three templates x/y/z, or uniform axes", choices=ORIENTATIONS
        ),
    )
    template_axis: str | None = field(
        default=None, metadata=_flag("the one template's axis (orientation lammps)", choices=AXES)
    )
    rate: float | None = field(
        default=None,
        metadata=_flag(
            "deposition rate: particle volume per d^2 of floor per sqrt(d/g) (0: fix pour's "
            "--insert-fraction instead); sets fix pour's vol, so --fraction and --insert-fraction are unused",
            unit="sqrt(gd)",
        ),
    )
    insert_every: int | None = field(
        default=None,
        metadata=_flag("0: fix pour's own schedule; K: a batch at the start of every K steps too", unit="steps"),
    )
    kn: float | None = field(
        default=None, metadata=_flag("override the preset's stiffness; default: the preset's", unit="mg/d")
    )
    gamma_n: float | None = field(default=None, metadata=_flag("override the preset's damping; default: the preset's"))
    dt: float | None = field(
        default=None, metadata=_flag("override the preset's timestep; default: the preset's", unit="sqrt(d/g)")
    )
    ke_threshold: float | None = field(
        default=None, metadata=_flag("settled below this KE per particle; default: the preset's", unit="mgd")
    )
    max_steps: int = field(
        default=3_000_000, metadata=_flag("step limit; a pour reaching it is recorded as not settled", unit="steps")
    )
    slab_lo: float | None = field(
        default=None,
        metadata=_flag(
            "bottom of the insertion region; default: where --insertion puts it (--insert-lo, raised above "
            "a pile that would reach it)",
            unit="d",
        ),
    )
    slab_hi: float | None = field(
        default=None,
        metadata=_flag("top of the insertion region; default: slab-lo + the region's thickness", unit="d"),
    )
    max_overlap: float = 0.1
    traj_every: int = field(
        default=0, metadata=_flag("trajectory frame every K steps (0: no trajectory)", unit="steps")
    )
    settle_on: str = field(
        default="all",
        metadata=_flag(
            "settled when the KE per particle of all dimers, or of the analysis bulk (5 d from floor and top), "
            "is below the threshold; docs/performance.md, 'When a pour may stop'",
            choices=SETTLE_ON,
        ),
    )
    quench_below: float | None = field(
        default=None,
        metadata=_flag(
            "opt-in: settling chunks starting below this KE per particle run with viscous drag (time "
            "constant 1 sqrt(d/g)); default: off; docs/performance.md, 'When a pour may stop'",
            unit="mgd",
        ),
    )
    quench_time: float = 1.0
    inertia: str = field(
        default="lammps",
        metadata=_flag(
            "the dimer's inertia: LAMMPS' (point masses plus each sphere's own 2/5 m r^2), or the point "
            "masses' alone (older LAMMPS molecule templates); sim.inputs.molecule_text",
            choices=INERTIA,
        ),
    )
    thermo_every: int = 1000
    chunk: int = 10_000

    def __post_init__(self):
        if self.protocol not in PROTOCOLS:
            raise PourInputError(f"protocol = {self.protocol!r}; valid protocols: {', '.join(PROTOCOLS)}")
        base = PROTOCOLS[self.protocol]
        # asked for, and not what the protocol holds anyway (params.json spells every choice out)
        given = {name for name in PROTOCOL_FIELDS if getattr(self, name) not in (None, getattr(base, name))}
        insertion = self.insertion if self.insertion is not None else base.insertion
        orientation = self.orientation if self.orientation is not None else base.orientation
        if insertion == "pile" and given & {"insert_lo", "insert_hi"}:
            raise PourInputError(
                f"insert_lo, insert_hi = {self.insert_lo!r}, {self.insert_hi!r} are for insertion = 'floor' "
                "or 'rising'; "
                "insertion = 'pile' puts the region just above the pile (slab_lo, slab_hi set it by hand)"
            )
        if orientation != "lammps" and "template_axis" in given:
            raise PourInputError(
                f"template_axis = {self.template_axis!r} is for orientation = 'lammps' (one template); "
                f"orientation = {orientation!r} has templates of its own"
            )
        if self.rate is None and (self.insert_fraction is not None or self.fraction is not None):
            object.__setattr__(self, "rate", 0.0)  # a fraction asked for explicitly: fix pour's own batches
        for name in PROTOCOL_FIELDS:  # resolve: params.json then holds every choice explicitly
            if getattr(self, name) is None:
                object.__setattr__(self, name, getattr(base, name))
        self._check()

    # -- validation --------------------------------------------------------
    def _check(self) -> None:
        def bad(msg):
            raise PourInputError(msg)

        if not (isinstance(self.alpha, (int, float)) and math.isfinite(self.alpha)) or not 1.0 <= self.alpha <= 2.0:
            bad(f"alpha = {self.alpha!r} is outside [1, 2]; alpha is 1 + l/d: 1 for spheres, up to 2")
        if int(self.n) != self.n or self.n < 1:
            bad(f"n = {self.n!r}: the number of particles must be a whole number >= 1")
        if int(self.seed) != self.seed or self.seed < 1:
            bad(f"seed = {self.seed!r} must be a whole number >= 1 (LAMMPS fix pour needs a positive seed)")
        if self.preset not in PRESETS:
            bad(f"preset = {self.preset!r}; valid presets: {', '.join(PRESETS)}")
        if self.quench_below is not None and not (math.isfinite(self.quench_below) and self.quench_below > 0):
            bad(f"quench_below = {self.quench_below!r} must be a positive KE per particle (mgd), or None (off)")
        if not (math.isfinite(self.quench_time) and self.quench_time > 0):
            bad(f"quench_time = {self.quench_time!r} must be a positive time (sqrt(d/g))")
        if self.settle_on not in SETTLE_ON:
            bad(f"settle_on = {self.settle_on!r}; valid: {', '.join(SETTLE_ON)}")
        if self.inertia not in INERTIA:
            bad(f"inertia = {self.inertia!r}; valid: {', '.join(INERTIA)}")
        if self.inertia == "point" and self.orientation == "uniform":
            # the templates along x, y, z have a diagonal tensor; the tilted ones need the molecule
            # header's products of inertia, whose order (Ixy Ixz Iyz against LAMMPS' internal yz xz xy)
            # is not checked here
            bad("inertia = 'point' needs templates along x, y or z (orientation 'lammps' or 'xyz'), not 'uniform'")
        for name, valid in (
            ("floor", FLOORS),
            ("insertion", INSERTIONS),
            ("fraction", FRACTIONS),
            ("orientation", ORIENTATIONS),
            ("template_axis", AXES),
        ):
            if getattr(self, name) not in valid:
                bad(f"{name} = {getattr(self, name)!r}; valid: {', '.join(valid)}")
        if not (math.isfinite(self.wall_friction) and self.wall_friction >= 0):
            bad(f"wall_friction = {self.wall_friction!r} must be a friction coefficient >= 0")
        if self.wall_friction > 0 and self.floor != "wall-hertz":
            bad(
                f"wall_friction = {self.wall_friction!r} needs floor = 'wall-hertz' (the other floors are frictionless)"
            )
        if not (math.isfinite(self.insert_fraction) and 0 < self.insert_fraction <= 1):
            bad(f"insert_fraction = {self.insert_fraction!r} must lie in (0, 1]")
        if not (
            math.isfinite(self.insert_lo) and math.isfinite(self.insert_hi) and 0 <= self.insert_lo < self.insert_hi
        ):
            bad(f"insert_lo, insert_hi = {self.insert_lo!r}, {self.insert_hi!r}: need 0 <= insert_lo < insert_hi (d)")
        if not (isinstance(self.rate, (int, float)) and math.isfinite(self.rate) and self.rate >= 0):
            bad(f"rate = {self.rate!r} must be a deposition rate >= 0 (sqrt(gd); 0: fix pour's fraction)")
        if int(self.insert_every) != self.insert_every or self.insert_every < 0:
            bad(f"insert_every = {self.insert_every!r}: 0 (fix pour's own schedule) or a number of steps >= 1")
        min_box = 2.0 * self.alpha + 1.0
        if not math.isfinite(self.box) or self.box < min_box * (1 - 1e-12):  # 3.4 at alpha 1.2 is 3.4 (rounding)
            bad(
                f"box = {self.box!r} d is too narrow: it must be at least 2*alpha + 1 = {min_box:.10g} d "
                "so that no particle touches its own periodic image"
            )
        for name in ("kn", "gamma_n", "dt", "ke_threshold"):
            v = getattr(self, name)
            if v is not None and not (math.isfinite(v) and v > 0):
                bad(f"{name} = {v!r} must be a positive number")
        for name in ("max_steps", "thermo_every", "chunk"):
            if int(getattr(self, name)) < 1:
                bad(f"{name} = {getattr(self, name)!r} must be >= 1")
        if self.traj_every < 0:
            bad(f"traj_every = {self.traj_every!r} must be >= 0 (0 writes no trajectory)")
        if not 0 < self.max_overlap < 1:
            bad(f"max_overlap = {self.max_overlap!r} must lie in (0, 1) d")
        lo, hi = self.slab
        if hi <= lo:
            bad(f"slab_hi = {hi:g} d must be above slab_lo = {lo:g} d (the insertion region's top and bottom)")
        if hi <= lo + 2 * self.r_mol:
            bad(f"insertion slab [{lo:g}, {hi:g}] d is thinner than one particle (2 R_mol = {2 * self.r_mol:g} d)")
        reach = self.pile_top + self.r_mol
        if self.insertion == "rising":
            if self.insert_every:
                bad(f"insertion = 'rising' pours one batch per region (insert_every = 0, not {self.insert_every!r})")
            if lo < 2 * self.r_mol:
                bad(f"insertion = 'rising': insert_lo = {lo:g} d must leave room above the surface (>= 2 R_mol)")
        elif lo < reach:
            bad(
                f"insertion slab starts at z = {lo:g} d, but the pile of {self.n} particles in a "
                f"{self.box:g} x {self.box:g} box reaches about z = {self.pile_top:.3g} d; "
                f"put slab_lo above {reach:.3g} d or widen the box"
            )
        if self.rate > 0:
            if self.insert_every:
                bad(f"rate = {self.rate!r} needs fix pour's own schedule (insert_every = 0, not {self.insert_every!r})")
            if self.rate > RATE_MAX:
                bad(
                    f"rate = {self.rate!r} sqrt(gd) is more than fix pour can place at alpha = {self.alpha:g}: "
                    f"at most {RATE_MAX:g} (sim.params.RATE_MAX, measured: bench/rate_limit.json)"
                )
            k = self.rate * self.box**2 * self.batch_steps * self.resolved.dt / self.particle_volume
            if k < 0.5:
                least = 0.5 * self.particle_volume / (self.box**2 * self.batch_steps * self.resolved.dt)
                bad(
                    f"rate = {self.rate!r} sqrt(gd) is less than one particle per batch in a {self.box:g} d box "
                    f"(a batch every {self.batch_steps} steps); the least is {least:.3g}, or widen the box"
                )

    # -- derived quantities -----------------------------------------------------
    @property
    def l(self) -> float:
        """Centre separation of the two spheres, in d."""
        return self.alpha - 1.0

    @property
    def is_dimer(self) -> bool:
        return self.alpha > 1.0

    @property
    def r_mol(self) -> float:
        """Radius of the sphere enclosing one particle (fix pour's R_mol), in d."""
        return self.l / 2 + 0.5

    @property
    def resolved(self) -> Preset:
        """The preset with any explicit overrides applied."""
        p = PRESETS[self.preset]
        return Preset(
            kn=self.kn if self.kn is not None else p.kn,
            gamma_n=self.gamma_n if self.gamma_n is not None else p.gamma_n,
            dt=self.dt if self.dt is not None else p.dt,
            ke_threshold=self.ke_threshold if self.ke_threshold is not None else p.ke_threshold,
        )

    @property
    def restitution(self) -> float:
        """Normal coefficient of restitution of a head-on collision of two particles of this pour in
        LAMMPS' gran/hooke: x'' + gamma_n x' + omega_0^2 x = 0 with omega_0^2 = K_n / m_eff (m_eff from
        the rigid masses: m for two dimers, m/2 for two spheres; K_n in mg/d), e = exp(-pi zeta /
        sqrt(1 - zeta^2)), zeta = gamma_n / (2 omega_0). The paper's three Table 1 rows all give 0.84
        for dimers (default: 0.839); 0 where the contact is overdamped."""
        p = self.resolved
        omega0 = math.sqrt(p.kn * (1.0 if self.is_dimer else 2.0))
        zeta = p.gamma_n / (2.0 * omega0)
        return math.exp(-math.pi * zeta / math.sqrt(1.0 - zeta * zeta)) if zeta < 1.0 else 0.0

    @property
    def pile_height(self) -> float:
        """Upper estimate of the settled pile's top, in d, at the loose PHI_LOOSE (the "pile" slab)."""
        return self.pile_estimate(PHI_LOOSE)

    def pile_estimate(self, phi: float) -> float:
        """Height (d) of a pile of the N particles at packing fraction ``phi``, plus 1 d: N V(alpha) / (phi L^2) + 1."""
        return self.n * float(dimer_volume(self.alpha)) / (phi * self.box**2) + 1.0

    @property
    def pile_top(self) -> float:
        """Estimate of the settled pile's highest point, in d: N V(alpha) / (PHI_POURED L^2) + 1.

        Above the measured top of every pour we made (e.g. N = 2000, box 10: 17.1, 23.9, 33.5 d
        at alpha = 1, 1.4, 2 against 18.5, 28.4, 35.9 estimated).
        """
        return self.pile_estimate(PHI_POURED)

    @property
    def slab(self) -> tuple[float, float]:
        """The insertion region's bottom and top, d above the floor (see ``Protocol.insertion``); for
        insertion = "rising" the first batch's (``rise_per_particle`` raises the later ones)."""
        if self.insertion == "pile":
            lo, thick = self.pile_height + self.r_mol + 2.0, max(4.0, 4 * self.r_mol)
        elif self.insertion == "rising":  # the first batch's region: above the bare floor
            lo, thick = self.insert_lo, self.insert_hi - self.insert_lo
        else:
            lo, thick = max(self.insert_lo, self.pile_top + self.r_mol), self.insert_hi - self.insert_lo
        lo = self.slab_lo if self.slab_lo is not None else lo
        hi = self.slab_hi if self.slab_hi is not None else lo + thick
        return float(lo), float(hi)

    @property
    def rise_per_particle(self) -> float:
        """insertion = "rising": how far the region rises per particle in (d): V(alpha) / (PHI_POURED L^2)."""
        return self.particle_volume / (PHI_POURED * self.box**2) if self.insertion == "rising" else 0.0

    @property
    def slab_top_last(self) -> float:
        """The top of the region the last particles fell from (d above the floor): the slab's top,
        raised for insertion = "rising" by the particles in before the last batch."""
        return self.slab[1] + self.rise_per_particle * max(0, self.n - self.batch_size)

    @property
    def drop_height(self) -> float:
        """Height above the floor (d) from which inserted particles have fallen: the region's top.

        fix pour gives each inserted particle the free-fall velocity from the top of the region.
        """
        return self.slab[1]

    @property
    def particle_volume(self) -> float:
        """V(alpha), the volume of one particle (d^3)."""
        return float(dimer_volume(self.alpha))

    @property
    def batch_steps(self) -> int:
        """Steps between fix pour's batches: its nfreq, the fall time sqrt(2 H / g) through the region in steps."""
        lo, hi = self.slab
        return int(math.sqrt(2.0 * (hi - lo)) / self.resolved.dt + 0.5)

    @property
    def batch_size(self) -> int:
        """Particles per batch: fix pour's nper for ``pour_vol`` (int(vol V_region / V_bounding), as it computes it)."""
        lo, hi = self.slab
        return int(self.pour_vol * self.box**2 * (hi - lo) / self.bounding_volume)

    @property
    def bounding_volume(self) -> float:
        """fix pour's volume of one particle: its bounding sphere, 4/3 pi R_mol^3 (d^3)."""
        return (4 / 3) * math.pi * self.r_mol**3

    @property
    def scheduled_rate(self) -> float:
        """The deposition rate fix pour's schedule delivers when every batch is full (sqrt(gd)):
        batch_size V(alpha) / (L^2 batch_steps dt). With ``rate`` > 0 it differs from it by rounding
        the batch to whole particles."""
        return self.batch_size * self.particle_volume / (self.box**2 * self.batch_steps * self.resolved.dt)

    @property
    def top_fraction(self) -> float:
        """Particle volume fraction of a full batch in the region's top 2 R_mol (see RATE_MAX):
        batch_size sqrt(2 R_mol / H) V(alpha) / (L^2 2 R_mol)."""
        lo, hi = self.slab
        h, r = hi - lo, self.r_mol
        return self.batch_size * math.sqrt(min(1.0, 2 * r / h)) * self.particle_volume / (self.box**2 * min(h, 2 * r))

    @property
    def pour_vol(self) -> float:
        """fix pour's ``vol``: from ``rate`` (a vol whose nper is the rate's batch, k + 1/2 of them so
        that fix pour's int() lands on k), else insert_fraction, scaled by V_bounding / V(alpha) for
        fraction = "true"."""
        if self.rate > 0:
            lo, hi = self.slab
            t = self.batch_steps * self.resolved.dt
            k = max(1, round(self.rate * self.box**2 * t / self.particle_volume))
            return float((k + 0.5) * self.bounding_volume / (self.box**2 * (hi - lo)))
        if self.fraction == "lammps" or not self.is_dimer:  # a sphere is its own bounding sphere
            return float(self.insert_fraction)
        return float(self.insert_fraction * (4 / 3) * math.pi * self.r_mol**3 / float(dimer_volume(self.alpha)))

    @property
    def templates(self) -> list[tuple[str, str | tuple[float, float, float]]]:
        """Molecule templates (file stem, axis) fix pour draws from, in equal fractions; the axis is
        "x", "y" or "z", or a unit vector (``sim.inputs.molecule_text`` takes either)."""
        if self.orientation == "lammps":
            return [(f"dimer_{self.template_axis}", self.template_axis)]
        if self.orientation == "xyz":
            return [(f"dimer_{a}", a) for a in AXES]
        k = UNIFORM_TEMPLATES  # Fibonacci lattice on the upper half sphere (a dimer's axis is +-u)
        out = []
        for i in range(k):
            z = (i + 0.5) / k
            r, t = math.sqrt(1.0 - z * z), math.pi * (1.0 + math.sqrt(5.0)) * (i + 0.5)
            out.append((f"dimer_u{i:02d}", (r * math.cos(t), r * math.sin(t), z)))
        return out

    @classmethod
    def flags(cls) -> list[tuple[str, type, dict, object]]:
        """(name, type, flag metadata, default) of every field that is a command-line flag, in field order."""
        types = {"float": float, "int": int, "str": str}
        out = []
        for f in dataclasses.fields(cls):
            if "flag" in f.metadata:
                kind = types[str(f.type).split(" |")[0]]
                default = None if f.default is dataclasses.MISSING else f.default
                out.append((f.name, kind, f.metadata["flag"], default))
        return out

    def to_dict(self) -> dict:
        return dataclasses.asdict(self)

    @classmethod
    def changed_fields(cls, old: dict, new: dict) -> dict:
        """The fields in which params.json ``old`` and ``new`` (both ``to_dict()``) differ, as
        {field: (old value, new value)}: a field missing from ``old`` (written before the field
        existed) counts as its default, which reproduces what that older pour did; a field ``old``
        has and ``new`` does not (retired) differs, with new value None."""
        defaults = {f.name: f.default for f in dataclasses.fields(cls) if f.default is not dataclasses.MISSING}
        out = {k: (old.get(k), v) for k, v in new.items() if old.get(k, defaults.get(k, v)) != v}
        out.update({k: (old[k], None) for k in set(old) - set(new)})
        return out

    @classmethod
    def same_run(cls, old: dict, new: dict) -> bool:
        """Whether params.json ``old`` describes the run of ``new`` (``changed_fields`` finds none)."""
        return not cls.changed_fields(old, new)

    @classmethod
    def from_dict(cls, d: dict) -> PourParams:
        names = {f.name for f in dataclasses.fields(cls)}
        unknown = set(d) - names
        if unknown:
            raise PourInputError(f"unknown pour parameters {sorted(unknown)}; valid: {sorted(names)}")
        return cls(**d)

    def lammps_variables(self) -> dict[str, str]:
        """The deck's variables, in LAMMPS units (stiffness x pi/6, energy in mgd)."""
        p = self.resolved
        lo, hi = self.slab
        skin = 0.3
        return {
            "alpha": repr(float(self.alpha)),
            "n": str(int(self.n)),
            "box": repr(float(self.box)),
            "seed": str(int(self.seed)),
            "is_dimer": "1" if self.is_dimer else "0",
            "spheres_per_particle": "2" if self.is_dimer else "1",
            "rough_floor": "1" if self.floor == "rough" else "0",
            "wall_model": "hertz/history" if self.floor == "wall-hertz" else "hooke",
            "wall_xmu": repr(float(self.wall_friction)),
            "wall_damp": "1" if self.wall_friction > 0 else "0",
            # insertion = "rising": one fix pour period a stage (the deck's rising loop)
            "insert_run": str(
                self.batch_steps if self.insertion == "rising" else int(self.insert_every or self.thermo_every)
            ),
            "insert_pre": "yes" if self.insert_every else "no",
            "kn": repr(p.kn * math.pi / 6),
            "gamma_n": repr(p.gamma_n),
            "dt": repr(p.dt),
            "ke_threshold": repr(p.ke_threshold),
            "max_steps": str(int(self.max_steps)),
            "max_overlap": repr(self.max_overlap),
            "slab_lo": repr(lo),
            "slab_hi": repr(hi),
            "zlo": "-1.0",
            "zhi": repr(hi + self.rise_per_particle * self.n + 1.0),
            "insert_rising": "1" if self.insertion == "rising" else "0",
            "rise_per_particle": repr(self.rise_per_particle),
            "pour_vol": repr(self.pour_vol),
            "skin": repr(skin),
            "contact_model": "hooke",
            "neigh_every": "1",
            "neigh_delay": "0",
            "procs_z": "1",  # MPI ranks split the box in x and y only (sim/driver.py, "Cost of a step")
            "comm_cutoff": repr(1.0 + skin),  # the neighbour cutoff; see "Cost of a step"
            "thermo_every": str(int(self.thermo_every)),
            "halt_every": str(max(1, int(self.thermo_every) // 4)),
            "chunk": str(int(self.chunk)),
            "traj_every": str(int(self.traj_every)),
            "settle_ke": "keper" if self.settle_on == "all" else "kebulk",
            "quench_below": repr(self.quench_below or 0.0),
            "quench_gamma": repr(math.pi / 6 / self.quench_time if self.quench_below else 0.0),
            "bulk_floor_cut": repr(BULK_CUT),
            "bulk_top_cut": repr(BULK_CUT),
        }
