"""Bench rows that pour: presets, stopping threshold and size (rows 1-3, one pool of pours), parallelism
(row 4), the driver's overhead and the protocol table (row 9)."""

from __future__ import annotations

import json
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent))


from sim.params import PRESETS  # noqa: E402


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
    from dimerviz.study_spec import StudySpec

    return StudySpec(alphas=(alpha,), seeds=seeds, n=n, box=_box(n), presets=presets, pour=pour or {}, **CUTS)


def _root(work: Path, spec) -> Path:
    """One directory per (alpha, N, pour overrides): runs of equal parameters are one run, whichever rows
    read it (the default pours serve rows 1, 2 and 3)."""
    extra = "".join(f"-{k}{v:g}" for k, v in sorted(spec.pour.items()))
    return work / f"a{spec.alphas[0]:g}-n{spec.n}{extra}"


def pour_plan(mode: str, stages: set) -> dict:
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


def pour_pool(plan: dict, work: Path, jobs: int = 2) -> dict:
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
            for run in spec.runs():
                tasks[(str(root), run.name)] = (spec, run)
    order = sorted(tasks, key=lambda t: -_expected_cost(tasks[t][0].n, tasks[t][1].preset, tasks[t][1].alpha))
    t0 = time.perf_counter()
    failed, core_s, poured = [], 0.0, 0
    with (
        ProcessPoolExecutor(max_workers=jobs) as ex,
        progress_bar(total=len(order), desc="bench pours", unit="pour") as bar,
    ):
        futures = {ex.submit(run_one, tasks[t][0], tasks[t][1], t[0]): t for t in order}
        for f in as_completed(futures):
            root, name = futures[f]
            try:
                r = f.result()
                core_s += r["wall_seconds"]
                poured += not r["reused"]
                bar.write(
                    f"{Path(root).name} {name}: {'reused' if r['reused'] else 'done'} ({r['wall_seconds']:.0f} s)",
                    file=sys.stderr,
                )
            except Exception as e:  # the others still finish; a rerun retries this one
                failed.append(f"{Path(root).name} {name}: {e}")
            bar.update()
    if failed:
        raise RuntimeError(f"{len(failed)} bench pours failed; rerun to retry them. First: {failed[0]}")
    return {"pours": len(order), "poured": poured, "wall_s": time.perf_counter() - t0, "pour_core_s": core_s}


def _summary(work, spec):
    from dimerviz.study_summary import aggregate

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
    from dimerviz.study import run_study
    from dimerviz.study_spec import StudySpec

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


PROTOCOL_METRICS = ("phi_j", "z", "z_c", "S", "chi", "Q6")


def bench_protocol(mode: str, work: Path, alphas=None, pour: bool = True) -> dict:
    """Row 9: what each pouring choice moves, the study of bench/studies/protocol.toml (``dimerviz study``):
    the paper protocol and each variant, paired by seed. Quick: alpha 1.4 and the flat floor; smoke: the
    code path on tiny soft pours. ``pour`` False: tabulate what has finished."""
    import dataclasses

    from dimerviz.study import run_study
    from dimerviz.study_spec import StudySpec
    from dimerviz.study_summary import differences, load_summary

    spec = StudySpec.from_toml(HERE / "studies" / "protocol.toml")
    if mode != "full":
        spec = dataclasses.replace(spec, alphas=(1.4,), variants=spec.variants[:1])
    if mode == "smoke":
        spec = dataclasses.replace(spec, n=60, box=4.0, presets=("soft",), seeds=(1,), floor_cut=2.0, top_cut=2.0)
    elif alphas:
        spec = dataclasses.replace(spec, alphas=tuple(alphas))
    root = work / "protocol"
    if pour:
        run_study(spec, root, jobs=2, progress=False, figures=False)
    rows = {}
    for p in load_summary(root)["points"]:
        if p["point"] == "":
            rows[f"alpha {p['alpha']:g} paper"] = {
                "alpha": p["alpha"], "reference": "paper", "change": "reference", "seeds": p["n_seeds"],
                **{m: p[m] for m in PROTOCOL_METRICS}, **{f"{m}_se": p[f"{m}_se"] for m in PROTOCOL_METRICS},
                "wall_s": p["wall_seconds"], "steps": p["steps"],
            }  # fmt: skip
    cost = {(p["point"], p["alpha"]): p for p in load_summary(root)["points"]}
    for d in differences(root, PROTOCOL_METRICS)["points"]:
        c = cost[(d["point"], d["alpha"])]
        rows[f"alpha {d['alpha']:g} {d['point']}"] = {
            "alpha": d["alpha"], "reference": "paper", "change": d["point"], "seeds": d["n_seeds"],
            **{k: v for k, v in d.items() if k.startswith("d_")}, "wall_s": c["wall_seconds"], "steps": c["steps"],
        }  # fmt: skip
    return rows
