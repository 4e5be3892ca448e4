"""What every bench stage uses: timing by medians, peak memory, growth with N, packings tiled laterally."""

from __future__ import annotations

import json
import math
import statistics
import subprocess
import sys
import time
import tracemalloc
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent))


def median_time(fn, repeats=3):
    ts = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        ts.append(time.perf_counter() - t0)
    return statistics.median(ts), ts


def peak_mb(fn) -> float:
    """Peak memory allocated through Python and numpy while ``fn`` runs (MB); allocations inside C++
    libraries (voro++, LAMMPS, freud) are not seen."""
    tracemalloc.start()
    try:
        fn()
        return tracemalloc.get_traced_memory()[1] / 2**20
    finally:
        tracemalloc.stop()


def growth(out: dict) -> dict:
    """Growth exponent of every timing and memory figure: slope of log(figure) against log(N dimers),
    least squares over the sizes measured."""
    rows = [r for r in out.values()]
    if len(rows) < 2:
        return {}
    n = np.log([r["n_dimers"] for r in rows])
    keys = [k for k in rows[0] if (k.endswith("_s") or k.endswith("_MB")) and all(k in r for r in rows)]
    g = {"n_dimers": "growth exponent"}
    for k in keys:
        g[k] = float(np.polyfit(n, np.log([r[k] for r in rows]), 1)[0])
    return {"growth_exponent": g}


def replicate(p, k):
    """Tile a packing k x k laterally (a larger packing built from a poured one)."""
    from dimerviz.packing import Packing

    whole = p.whole_spheres  # unsplit dimers at the boundary
    sp, fl = [], []
    for i in range(k):
        for j in range(k):
            sh = np.array([i * p.box[0], j * p.box[1], 0.0])
            sp.append(whole + sh)
            fl.append(p.floor_spheres + sh)
    return Packing(
        spheres=np.concatenate(sp),
        alpha=p.alpha,
        box=p.box * k,
        body_id=np.arange(p.n * k * k),
        floor_spheres=np.concatenate(fl),
        source="replicated",
    )


def write_between(path: Path, marks: tuple[str, str], text: str) -> None:
    """Replace what lies between the marker lines ``marks`` in ``path`` (a doc's generated table) by
    ``text``, atomically; an ``Error:`` naming the file and markers when either is missing or they
    are out of order."""
    from dimerbase.atomic import write_text

    old = path.read_text()
    i, j = old.find(marks[0]), old.find(marks[1])
    if not 0 <= i < j:
        raise SystemExit(f"Error: {path} has no {marks[0]} ... {marks[1]} markers")
    write_text(path, old[:i] + marks[0] + "\n" + text + "\n" + old[j:])


# ----------------------------------------------------------------- queues of pours (protocol.py, rate.py)
def pour_command(p: dict, out: Path) -> list[str]:
    """``dimerviz pour --quiet --resume --out OUT --key value ...``: resumable, one line of output."""
    cmd = [str(HERE.parent / ".venv" / "bin" / "dimerviz"), "pour", "--quiet", "--resume", "--out", str(out)]
    for k, v in p.items():
        cmd += [f"--{k.replace('_', '-')}", str(v)]
    return cmd


def in_use(d: Path) -> bool:
    """A pour (ours or another process's) holds the run directory's lock."""
    from dimerbase.processes import DirectoryInUse, DirectoryLock

    if not (d / ".dimerviz.lock").exists():
        return False
    try:
        DirectoryLock(d).acquire().release()
        return False
    except DirectoryInUse:
        return True


def read_queue(path: Path, parse) -> list:
    """Jobs from a queue file, one per line (``a | b | c``, '#' comments), each ``parse(*fields)``."""
    out = []
    for line in path.read_text().splitlines():
        if line.strip() and not line.lstrip().startswith("#"):
            out.append(parse(*(f.strip() for f in line.split("|"))))
    return out


def pour_queue(work: Path, n_jobs: int, todo, run_dir, params_of, landed, layout: str = "a*/*-s*") -> None:
    """Run the jobs of ``todo()`` (re-read whenever a slot frees, so a queue file can be edited while
    it runs) ``n_jobs`` at a time, counting the pours other processes hold under ``work`` as slots
    taken; ``run_dir(*job)`` is a job's directory (done when it holds run.json), ``params_of(*job)``
    its ``dimerviz pour`` flags; ``landed(job, d)`` returns the line printed when one finishes;
    ``layout`` is the glob of run directories under ``work`` (where others' pours are looked for)."""
    running: dict = {}
    while True:
        jobs = todo()
        for job, (proc, log) in list(running.items()):
            if proc.poll() is None:
                continue
            log.close()
            del running[job]
            d = run_dir(*job)
            if proc.returncode or not (d / "run.json").exists():
                print(f"{' '.join(map(str, job))}: FAILED (see {d}.log)", flush=True)
                continue
            try:
                print(landed(job, d), flush=True)
            except ValueError as e:  # DimervizError: e.g. no bulk under the cuts
                print(f"{' '.join(map(str, job))}: not analysed: {e}", flush=True)
        pending = [j for j in jobs if j not in running and not (run_dir(*j) / "run.json").exists()]
        mine = {run_dir(*j) for j in running}
        held = [d for d in work.glob(layout) if d.is_dir() and d not in mine and in_use(d)]  # others' pours
        free = [j for j in pending if run_dir(*j) not in held]
        if not running and not held and not free:
            return
        while free and len(running) + len(held) < n_jobs:
            job = free.pop(0)
            d = run_dir(*job)
            d.parent.mkdir(parents=True, exist_ok=True)
            log = open(f"{d}.log", "w")
            running[job] = (subprocess.Popen(["nice", *pour_command(params_of(*job), d)], stdout=log, stderr=log), log)
        time.sleep(5)


def mean_se(xs) -> tuple[float, float]:
    """Mean and standard error over the finite values (NaN for both when none is: S and chi of spheres)."""
    xs = [x for x in xs if x == x]
    if not xs:
        return math.nan, math.nan
    return statistics.fmean(xs), (statistics.stdev(xs) / math.sqrt(len(xs)) if len(xs) > 1 else math.nan)


def structure(d: Path, cuts=(5.0, 5.0)) -> tuple[dict, object, object]:
    """A finished pour's bulk numbers (phi_j, z, z_c, S, chi, Q6, qbar6, type fractions) and cost,
    with its packing and analysis (for a caller's extra columns)."""
    from dimerviz.analysis import analyze
    from dimerviz.readers import read_packing

    run = json.loads((d / "run.json").read_text())
    p = read_packing(d)
    res = analyze(p, floor_cut=cuts[0], top_cut=cuts[1], degrees=(6,))
    out = {
        "phi_j": res.phi_j,
        "z": res.z,
        "z_c": res.z_c,
        "S": res.nematic.S,
        "chi": res.nematic.chi,
        "Q6": res.bond_order[6].order,
        "qbar6": res.bond_order[6].qbar_tilde_mean,
        **{f"f{k + 1}": float(f) for k, f in enumerate(res.type_fractions)},
        "n_bulk": res.n_bulk,
        "wall_seconds": run["wall_seconds"],
        "lammps_loop_seconds": run.get("lammps_loop_seconds"),
        "steps": run["steps"],
        "settled": run["settled"],
        "insertion_end": run["insertion"]["end_step"],
    }
    return out, p, res
