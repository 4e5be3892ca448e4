"""A study's spec: what it pours (``StudySpec``: alphas x seeds x presets x the grid's points and the
variants) and each run it names (``Run``), every field checked before anything is created. Its file
format and the layout of a study folder: :mod:`dimerviz.study`."""

from __future__ import annotations

import dataclasses
import itertools
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from dimerbase.errors import DimervizError

from .analysis import metrics

__all__ = ["StudySpec", "Run", "load_toml", "value_name", "SCALARS", "OWN", "VARIANT_KEYS"]


# the study's scalar columns: the analysis' scalar metrics, declared once (analysis.metrics)
SCALARS = [m.key for m in metrics((4, 6))]


OWN = ("alpha", "seed", "preset")  # the study's own axes: never grid or variant keys
VARIANT_LISTS = ("alphas", "seeds")  # a variant's own subsets of the study's alphas and seeds
VARIANT_KEYS = ("name", *VARIANT_LISTS)  # a variant's keys that are not pour fields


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


def _listed(x):
    """A variant's tuple (or per-alpha dict of tuples) as JSON lists, for study.json."""
    return {value_name(a): list(v) for a, v in x.items()} if isinstance(x, dict) else list(x)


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
        the study's alphas only (an orientation choice means nothing for spheres), ``seeds`` (a count
        k: the study's first k seeds; or a list among them) at fewer seeds (an arm already decided,
        or too costly to pour at every seed); ``seeds`` may also be a table by alpha
        (``seeds = { "2" = 18, "1.4" = 27 }``), one count or list for each of the variant's alphas,
        when its scatter differs between them.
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
            its_seeds = v.pop("seeds", None)  # ... or that stops at fewer seeds (an arm already decided)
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
            if its_seeds is not None:
                where = f"{w}variant {name!r}: "
                if isinstance(its_seeds, dict):  # per alpha: {"2" = 18, "1.4" = 27}
                    entry["seeds"] = self._seeds_by_alpha(where, its_seeds, entry.get("alphas", self.alphas))
                else:
                    entry["seeds"] = self._seed_subset(where, "seeds", its_seeds)
            variants.append(entry)
        set_("variants", tuple(variants))

    def _seeds_by_alpha(self, where: str, given: dict, alphas: tuple) -> dict:
        """A variant's ``seeds = { "2" = 18, "1.4" = 27 }``: alpha -> its seeds, one entry for each of
        the variant's ``alphas`` and no other."""
        per = {}
        for key, one in given.items():
            try:
                a = float(key)
            except (TypeError, ValueError):
                a = None
            if a not in alphas or a in per:
                what = "is given twice" if a in per else f"is not one of its alphas {list(alphas)}"
                raise DimervizError(
                    f"{where}seeds: {key!r} {what}; give a count or a list for each, "
                    f'e.g. seeds = {{ "{alphas[0]:g}" = 8 }}'
                )
            per[a] = self._seed_subset(where, f"seeds.{key}", one)
        if set(per) != set(alphas):
            raise DimervizError(
                f"{where}seeds gives no count for alpha {sorted(set(alphas) - set(per))}; give one for each of "
                f"its alphas {list(alphas)}"
            )
        return {a: per[a] for a in alphas}

    def _seed_subset(self, where: str, name: str, given) -> tuple:
        """A variant's seeds (its field ``name``), ``given`` as a count k (the study's first k) or a
        list among the study's seeds, in the study's order."""
        if isinstance(given, (list, tuple)):
            slist = tuple(_number(where, f"{name}[]", s, integer=True) for s in given)
        else:
            k = _number(where, name, given, integer=True)
            slist = self.seeds[:k] if k >= 1 else ()
        if not slist or not set(slist) <= set(self.seeds) or len(set(slist)) != len(slist):
            raise DimervizError(
                f"{where}{name} = {given!r} must be a count >= 1 (the study's first k seeds) or "
                f"distinct seeds among the study's {list(self.seeds)}"
            )
        return tuple(s for s in self.seeds if s in slist)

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
        d["variants"] = [{k: _listed(x) if k in VARIANT_LISTS else x for k, x in v.items()} for v in self.variants]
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
            own = {k: x for k, x in v.items() if k not in VARIANT_KEYS}
            out.append((v["name"], v["name"], {**base, **own}))
        return out

    def _variant(self, variant: str | None) -> dict:
        return next((v for v in self.variants if v["name"] == variant), {}) if variant else {}

    def alphas_of(self, variant: str | None) -> tuple:
        """The alphas a point is poured at: the study's, or a variant's own ``alphas``."""
        return self._variant(variant).get("alphas", self.alphas)

    def seeds_of(self, variant: str | None, alpha: float) -> tuple:
        """The seeds a point is poured at, at ``alpha``: the study's, or a variant's own ``seeds``
        (one list for all its alphas, or one per alpha)."""
        own = self._variant(variant).get("seeds", self.seeds)
        return own[alpha] if isinstance(own, dict) else own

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
        order = [f.name for f in dataclasses.fields(sim.PourParams)]
        for label, variant, fields_ in self.points():
            for seed in self.seeds:
                for preset in self.presets:
                    for alpha in (a for a in self.alphas_of(variant) if seed in self.seeds_of(variant, a)):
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
                        # the name's order is PourParams' field order, then the preset: never the order the
                        # file happens to list them in (a reordered file, or study.json, names the same runs)
                        keys = [k for k in order if k in fields_] + ["preset"]
                        given = {**fields_, "preset": preset}
                        differs = {k: given[k] for k in keys if params[k] != base[k]}
                        name = "_".join(
                            [f"{k}-{value_name(v)}" for k, v in differs.items()]
                            + [f"a{value_name(float(alpha))}", f"s{seed}"]
                        )
                        if name in seen:
                            other = seen[name]
                            same = other.pour == params
                            this = f"variant {variant!r}" if variant else f"point {label!r}"
                            that = (f"variant {other.variant!r}" if other.variant
                                    else f"point {other.point!r}" if other.point else "the study's base")  # fmt: skip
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
