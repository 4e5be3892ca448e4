"""Benchmarks (not tests): what each stage costs against how accurate it is.

    python bench/run.py [--quick | --smoke] [--only STAGE,...] [--out DIR] [--work DIR]

Modes: full (`make bench`; its cost, measured, heads REPORT.md), quick (`--quick`, a few minutes,
smaller sizes) and smoke (the smallest sizes; what tests/test_bench.py runs).
Full writes bench/results.json and bench/REPORT.md and the headline table in
docs/performance.md; quick and smoke write under bench/quick/ and bench/smoke/ unless
--out says otherwise, so they never replace full figures. Stages not rerun keep
their last rows; every row says when (`measured`) and in which mode it was made.

How figures are obtained: timings are medians of repeats in this run, and every
comparison is a ratio to a reference measured side by side, since this 2-core
machine is shared and noisy. The pour rows (1-3) go through the study's own task
(`dimerviz.study.run_one`: pour, resume or reuse, then analyse) in one pool of
two processes, longest pour first; runs of equal parameters are one run whichever
row reads it, and with --work they persist, so an interrupted bench resumes.
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
import tracemalloc
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent))
from report import write_report  # noqa: E402  (bench/report.py: the reporting half)

from dimerbase.atomic import write_text  # noqa: E402
from sim.params import PRESETS  # noqa: E402


def median_time(fn, repeats=3):
    ts = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        ts.append(time.perf_counter() - t0)
    return statistics.median(ts), ts


def bench_pour(quick: bool, sizes=None) -> dict:
    """Driver overhead: `dimerviz pour` (sim.pour) and `lmp -in in.pour` on the same deck, run at the same
    time, one per core, so both see the same machine; wall time and LAMMPS' own atom-steps per second."""
    from concurrent.futures import ThreadPoolExecutor

    import sim
    from sim import lammps_env
    from sim.deck import write_run_directory
    from sim.log import parse_log

    out = {}
    sizes = sizes or ([500] if quick else [2000])
    for n in sizes:
        box = 10.0 if n >= 2000 else 8.0
        params = sim.PourParams(alpha=1.4, n=n, box=box, seed=1, preset="default")
        with tempfile.TemporaryDirectory() as d:
            write_run_directory(params, Path(d) / "raw")

            def driver():
                t0 = time.perf_counter()
                m = sim.pour(params, Path(d) / "drv", progress=False)
                return time.perf_counter() - t0, m

            def raw():
                t0 = time.perf_counter()
                subprocess.run(
                    lammps_env.lmp_command() + ["-in", "in.pour", "-log", "log.lammps", "-screen", "none"],
                    cwd=Path(d) / "raw",
                    env=lammps_env.subprocess_env(),
                    check=True,
                )
                return time.perf_counter() - t0

            with ThreadPoolExecutor(2) as ex:
                fd, fr = ex.submit(driver), ex.submit(raw)
                (t_drv, meta), t_raw = fd.result(), fr.result()
            raw_stats = parse_log(Path(d) / "raw" / "log.lammps")
            raw_rate = raw_stats["atom_steps"] / raw_stats["lammps_loop_seconds"]
            row = {
                "n": n,
                "preset": params.preset,
                "steps": meta["steps"],
                "settled": meta["settled"],
                "driver_wall_s": t_drv,
                "lmp_in_wall_s": t_raw,
                "driver_overhead": t_drv / t_raw - 1,
                "atom_steps_per_second": meta["atom_steps_per_second"],
                "lmp_in_atom_steps_per_second": raw_rate,
                "driver_atom_step_cost_over_lmp_in": raw_rate / meta["atom_steps_per_second"],
                "same_final_file": (Path(d) / "drv" / "final.dump").read_bytes()
                == (Path(d) / "raw" / "final.dump").read_bytes(),
            }
        out[f"n{n}"] = row
        print(json.dumps(row), flush=True)
    return out


# ---------------------------------------------------------------- pour protocol rows (1-4)
# Sizes of each mode: full (`make bench`), quick (`--quick`, under 5 minutes), smoke (the test: quick at the
# smallest sizes).
MODES = {
    "full": dict(
        preset_sizes=(500, 2000),
        seeds=3,
        size_sweep=(500, 1000, 2000, 4000),
        threshold_n=500,
        threshold_alphas=(1.4, 1.05),
        parallel_n=1000,
        study_n=500,
    ),
    "quick": dict(
        preset_sizes=(100,),
        seeds=2,
        size_sweep=(100, 200),
        threshold_n=100,
        threshold_alphas=(1.4,),
        parallel_n=200,
        study_n=100,
    ),
    "smoke": dict(
        preset_sizes=(60,),
        seeds=2,
        size_sweep=(60,),
        threshold_n=60,
        threshold_alphas=(1.4,),
        parallel_n=60,
        study_n=120,
    ),
}
CUTS = dict(floor_cut=2.0, top_cut=2.0)  # one bulk definition for every pour row, small piles included
PRESET_NAMES = tuple(PRESETS)  # soft, default, hard: the one list is sim.params.PRESETS
THRESHOLDS = (1e-6, 1e-7, 1e-8)  # the strictest is the default preset's, so that row is the default pour


def _box(n: int) -> float:
    """Lateral box at fixed pile aspect: 8 d at N = 500, scaled as N^(1/3)."""
    return round(8.0 * (n / 500) ** (1 / 3), 2)


