"""Studies: pour and analyse every (preset, alpha, seed), then aggregate over seeds (``dimerviz study``).

Layout of a study directory::

    study.json                 the spec (a rerun with another spec is refused)
    runs/<preset>-a<alpha>-s<seed>/   a sim run directory + analysis.json
    summary.json, summary.csv  mean and standard error over seeds of every scalar metric
    figures/*.png, report.html written by :mod:`dimerviz.report`

Resumable and idempotent: a finished run (its ``analysis.json`` exists, written
atomically and last) is skipped; an unfinished pour resumes from its checkpoint
(``sim.pour(resume=True)``); a run directory of other parameters is refused by
``sim``. One code path runs everywhere: runs are tasks submitted to a
``concurrent.futures.Executor``, a local process pool (``--jobs``) or a Dask
cluster's executor (``Client.get_executor()``, ``--scheduler``).

Standard error: s / sqrt(k) over the k seeds (sample standard deviation s,
ddof = 1; NaN for one seed).
"""

from __future__ import annotations

import json
import sys
import time
from concurrent.futures import ProcessPoolExecutor, as_completed
from dataclasses import asdict, dataclass, field
from pathlib import Path

import numpy as np

from dimerbase.atomic import write_json, write_text
from dimerbase.errors import DimervizError
from dimerbase.processes import DirectoryLock, end_with_parent
from dimerbase.progress import progress_bar

from .analysis import metrics

__all__ = ["StudySpec", "run_study", "run_one", "aggregate", "SCALARS"]

# the study's scalar columns: the analysis' scalar metrics, declared once (analysis.metrics)
SCALARS = [m.key for m in metrics((4, 6))]


def _number(where: str, name: str, v, integer: bool = False):
    """``v`` as a float (or int) if it is a real number of that kind, else DimervizError naming ``name``."""
    ok = isinstance(v, (int, float, np.integer, np.floating)) and not isinstance(v, bool) and np.isfinite(v)
    if integer:
        ok = ok and float(v).is_integer()
    if not ok:
        kind = "a whole number" if integer else "a number"
        raise DimervizError(f"{where}{name} = {v!r}: expected {kind}")
    return int(v) if integer else float(v)


