"""Benchmarks (not tests): pour cost and analysis cost against public references.

    python bench/run.py [--quick | --smoke] [--only STAGE,...] [--out DIR] [--work DIR]

Writes bench/results.json and bench/REPORT.md. Every timing is the median of
repeats measured in this run; comparisons are ratios to a reference measured
side by side, since this machine is shared and noisy.
"""
from __future__ import annotations

import argparse
import json
import os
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
from dimerviz.atomic import write_json, write_text  # noqa: E402


def median_time(fn, repeats=3):
    ts = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        ts.append(time.perf_counter() - t0)
    return statistics.median(ts), ts


def bench_pour(quick: bool, sizes=None) -> dict:
    import sim
    from sim import lammps_env
    from sim.driver import write_run_directory
    out = {}
    sizes = sizes or ([500] if quick else [500, 2000])
    for n in sizes:
        box = 10.0 if n >= 2000 else 8.0
        params = sim.PourParams(alpha=1.4, n=n, box=box, seed=1, preset="default")
        with tempfile.TemporaryDirectory() as d:
            t0 = time.perf_counter()
            meta = sim.pour(params, Path(d) / "drv", progress=False)
            t_drv = time.perf_counter() - t0
            write_run_directory(params, Path(d) / "raw")
            t0 = time.perf_counter()
            subprocess.run(lammps_env.lmp_command() + ["-in", "in.pour", "-log", "none", "-screen", "none"],
                           cwd=Path(d) / "raw", env=lammps_env.subprocess_env(), check=True)
            t_raw = time.perf_counter() - t0
            row = {"n": n, "preset": params.preset, "steps": meta["steps"], "settled": meta["settled"],
                   "driver_wall_s": t_drv, "lmp_in_wall_s": t_raw, "driver_overhead": t_drv / t_raw - 1,
                   "atom_steps_per_second": meta["atom_steps_per_second"]}
            if n >= 500:
                t0 = time.perf_counter()
                sim.pour(params, Path(d) / "np2", np=2, progress=False)
                row["np2_wall_s"] = time.perf_counter() - t0
                row["np2_speedup"] = t_drv / row["np2_wall_s"]
        out[f"n{n}"] = row
        print(json.dumps(row), flush=True)
    return out


# ---------------------------------------------------------------- pour protocol rows (1-4)
# Sizes of each mode: full (`make bench`), quick (`--quick`, under 5 minutes), smoke (the test).
MODES = {
    "full": dict(preset_sizes=(500, 2000), seeds=3, size_sweep=(500, 1000, 2000, 4000), threshold_n=500,
                 parallel_n=2000, study_n=500),
    "quick": dict(preset_sizes=(150,), seeds=2, size_sweep=(150, 300), threshold_n=150, parallel_n=300,
                  study_n=150),
    "smoke": dict(preset_sizes=(60,), seeds=2, size_sweep=(60,), threshold_n=60, parallel_n=60, study_n=120),
}
CUTS = dict(floor_cut=2.0, top_cut=2.0)  # one bulk definition for every pour row, small piles included


def _box(n: int) -> float:
    """Lateral box at fixed pile aspect: 8 d at N = 500, scaled as N^(1/3)."""
    return round(8.0 * (n / 500) ** (1 / 3), 2)


def _study(root: Path, **kw) -> dict:
    """Pours of one row through `dimerviz study`: two at a time, one per core (each pour is serial),
    which keeps `make bench` under an hour; per-pour wall times are those of a loaded machine."""
    from dimerviz.study import StudySpec, run_study
    return run_study(StudySpec(alphas=(1.4,), box=_box(kw["n"]), **CUTS, **kw), root, jobs=2, progress=False,
                     figures=False)


def _spread(summary, preset, key):
    p = next(q for q in summary["points"] if q["preset"] == preset)
    return p[key], p[f"{key}_se"] * np.sqrt(p["n_seeds"]) if np.isfinite(p[f"{key}_se"]) else float("nan")