def _spec(n, presets=("default",), seeds=1, alpha=1.4, pour=None):
    from dimerviz.study import StudySpec

    return StudySpec(alphas=(alpha,), seeds=seeds, n=n, box=_box(n), presets=presets, pour=pour or {}, **CUTS)


def _root(work: Path, spec) -> Path:
    """One directory per (alpha, N, pour overrides): runs of equal parameters are one run, whichever rows
    read it (the default pours serve rows 1, 2 and 3)."""
    extra = "".join(f"-{k}{v:g}" for k, v in sorted(spec.pour.items()))
    return work / f"a{spec.alphas[0]:g}-n{spec.n}{extra}"


def _pour_plan(mode: str, stages: set) -> dict:
    """What each selected pour row reads: {stage: [(label, spec), ...]}."""
    import sim

    m = MODES[mode]
    assert sim.PRESETS["default"].ke_threshold == THRESHOLDS[-1], "row 2's strictest row is the default pour"
    plan = {}
    if "presets" in stages:
        plan["presets"] = [(f"n{n}", _spec(n, PRESET_NAMES, m["seeds"])) for n in m["preset_sizes"]]
    if "threshold" in stages:
        plan["threshold"] = [
            ((a, ke), _spec(m["threshold_n"], alpha=a, pour=None if ke == THRESHOLDS[-1] else {"ke_threshold": ke}))
            for a in m["threshold_alphas"]
            for ke in THRESHOLDS
        ]
    if "sizes" in stages:
        plan["sizes"] = [(("soft", n), _spec(n, ("soft",), m["seeds"])) for n in m["size_sweep"]]
        plan["sizes"] += [
            (("default", n), _spec(n, ("default",), m["seeds"])) for n in m["size_sweep"] if n in m["preset_sizes"]
        ]  # free: the preset row's pours
    return plan


def _expected_cost(n, preset, alpha):
    """Rough core-seconds, only to start the longest pours first (atom-steps ~ N^1.5 x preset x alpha)."""
    return n**1.5 * {"soft": 0.25, "default": 1.0, "hard": 3.0}[preset] * (3.0 if alpha < 1.1 else 1.0)


def _pour_pool(plan: dict, work: Path, jobs: int = 2) -> dict:
    """Every pour the rows need, once, through the study's own task (`dimerviz.study.run_one`: pour or
    resume, then analyse), two at a time (one per core), longest first. One pool rather than one study
    per row keeps both cores busy to the end; per-pour wall times are therefore those of a machine
    running two pours.

    Returns the pool's wall time, how many pours it ran (the others were reused) and ``pour_core_s``, the
    sum of every pour's own wall time (when it was poured): the cost of rows 1-3 whether or not reused."""
    from concurrent.futures import ProcessPoolExecutor, as_completed

    from dimerbase.progress import progress_bar
    from dimerviz.study import run_one

    tasks = {}
    for rows in plan.values():
        for _, spec in rows:
            root = _root(work, spec)
            for preset, alpha, seed in spec.runs():
                tasks[(str(root), preset, alpha, seed)] = spec
    order = sorted(tasks, key=lambda t: -_expected_cost(tasks[t].n, t[1], t[2]))
    t0 = time.perf_counter()
    failed, core_s, poured = [], 0.0, 0
    with (
        ProcessPoolExecutor(max_workers=jobs) as ex,
        progress_bar(total=len(order), desc="bench pours", unit="pour") as bar,
    ):
        futures = {ex.submit(run_one, tasks[t], t[1], t[2], t[3], t[0]): t for t in order}
        for f in as_completed(futures):
            root, preset, alpha, seed = futures[f]
            try:
                r = f.result()
                core_s += r["wall_seconds"]
                poured += not r["reused"]
                bar.write(
                    f"{Path(root).name} {preset} s{seed}: {'reused' if r['reused'] else 'done'} "
                    f"({r['wall_seconds']:.0f} s)",
                    file=sys.stderr,
                )
            except Exception as e:  # the others still finish; a rerun retries this one
                failed.append(f"{Path(root).name} {preset} s{seed}: {e}")
            bar.update()
    if failed:
        raise RuntimeError(f"{len(failed)} bench pours failed; rerun to retry them. First: {failed[0]}")
    return {"pours": len(order), "poured": poured, "wall_s": time.perf_counter() - t0, "pour_core_s": core_s}


def _summary(work, spec):
    from dimerviz.study import aggregate

    return aggregate(_root(work, spec), spec, write=False)


def _spread(summary, preset, key):
    """Mean over seeds and the spread (sample sd, ddof 1) of one scalar of one preset."""
    p = next(q for q in summary["points"] if q["preset"] == preset)
    return p[key], p[f"{key}_se"] * np.sqrt(p["n_seeds"]) if np.isfinite(p[f"{key}_se"]) else float("nan")


def _cost(p, n):
    walls = [r["pour_wall_seconds"] for r in p["runs"]]
    return {
        "wall_s_per_pour": float(np.mean(walls)),
        "wall_s_sd": float(np.std(walls, ddof=1)) if len(walls) > 1 else float("nan"),
        "steps": float(np.mean([r["steps"] for r in p["runs"]])),
        "atom_steps_per_second": float(np.mean([2 * n * r["steps"] / r["pour_wall_seconds"] for r in p["runs"]])),
    }


