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

from .atomic import write_json, write_text
from .errors import DimervizError

__all__ = ["StudySpec", "run_study", "run_one", "aggregate", "SCALARS"]

SCALARS = ["phi_j", "z", "z_c", "z_adjusted", "double_fraction", "cusp_fraction", "S", "chi", "Q4", "Q6",
           "q4bar_mean", "q6bar_mean", "q4_mean", "q6_mean", "n_bulk", "n_rattlers"]
PRESETS = ("soft", "default", "hard")


@dataclass(frozen=True)
class StudySpec:
    """What a study pours: every combination of ``presets`` x ``alphas`` x ``seeds``.

    alphas : aspect ratios in [1, 2]; seeds : number of seeds (1..seeds) per point;
    n, box : dimers per pour and lateral box (d); floor_cut, top_cut : bulk cuts (d);
    pour : extra ``sim.PourParams`` fields shared by all runs (e.g. {"floor": "flat"}).
    """

    alphas: tuple
    seeds: int = 3
    n: int = 2000
    box: float = 10.0
    presets: tuple = ("default",)
    floor_cut: float = 5.0
    top_cut: float = 5.0
    pour: dict = field(default_factory=dict)

    def __post_init__(self):
        object.__setattr__(self, "alphas", tuple(float(a) for a in self.alphas))
        object.__setattr__(self, "presets", tuple(self.presets))
        if not self.alphas:
            raise DimervizError("a study needs at least one alpha (--alphas 1.2,1.4)")
        bad = [a for a in self.alphas if not 1.0 <= a <= 2.0]
        if bad:
            raise DimervizError(f"alphas {bad} are outside [1, 2]")
        if len(set(self.alphas)) != len(self.alphas):
            raise DimervizError(f"alphas {list(self.alphas)} repeat a value")
        if not (isinstance(self.seeds, int) and self.seeds >= 1):
            raise DimervizError(f"seeds = {self.seeds!r}: expected an integer >= 1 (seeds 1..N are poured)")
        badp = [p for p in self.presets if p not in PRESETS]
        if badp:
            raise DimervizError(f"presets {badp} unknown; choose from {list(PRESETS)}")

    @classmethod
    def from_toml(cls, path) -> "StudySpec":
        import tomllib
        path = Path(path)
        try:
            d = tomllib.loads(path.read_text())
        except (OSError, tomllib.TOMLDecodeError) as e:
            raise DimervizError(f"{path}: cannot read the study file ({e})") from None
        unknown = set(d) - {f for f in cls.__dataclass_fields__}
        if unknown:
            raise DimervizError(f"{path}: unknown keys {sorted(unknown)}; valid: {sorted(cls.__dataclass_fields__)}")
        return cls(**d)

    def runs(self) -> list[tuple[str, float, int]]:
        return [(p, a, s) for p in self.presets for a in self.alphas for s in range(1, self.seeds + 1)]

    def to_dict(self) -> dict:
        d = asdict(self)
        d["alphas"], d["presets"] = list(self.alphas), list(self.presets)
        return d


def run_name(preset: str, alpha: float, seed: int) -> str:
    return f"{preset}-a{alpha:g}-s{seed}"


