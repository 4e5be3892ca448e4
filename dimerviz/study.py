"""Studies: pour and analyse every point of a sweep of pour choices, then aggregate over seeds.

A study is a product: ``presets`` x ``alphas`` x ``seeds`` x the *points*, where the points are
the full product of the ``grid`` axes (any ``sim.PourParams`` field, a list of values each) and
any number of named ``variants`` (one-off combinations of fields, each applied to the grid's
baseline: the first value of every axis). Every run is a ``sim`` run directory named by the
fields it differs by from the study's base (``rate-0.05_floor-flat_a1.4_s2``; the base is
``sim.PourParams(alpha, seed, n, box, **pour)``), so a study grows in place: adding a value, a
seed, a variant or an axis whose first value is the base's leaves every finished run where it is.

Layout of a study directory (signac's workspace of state points is the model)::

    study.json                 the spec (the latest that ran) and where it came from
    runs/<name>/               a sim run directory (params.json: every field) + analysis.json
    summary.json, summary.csv  per point: mean and standard error over seeds of every scalar
    figures/*.png, report.html written by :mod:`dimerviz.report`

Resumable and idempotent: a finished run (its ``analysis.json`` exists, written atomically and
last) is skipped; an unfinished pour resumes from its checkpoint (``sim.pour(resume=True)``); a run
directory whose params.json differs from what the spec now asks is refused before anything runs,
naming the runs and the fields. One code path runs everywhere: runs are tasks submitted to a
``concurrent.futures.Executor``, a local process pool (``--jobs``) or a Dask cluster's
(``Client.get_executor()``, ``--scheduler``). Ctrl-C stops the workers and their pours at once:
finished runs are kept, running ones resume from their last checkpoint on the next run.

Standard error: s / sqrt(k) over the k seeds (sample standard deviation s, ddof = 1; NaN for one).
"""

from __future__ import annotations

import dataclasses
import itertools
import json
import sys
import time
from concurrent.futures import ProcessPoolExecutor, as_completed
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from dimerbase.atomic import write_json, write_text
from dimerbase.errors import DimervizError
from dimerbase.processes import DirectoryLock, end_with_parent
from dimerbase.progress import progress_bar
from dimerbase.rundir import RunDirectory

from .analysis import metrics

__all__ = [
    "StudySpec",
    "Run",
    "run_study",
    "run_one",
    "aggregate",
    "plan",
    "adopt",
    "adoptable",
    "load_toml",
    "mean_se",
    "SCALARS",
    "OWN",
]

# the study's scalar columns: the analysis' scalar metrics, declared once (analysis.metrics)
SCALARS = [m.key for m in metrics((4, 6))]
OWN = ("alpha", "seed", "preset")  # the study's own axes: never grid or variant keys
COST = ("steps", "wall_seconds")  # each point's cost columns (mean over seeds)


def load_toml(text: str) -> dict:
    """TOML text as a dict: ``tomllib`` (Python 3.11+), else ``tomli`` (its backport, a dependency on 3.10)."""
    try:
        import tomllib
    except ModuleNotFoundError:  # Python 3.10
        import tomli as tomllib
    return tomllib.loads(text)


def _toml_error() -> type:
    try:
        import tomllib
    except ModuleNotFoundError:
        import tomli as tomllib
    return tomllib.TOMLDecodeError


def _number(where: str, name: str, v, integer: bool = False):
    """``v`` as a float (or int) if it is a real number of that kind, else DimervizError naming ``name``."""
    ok = isinstance(v, (int, float, np.integer, np.floating)) and not isinstance(v, bool) and np.isfinite(v)
    if integer:
        ok = ok and float(v).is_integer()
    if not ok:
        kind = "a whole number" if integer else "a number"
        raise DimervizError(f"{where}{name} = {v!r}: expected {kind}")
    return int(v) if integer else float(v)


def value_name(v) -> str:
    """A value as it appears in a run's name: distinct values give distinct names (floats by their
    shortest round-trip repr, ``2.0`` as ``2``), so two runs of different parameters never share a folder."""
    if isinstance(v, float):
        s = repr(v)
        return s[:-2] if s.endswith(".0") else s
    return str(v).replace("/", "-").replace(" ", "-")


def _pour_fields() -> dict:
    """Every ``sim.PourParams`` field a study may set (grid, variant or pour), with its type."""
    import sim

    return {f.name: f for f in dataclasses.fields(sim.PourParams) if f.name not in OWN}


def _field_type(f) -> type:
    return {"float": float, "int": int, "str": str}[str(f.type).split(" |")[0]]


def _check_value(where: str, key: str, v, fields: dict):
    """``v`` checked against the type of PourParams field ``key`` (ints are floats where a float is asked)."""
    if key not in fields:
        raise DimervizError(
            f"{where}unknown pour field {key!r} (alpha, seed and preset are the study's own: alphas, seeds, "
            f"presets); valid fields: {', '.join(sorted(fields))}"
        )
    kind = _field_type(fields[key])
    if kind is str:
        if not isinstance(v, str):
            raise DimervizError(f"{where}{key} = {v!r}: expected a name (a string)")
        choices = (fields[key].metadata.get("flag") or {}).get("choices")
        if choices and v not in choices:
            raise DimervizError(f"{where}{key} = {v!r}; valid: {', '.join(choices)}")
        return v
    return _number(where, key, v, integer=kind is int)