@dataclass(frozen=True)
class StudySpec:
    """What a study pours: every combination of ``presets`` x ``alphas`` x ``seeds``.

    alphas : aspect ratios in [1, 2]; seeds : number of seeds (1..seeds) per point;
    n, box : dimers per pour and lateral box (d); floor_cut, top_cut : bulk cuts (d);
    pour : extra ``sim.PourParams`` fields shared by all runs (e.g. {"floor": "flat"}).
    Every field is type-checked here; ``where`` prefixes messages (a file name).
    """

    alphas: tuple
    seeds: int = 3
    n: int = 2000
    box: float = 10.0
    presets: tuple = ("default",)
    floor_cut: float = 5.0
    top_cut: float = 5.0
    pour: dict = field(default_factory=dict)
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
        set_("seeds", _number(w, "seeds", self.seeds, integer=True))
        set_("n", _number(w, "n", self.n, integer=True))
        for k in ("box", "floor_cut", "top_cut"):
            set_(k, _number(w, k, getattr(self, k)))
        if not isinstance(self.pour, dict):
            raise DimervizError(
                f'{w}pour = {self.pour!r}: expected a table of pour parameters, e.g. pour = {{floor = "flat"}}'
            )
        if not self.alphas:
            raise DimervizError(f"{w}a study needs at least one alpha (--alphas 1.2,1.4)")
        bad = [a for a in self.alphas if not 1.0 <= a <= 2.0]
        if bad:
            raise DimervizError(f"{w}alphas {bad} are outside [1, 2]")
        if len(set(self.alphas)) != len(self.alphas):
            raise DimervizError(f"{w}alphas {list(self.alphas)} repeat a value")
        if self.seeds < 1:
            raise DimervizError(f"{w}seeds = {self.seeds!r}: expected an integer >= 1 (seeds 1..N are poured)")
        if self.n < 1:
            raise DimervizError(f"{w}n = {self.n!r}: expected an integer >= 1 (particles per pour)")
        from sim.params import PRESETS  # the one list of presets (names and numbers)

        badp = [p for p in self.presets if p not in PRESETS]
        if badp or not self.presets:
            raise DimervizError(f"{w}presets {badp or '[]'} unknown; choose from {list(PRESETS)}")

    REQUIRED_IN_FILE = ("alphas", "n", "presets")  # the costly choices: a study file states them

    @classmethod
    def from_toml(cls, path: Path | str, overrides: dict | None = None) -> StudySpec:
        """Read a study file; ``overrides`` (the command line's flags) replace its fields, except that
        an overriding ``pour`` table is merged into the file's (``--floor flat`` keeps its other pour fields).

        The file must state ``alphas``, ``n`` and ``presets`` unless the overrides
        give them: a forgotten ``n`` silently meant hours of 2,000-dimer pours.
        """
        import tomllib

        path = Path(path)
        try:
            d = tomllib.loads(path.read_text())
        except (OSError, UnicodeDecodeError, tomllib.TOMLDecodeError) as e:
            raise DimervizError(f"{path}: cannot read the study file ({e})") from None
        fields_ = {f for f in cls.__dataclass_fields__ if f != "where"}
        unknown = set(d) - fields_
        if unknown:
            raise DimervizError(f"{path}: unknown keys {sorted(unknown)}; valid: {sorted(fields_)}")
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

    def runs(self) -> list[tuple[str, float, int]]:
        return [(p, a, s) for p in self.presets for a in self.alphas for s in range(1, self.seeds + 1)]

    def to_dict(self) -> dict:
        d = asdict(self)
        d.pop("where")
        d["alphas"], d["presets"] = list(self.alphas), list(self.presets)
        return d

    def check_pours(self) -> None:
        """Build every run's ``sim.PourParams`` now, so a bad ``pour`` field stops the study before any pour."""
        import dataclasses

        import sim

        own = ("alpha", "n", "box", "seed", "preset")  # set by the study itself
        valid = sorted(f.name for f in dataclasses.fields(sim.PourParams) if f.name not in own)
        unknown = sorted(set(self.pour) - set(valid))
        if unknown:
            raise DimervizError(
                f"{self.where}pour: unknown field{'s' * (len(unknown) > 1)} {', '.join(unknown)}"
                f" (alpha, n, box, seed and preset are the study's own); valid pour fields: "
                f"{', '.join(valid)}"
            )
        for preset, alpha, seed in self.runs():
            try:
                sim.PourParams(alpha=alpha, n=self.n, box=self.box, seed=seed, preset=preset, **self.pour)
            except sim.PourInputError as e:
                raise DimervizError(f"{self.where}pour ({run_name(preset, alpha, seed)}): {e}") from None


def run_name(preset: str, alpha: float, seed: int) -> str:
    return f"{preset}-a{alpha:g}-s{seed}"


def run_one(spec: StudySpec, preset: str, alpha: float, seed: int, root: str) -> dict:
    """Pour (or resume, or reuse) and analyse one run of ``spec``; return its scalar results.

    A task for a process pool or a dask cluster: its arguments pickle (a frozen StudySpec does).
    """
    import sim

    from .analysis import analyze
    from .readers import read_packing

    run = Path(root) / "runs" / run_name(preset, alpha, seed)
    done = run / "analysis.json"
    if done.exists():
        return _row(json.loads(done.read_text()), preset, alpha, seed, reused=True)
    t0 = time.perf_counter()
    params = sim.PourParams(alpha=alpha, n=spec.n, box=spec.box, seed=seed, preset=preset, **spec.pour)
    meta = sim.pour(params, run, resume=True, progress=False)
    t_pour = time.perf_counter() - t0
    t0 = time.perf_counter()
    res = analyze(read_packing(run), floor_cut=spec.floor_cut, top_cut=spec.top_cut)
    d = res.to_dict()
    d["run"] = {
        "preset": preset,
        "alpha": alpha,
        "seed": seed,
        "steps": meta["steps"],
        "settled": meta["settled"],
        "resumed": meta["resumed"],
        "resume_exact": meta.get("resume_exact", True),
        "pour_wall_seconds": meta["wall_seconds"],
        "study_pour_seconds": t_pour,
        "analysis_seconds": time.perf_counter() - t0,
        "lammps_version": meta.get("lammps_version"),
    }
    write_json(done, d)  # last: its presence means the run is finished
    return _row(d, preset, alpha, seed, reused=False)