def bench_presets(plan, work: Path) -> dict:
    """Row 1: presets at alpha 1.4 (seeds 1..k): cost, results with their spread, difference from hard."""
    out = {}
    for _, spec in plan:
        s = _summary(work, spec)
        hard = {k: _spread(s, "hard", k)[0] for k in ("phi_j", "z", "z_c", "S")}
        for preset in PRESET_NAMES:
            p = next(q for q in s["points"] if q["preset"] == preset)
            row = {"n": spec.n, "preset": preset, "seeds": p["n_seeds"], **_cost(p, spec.n)}
            for k in ("phi_j", "z", "z_c", "S"):
                v, sd = _spread(s, preset, k)
                row[k], row[f"{k}_sd"], row[f"{k}_minus_hard"] = v, sd, v - hard[k]
            row["all_settled"] = p["all_settled"]
            out[f"n{spec.n}-{preset}"] = row
            print(json.dumps(row), flush=True)
    return out


def bench_threshold(plan, work: Path) -> dict:
    """Row 2: stopping threshold (KE per particle): steps, time, drift of phi_j and z from the strictest,
    at alpha 1.4 and near spheres (alpha 1.05), where frictionless dimers relax slowly."""
    rows = {}
    for (alpha, ke), spec in plan:
        p = _summary(work, spec)["points"][0]
        run = p["runs"][0]
        rows[(alpha, ke)] = {
            "alpha": alpha,
            "n": spec.n,
            "ke_threshold": ke,
            "steps": run["steps"],
            "settled": run["settled"],
            "wall_s": run["pour_wall_seconds"],
            "phi_j": p["phi_j"],
            "z": p["z"],
        }
    out = {}
    for (alpha, ke), r in rows.items():
        strict = rows[(alpha, THRESHOLDS[-1])]
        r["phi_j_drift"], r["z_drift"] = r["phi_j"] - strict["phi_j"], r["z"] - strict["z"]
        r["steps_over_strictest"] = r["steps"] / strict["steps"]
        out[f"a{alpha:g}-ke{ke:g}"] = r
        print(json.dumps(r), flush=True)
    return out


def bench_sizes(plan, work: Path) -> dict:
    """Row 3: system size at fixed pile aspect: wall time against the spread of phi_j over seeds."""
    out = {}
    for (preset, n), spec in plan:
        s = _summary(work, spec)
        p = s["points"][0]
        v, sd = _spread(s, preset, "phi_j")
        row = {
            "preset": preset,
            "n": n,
            "box": _box(n),
            "seeds": p["n_seeds"],
            "n_bulk": p["n_bulk"],
            **_cost(p, n),
            "phi_j": v,
            "phi_j_sd": sd,
            "phi_j_se": p["phi_j_se"],
        }
        out[f"{preset}-n{n}"] = row
        print(json.dumps(row), flush=True)
    return out


def bench_parallel(mode: str, work: Path) -> dict:
    """Row 4: one pour serial, --np 2 (MPI), 2 OpenMP threads; a 4-run study with 1 and 2 concurrent pours.

    The three single pours follow different trajectories (the force sums are added in another order), so
    they settle after different step counts: ``speedup`` compares wall times of whole pours, and
    ``rate_speedup`` compares atom-steps per second, the cost of one step."""
    import sim
    from dimerviz.study import StudySpec, run_study

    n = MODES[mode]["parallel_n"]
    out = {}
    for name, kw in (("serial", {}), ("mpi_np2", {"np": 2}), ("omp_2threads", {"omp_threads": 2})):
        params = sim.PourParams(alpha=1.4, n=n, box=_box(n), seed=1, preset="default")
        run = work / f"parallel-{name}-n{n}"
        if run.exists():  # a timing must be of a whole pour in this run, never a resumed one
            shutil.rmtree(run)
        t0 = time.perf_counter()
        meta = sim.pour(params, run, progress=False, **kw)
        t = time.perf_counter() - t0
        out[name] = {
            "n": n,
            "how": name,
            "wall_s": t,
            "steps": meta["steps"],
            "atom_steps_per_second": 2 * n * meta["steps"] / t,
        }
        out[name]["speedup"] = out["serial"]["wall_s"] / t
        out[name]["rate_speedup"] = out[name]["atom_steps_per_second"] / out["serial"]["atom_steps_per_second"]
        print(json.dumps(out[name]), flush=True)
    ns = MODES[mode]["study_n"]
    for jobs in (1, 2):
        spec = StudySpec(alphas=(1.4, 2.0), seeds=2, n=ns, box=max(_box(ns), 5.0), presets=("soft",), **CUTS)
        root = work / f"study-jobs{jobs}-n{ns}"
        if root.exists():
            shutil.rmtree(root)
        t0 = time.perf_counter()
        run_study(spec, root, jobs=jobs, progress=False, figures=False)
        out[f"study_jobs{jobs}"] = {
            "n": ns,
            "how": f"study of 4 pours, {jobs} concurrent",
            "wall_s": time.perf_counter() - t0,
        }
    out["study_jobs2"]["speedup"] = out["study_jobs1"]["wall_s"] / out["study_jobs2"]["wall_s"]
    for k in ("study_jobs1", "study_jobs2"):
        print(json.dumps(out[k]), flush=True)
    return out