@dataclass(frozen=True)
class Run:
    """One pour of a study: its folder name, the point it belongs to and its full ``PourParams`` keywords."""

    name: str
    point: str  # the point's label: "" (no grid, no variant), "rate=0.05, floor=flat" or a variant's name
    variant: str | None
    fields: dict  # the point's own fields (grid values or the variant's), as the study file gives them
    differs: dict  # the fields by which the run differs from the study's base (its name)
    preset: str
    alpha: float
    seed: int
    pour: dict  # sim.PourParams(**pour)


@dataclass(frozen=True)
class StudySpec:
    """What a study pours: ``presets`` x ``alphas`` x ``seeds`` x (the ``grid``'s product and ``variants``).

    Parameters
    ----------
    alphas : aspect ratios in [1, 2].
    seeds : a count k (seeds 1..k) or an explicit list of seeds >= 1.
    n, box : dimers per pour and lateral box (d); the base of every run (a grid axis may vary them).
    presets : names of ``sim.PRESETS``.
    floor_cut, top_cut : the analysis' bulk cuts (d).
    pour : ``sim.PourParams`` fields shared by every run (e.g. {"floor": "flat"}).
    grid : field -> list of values; every combination is a point (``rate = [0.05, 0.1, 0.2]``).
    variants : tables with a ``name`` and fields, each one point: the grid's baseline (the first
        value of each axis) with those fields replaced; ``alphas`` in a variant pours it at those of
        the study's alphas only (an orientation choice means nothing for spheres).
    replay : analyse every k-th frame of each run's trajectory into ``replay.json`` (0: off; needs
        ``traj_every`` > 0 in the pour fields); :func:`dimerviz.replay.replay`.
    order : "point" (every seed of a point, then the next point: a partial study holds whole points)
        or "seed" (every point at seed 1, then seed 2: a partial study compares every point early).
        Which runs exist does not depend on it, so it may change between runs of a study.

    Every field is checked here, before anything is created: types, the PourParams field names
    and choices, and every run's PourParams; ``where`` prefixes messages (the file's name).
    """

    alphas: tuple
    seeds: tuple = 3
    n: int = 2000
    box: float = 10.0
    presets: tuple = ("default",)
    floor_cut: float = 5.0
    top_cut: float = 5.0
    pour: dict = field(default_factory=dict)
    grid: dict = field(default_factory=dict)
    variants: tuple = ()
    replay: int = 0
    order: str = "point"
    where: str = field(default="", compare=False, repr=False)

    def __post_init__(self):
        w = self.where

        def set_(k, v):
            return object.__setattr__(self, k, v)

        # One rule for both lists: a list, or one value of its kind (alphas = 1.4, presets = "soft");
        # never a comma-separated string (that is the command line's spelling, not TOML's)
        if isinstance(self.alphas, (int, float)) and not isinstance(self.alphas, bool):
            set_("alphas", (self.alphas,))
        if isinstance(self.alphas, (str, bytes)) or not hasattr(self.alphas, "__iter__"):
            raise DimervizError(
                f"{w}alphas = {self.alphas!r}: expected a list of numbers or one number, e.g. [1.2, 1.4, 2] or 1.4"
            )
        set_("alphas", tuple(_number(w, "alphas[]", a) for a in self.alphas))
        if isinstance(self.presets, str):
            if "," in self.presets:
                raise DimervizError(
                    f'{w}presets = {self.presets!r}: expected a list of names or one name, e.g. ["soft", "default"]'
                )
            set_("presets", (self.presets,))
        if isinstance(self.presets, (bytes, int, float)) or not all(isinstance(p, str) for p in self.presets):
            raise DimervizError(
                f'{w}presets = {self.presets!r}: expected a list of names or one name, e.g. ["default"] or "soft"'
            )
        set_("presets", tuple(self.presets))
        if isinstance(self.seeds, (list, tuple)):
            set_("seeds", tuple(_number(w, "seeds[]", s, integer=True) for s in self.seeds))
            if not self.seeds or min(self.seeds) < 1 or len(set(self.seeds)) != len(self.seeds):
                raise DimervizError(f"{w}seeds = {list(self.seeds)}: expected distinct whole numbers >= 1")
        else:
            k = _number(w, "seeds", self.seeds, integer=True)
            if k < 1:
                raise DimervizError(f"{w}seeds = {k!r}: expected an integer >= 1 (seeds 1..N are poured) or a list")
            set_("seeds", tuple(range(1, k + 1)))
        set_("n", _number(w, "n", self.n, integer=True))
        for k in ("box", "floor_cut", "top_cut"):
            set_(k, _number(w, k, getattr(self, k)))
        set_("replay", _number(w, "replay", self.replay, integer=True))
        if self.order not in ("point", "seed"):
            raise DimervizError(
                f"{w}order = {self.order!r}; valid: point (whole points first), seed (whole seeds first)"
            )
        if self.replay < 0:
            raise DimervizError(f"{w}replay = {self.replay}: expected 0 (off) or k >= 1 (every k-th frame)")
        for k, want in (("pour", "pour = {floor = 'flat'}"), ("grid", "[grid] rate = [0.1, 0.2]")):
            if not isinstance(getattr(self, k), dict):
                raise DimervizError(f"{w}{k} = {getattr(self, k)!r}: expected a table, e.g. {want}")
        if not self.alphas:
            raise DimervizError(f"{w}a study needs at least one alpha (--alphas 1.2,1.4)")
        bad = [a for a in self.alphas if not 1.0 <= a <= 2.0]
        if bad:
            raise DimervizError(f"{w}alphas {bad} are outside [1, 2]")
        if len(set(self.alphas)) != len(self.alphas):
            raise DimervizError(f"{w}alphas {list(self.alphas)} repeat a value")
        if self.n < 1:
            raise DimervizError(f"{w}n = {self.n!r}: expected an integer >= 1 (particles per pour)")
        from sim.params import PRESETS  # the one list of presets (names and numbers)

        badp = [p for p in self.presets if p not in PRESETS]
        if badp or not self.presets:
            raise DimervizError(f"{w}presets {badp or '[]'} unknown; choose from {list(PRESETS)}")
        fields_ = _pour_fields()
        set_("pour", {k: _check_value(f"{w}pour: ", k, v, fields_) for k, v in self.pour.items()})
        grid = {}
        for k, vs in self.grid.items():
            if not isinstance(vs, (list, tuple)) or not vs:
                raise DimervizError(f"{w}grid: {k} = {vs!r}: expected a list of values, e.g. {k} = [a, b]")
            vals = tuple(_check_value(f"{w}grid: ", k, v, fields_) for v in vs)
            if len(set(vals)) != len(vals):
                raise DimervizError(f"{w}grid: {k} = {list(vals)} repeats a value")
            grid[k] = vals
        set_("grid", grid)
        variants, names = [], set()
        vlist = self.variants if isinstance(self.variants, (list, tuple)) else None
        if vlist is None or not all(isinstance(v, dict) for v in vlist):
            raise DimervizError(f'{w}variant: expected [[variant]] tables, e.g. [[variant]] name = "f" floor = "flat"')
        for i, v in enumerate(vlist):
            v = dict(v)
            name = v.pop("name", None)
            only = v.pop("alphas", None)  # a variant that applies to some alphas only
            if not isinstance(name, str) or not name.strip():
                raise DimervizError(f'{w}variant {i + 1}: give it a name (name = "flat floor")')
            if name in names:
                raise DimervizError(f"{w}variant {name!r} appears twice")
            if not v:
                raise DimervizError(f'{w}variant {name!r} changes no field; add one, e.g. floor = "flat"')
            names.add(name)
            entry = {"name": name, **{k: _check_value(f"{w}variant {name!r}: ", k, x, fields_) for k, x in v.items()}}
            if only is not None:
                only = [only] if isinstance(only, (int, float)) else only
                alist = tuple(_number(f"{w}variant {name!r}: ", "alphas[]", a) for a in only)
                if not alist or not set(alist) <= set(self.alphas):
                    raise DimervizError(
                        f"{w}variant {name!r}: alphas = {list(alist)} must be some of the study's alphas "
                        f"{list(self.alphas)}"
                    )
                entry["alphas"] = alist
            variants.append(entry)
        set_("variants", tuple(variants))

    REQUIRED_IN_FILE = ("alphas", "n", "presets")  # the costly choices: a study file states them
    FILE_KEYS = {"variant": "variants"}  # TOML's [[variant]] tables are the field ``variants``

    @classmethod
    def from_toml(cls, path: Path | str, overrides: dict | None = None) -> StudySpec:
        """Read a study file; ``overrides`` (the command line's flags) replace its fields, except that
        an overriding ``pour`` table is merged into the file's (``--floor flat`` keeps its other pour fields).

        The file must state ``alphas``, ``n`` and ``presets`` unless the overrides
        give them: a forgotten ``n`` silently meant hours of 2,000-dimer pours.
        """
        path = Path(path)
        try:
            d = load_toml(path.read_text(encoding="utf-8-sig"))
        except (OSError, UnicodeDecodeError, _toml_error()) as e:
            raise DimervizError(f"{path}: cannot read the study file ({e})") from None
        d = {cls.FILE_KEYS.get(k, k): v for k, v in d.items()}
        fields_ = {f for f in cls.__dataclass_fields__ if f != "where"}
        unknown = set(d) - fields_
        if unknown:
            valid = sorted({k for k in fields_ if k != "variants"} | {"variant"})
            raise DimervizError(f"{path}: unknown keys {sorted(unknown)}; valid: {valid}")
        overrides = dict(overrides or {})
        if isinstance(d.get("pour"), dict) and "pour" in overrides:
            overrides["pour"] = {**d["pour"], **overrides["pour"]}
        d.update(overrides)
        missing = [k for k in cls.REQUIRED_IN_FILE if k not in d]
        if missing:
            raise DimervizError(
                f"{path}: the study file does not say {', '.join(missing)}; add e.g. "
                + ", ".join(
                    {"alphas": "alphas = [1.2, 1.4]", "n": "n = 2000", "presets": 'presets = ["default"]'}[k]
                    for k in missing
                )
                + " (or give --"
                + ", --".join("preset" if k == "presets" else k for k in missing)
                + ")"
            )
        return cls(**d, where=f"{path}: ")

    def to_dict(self) -> dict:
        d = {k: getattr(self, k) for k in self.__dataclass_fields__ if k != "where"}
        d["alphas"], d["presets"], d["seeds"] = list(self.alphas), list(self.presets), list(self.seeds)
        d["grid"] = {k: list(v) for k, v in self.grid.items()}
        d["variants"] = [{k: list(x) if k == "alphas" else x for k, x in v.items()} for v in self.variants]
        return d

    # -- the runs ----------------------------------------------------------------
    def points(self) -> list[tuple[str, str | None, dict]]:
        """(label, variant name or None, fields) of every point: the grid's product, then the variants."""
        axes = list(self.grid)
        out = []
        for combo in itertools.product(*(self.grid[k] for k in axes)):
            f = dict(zip(axes, combo))
            out.append((", ".join(f"{k}={value_name(v)}" for k, v in f.items()), None, f))
        base = {k: vs[0] for k, vs in self.grid.items()}
        for v in self.variants:
            own = {k: x for k, x in v.items() if k not in ("name", "alphas")}
            out.append((v["name"], v["name"], {**base, **own}))
        return out

    def alphas_of(self, variant: str | None) -> tuple:
        """The alphas a point is poured at: the study's, or a variant's own ``alphas``."""
        v = next((v for v in self.variants if v["name"] == variant), {}) if variant else {}
        return v.get("alphas", self.alphas)

    def runs(self) -> list[Run]:
        """Every run, in the order they are poured: point by point (then seed, preset, alpha), or with
        ``order = "seed"`` seed by seed (then point). Refuses two points that pour the same runs, and
        names that could collide, and checks each run's ``sim.PourParams`` (a bad value stops here)."""
        runs = self._runs()
        if self.order == "seed":
            seeds = {s: k for k, s in enumerate(self.seeds)}
            runs.sort(key=lambda r: seeds[r.seed])  # stable: points keep their order within a seed
        return runs

    def _runs(self) -> list[Run]:
        import sim

        out, seen = [], {}
        for label, variant, fields_ in self.points():
            for seed in self.seeds:
                for preset in self.presets:
                    for alpha in self.alphas_of(variant):
                        base_kw = dict(alpha=alpha, n=self.n, box=self.box, seed=seed, preset="default", **self.pour)
                        kw = {**base_kw, "preset": preset}
                        try:
                            base = sim.PourParams(**base_kw).to_dict()
                            own = sim.PRESETS[preset]  # a preset's own value is no override (same params.json)
                            kw.update({k: v for k, v in fields_.items() if getattr(own, k, None) != v})
                            params = sim.PourParams(**kw).to_dict()
                        except sim.PourInputError as e:
                            what = f"{label or 'the study'}, alpha {alpha:g}, seed {seed}, preset {preset}"
                            raise DimervizError(f"{self.where}{what}: {e}") from None
                        differs = {k: v for k, v in {**fields_, "preset": preset}.items() if params[k] != base[k]}
                        name = "_".join(
                            [f"{k}-{value_name(v)}" for k, v in differs.items()]
                            + [f"a{value_name(float(alpha))}", f"s{seed}"]
                        )
                        if name in seen:
                            other = seen[name]
                            same = other.pour == params
                            this = f"variant {variant!r}" if variant else f"point {label!r}"
                            that = f"variant {other.variant!r}" if other.variant else f"point {other.point!r}"
                            raise DimervizError(
                                f"{self.where}{this} pours the same runs as {that}; remove one of them"
                                if same
                                else f"{self.where}{this} would share the folder runs/{name} with {that}; "
                                "make the values differ"
                            )
                        run = Run(name, label, variant, fields_, differs, preset, alpha, seed, params)
                        seen[name] = run
                        out.append(run)
        return out

    def check_pours(self) -> list[Run]:
        """Build every run's ``sim.PourParams`` now, so a bad field stops the study before any pour."""
        runs = self.runs()
        if self.replay and not any(r.pour["traj_every"] for r in runs):
            raise DimervizError(f"{self.where}replay = {self.replay} needs a trajectory: set pour.traj_every = K")
        return runs