def bench_presets(mode: str, work: Path) -> dict:
    """Row 1: presets at alpha 1.4 (seeds 1..k): cost, results with their spread, difference from hard."""
    m = MODES[mode]
    out = {}
    for n in m["preset_sizes"]:
        t0 = time.perf_counter()
        s = _study(work / f"presets-n{n}", n=n, seeds=m["seeds"], presets=("soft", "default", "hard"))
        wall = time.perf_counter() - t0
        hard = {k: _spread(s, "hard", k)[0] for k in ("phi_j", "z", "z_c", "S")}
        for preset in ("soft", "default", "hard"):
            p = next(q for q in s["points"] if q["preset"] == preset)
            row = {"n": n, "preset": preset, "seeds": p["n_seeds"],
                   "wall_s_per_pour": float(np.mean([r["pour_wall_seconds"] for r in p["runs"]])),
                   "steps": float(np.mean([r["steps"] for r in p["runs"]])),
                   "atom_steps_per_second": float(np.mean([2 * n * r["steps"] / r["pour_wall_seconds"]
                                                           for r in p["runs"]]))}
            for k in ("phi_j", "z", "z_c", "S"):
                v, sd = _spread(s, preset, k)
                row[k], row[f"{k}_sd"], row[f"{k}_minus_hard"] = v, sd, v - hard[k]
            out[f"n{n}-{preset}"] = row
            print(json.dumps(row), flush=True)
        out[f"n{n}-study_wall"] = {"n": n, "preset": "all", "study_wall_s": wall}
    return out


def bench_threshold(mode: str, work: Path) -> dict:
    """Row 2: stopping threshold (KE per particle): steps, time, drift of phi_j and z from the strictest."""
    n = MODES[mode]["threshold_n"]
    rows = {}
    for ke in (1e-6, 1e-7, 1e-8):
        s = _study(work / f"threshold-{ke:g}-n{n}", n=n, seeds=1, pour={"ke_threshold": ke})
        p = s["points"][0]
        rows[ke] = {"n": n, "ke_threshold": ke, "steps": p["runs"][0]["steps"], "settled": p["runs"][0]["settled"],
                    "wall_s": p["runs"][0]["pour_wall_seconds"], "phi_j": p["phi_j"], "z": p["z"]}
    strict = rows[1e-8]
    out = {}
    for ke, r in rows.items():
        r["phi_j_drift"], r["z_drift"] = r["phi_j"] - strict["phi_j"], r["z"] - strict["z"]
        out[f"ke{ke:g}"] = r
        print(json.dumps(r), flush=True)
    return out


def bench_sizes(mode: str, work: Path) -> dict:
    """Row 3: system size at fixed box aspect: wall time against the spread of phi_j over seeds."""
    m = MODES[mode]
    out = {}
    for n in m["size_sweep"]:
        s = _study(work / f"size-n{n}", n=n, seeds=m["seeds"])
        p = s["points"][0]
        v, sd = _spread(s, "default", "phi_j")
        row = {"n": n, "box": _box(n), "seeds": p["n_seeds"], "n_bulk": p["n_bulk"],
               "wall_s_per_pour": float(np.mean([r["pour_wall_seconds"] for r in p["runs"]])),
               "phi_j": v, "phi_j_sd": sd, "phi_j_se": p["phi_j_se"]}
        out[f"n{n}"] = row
        print(json.dumps(row), flush=True)
    return out


def bench_parallel(mode: str, work: Path) -> dict:
    """Row 4: one pour serial, --np 2 (MPI), 2 OpenMP threads; a 4-run study with 1 and 2 concurrent pours."""
    import sim
    from dimerviz.study import StudySpec, run_study
    n = MODES[mode]["parallel_n"]
    out = {}
    base = None
    for name, kw in (("serial", {}), ("mpi_np2", {"np": 2}), ("omp_2threads", {"omp_threads": 2})):
        params = sim.PourParams(alpha=1.4, n=n, box=_box(n), seed=1, preset="default")
        t0 = time.perf_counter()
        meta = sim.pour(params, work / f"parallel-{name}-n{n}", progress=False, **kw)
        t = time.perf_counter() - t0
        base = base or t
        out[name] = {"n": n, "how": name, "wall_s": t, "speedup": base / t, "steps": meta["steps"]}
        print(json.dumps(out[name]), flush=True)
    ns = MODES[mode]["study_n"]
    for jobs in (1, 2):
        spec = StudySpec(alphas=(1.4, 2.0), seeds=2, n=ns, box=max(_box(ns), 5.0), presets=("soft",), **CUTS)
        t0 = time.perf_counter()
        run_study(spec, work / f"study-jobs{jobs}-n{ns}", jobs=jobs, progress=False, figures=False)
        out[f"study_jobs{jobs}"] = {"n": ns, "how": f"study of 4 pours, {jobs} concurrent",
                                    "wall_s": time.perf_counter() - t0}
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
        for name, build in (("spheres", export.spheres_grid), ("dimers", export.dimers_grid),
                            ("contacts", export.contacts_grid), ("cusps", export.cusps_grid),
                            ("voronoi", export.voronoi_grid)):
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
    return Packing(spheres=np.concatenate(sp), alpha=p.alpha, box=p.box * k,
                   body_id=np.arange(p.n * k * k), floor_spheres=np.concatenate(fl), source="replicated")