def run_one(spec: dict, preset: str, alpha: float, seed: int, root: str) -> dict:
    """Pour (or resume, or reuse) and analyse one run; return its scalar results. A task: picklable."""
    import sim
    from .analysis import analyze
    from .readers import read_packing
    run = Path(root) / "runs" / run_name(preset, alpha, seed)
    done = run / "analysis.json"
    if done.exists():
        return _row(json.loads(done.read_text()), preset, alpha, seed, reused=True)
    t0 = time.perf_counter()
    params = sim.PourParams(alpha=alpha, n=spec["n"], box=spec["box"], seed=seed, preset=preset, **spec["pour"])
    meta = sim.pour(params, run, resume=True, progress=False)
    t_pour = time.perf_counter() - t0
    t0 = time.perf_counter()
    res = analyze(read_packing(run), floor_cut=spec["floor_cut"], top_cut=spec["top_cut"])
    d = res.to_dict()
    d["run"] = {"preset": preset, "alpha": alpha, "seed": seed, "steps": meta["steps"], "settled": meta["settled"],
                "resumed": meta["resumed"], "resume_exact": meta.get("resume_exact", True),
                "pour_wall_seconds": meta["wall_seconds"], "study_pour_seconds": t_pour,
                "analysis_seconds": time.perf_counter() - t0, "lammps_version": meta.get("lammps_version")}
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
            for k in [k for k in rows[0] if k not in ("preset", "alpha", "seed", "reused", "settled")]:
                point[k], point[f"{k}_se"] = _mean_se([r[k] for r in rows])
            point["all_settled"] = all(r["settled"] for r in rows)
            point["g_r"] = _mean_curve([d["g_r"] for d in ds])
            point["S2_r"] = _mean_curve([d["S2_r"] for d in ds])
            point["P_z"] = _mean_hist([d["P_z"] for d in ds])
            point["P_zc"] = _mean_hist([d["P_zc"] for d in ds])
            point["runs"] = [{"seed": d["run"]["seed"], **{k: d["run"][k] for k in
                              ("steps", "settled", "pour_wall_seconds", "analysis_seconds")}} for d in ds]
            points.append(point)
    from . import __version__
    summary = {"spec": spec.to_dict(), "dimerviz_version": __version__, "points": points}
    if not write:
        return summary
    write_json(root / "summary.json", summary)
    cols = ["preset", "alpha", "n_seeds"] + [k for k in points[0] if k not in ("preset", "alpha", "n_seeds", "g_r",
                                                                               "S2_r", "P_z", "P_zc", "runs")] \
        if points else []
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
    if scheduler is None:
        return ProcessPoolExecutor(max_workers=jobs), None
    try:
        from dask.distributed import Client
    except ImportError as e:
        raise DimervizError(f"--scheduler needs dask.distributed ({e})") from None
    client = scheduler if isinstance(scheduler, Client) else Client(scheduler, timeout="30s")
    return client.get_executor(pure=False), (None if client is scheduler else client)


def run_study(spec: StudySpec, root, *, jobs: int = 2, scheduler=None, progress: bool = True,
              figures: bool = True) -> dict:
    """Run every run of ``spec`` under ``root`` (resuming), then aggregate; returns the summary.

    scheduler : None (local processes, ``jobs`` at a time), a Dask scheduler address
        "tcp://host:port", or a ``dask.distributed.Client``.
    """
    root = Path(root)
    root.mkdir(parents=True, exist_ok=True)
    sj = root / "study.json"
    if sj.exists():
        old = json.loads(sj.read_text())
        if old != spec.to_dict():
            raise DimervizError(f"{root} holds a study of other parameters ({sj}); choose a new --out")
    else:
        write_json(sj, spec.to_dict())
    todo = spec.runs()
    ex, own_client = _executor(jobs, scheduler)
    bar = None
    if progress:
        from tqdm import tqdm
        bar = tqdm(total=len(todo), desc="study", unit="run", file=sys.stderr, dynamic_ncols=True)
    failures = []
    try:
        futures = {ex.submit(run_one, spec.to_dict(), p, a, s, str(root)): (p, a, s) for p, a, s in todo}
        for f in as_completed(futures):
            p, a, s = futures[f]
            try:
                row = f.result()
                line = (f"{run_name(p, a, s)}: {'reused' if row['reused'] else 'done'} phi_j={row['phi_j']:.4f} "
                        f"z={row['z']:.3f} z_c={row['z_c']:.3f} ({row['wall_seconds']:.0f} s"
                        f"{'' if row['settled'] else ', NOT settled'})")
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
    summary = aggregate(root, spec)
    if figures and summary["points"]:
        from .report import write_report
        write_report(root, summary)
    if failures:
        raise DimervizError(f"{len(failures)} of {len(todo)} runs failed (first: {failures[0][0]}: "
                            f"{failures[0][1]}); rerun the same command to retry them")
    return summary