def run_one(spec: StudySpec, run: Run, root: str) -> dict:
    """Pour (or resume, or reuse) and analyse one run of ``spec``; return its row.

    A task for a process pool or a dask cluster: its arguments pickle (a frozen StudySpec and Run do).
    """
    import warnings

    import sim

    from .analysis import analyze
    from .readers import DoubtfulInputWarning, read_packing

    folder = Path(root) / "runs" / run.name
    done = folder / RunDirectory.ANALYSIS
    if done.exists():
        return _row(json.loads(done.read_text()), run, reused=True)
    t0 = time.perf_counter()
    meta = sim.pour(sim.PourParams(**run.pour), folder, resume=True, progress=False, quiet=True)
    t_pour = time.perf_counter() - t0
    t0 = time.perf_counter()
    with warnings.catch_warnings():  # the run's doubts are recorded in its row (settled, resumed), said once
        warnings.simplefilter("ignore", DoubtfulInputWarning)
        res = analyze(read_packing(folder), floor_cut=spec.floor_cut, top_cut=spec.top_cut)
    d = res.to_dict()
    d["run"] = {
        "name": run.name,
        "point": run.point,
        "variant": run.variant,
        "fields": run.fields,
        "preset": run.preset,
        "alpha": run.alpha,
        "seed": run.seed,
        "steps": meta["steps"],
        "settled": meta["settled"],
        "resumed": meta["resumed"],
        "resume_exact": meta.get("resume_exact", True),
        "pour_wall_seconds": meta["wall_seconds"],
        "study_pour_seconds": t_pour,
        "analysis_seconds": time.perf_counter() - t0,
        "lammps_version": meta.get("lammps_version"),
        "deposition_rate": meta.get("deposition_rate"),
        "floor_cut": spec.floor_cut,
        "top_cut": spec.top_cut,
    }
    if spec.replay and run.pour["traj_every"]:
        from .replay import replay

        write_json(folder / "replay.json", replay(folder, every=spec.replay, floor_cut=spec.floor_cut,
                                                   top_cut=spec.top_cut))  # fmt: skip
    write_json(done, d)  # last: its presence means the run is finished
    return _row(d, run, reused=False)