ANALYSIS_SIZES = {"full": [2000, 15000, 60000], "quick": [2000, 15000], "smoke": [600]}
RENDER_SIZE = {"full": 15000, "quick": 2000, "smoke": 600}


def bench_analysis(mode: str, run_dir: Path) -> dict:
    from scipy.spatial import cKDTree
    from dimerviz.analysis import bulk_mask, voronoi_phi
    from dimerviz.contacts import find_contacts
    from dimerviz.readers import read_packing
    base = read_packing(run_dir)
    out = {}
    for target in ANALYSIS_SIZES[mode]:
        k = max(1, int(round(np.sqrt(target / base.n))))
        p = _replicate(base, k)
        pos = p.sphere_positions
        z0 = pos[:, 2].min()
        pts = np.column_stack([pos[:, :2], pos[:, 2] - z0])
        ref_pairs, _ = median_time(lambda: cKDTree(pts, boxsize=[p.box[0], p.box[1], 1e4]).query_pairs(1.0, output_type="ndarray"))
        t_cont, _ = median_time(lambda: find_contacts(p))
        bulk = bulk_mask(p, 3.0, 2.0)
        t_vor, _ = median_time(lambda: voronoi_phi(p, bulk), repeats=3)
        _, _, sphere_vol = voronoi_phi(p, bulk)
        tracemalloc.start()
        voronoi_phi(p, bulk)
        find_contacts(p)
        peak = tracemalloc.get_traced_memory()[1]
        tracemalloc.stop()
        row = {"n_dimers": p.n, "contacts_s": t_cont, "cKDTree_query_pairs_s": ref_pairs,
               "contacts_over_query_pairs": t_cont / ref_pairs, "voronoi_phi_s": t_vor,
               "peak_python_alloc_MB": peak / 2**20}
        try:
            row.update(_ovito_reference(p, t_vor))
        except ImportError:
            pass
        if target <= 15000:
            row["max_rel_diff_vs_lammps_voronoi_atom"] = _lammps_voronoi_difference(p, bulk, sphere_vol)
        out[f"n{p.n}"] = row
        print(json.dumps(row), flush=True)
    return out


def _ovito_reference(p, t_vor) -> dict:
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
    return {"ovito_voronoi_s": t, "voronoi_over_ovito": t_vor / t}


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
        for name, fn in (("nematic", nematic), ("steinhardt_eslami_l4_l6", steinhardt), ("g_and_S2", radial),
                         ("g_only", g_only), ("bond_angles", angles), ("order_total", whole)):
            row[f"{name}_s"], _ = median_time(fn)
        tracemalloc.start()
        whole()
        row["order_peak_python_alloc_MB"] = tracemalloc.get_traced_memory()[1] / 2**20
        tracemalloc.stop()
        try:
            row.update(_freud_order_reference(p, bulk, c, r_max))
            row["g_only_over_freud_rdf"] = row["g_only_s"] / row["freud_rdf_s"]
            row["steinhardt_q_only_over_freud"] = row["steinhardt_q_only_s"] / row["freud_steinhardt_l4_l6_s"]
        except ImportError:
            pass
        out[f"n{p.n}"] = row
        print(json.dumps(row), flush=True)
    return out