def _row(d: dict, preset, alpha, seed, reused) -> dict:
    row = {"preset": preset, "alpha": alpha, "seed": seed, "reused": reused}
    row.update({k: d.get(k) for k in SCALARS})
    for k, f in enumerate(d["type_fractions"]):
        row[f"type{k + 1}_fraction"] = f
    for k, f in enumerate(d["type_fractions_adjusted"]):
        row[f"type{k + 1}_fraction_adjusted"] = f
    row["wall_seconds"] = d["run"]["pour_wall_seconds"] + d["run"]["analysis_seconds"]
    row["settled"] = d["run"]["settled"]
    row["resumed"] = d["run"].get("resumed", False)
    row["resume_exact"] = d["run"].get("resume_exact", True)
    return row


def _mean_se(values) -> tuple[float, float]:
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


def aggregate(root: Path, spec: StudySpec, write: bool = True) -> dict:
    """Mean and standard error over seeds from the runs' analysis.json; ``write``: also summary.json/.csv.

    Runs absent from ``root`` are left out (a point's ``n_seeds`` says how many it holds).
    """
    root = Path(root)
    points = []
    for preset in spec.presets:
        for alpha in spec.alphas:
            ds = []
            for seed in range(1, spec.seeds + 1):
                f = root / "runs" / run_name(preset, alpha, seed) / "analysis.json"
                if f.exists():
                    ds.append(json.loads(f.read_text()))
            if not ds:
                continue
            rows = [_row(d, preset, alpha, d["run"]["seed"], True) for d in ds]
            point = {"preset": preset, "alpha": alpha, "n_seeds": len(ds)}
            flags = ("preset", "alpha", "seed", "reused", "settled", "resumed", "resume_exact")
            for k in [k for k in rows[0] if k not in flags]:
                point[k], point[f"{k}_se"] = _mean_se([r[k] for r in rows])
            point["all_settled"] = all(r["settled"] for r in rows)
            point["n_unsettled"] = sum(not r["settled"] for r in rows)
            point["n_resumed"] = sum(bool(r["resumed"]) for r in rows)
            point["n_resumed_inexact"] = sum(bool(r["resumed"]) and not r["resume_exact"] for r in rows)
            point["g_r"] = _mean_curve([d["g_r"] for d in ds])
            point["S2_r"] = _mean_curve([d["S2_r"] for d in ds])
            point["P_z"] = _mean_hist([d["P_z"] for d in ds])
            point["P_zc"] = _mean_hist([d["P_zc"] for d in ds])
            point["runs"] = [
                {
                    "seed": d["run"]["seed"],
                    **{k: d["run"][k] for k in ("steps", "settled", "pour_wall_seconds", "analysis_seconds")},
                    "resumed": d["run"].get("resumed", False),
                    "resume_exact": d["run"].get("resume_exact", True),
                }
                for d in ds
            ]
            points.append(point)
    from . import __version__

    summary = {
        "spec": spec.to_dict(),
        "dimerviz_version": __version__,
        "points": points,
        "n_runs": sum(p["n_seeds"] for p in points),
        "n_unsettled": sum(p["n_unsettled"] for p in points),
        "n_resumed": sum(p["n_resumed"] for p in points),
        "n_resumed_inexact": sum(p["n_resumed_inexact"] for p in points),
    }
    sj = root / "study.json"
    summary["provenance"] = json.loads(sj.read_text()).get("provenance", {}) if sj.exists() else {}
    if not write:
        return summary
    write_json(root / "summary.json", summary)
    skip = ("preset", "alpha", "n_seeds", "g_r", "S2_r", "P_z", "P_zc", "runs")
    cols = ["preset", "alpha", "n_seeds"] + [k for k in points[0] if k not in skip] if points else []
    lines = [",".join(cols)] + [",".join(_csv(p[c]) for c in cols) for p in points]
    write_text(root / "summary.csv", "\n".join(lines) + "\n")
    return summary


def _mean_hist(hs: list[dict]) -> dict:
    n = max(len(h["p"]) for h in hs)
    p = np.zeros(n)
    for h in hs:
        p[: len(h["p"])] += np.array(h["p"])
    return {"value": list(range(n)), "p": (p / len(hs)).tolist()}