def _row(d: dict, run: Run, reused: bool) -> dict:
    row = {"point": run.point, "variant": run.variant, **run.fields, "preset": run.preset, "alpha": run.alpha,
           "seed": run.seed, "reused": reused}  # fmt: skip
    row.update({k: d.get(k) for k in SCALARS})
    for k, f in enumerate(d["type_fractions"]):
        row[f"type{k + 1}_fraction"] = f
    for k, f in enumerate(d["type_fractions_adjusted"]):
        row[f"type{k + 1}_fraction_adjusted"] = f
    rate = d["run"].get("deposition_rate") or {}
    row["rate_realised"] = rate.get("realised")  # sqrt(gd), what fix pour delivered (sim.log.deposition_rate)
    row["short_batches"] = rate.get("short_batches")
    row["steps"] = d["run"]["steps"]
    row["wall_seconds"] = d["run"]["pour_wall_seconds"] + d["run"]["analysis_seconds"]
    row["settled"] = d["run"]["settled"]
    row["resumed"] = d["run"].get("resumed", False)
    row["resume_exact"] = d["run"].get("resume_exact", True)
    return row


def mean_se(values) -> tuple[float, float]:
    """Mean and standard error (s / sqrt(k), ddof 1; NaN for one value) of the finite values (None: skipped)."""
    v = np.array([np.nan if x is None else x for x in values], float)
    v = v[np.isfinite(v)]
    if not len(v):
        return float("nan"), float("nan")
    se = float(v.std(ddof=1) / np.sqrt(len(v))) if len(v) > 1 else float("nan")
    return float(v.mean()), se