def bench_export(mode: str, run_dir: Path) -> dict:
    """Row 7: VTU size and write time per file type, compressed and not (median of 3)."""
    from dimerviz import export
    from dimerviz.analysis import analyze
    from dimerviz.readers import read_packing

    base = read_packing(run_dir)
    p = _replicate(base, max(1, int(round(np.sqrt(RENDER_SIZE[mode] / base.n)))))
    res = analyze(p, 3.0, 2.0)
    out = {}
    with tempfile.TemporaryDirectory() as d:
        for name, build in (
            ("spheres", export.spheres_grid),
            ("dimers", export.dimers_grid),
            ("contacts", export.contacts_grid),
            ("cusps", export.cusps_grid),
            ("voronoi", export.voronoi_grid),
        ):
            t_build, _ = median_time(lambda: build(p, res), repeats=1 if name == "voronoi" else 3)
            g = build(p, res)
            row = {"n_dimers": p.n, "file": f"{name}.vtu", "build_s": t_build}
            for comp in (True, False):
                path = Path(d) / f"{name}-{comp}.vtu"
                t, _ = median_time(lambda: export.write_vtu(path, g, compress=comp))
                tag = "zlib" if comp else "raw"
                row[f"write_s_{tag}"], row[f"MB_{tag}"] = t, path.stat().st_size / 2**20
            out[name] = row
            print(json.dumps(row), flush=True)
    return out


def _replicate(p, k):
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


ANALYSIS_SIZES = {"full": [2000, 15000, 60000], "quick": [2000, 15000], "smoke": [600]}
RENDER_SIZE = {"full": 15000, "quick": 2000, "smoke": 600}