def _csv(v) -> str:
    if isinstance(v, float):
        return "" if not np.isfinite(v) else repr(v)
    return str(v)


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


def run_study(
    spec: StudySpec,
    root: Path | str,
    *,
    jobs: int = 2,
    scheduler: object = None,
    progress: bool = True,
    figures: bool = True,
    provenance: dict | None = None,
) -> dict:
    """Run every run of ``spec`` under ``root`` (resuming), then aggregate; returns the summary.

    jobs : concurrent pours on this machine (>= 1).
    scheduler : None (local processes, ``jobs`` at a time), a Dask scheduler address
        "tcp://host:port", or a ``dask.distributed.Client``.
    provenance : where the spec came from (config file, command-line overrides), kept
        in ``study.json`` and the report; not part of what a rerun must match.

    The study folder is locked while the study runs (:class:`dimerbase.processes.DirectoryLock`):
    a second study on it stops with an error naming this one's PID. Local workers end
    with this process (:func:`dimerbase.processes.end_with_parent`), and so do their pours.
    """
    if isinstance(jobs, bool) or not isinstance(jobs, int) or jobs < 1:
        raise DimervizError(f"jobs = {jobs!r}: expected a whole number >= 1 (concurrent pours, --jobs)")
    spec.check_pours()
    root = Path(root)
    if root.exists() and not root.is_dir():
        raise DimervizError(f"study folder {root} exists and is not a directory; choose another --out")
    with DirectoryLock(root, "study folder"):
        return _run_study_locked(spec, root, jobs, scheduler, progress, figures, provenance or {})


def _run_study_locked(spec, root: Path, jobs, scheduler, progress, figures, provenance) -> dict:
    sj = root / "study.json"
    if sj.exists():
        old = json.loads(sj.read_text())
        old.pop("provenance", None)
        if old != spec.to_dict():
            diff = ", ".join(
                f"{k}: {old.get(k)!r} there, {v!r} asked" for k, v in spec.to_dict().items() if old.get(k) != v
            )
            raise DimervizError(f"{root} holds a study of other parameters ({sj}: {diff}); choose a new --out")
    else:
        write_json(sj, {**spec.to_dict(), "provenance": provenance})
    todo = spec.runs()
    ex, own_client = _executor(jobs, scheduler)
    bar = progress_bar(total=len(todo), desc="study", unit="run") if progress else None
    failures = []
    try:
        futures = {ex.submit(run_one, spec, p, a, s, str(root)): (p, a, s) for p, a, s in todo}
        for f in as_completed(futures):
            p, a, s = futures[f]
            try:
                row = f.result()
                notes = [w for w, bad in (("NOT settled", not row["settled"]), ("resumed", row.get("resumed"))) if bad]
                line = (
                    f"{run_name(p, a, s)}: {'reused' if row['reused'] else 'done'} phi_j={row['phi_j']:.4f} "
                    f"z={row['z']:.3f} z_c={row['z_c']:.3f} ({row['wall_seconds']:.0f} s"
                    + "".join(f", {n}" for n in notes)
                    + ")"
                )
            except Exception as e:  # one failed run does not lose the others
                failures.append((run_name(p, a, s), e))
                line = f"{run_name(p, a, s)}: FAILED: {e}"
            if bar is not None:
                bar.write(line, file=sys.stderr)
                bar.update()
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


def _failure_advice(failures: list[tuple[str, BaseException]]) -> str:
    """Why the runs failed (each distinct reason once, with its first run) and whether a rerun can help:
    bad parameters and blow-ups fail the same way again; anything else (a killed worker) may not."""
    import sim

    reasons: dict[str, str] = {}
    for name, e in failures:
        reasons.setdefault(str(e), name)
    said = "; ".join(f"{name}{' and others' * (n > 1)}: {msg}" for msg, name in list(reasons.items())[:3]
                     for n in [sum(str(e) == msg for _, e in failures)])  # fmt: skip
    if len(reasons) > 3:
        said += f"; and {len(reasons) - 3} other reasons"
    same = all(isinstance(e, (DimervizError, sim.PourError, sim.PourInputError)) for _, e in failures)
    advice = (
        "These inputs fail the same way when rerun: fix them (the pour flags or the study file) first"
        if same
        else "Rerun the same command to retry them (finished runs are kept)"
    )
    return f"{said.rstrip('.')}. {advice}"