def _mean_curve(curves: list[dict]) -> dict:
    r = curves[0]["r"]
    vals = np.array([[np.nan if x is None else x for x in c["value"]] for c in curves if c["r"] == r], float)
    import warnings

    with warnings.catch_warnings():  # an all-NaN shell (S2 at alpha = 1) stays NaN
        warnings.simplefilter("ignore", RuntimeWarning)
        m = np.nanmean(vals, axis=0) if len(vals) else np.full(len(r), np.nan)
    return {"r": r, "value": [None if not np.isfinite(x) else float(x) for x in m]}


def _mean_hist(hs: list[dict]) -> dict:
    n = max(len(h["p"]) for h in hs)
    p = np.zeros(n)
    for h in hs:
        p[: len(h["p"])] += np.array(h["p"])
    return {"value": list(range(n)), "p": (p / len(hs)).tolist()}


def _mean_binned(hs: list[dict]) -> dict | None:
    """Mean density of a binned curve ({"edges", "density", ...}) over runs with the same bins."""
    hs = [h for h in hs if h]
    if not hs:
        return None
    e = hs[0]["edges"]
    dens = np.array([h["density"] for h in hs if h["edges"] == e], float)
    return {"edges": e, "density": dens.mean(axis=0).tolist(), "n_runs": len(dens)}


def _resolved(pour: dict, k: str):
    """Field ``k`` of a run's PourParams as it ran: a preset's value where the field is None (kn, ...)."""
    if pour.get(k) is None and k in ("kn", "gamma_n", "dt", "ke_threshold"):
        import sim

        return getattr(sim.PourParams(**pour).resolved, k)
    return pour.get(k)


FLAGS = ("point", "variant", "preset", "alpha", "seed", "reused", "settled", "resumed", "resume_exact")


def columns(spec: StudySpec) -> list[str]:
    """The key columns of a study's table: the point, one per grid axis and variant key, preset, alpha."""
    keys = list(spec.grid)
    for v in spec.variants:
        keys += [k for k in v if k not in ("name", "alphas") and k not in keys]
    return ["point", "variant", *keys, "preset", "alpha"]