def bench_render(mode: str, run_dir: Path) -> dict:
    """A whole-packing view at 1920x1080: each drawing choice, its time and its foreground PSNR against
    48x48 glyphs (unculled), anti-aliased by SSAA (the best image) and by pyvista's default MSAA."""
    from dimerviz.readers import read_packing
    from dimerviz.render import psnr, render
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
    choices = {"glyph16_plain": dict(spheres="mesh", resolution=16, cull=False, anti_aliasing="msaa"),
               "glyph_lod": dict(spheres="mesh", cull=False),
               "glyph_lod_culled": dict(spheres="mesh", cull=True),
               "impostor": dict(spheres="impostor", cull=False),
               "impostor_culled": dict(spheres="impostor", cull=True)}
    rows = {"reference_glyph48_ssaa": {"seconds": t_ref_ssaa}, "reference_glyph48_msaa": {"seconds": t_ref_msaa}}
    for name, kw in choices.items():
        img = render(p, size=size, **kw)
        t, _ = median_time(lambda: render(p, size=size, **kw), repeats=1 if name == "glyph16_plain" else 3)
        rows[name] = {"seconds": t, "psnr_vs_glyph48_ssaa_dB": psnr(img, ref_ssaa),
                      "psnr_vs_glyph48_msaa_dB": psnr(img, ref_msaa)}
    base_t = rows["glyph16_plain"]["seconds"]
    for r in rows.values():
        r["time_over_glyph16_plain"] = r["seconds"] / base_t
    out = {f"{k}_n{p.n}": {"n_dimers": p.n, "choice": k, **v} for k, v in rows.items()}
    for r in out.values():
        print(json.dumps(r), flush=True)
    return out


def _freud_order_reference(p, bulk, c, r_max=5.0) -> dict:
    import freud
    from dimerviz import order
    from dimerviz.analysis import neighbour_bonds
    freud.parallel.set_num_threads(1)
    cen = p.centres
    H = cen[:, 2].max() - cen[:, 2].min() + 12
    box = freud.box.Box(p.box[0], p.box[1], H)
    pts = (np.column_stack([np.mod(cen[:, :2], p.box), cen[:, 2] - cen[:, 2].min() + 6])
           - [p.box[0] / 2, p.box[1] / 2, H / 2]).astype(np.float32)
    qp = pts[bulk]
    rdf = freud.density.RDF(bins=int(round(r_max / 0.025)), r_max=r_max)
    t_rdf, _ = median_time(lambda: rdf.compute((box, pts), query_points=qp, neighbors={"r_max": r_max}))
    i, j, b, _ = neighbour_bonds(p, c)
    o = np.argsort(i, kind="stable")
    nl = freud.locality.NeighborList.from_arrays(p.n, p.n, i[o], j[o], b[o].astype(np.float32))
    sts = [freud.order.Steinhardt(l) for l in (4, 6)]
    t_st, _ = median_time(lambda: [st.compute((box, pts), neighbors=nl) for st in sts])
    # our Steinhardt alone (no Eslami), on the same bonds, for a like-for-like ratio
    import scipy.sparse as sp
    def q_only():
        deg = np.bincount(i, minlength=p.n)
        m = sp.csr_matrix((1.0 / deg[i], (i, np.arange(len(i)))), shape=(p.n, len(i)))
        for l in (4, 6):
            qlm = m @ order.spherical_harmonics(l, b)
            np.sqrt(4 * np.pi / (2 * l + 1) * (np.abs(qlm) ** 2) @ order._m_weights(l))
    t_q, _ = median_time(q_only)
    return {"freud_rdf_s": t_rdf, "freud_steinhardt_l4_l6_s": t_st, "steinhardt_q_only_s": t_q}


def _lammps_voronoi_difference(p, bulk, sphere_vol) -> float:
    """Largest relative difference of bulk sphere cells against LAMMPS' compute voronoi/atom."""
    from sim.reference import lammps_voronoi_volumes
    gens = np.vstack([p.sphere_positions, p.floor_spheres])
    ref = lammps_voronoi_volumes(gens, p.box, gens[:, 2].min() - 1, gens[:, 2].max() + 5)
    m = np.repeat(bulk, p.spheres_per_particle)
    ref = ref[: len(sphere_vol)]
    return float(np.max(np.abs(sphere_vol[m] / ref[m] - 1)))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true")
    stages = ["presets", "threshold", "sizes", "parallel", "pour", "analysis", "order", "render", "export"]
    ap.add_argument("--only", help=f"comma-separated stages of {stages}")
    ap.add_argument("--smoke", action="store_true", help="tiniest sizes (what the test runs)")
    ap.add_argument("--out", default=str(HERE), help="where results.json and REPORT.md go")
    ap.add_argument("--work", help="where the bench's pours go (default: a temporary directory); with a "
                    "directory, an interrupted bench reuses the pours it finished")
    ap.add_argument("--run", default="out/demo/pour", help="poured run to analyse/replicate")
    ap.add_argument("--pour-sizes", type=lambda s: [int(v) for v in s.split(",")], help="e.g. 500,2000")
    args = ap.parse_args()
    only = set(args.only.split(",")) if args.only else set(stages) - {"pour"}  # "pour": the driver-overhead row
    bad = only - set(stages)
    if bad:
        ap.error(f"unknown stages {sorted(bad)}; choose from {stages}")
    mode = "smoke" if args.smoke else "quick" if args.quick else "full"
    quick = mode != "full"
    out = Path(args.out)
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
    jobs = {"presets": lambda: bench_presets(mode, work), "threshold": lambda: bench_threshold(mode, work),
            "sizes": lambda: bench_sizes(mode, work), "parallel": lambda: bench_parallel(mode, work),
            "pour": lambda: bench_pour(quick, args.pour_sizes), "analysis": lambda: bench_analysis(mode, run),
            "order": lambda: bench_order(mode, run), "render": lambda: bench_render(mode, run),
            "export": lambda: bench_export(mode, run)}
    t_all = time.perf_counter()
    done = []
    for stage in stages:
        if stage in only:
            t0 = time.perf_counter()
            res[stage] = {k: {**r, "measured": today, "mode": mode} for k, r in jobs[stage]().items()}
            done.append(stage)
            print(f"# {stage}: {time.perf_counter() - t0:.0f} s", file=sys.stderr, flush=True)
            # after every stage, so an interrupted bench keeps what it measured
            res.setdefault("_meta", {})[mode] = {"stages": done, "wall_s": time.perf_counter() - t_all,
                                                 "measured": today}
            write_json(out / "results.json", res)
            write_report(res, out)
    if work_tmp is not None:
        work_tmp.cleanup()