def bench_analysis(mode: str, run_dir: Path) -> dict:
    from scipy.spatial import cKDTree

    from dimerviz.analysis import bulk_mask, voronoi_phi
    from dimerviz.contacts import find_contacts, sphere_pairs
    from dimerviz.readers import read_packing

    base = read_packing(run_dir)
    out = {}
    for target in ANALYSIS_SIZES[mode]:
        k = max(1, int(round(np.sqrt(target / base.n))))
        p = _replicate(base, k)
        pos = p.sphere_positions
        z0 = pos[:, 2].min()
        pts = np.column_stack([pos[:, :2], pos[:, 2] - z0])

        def tree_pairs():
            return cKDTree(pts, boxsize=[p.box[0], p.box[1], 1e4]).query_pairs(1.0, output_type="ndarray")

        ref_pairs, _ = median_time(tree_pairs)
        t_cont, _ = median_time(lambda: find_contacts(p))
        bulk = bulk_mask(p, 3.0, 2.0)
        t_vor, _ = median_time(lambda: voronoi_phi(p, bulk), repeats=3)
        _, _, sphere_vol = voronoi_phi(p, bulk)
        row = {
            "n_dimers": p.n,
            "contacts_s": t_cont,
            "cKDTree_query_pairs_s": ref_pairs,
            "contacts_over_query_pairs": t_cont / ref_pairs,
            "voronoi_phi_s": t_vor,
            "contacts_peak_MB": _peak_mb(lambda: find_contacts(p)),
            "voronoi_phi_peak_MB": _peak_mb(lambda: voronoi_phi(p, bulk)),
        }
        # the same sub-task's result: the sphere pairs of different dimers within d (a set difference)
        ref = tree_pairs()
        sp = p.spheres_per_particle
        ref = {tuple(q) for q in ref[ref[:, 0] // sp != ref[:, 1] // sp]}
        ours = {tuple(q) for q in sphere_pairs(p)[0]}
        row["contact_pairs_not_in_both"] = len(ref ^ ours)
        try:
            row.update(_ovito_reference(p, t_vor, sphere_vol))
        except ImportError:
            pass
        if target <= 15000:
            row["max_rel_diff_vs_lammps_voronoi_atom"] = _lammps_voronoi_difference(p, bulk, sphere_vol)
        row.update(_whole_analysis(p, ref_pairs))
        out[f"n{p.n}"] = row
        print(json.dumps(row), flush=True)
    return {**out, **_growth(out)}


def _whole_analysis(p, query_pairs_s: float) -> dict:
    """What `dimerviz analyze` does to a dump of ``p`` (read it, then every number), against query_pairs."""
    from dimerviz.analysis import analyze
    from dimerviz.exchange import write_dump
    from dimerviz.readers import read_packing

    with tempfile.TemporaryDirectory() as d:
        path = Path(d) / "packing.dump"
        write_dump(p, path)
        t_read, _ = median_time(lambda: read_packing(path))
        q = read_packing(path)
        t_an, _ = median_time(lambda: analyze(q, floor_cut=3.0, top_cut=2.0))  # the cuts of the rows above
    return {
        "read_dump_s": t_read,
        "analyze_s": t_an,
        "read_and_analyze_over_query_pairs": (t_read + t_an) / query_pairs_s,
    }


def _ovito_reference(p, t_vor, sphere_vol) -> dict:
    """OVITO's VoronoiAnalysisModifier (voro++ too) on the same generators: time, and the largest relative
    difference of the cells dimerviz counts as exact."""
    os.environ.setdefault("OVITO_THREAD_COUNT", "1")
    from ovito.data import DataCollection
    from ovito.modifiers import VoronoiAnalysisModifier
    from ovito.pipeline import Pipeline, StaticSource

    gens = np.vstack([p.sphere_positions, p.floor_spheres])
    dc = DataCollection()
    zlo, zhi = gens[:, 2].min() - 1, gens[:, 2].max() + 1
    cell = dc.create_cell([[p.box[0], 0, 0], [0, p.box[1], 0], [0, 0, zhi - zlo]], pbc=(True, True, False))
    cell[:, 3] = (0, 0, zlo)
    dc.create_particles(count=len(gens)).create_property("Position", data=gens)

    def run():
        pipe = Pipeline(source=StaticSource(data=dc))
        pipe.modifiers.append(VoronoiAnalysisModifier())
        return pipe.compute()

    t, _ = median_time(run)
    vol = np.asarray(run().particles["Atomic Volume"])[: len(sphere_vol)]
    ok = np.isfinite(sphere_vol)
    return {
        "ovito_voronoi_s": t,
        "voronoi_over_ovito": t_vor / t,
        "max_rel_diff_vs_ovito": float(np.max(np.abs(sphere_vol[ok] / vol[ok] - 1))),
    }


def _peak_mb(fn) -> float:
    """Peak memory allocated through Python and numpy while ``fn`` runs (MB); allocations inside C++
    libraries (voro++, LAMMPS, freud) are not seen."""
    tracemalloc.start()
    try:
        fn()
        return tracemalloc.get_traced_memory()[1] / 2**20
    finally:
        tracemalloc.stop()


def _growth(out: dict) -> dict:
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


def bench_order(mode: str, run_dir: Path) -> dict:
    """The whole order analysis (S, chi, Steinhardt + Eslami l = 4, 6, g(r) and S2(r), bond angles)
    against freud single-threaded on the sub-tasks freud also does (RDF; Steinhardt on a given list)."""
    from dimerviz import order
    from dimerviz.analysis import bond_angle_pdfs, bulk_mask, neighbour_bonds, voronoi_phi
    from dimerviz.contacts import find_contacts
    from dimerviz.readers import read_packing

    base = read_packing(run_dir)
    out = {}
    for target in ANALYSIS_SIZES[mode]:
        k = max(1, int(round(np.sqrt(target / base.n))))
        p = _replicate(base, k)
        bulk = bulk_mask(p, 3.0, 2.0)
        W, _, _ = voronoi_phi(p, bulk)
        c = find_contacts(p)
        rho = bulk.sum() / W[bulk].sum()
        axes, centres = p.axes, p.centres

        def nematic():
            return order.nematic_order(axes[bulk])

        def steinhardt():
            i, j, b, _ = neighbour_bonds(p, c)
            return [order.bond_order(l, i, j, b, p.n, select=bulk) for l in (4, 6)]

        r_max = min(5.0, 0.45 * float(p.box.min()))  # freud needs r_max < L/2

        def radial():
            return order.radial_profiles(centres, p.box, bulk, rho, axes=axes, r_max=r_max)

        def g_only():
            return order.radial_profiles(centres, p.box, bulk, rho, r_max=r_max)

        def angles():
            i, j, b, t = neighbour_bonds(p, c)
            return bond_angle_pdfs(p, bulk, i, b, t)

        def whole():
            nematic(), steinhardt(), radial(), angles()

        row = {"n_dimers": p.n, "n_bulk": int(bulk.sum())}
        stages = (
            ("nematic", nematic),
            ("steinhardt_eslami_l4_l6", steinhardt),
            ("g_and_S2", radial),
            ("g_only", g_only),
            ("bond_angles", angles),
            ("order_total", whole),
        )
        for name, fn in stages:
            row[f"{name}_s"], _ = median_time(fn)
        for name, fn in stages:
            row[f"{name}_peak_MB"] = _peak_mb(fn)
        try:
            q = [bo.particle_order for bo in steinhardt()]  # dimerviz's own q4, q6, compared with freud's
            row.update(_freud_order_reference(p, bulk, c, r_max, g_only().counts, q))
            row["g_only_over_freud_rdf"] = row["g_only_s"] / row["freud_rdf_s"]
            row["steinhardt_q_only_over_freud"] = row["steinhardt_q_only_s"] / row["freud_steinhardt_l4_l6_s"]
        except ImportError:
            pass
        out[f"n{p.n}"] = row
        print(json.dumps(row), flush=True)
    return {**out, **_growth(out)}


def bench_render(mode: str, run_dir: Path) -> dict:
    """A whole-packing view at 1920x1080: each drawing choice, its time and its foreground PSNR against
    48x48 glyphs (unculled), anti-aliased by SSAA (the best image) and by pyvista's default MSAA."""
    from dimerviz.images import psnr
    from dimerviz.readers import read_packing
    from dimerviz.render import render

    base = read_packing(run_dir)
    target = RENDER_SIZE[mode]
    k = max(1, int(round(np.sqrt(target / base.n))))
    p = _replicate(base, k)
    size = (1920, 1080) if mode != "smoke" else (640, 360)
    render(base, size=(320, 200))  # EGL start-up, not charged to any choice
    t0 = time.perf_counter()
    ref_ssaa = render(p, size=size, spheres="mesh", resolution=48, cull=False, anti_aliasing="ssaa")
    t_ref_ssaa = time.perf_counter() - t0
    t0 = time.perf_counter()
    ref_msaa = render(p, size=size, spheres="mesh", resolution=48, cull=False, anti_aliasing="msaa")
    t_ref_msaa = time.perf_counter() - t0
    choices = {
        "glyph16_plain": dict(spheres="mesh", resolution=16, cull=False, anti_aliasing="msaa"),
        "glyph_lod": dict(spheres="mesh", cull=False),
        "glyph_lod_culled": dict(spheres="mesh", cull=True),
        "impostor": dict(spheres="impostor", cull=False),
        "impostor_culled": dict(spheres="impostor", cull=True),
    }
    rows = {"reference_glyph48_ssaa": {"seconds": t_ref_ssaa}, "reference_glyph48_msaa": {"seconds": t_ref_msaa}}
    for name, kw in choices.items():
        img = render(p, size=size, **kw)
        t, _ = median_time(lambda: render(p, size=size, **kw), repeats=1 if name == "glyph16_plain" else 3)
        rows[name] = {
            "seconds": t,
            "psnr_vs_glyph48_ssaa_dB": psnr(img, ref_ssaa),
            "psnr_vs_glyph48_msaa_dB": psnr(img, ref_msaa),
        }
    base_t = rows["glyph16_plain"]["seconds"]
    for r in rows.values():
        r["time_over_glyph16_plain"] = r["seconds"] / base_t
    out = {f"{k}_n{p.n}": {"n_dimers": p.n, "size": f"{size[0]}x{size[1]}", "choice": k, **v} for k, v in rows.items()}
    for r in out.values():
        print(json.dumps(r), flush=True)
    return out


FILM = {"full": ([600, 15000], 20), "quick": ([600, 15000], 8), "smoke": ([600], 3)}  # sizes, frames


def _film_run(p, d: Path, frames: int) -> None:
    """A run directory whose traj.dump grows ``p`` in ``frames`` frames (the lowest dimers first), as a
    pour's trajectory looks; the film's cost does not depend on the physics between frames."""
    d.mkdir(parents=True, exist_ok=True)
    order = np.argsort(p.centres[:, 2], kind="stable")
    pos = p.spheres.reshape(-1, 3)
    top = float(pos[:, 2].max()) + 10
    (d / "params.json").write_text(json.dumps({"alpha": p.alpha, "n": p.n}))
    (d / "run.json").write_text(json.dumps({"resolved": {"dt": 0.001}, "slab": [top - 10, top]}))
    with open(d / "traj.dump", "w") as f:
        for j in range(1, frames + 1):
            keep = np.sort(order[: int(round(p.n * j / frames))])
            rows = np.column_stack([2 * keep + 1, 2 * keep + 2]).ravel()  # atom ids
            f.write(f"ITEM: TIMESTEP\n{1000 * j}\nITEM: NUMBER OF ATOMS\n{len(rows)}\nITEM: BOX BOUNDS pp pp ff\n")
            f.write(f"0 {p.box[0]:.17g}\n0 {p.box[1]:.17g}\n-1 {top:.17g}\nITEM: ATOMS id mol type x y z\n")
            xyz = pos[rows - 1]
            np.savetxt(
                f, np.column_stack([rows, (rows + 1) // 2, np.ones(len(rows)), xyz]), fmt="%d %d %d %.17g %.17g %.17g"
            )


def bench_animate(mode: str, run_dir: Path, work: Path) -> dict:
    """Row 8. The film (dimerviz animate): seconds and kB per frame of MP4 at 720x720 with SSAA and
    without anti-aliasing (PSNR of the last frame against SSAA), and the same frame drawn in a fresh
    window each time (what calling render() per frame costs) against one window for every frame."""
    import imageio.v3 as iio

    from dimerviz import render as R
    from dimerviz.animate import animate, frame_particles
    from dimerviz.images import psnr
    from dimerviz.readers import iter_dump_frames, read_packing
    from dimerviz.scene import CAMERAS, Scene

    base = read_packing(run_dir)
    sizes, frames = FILM[mode]
    out = {}
    R.plotter((320, 200)).close()  # EGL start-up, not charged
    for n in sizes:
        k = max(1, int(round(np.sqrt(n / base.n))))
        p = _replicate(base, k)
        d = work / f"film-n{p.n}"
        _film_run(p, d, frames)
        film = {
            aa: animate(d, work / f"film-n{p.n}-{aa}.mp4", progress=False, anti_aliasing=aa) for aa in ("ssaa", "none")
        }
        last = {aa: iio.imread(work / f"film-n{p.n}-{aa}.mp4", index=None)[-1] for aa in film}
        # a fresh window per frame: the last frame drawn as animate draws it, window made and closed each time
        fr = list(iter_dump_frames(d / "traj.dump"))[-1]
        sph, _ = frame_particles(fr, p.alpha)
        scene = Scene(size=(720, 720), color_by="height / d", spheres="impostor")
        top = float(json.loads((d / "run.json").read_text())["slab"][1])

        def fresh_window():
            pl = R.plotter((720, 720))
            pl.set_background("white")
            pl.enable_anti_aliasing("ssaa")
            R.set_camera(pl, *CAMERAS["iso"], [0, p.box[0], 0, p.box[1], 0, top], (720, 720))
            R.add_scalar_bar(pl, scene, (0.0, top))
            R.add_spheres(pl, sph.reshape(-1, 3), np.repeat(sph.mean(axis=1)[:, 2], 2), scene, "tan", (0.0, top), 12)
            pl.screenshot(return_img=True)
            pl.close()

        t_fresh, _ = median_time(fresh_window, repeats=3)
        s_ssaa = film["ssaa"]["seconds_per_frame"]
        out[f"n{p.n}"] = {
            "n_dimers": p.n,
            "frames": film["ssaa"]["frames"],
            "size": film["ssaa"]["size"],
            "seconds_per_frame": s_ssaa,
            "kB_per_frame": film["ssaa"]["bytes"] / 1e3 / film["ssaa"]["frames"],
            "seconds_per_frame_no_aa": film["none"]["seconds_per_frame"],
            "ssaa_over_no_aa": s_ssaa / film["none"]["seconds_per_frame"],
            "psnr_no_aa_vs_ssaa_dB": psnr(last["none"], last["ssaa"]),
            "fresh_window_per_frame_s": t_fresh,
            "fresh_window_over_reuse": t_fresh / s_ssaa,
        }
        print(json.dumps(out[f"n{p.n}"]), flush=True)
    return out


def _freud_order_reference(p, bulk, c, r_max, counts, q) -> dict:
    """freud (1 thread, float32) on the sub-tasks it shares with dimerviz: the RDF's pair counts per shell
    and Steinhardt q4, q6 on dimerviz's own bond list; times, and the largest differences from dimerviz's
    results (``counts``: its shell pair counts; ``q``: its per-particle q4, q6 from `order.bond_order`)."""
    import freud
    import scipy.sparse as sp

    from dimerviz import order
    from dimerviz.analysis import neighbour_bonds

    freud.parallel.set_num_threads(1)
    cen = p.centres
    H = cen[:, 2].max() - cen[:, 2].min() + 12
    box = freud.box.Box(p.box[0], p.box[1], H)
    pts = (
        np.column_stack([np.mod(cen[:, :2], p.box), cen[:, 2] - cen[:, 2].min() + 6])
        - [p.box[0] / 2, p.box[1] / 2, H / 2]
    ).astype(np.float32)
    qp = pts[bulk]
    rdf = freud.density.RDF(bins=len(counts), r_max=r_max)
    t_rdf, _ = median_time(lambda: rdf.compute((box, pts), query_points=qp, neighbors={"r_max": r_max}))
    # with query points apart from points, freud counts each query point's self pair (r = 0) in the first
    # shell; dimerviz leaves it out
    fc = np.asarray(rdf.bin_counts, float)
    fc[0] -= len(qp)
    i, j, b, _ = neighbour_bonds(p, c)
    o = np.argsort(i, kind="stable")
    nl = freud.locality.NeighborList.from_arrays(p.n, p.n, i[o], j[o], b[o].astype(np.float32))
    sts = [freud.order.Steinhardt(l) for l in (4, 6)]
    t_st, _ = median_time(lambda: [st.compute((box, pts), neighbors=nl) for st in sts])

    def q_only():  # our Steinhardt alone (no Eslami), on the same bonds, for a like-for-like time ratio
        deg = np.bincount(i, minlength=p.n)
        m = sp.csr_matrix((1.0 / deg[i], (i, np.arange(len(i)))), shape=(p.n, len(i)))
        for l in (4, 6):
            np.sqrt(4 * np.pi / (2 * l + 1) * (np.abs(m @ order.spherical_harmonics(l, b)) ** 2) @ order.m_weights(l))

    t_q, _ = median_time(q_only)
    has = np.isfinite(q[0])  # rattlers (no bonds) are NaN in dimerviz
    dq = max(float(np.max(np.abs(ql[has] - np.asarray(st.particle_order)[has]))) for ql, st in zip(q, sts))
    return {
        "freud_rdf_s": t_rdf,
        "freud_steinhardt_l4_l6_s": t_st,
        "steinhardt_q_only_s": t_q,
        "max_abs_diff_q4_q6_vs_freud": dq,
        "shell_counts_moved_vs_freud": int(np.abs(counts - fc).sum() / 2),
        "shell_pairs_total": int(counts.sum()),
    }


def _lammps_voronoi_difference(p, bulk, sphere_vol) -> float:
    """Largest relative difference of bulk sphere cells against LAMMPS' compute voronoi/atom."""
    from sim.reference import lammps_voronoi_volumes

    gens = np.vstack([p.sphere_positions, p.floor_spheres])
    ref = lammps_voronoi_volumes(gens, p.box, gens[:, 2].min() - 1, gens[:, 2].max() + 5)
    m = np.repeat(bulk, p.spheres_per_particle)
    ref = ref[: len(sphere_vol)]
    return float(np.max(np.abs(sphere_vol[m] / ref[m] - 1)))


def bench_protocol(mode: str, work: Path, alphas=None, pour: bool = True) -> dict:
    """Row 9: what each pouring choice moves (bench/protocol.py), one row per alpha and change."""
    import protocol

    alphas = alphas or (protocol.ALPHAS if mode == "full" else (1.4,))
    only = None if mode == "full" else {"paper", "floor flat"}
    if mode == "smoke":  # the code path only: two tiny soft pours
        protocol.COMMON.update(n=150, box=5.0, preset="soft")
        protocol.SEEDS, protocol.CUTS = (1,), (2.0, 2.0)
    if pour:  # else: tabulate the finished run directories only (e.g. while bench/protocol.py's queue runs)
        protocol.pour_all(work / "protocol", alphas, 2, only)
    rows = {}
    for a, row in protocol.table(work / "protocol", alphas).items():
        rows[f"alpha {a} paper"] = {
            "alpha": float(a),
            "change": "reference",
            "seeds": len(row["seeds"]),
            **{m: row["base"][m][0] for m in protocol.METRICS},
            **{f"{m}_se": row["base"][m][1] for m in protocol.METRICS},
            "wall_s": row["base_cost"]["wall_seconds"],
            "steps": row["base_cost"]["steps"],
        }
        for v, r in row["variants"].items():
            rows[f"alpha {a} {v}"] = {
                "alpha": float(a),
                "change": v,
                "seeds": len(r["seeds"]),
                **{f"d_{m}": r["diff"][m][0] for m in protocol.METRICS},
                **{f"d_{m}_se": r["diff"][m][1] for m in protocol.METRICS},
                "wall_s": r["wall_seconds"],
                "steps": r["steps"],
            }
    return rows


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true")
    stages = [
        "presets",
        "threshold",
        "sizes",
        "parallel",
        "pour",
        "stopping",
        "steps",
        "paper",
        "plain",
        "protocol",
        "analysis",
        "order",
        "render",
        "export",
        "animate",
    ]
    ap.add_argument("--only", help=f"comma-separated stages of {stages}")
    ap.add_argument("--smoke", action="store_true", help="tiniest sizes (what the test runs)")
    ap.add_argument(
        "--out",
        help="where results.json and REPORT.md go (default: bench/ for the full bench, "
        "bench/quick/ or bench/smoke/ for the others, so a quick run never replaces full figures)",
    )
    ap.add_argument(
        "--work",
        help="where the bench's pours go (default: a temporary directory); with a "
        "directory, an interrupted bench reuses the pours it finished",
    )
    ap.add_argument("--run", default="out/demo/pour", help="poured run to analyse/replicate")
    ap.add_argument(
        "--protocol-alphas",
        type=lambda s: [float(v) for v in s.split(",")],
        help="alphas of row 9 (default 1.4,2,1), e.g. 1.4",
    )
    ap.add_argument(
        "--protocol-no-pour", action="store_true", help="row 9 from the finished run directories only, pouring nothing"
    )
    ap.add_argument("--pour-sizes", type=lambda s: [int(v) for v in s.split(",")], help="e.g. 500,2000")
    args = ap.parse_args()
    # "pour": the driver-overhead row; "paper" (two 12,000-dimer pours, about an hour) and "protocol"
    # (105 pours of N = 2000-4000, several hours on 2 cores): only when asked for
    only = set(args.only.split(",")) if args.only else set(stages) - {"pour", "paper", "protocol"}
    bad = only - set(stages)
    if bad:
        ap.error(f"unknown stages {sorted(bad)}; choose from {stages}")
    mode = "smoke" if args.smoke else "quick" if args.quick else "full"
    quick = mode != "full"
    out = Path(args.out) if args.out else HERE if mode == "full" else HERE / mode
    out.mkdir(parents=True, exist_ok=True)
    # stages not run this time keep their last figures (each row says when it was measured)
    old = out / "results.json"
    res = json.loads(old.read_text()) if old.exists() else {}
    today = time.strftime("%Y-%m-%d")
    work_tmp = None if args.work else tempfile.TemporaryDirectory()
    work = Path(args.work or work_tmp.name)
    run = Path(args.run)
    if not (run / "run.json").exists():  # the analysis rows tile a poured packing: pour the demo's if missing
        import sim
        from dimerviz.demo import DEFAULT

        sim.pour(sim.PourParams(**DEFAULT), run, resume=True, progress=False)
    import pour_speed

    jobs = {
        "parallel": lambda: bench_parallel(mode, work),
        "pour": lambda: bench_pour(quick, args.pour_sizes),
        "steps": lambda: pour_speed.bench_steps(mode, work, work / "paper-after-np2-all"),
        "stopping": lambda: pour_speed.bench_stopping(mode, work),
        "paper": lambda: pour_speed.bench_paper(mode, work),
        "plain": lambda: pour_speed.bench_plain(mode, work),
        "protocol": lambda: bench_protocol(mode, work, args.protocol_alphas, not args.protocol_no_pour),
        "analysis": lambda: bench_analysis(mode, run),
        "order": lambda: bench_order(mode, run),
        "render": lambda: bench_render(mode, run),
        "export": lambda: bench_export(mode, run),
        "animate": lambda: bench_animate(mode, run, work),
    }
    rows_of = {"presets": bench_presets, "threshold": bench_threshold, "sizes": bench_sizes}
    meta = res.setdefault("_meta", {})

    def finish(stage, rows, t0):
        res[stage] = {k: {**r, "measured": today, "mode": mode} for k, r in rows.items()}
        print(f"# {stage}: {time.perf_counter() - t0:.0f} s", file=sys.stderr, flush=True)
        # after every stage, so an interrupted bench keeps what it measured
        m = meta.setdefault(mode, {})
        m.pop("stages", None), m.pop("wall_s", None), m.pop("pour_pool_wall_s", None)  # an older layout
        m.setdefault("stage_wall_s", {})[stage] = time.perf_counter() - t0
        m["measured"] = today
        write_text(out / "results.json", json.dumps(res, indent=2) + "\n")  # rows keep their build order
        write_report(res, out)

    plan = _pour_plan(mode, only)
    if plan:  # rows 1-3: all their pours in one pool first, then each row reads its runs
        pool = _pour_pool(plan, work)
        print(f"# pours of {', '.join(plan)}: {pool['wall_s']:.0f} s", file=sys.stderr, flush=True)
        m = meta.setdefault(mode, {})
        m["pour_core_s"], m["pours"] = pool["pour_core_s"], pool["pours"]
        if pool["poured"]:  # a pool that only reused pours says nothing of their wall time
            m["pour_pool"] = {"wall_s": pool["wall_s"], "poured": pool["poured"], "measured": today}
        for stage in ("presets", "threshold", "sizes"):
            if stage in plan:
                t0 = time.perf_counter()
                finish(stage, rows_of[stage](plan[stage], work), t0)
    for stage in stages:
        if stage in only and stage in jobs:
            t0 = time.perf_counter()
            finish(stage, jobs[stage](), t0)
    if work_tmp is not None:
        work_tmp.cleanup()


if __name__ == "__main__":
    main()