def aggregate(root: Path, spec: StudySpec, write: bool = True) -> dict:
    """Mean and standard error over seeds from the runs' analysis.json; ``write``: also summary.json/.csv.

    Runs absent from ``root`` are left out (a point's ``n_seeds`` says how many it holds), so a study
    still running can be summarised from what has finished.
    """
    root = Path(root)
    keys = columns(spec)
    groups: dict[tuple, list] = {}
    for run in spec.runs():
        f = root / "runs" / run.name / RunDirectory.ANALYSIS
        if f.exists():
            groups.setdefault((run.point, run.preset, run.alpha), []).append((run, json.loads(f.read_text())))
    points = []
    for (label, preset, alpha), rds in groups.items():
        run0 = rds[0][0]
        rows = [_row(d, run, True) for run, d in rds]
        ds = [d for _, d in rds]
        base = {k: vs[0] for k, vs in spec.grid.items()}
        point = {"point": label, "variant": run0.variant}
        for k in keys[2:-2]:  # a variant's row shows the baseline's value of every axis it leaves alone
            point[k] = run0.fields.get(k, base.get(k, _resolved(run0.pour, k)))
        point.update({"preset": preset, "alpha": alpha, "n_seeds": len(rds)})
        for k in [k for k in rows[0] if k not in FLAGS and k not in point]:
            point[k], point[f"{k}_se"] = mean_se([r[k] for r in rows])
        point["all_settled"] = all(r["settled"] for r in rows)
        point["n_unsettled"] = sum(not r["settled"] for r in rows)
        point["n_resumed"] = sum(bool(r["resumed"]) for r in rows)
        point["n_resumed_inexact"] = sum(bool(r["resumed"]) and not r["resume_exact"] for r in rows)
        point["g_r"] = _mean_curve([d["g_r"] for d in ds])
        point["S2_r"] = _mean_curve([d["S2_r"] for d in ds])
        point["P_z"] = _mean_hist([d["P_z"] for d in ds])
        point["P_zc"] = _mean_hist([d["P_zc"] for d in ds])
        point["P_cos_theta"] = _mean_binned([d.get("P_cos_theta") for d in ds])
        point["runs"] = [
            {
                "name": run.name,
                "seed": run.seed,
                **{k: d["run"][k] for k in ("steps", "settled", "pour_wall_seconds", "analysis_seconds")},
                "resumed": d["run"].get("resumed", False),
                "resume_exact": d["run"].get("resume_exact", True),
            }
            for run, d in rds
        ]
        points.append(point)
    from . import __version__

    summary = {
        "spec": spec.to_dict(),
        "columns": keys,
        "dimerviz_version": __version__,
        "points": points,
        "n_runs": sum(p["n_seeds"] for p in points),
        "n_runs_planned": len(spec.runs()),
        "n_unsettled": sum(p["n_unsettled"] for p in points),
        "n_resumed": sum(p["n_resumed"] for p in points),
        "n_resumed_inexact": sum(p["n_resumed_inexact"] for p in points),
    }
    sj = root / "study.json"
    summary["provenance"] = json.loads(sj.read_text()).get("provenance", {}) if sj.exists() else {}
    if not write:
        return summary
    write_json(root / "summary.json", summary)
    write_text(root / "summary.csv", summary_csv(summary))
    return summary


CURVES = ("g_r", "S2_r", "P_z", "P_zc", "P_cos_theta", "runs")


def summary_csv(summary: dict) -> str:
    """The summary's points as CSV: the key columns, n_seeds, then every mean and standard error."""
    points = summary["points"]
    if not points:
        return ""
    keys = summary["columns"]
    cols = [*keys, "n_seeds"] + [k for k in points[0] if k not in CURVES and k not in keys and k != "n_seeds"]
    return "\n".join([",".join(cols)] + [",".join(_csv(p.get(c)) for c in cols) for p in points]) + "\n"


def _csv(v) -> str:
    if v is None:
        return ""
    if isinstance(v, float):
        return "" if not np.isfinite(v) else repr(v)
    s = str(v)
    return f'"{s}"' if "," in s else s


# -- the plan: what a run of the study would do (--dry-run) --------------------------
# Atom-steps per second of one core with the paper's deck, the fallback when no pour of this
# machine is on record (docs/performance.md: 1.6e6 for 2,000 alpha 1.4 dimers, default preset).
FALLBACK_ATOM_STEPS_PER_SECOND = 1.6e6


def _status(folder: Path) -> str:
    if (folder / RunDirectory.ANALYSIS).exists():
        return "done"
    from dimerbase.processes import LOCK_NAME, DirectoryInUse

    if (folder / LOCK_NAME).exists():  # a pour holds it, or held it and died (then the lock is stale)
        try:
            DirectoryLock(folder).acquire().release()
        except DirectoryInUse as e:
            return f"running (pid {e.pid})"
    rd = RunDirectory(folder)
    if rd.run is not None:
        return "poured (to analyse)"
    if (folder / rd.CHECKPOINT).exists():
        return "unfinished (resumes)"
    if (folder / rd.PARAMS).exists():
        return "unfinished (restarts)"
    return "new"


def adoptable(sources, pour: dict) -> Path | None:
    """A finished run directory among ``sources`` (study folders, run directories, or folders of them)
    poured with exactly the parameters ``pour`` (``sim.PourParams.same_run``), or None."""
    import sim

    for src in map(Path, sources):
        dirs = (
            [src] if (src / RunDirectory.PARAMS).exists() else sorted((src / "runs").glob("*")) or sorted(src.glob("*"))
        )
        for d in dirs:
            rd = RunDirectory(d)
            try:
                old = rd.params
            except DimervizError:
                continue
            if old is not None and rd.file(rd.RUN).exists() and sim.PourParams.same_run(old, pour):
                return d
    return None