INTRO = {
    "presets": "Row 1. Presets at alpha 1.4, seeds 1..k, two pours at a time (one per core): mean over seeds, "
               "sd = spread over "
               "seeds, and the difference from the hard preset.",
    "threshold": "Row 2. Kinetic-energy stopping threshold (mgd per particle), default preset, seed 1; drift "
                 "from the strictest (1e-8). A near-spherical frictionless dimer relaxes slowly: at alpha = 1.05 "
                 "a 2000-dimer pour needs about 1e6 steps against 1.5e5 at alpha 1.4.",
    "sizes": "Row 3. System size at fixed pile aspect (box 8 d at N = 500, scaled as N^(1/3)): cost against the "
             "spread of phi_j over seeds.",
    "parallel": "Row 4. One pour serial, under MPI (--np 2) and with 2 OpenMP threads; a study of 4 pours with "
                "1 and 2 concurrent pours.",
    "pour": "Driver overhead: `dimerviz pour` against `lmp -in in.pour` on the same deck, single runs.",
    "analysis": "Row 5a. Contacts and Voronoi at 2,400 / 15,000 / 60,000 dimers (the demo pour tiled "
                "laterally), medians of 3, against cKDTree.query_pairs, OVITO (1 thread) and LAMMPS voronoi/atom.",
    "order": "Row 5b. Order analysis, medians of 3, against freud (1 thread).",
    "render": "Row 6. Whole-packing view at 1920x1080 (640x360 in smoke mode): time (median of 3; one run for the 16x16 glyphs) against "
              "foreground PSNR to 48x48 glyphs, anti-aliased by SSAA and by pyvista's default MSAA.",
    "export": "Row 7. VTU build and write time (median of 3) and size per file, zlib-compressed and raw.",
}


def write_report(res: dict, out: Path = HERE) -> None:
    lines = ["# dimerviz benchmark report", "",
             "Written by `python bench/run.py` (`make bench`); every number below was measured by it, on this "
             "2-core machine, in the run its row's `measured`/`mode` names. Comparisons are ratios within "
             "one run.", ""]
    for mode, meta in res.get("_meta", {}).items():
        lines.append(f"- mode {mode}: stages {', '.join(meta['stages'])} took {meta['wall_s']:.0f} s "
                     f"({meta['measured']})")
    lines.append("")
    for stage, rows in res.items():
        if stage.startswith("_"):
            continue
        lines.append(f"## {stage}")
        if stage in INTRO:
            lines += ["", INTRO[stage], ""]
        keys = sorted({k for r in rows.values() for k in r})
        lines.append("| " + " | ".join(keys) + " |")
        lines.append("|" + "---|" * len(keys))
        for r in rows.values():
            lines.append("| " + " | ".join(f"{r.get(k):.4g}" if isinstance(r.get(k), float) else str(r.get(k, ""))
                                           for k in keys) + " |")
        lines.append("")
    write_text(out / "REPORT.md", "\n".join(lines))


if __name__ == "__main__":
    main()
