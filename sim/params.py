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
from dataclasses import dataclass

__all__ = ["Preset", "PRESETS", "PourParams", "PourInputError", "dimer_volume"]


class PourInputError(ValueError):
    """A pour parameter is invalid; the message names it and the valid values."""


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

FLOORS = ("rough", "flat")
SETTLE_ON = ("all", "bulk")
BULK_CUT = 5.0  # d: the analysis' default floor_cut and top_cut (spec, "Bulk")
PHI_LOOSE = 0.55  # lower bound on a poured packing's density, for the pile estimate


def dimer_volume(alpha: float) -> float:
    """Volume of a dimer of aspect ratio alpha, in d^3 (the one closed form, in dimerviz.packing)."""
    from dimerviz.packing import dimer_volume as v
    return float(v(alpha))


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
    floor : "rough" (frozen random sphere layer on a frictionless wall) or "flat".
    kn, gamma_n, dt, ke_threshold : override the preset's values (mg/d, -, sqrt(d/g), mgd).
    max_steps : step limit; a pour that reaches it records settled = false.
    slab_lo, slab_hi : insertion slab in d; default just above the estimated pile.
    max_overlap : overlap (in d) taken as a blow-up. 0.1 by default: a soft-preset
        dimer falling 30 d hits the floor with ~8% overlap, a real blow-up
        (dt too large) goes to ~1.
    traj_every : write a trajectory frame every K steps (0: none).
    settle_on : "all": the pour is settled when the kinetic energy per particle of all
        dimers is below ke_threshold (the paper's rule); "bulk": of the dimers in the
        bulk the analysis measures (atoms 5 d above the floor and 5 d below the top).
        See the README, "When a pour may stop", for what each costs and changes.
    quench_below : opt-in quench: settling chunks that start with a KE per particle
        below this (mgd) run with viscous drag on every atom (None: off, the paper's protocol).
    quench_time : the drag's time constant m / gamma in sqrt(d/g) (gamma = (pi/6) / quench_time).
    """

    alpha: float
    n: int
    box: float
    seed: int = 1
    preset: str = "default"
    floor: str = "rough"
    kn: float | None = None
    gamma_n: float | None = None
    dt: float | None = None
    ke_threshold: float | None = None
    max_steps: int = 3_000_000
    slab_lo: float | None = None
    slab_hi: float | None = None
    max_overlap: float = 0.1
    traj_every: int = 0
    settle_on: str = "all"
    quench_below: float | None = None
    quench_time: float = 1.0
    thermo_every: int = 1000
    chunk: int = 10_000

    def __post_init__(self):
        self._check()

    # -- validation --------------------------------------------------------
    def _check(self) -> None:
        def bad(msg):
            raise PourInputError(msg)

        if not (isinstance(self.alpha, (int, float)) and math.isfinite(self.alpha)) or not 1.0 <= self.alpha <= 2.0:
            bad(f"alpha = {self.alpha!r} is outside [1, 2]; alpha = 1 + l/d, use 1 for spheres, up to 2")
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
        if self.floor not in FLOORS:
            bad(f"floor = {self.floor!r}; valid floors: {', '.join(FLOORS)}")
        min_box = 2.0 * self.alpha + 1.0
        if not math.isfinite(self.box) or self.box < min_box:
            bad(f"box = {self.box!r} d is too narrow: it must be at least 2*alpha + 1 = {min_box:g} d "
                "so that no particle touches its own periodic image")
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
        if hi <= lo + 2 * self.r_mol:
            bad(f"insertion slab [{lo:g}, {hi:g}] d is thinner than one particle (2 R_mol = {2*self.r_mol:g} d)")
        reach = self.pile_height + self.r_mol
        if lo < reach:
            bad(f"insertion slab starts at z = {lo:g} d, but the pile of {self.n} particles in a "
                f"{self.box:g} x {self.box:g} box reaches about z = {self.pile_height:.3g} d; "
                f"put slab_lo above {reach:.3g} d or widen the box")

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
    def pile_height(self) -> float:
        """Upper estimate of the settled pile's top, in d: N V(alpha) / (phi_loose L^2) + 1."""
        return self.n * dimer_volume(self.alpha) / (PHI_LOOSE * self.box**2) + 1.0

    @property
    def slab(self) -> tuple[float, float]:
        lo = self.slab_lo if self.slab_lo is not None else self.pile_height + self.r_mol + 2.0
        hi = self.slab_hi if self.slab_hi is not None else lo + max(4.0, 4 * self.r_mol)
        return float(lo), float(hi)

    def to_dict(self) -> dict:
        return dataclasses.asdict(self)

    @classmethod
    def from_dict(cls, d: dict) -> "PourParams":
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
            "kn": repr(p.kn * math.pi / 6),
            "gamma_n": repr(p.gamma_n),
            "dt": repr(p.dt),
            "ke_threshold": repr(p.ke_threshold),
            "max_steps": str(int(self.max_steps)),
            "max_overlap": repr(self.max_overlap),
            "slab_lo": repr(lo),
            "slab_hi": repr(hi),
            "zlo": "-1.0",
            "zhi": repr(hi + 1.0),
            "pour_vol": "0.3",
            "skin": repr(skin),
            "contact_model": "hooke",
            "neigh_every": "1",
            "neigh_delay": "0",
            "procs_z": "1",  # MPI ranks split the box in x and y only (README, "Cost of a step")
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