def adopt(spec: StudySpec, root: Path | str, sources) -> list[tuple[str, Path]]:
    """Copy into ``root/runs`` every finished pour of ``sources`` that a run of ``spec`` lacks and that has
    exactly its parameters, so that no pour is repeated across studies (its files bit for bit; the
    analysis is redone with this study's cuts). Returns (run name, source) of each copied run."""
    import shutil

    from dimerbase.processes import LOCK_NAME

    root, done = Path(root), []
    for run in spec.runs():
        dest = root / "runs" / run.name
        if dest.exists():
            continue
        src = adoptable(sources, run.pour)
        if src is None:
            continue
        tmp = root / "runs" / f".{run.name}.adopting"
        shutil.rmtree(tmp, ignore_errors=True)
        keep = {RunDirectory.ANALYSIS, "replay.json", LOCK_NAME}
        shutil.copytree(src, tmp, ignore=lambda d, names: [n for n in names if n in keep])
        tmp.rename(dest)  # whole or not at all
        done.append((run.name, src))
    return done


def plan(spec: StudySpec, root: Path | str, adopt_from: tuple = ()) -> dict:
    """Every run with its status and an estimate of its cost; refuses finished runs that the spec changed.

    The estimate: the steps of finished runs of this study at the same alpha and preset (median),
    else fix pour's insertion steps plus 1e5 settling steps x (0.001 / dt); times the atoms (2 n
    for dimers); over the median atom-steps per second of this study's finished pours, else of the
    pours recorded on this machine (``sim.step_cost_record``), else FALLBACK_ATOM_STEPS_PER_SECOND.
    """
    import sim

    root = Path(root)
    runs = spec.check_pours()
    changed, rows, done_steps, rates = [], [], {}, []
    for run in runs:
        folder = root / "runs" / run.name
        old = RunDirectory(folder).params if folder.exists() else None
        if old is not None and not sim.PourParams.same_run(old, run.pour):
            diff = {k: (old.get(k), v) for k, v in run.pour.items() if old.get(k, v) != v}
            changed.append((run, diff))
        done = folder / RunDirectory.ANALYSIS
        if done.exists():
            d = json.loads(done.read_text())["run"]
            if (d.get("floor_cut", spec.floor_cut), d.get("top_cut", spec.top_cut)) != (spec.floor_cut, spec.top_cut):
                changed.append((run, {"floor_cut, top_cut": ((d.get("floor_cut"), d.get("top_cut")),
                                                             (spec.floor_cut, spec.top_cut))}))  # fmt: skip
            done_steps.setdefault((run.alpha, run.preset), []).append(d["steps"])
        meta = RunDirectory(folder).run if folder.exists() else None
        if meta and meta.get("atom_steps_per_second"):
            rates.append(meta["atom_steps_per_second"])
        status = _status(folder)
        if status == "new" and adopt_from:
            src = adoptable(adopt_from, run.pour)
            status = f"adopt from {src}" if src is not None else status
        rows.append((run, status))
    if changed:
        names = ", ".join(r.name for r, _ in changed[:6])
        names += f" and {len(changed) - 6} more" if len(changed) > 6 else ""
        what = "; ".join(sorted({f"{k}: {a!r} there, {b!r} now" for _, diff in changed for k, (a, b) in diff.items()}))
        raise DimervizError(
            f"{root}: {len(changed)} run(s) already poured or analysed with other values than the study now "
            f"asks ({names}; {what}). Put the old values back, or give the new ones a new --out "
            "(or delete those run folders to pour them again)"
        )
    if rates:
        rate, rate_from = float(np.median(rates)), "this study's finished pours"
    else:
        rec = sim.step_cost_record()
        rate, rate_from = (
            (rec["atom_steps_per_second"], f"{rec['n']} pours on this machine")
            if rec
            else (FALLBACK_ATOM_STEPS_PER_SECOND, "no pour measured on this machine yet: docs/performance.md's")
        )
    out = []
    for run, status in rows:
        p = sim.PourParams(**run.pour)
        if (run.alpha, run.preset) in done_steps:
            steps = float(np.median(done_steps[(run.alpha, run.preset)]))
        else:
            batches = -(-p.n // max(1, p.batch_size))
            steps = batches * p.batch_steps + 1e5 * 0.001 / p.resolved.dt
        atoms = p.n * (2 if p.is_dimer else 1)
        seconds = 0.0 if status == "done" or status.startswith("adopt") else steps * atoms / rate
        out.append({"name": run.name, "differs": run.differs, "status": status, "steps": int(steps),
                    "seconds": seconds})  # fmt: skip
    return {"runs": out, "atom_steps_per_second": rate, "rate_from": rate_from}


def _executor(jobs: int, scheduler):
    """A concurrent.futures executor: local processes, or a Dask cluster's."""
    if scheduler is None:  # workers (and through the pour driver their LAMMPS runs) die with this process
        return ProcessPoolExecutor(max_workers=jobs, initializer=end_with_parent), None
    try:
        from dask.distributed import Client
    except ImportError as e:
        raise DimervizError(f"--scheduler needs dask.distributed ({e})") from None
    client = scheduler if isinstance(scheduler, Client) else Client(scheduler, timeout="30s")
    return client.get_executor(pure=False), (None if client is scheduler else client)


def _stop_workers() -> int:
    """Kill this process's worker processes at once (their LAMMPS runs die with them, see
    ``dimerbase.processes.end_with_parent``); return how many were running."""
    import multiprocessing
    import os
    import signal

    kids = multiprocessing.active_children()
    for p in kids:
        try:
            os.kill(p.pid, signal.SIGKILL)
        except ProcessLookupError:
            pass
    return len(kids)


def run_study(
    spec: StudySpec,
    root: Path | str,
    *,
    jobs: int = 2,
    scheduler: object = None,
    progress: bool = True,
    figures: bool = True,
    provenance: dict | None = None,
    adopt_from: tuple = (),
) -> dict:
    """Run every run of ``spec`` under ``root`` (resuming), then aggregate; returns the summary.

    jobs : concurrent pours on this machine (>= 1).
    scheduler : None (local processes, ``jobs`` at a time), a Dask scheduler address
        "tcp://host:port", or a ``dask.distributed.Client``.
    provenance : where the spec came from (config file, command-line overrides), kept
        in ``study.json`` and the report; not part of what a rerun must match.
    adopt_from : other study folders or run directories whose finished pours of equal parameters are
        copied in instead of poured again (:func:`adopt`).

    The study folder is locked while the study runs (:class:`dimerbase.processes.DirectoryLock`):
    a second study on it stops with an error naming this one's PID. Local workers end
    with this process (:func:`dimerbase.processes.end_with_parent`), and so do their pours;
    KeyboardInterrupt (Ctrl-C, SIGINT) kills them at once, says on stderr what was kept and how to go on,
    and is raised again.
    """
    if isinstance(jobs, bool) or not isinstance(jobs, int) or jobs < 1:
        raise DimervizError(f"jobs = {jobs!r}: expected a whole number >= 1 (concurrent pours, --jobs)")
    root = Path(root)
    if root.exists() and not root.is_dir():
        raise DimervizError(f"study folder {root} exists and is not a directory; choose another --out")
    plan(spec, root)  # refuses a changed spec before anything is created
    with DirectoryLock(root, "study folder"):
        for name, src in adopt(spec, root, adopt_from):
            print(f"{name}: adopted from {src} (the same parameters; its pour is not repeated)", file=sys.stderr)
        return _run_study_locked(spec, root, jobs, scheduler, progress, figures, provenance or {})


def _run_study_locked(spec, root: Path, jobs, scheduler, progress, figures, provenance) -> dict:
    write_json(root / "study.json", {**spec.to_dict(), "provenance": provenance})
    todo = spec.runs()
    ex, own_client = _executor(jobs, scheduler)
    bar = progress_bar(total=len(todo), desc="study", unit="run") if progress else None
    failures, finished = [], 0
    try:
        futures = {ex.submit(run_one, spec, run, str(root)): run for run in todo}
        for f in as_completed(futures):
            run = futures[f]
            try:
                row = f.result()
                finished += 1
                notes = [w for w, bad in (("NOT settled", not row["settled"]), ("resumed", row.get("resumed"))) if bad]
                line = (
                    f"{run.name}: {'reused' if row['reused'] else 'done'} phi_j={row['phi_j']:.4f} "
                    f"z={row['z']:.3f} S={_fmt(row.get('S'))} ({row['wall_seconds']:.0f} s"
                    + "".join(f", {n}" for n in notes)
                    + ")"
                )
            except Exception as e:  # one failed run does not lose the others
                failures.append((run.name, e))
                line = f"{run.name}: FAILED: {e}"
            if bar is not None:
                bar.write(line, file=sys.stderr)
                bar.update()
    except KeyboardInterrupt:  # Ctrl-C, or SIGINT to this process alone: stop now, keep what is done
        ex.shutdown(wait=False, cancel_futures=True)
        killed = _stop_workers() if scheduler is None else 0
        print(
            f"Interrupted: {finished} run(s) finished this time; every finished run is kept in {root / 'runs'}. "
            f"{killed} worker(s) stopped with their pours, which resume from their last checkpoint: rerun the "
            "same command to go on.",
            file=sys.stderr,
        )
        raise
    finally:
        if bar is not None:
            bar.close()
        ex.shutdown(wait=True)
        if own_client is not None:
            own_client.close()
    if failures and len(failures) == len(todo):  # nothing to aggregate: no empty summary
        raise DimervizError(f"all {len(todo)} runs failed, so there is no summary: {_failure_advice(failures)}")
    summary = aggregate(root, spec)
    if figures and summary["points"]:
        from .report import write_report

        write_report(root, summary)
    if failures:
        raise DimervizError(
            f"{len(failures)} of {len(todo)} runs failed (the summary holds the others): {_failure_advice(failures)}"
        )
    return summary


def _fmt(v) -> str:
    return "nan" if v is None or not np.isfinite(v) else f"{v:.4f}"


def _failure_advice(failures: list[tuple[str, BaseException]]) -> str:
    """Why the runs failed (each distinct reason once, with its first run) and whether a rerun can help:
    bad parameters and blow-ups fail the same way again; anything else (a killed worker) may not."""
    reasons: dict[str, str] = {}
    for name, e in failures:
        reasons.setdefault(str(e), name)
    said = "; ".join(f"{name}{' and others' * (n > 1)}: {msg}" for msg, name in list(reasons.items())[:3]
                     for n in [sum(str(e) == msg for _, e in failures)])  # fmt: skip
    if len(reasons) > 3:
        said += f"; and {len(reasons) - 3} other reasons"
    same = all(isinstance(e, DimervizError) for _, e in failures)  # sim's errors are DimervizErrors
    advice = (
        "These inputs fail the same way when rerun: fix them (the pour flags or the study file) first"
        if same
        else "Rerun the same command to retry them (finished runs are kept)"
    )
    return f"{said.rstrip('.')}. {advice}"
