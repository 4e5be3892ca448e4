"""Bench rows that pour: the studies (rows 1-3 and 9, each a file under bench/studies/), parallelism
(row 4), the driver's overhead and the plain LAMMPS deck (row 8d).

A study row is the study's own summary (``dimerviz study``: mean and s.e. over seeds, each point's
cost, each variant's paired change from the baseline): what a user gets from ``dimerviz study
table``; the bench adds only its quick and smoke modes' smaller sizes (:func:`scaled`).
"""

from __future__ import annotations

import dataclasses
import json
import shutil
import subprocess
import sys
import time
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent))
from dimerbase.rundir import RunDirectory  # noqa: E402

STUDIES = ("presets", "threshold", "sizes", "protocol")  # rows 1-3 and 9: the stage pours bench/studies/STAGE.toml
METRICS = ("phi_j", "z", "z_c", "S", "chi", "Q6")
SMALL = {"quick": (200, 5.0), "smoke": (60, 4.0)}  # n, box of the modes that only walk the code path


def scaled(spec, mode: str):
    """The study as ``mode`` pours it: ``full`` as written; ``quick`` and ``smoke`` at small N (SMALL),
    the first alpha, seeds 1-2, the first variant that leaves N and the box alone, soft pours (a
    study of presets keeps its presets), 2 d bulk cuts (a small pile has no 5 d bulk)."""
    if mode == "full":
        return spec
    n, box = SMALL[mode]
    keep = [v for v in spec.variants if not {"n", "box"} & set(v)][:1]
    keep = [{k: x for k, x in v.items() if k not in ("alphas", "seeds")} for v in keep]
    return dataclasses.replace(
        spec, alphas=spec.alphas[:1], seeds=(1, 2), n=n, box=box, variants=tuple(keep), floor_cut=2.0, top_cut=2.0,
        presets=spec.presets if len(spec.presets) > 1 else ("soft",),
    )  # fmt: skip


def study_about(stage: str) -> str:
    """A study row's description in REPORT.md: its study file's opening comment, the lines before the
    first command line."""
    lines = (HERE / "studies" / f"{stage}.toml").read_text().splitlines()
    text = [ln[1:].strip() for ln in lines[: next(i for i, ln in enumerate(lines) if not ln.startswith("#"))]]
    return " ".join(text[: next((i for i, t in enumerate(text) if t.startswith(".venv/")), len(text))])


def bench_study(stage: str, mode: str, work: Path, pour: bool = True) -> dict:
    """One row per point, preset and alpha of the study bench/studies/STAGE.toml, poured under
    ``work/stage`` (2 at a time; finished pours of equal parameters in the other studies under
    ``work`` are adopted, not poured again): mean ± s.e. of METRICS, wall seconds and steps per pour,
    and a variant's change from the baseline paired by seed (``d_*``). ``pour`` False: what finished."""
    from dimerviz.study import run_study
    from dimerviz.study_spec import StudySpec
    from dimerviz.study_summary import differences, load_summary

    spec = scaled(StudySpec.from_toml(HERE / "studies" / f"{stage}.toml"), mode)
    root = work / stage
    if pour:
        others = tuple(d for d in work.glob("*") if d.is_dir() and d != root and (d / "runs").is_dir())
        run_study(spec, root, jobs=2, progress=False, figures=False, adopt_from=others)
    change = {(d["point"], d["preset"], d["alpha"]): d for d in differences(root, METRICS)["points"]}
    rows = {}
    for p in load_summary(root)["points"]:
        key = (p["point"], p["preset"], p["alpha"])
        row = {"point": p["point"] or "baseline", "preset": p["preset"], "alpha": p["alpha"], "seeds": p["n_seeds"]}
        row.update({k: p[k] for m in METRICS for k in (m, f"{m}_se")})
        row.update(wall_s=p["wall_seconds"], steps=p["steps"], all_settled=p["all_settled"])
        row.update({k: v for k, v in change.get(key, {}).items() if k.startswith("d_")})
        rows[f"{row['point']} {p['preset']} a{p['alpha']:g}"] = row
        print(json.dumps(row), flush=True)
    return rows


def side_by_side(deck_dir: Path, lmp_args: list, params, ours: Path) -> tuple[float, float, dict]:
    """``lmp -in`` in ``deck_dir`` and ``sim.pour(params, ours)`` at the same time, one per core, so both
    see the same machine: (lmp wall s, dimerviz wall s, dimerviz's run metadata)."""
    import sim
    from sim import lammps_env

    def plain():
        t0 = time.perf_counter()
        subprocess.run(lammps_env.lmp_command() + [*lmp_args, "-log", "log.lammps", "-screen", "none"],
                       cwd=deck_dir, env=lammps_env.subprocess_env(), check=True)  # fmt: skip
        return time.perf_counter() - t0

    def mine():
        t0 = time.perf_counter()
        meta = sim.pour(params, ours, progress=False)
        return time.perf_counter() - t0, meta

    shutil.rmtree(ours, ignore_errors=True)
    with ThreadPoolExecutor(2) as ex:
        fp, fm = ex.submit(plain), ex.submit(mine)
        t_plain, (t_ours, meta) = fp.result(), fm.result()
    return t_plain, t_ours, meta


def bench_pour(mode: str, work: Path, sizes=None) -> dict:
    """Driver overhead: `dimerviz pour` (sim.pour) and `lmp -in in.pour` on the same deck, side by side;
    wall time and LAMMPS' own atom-steps per second."""
    import sim
    from sim.deck import write_run_directory
    from sim.log import parse_log

    out = {}
    for n in sizes or ([500] if mode != "full" else [2000]):
        params = sim.PourParams(alpha=1.4, n=n, box=10.0 if n >= 2000 else 8.0, seed=1, preset="default")
        raw, drv = work / f"overhead-n{n}-lmp", work / f"overhead-n{n}-dimerviz"
        shutil.rmtree(raw, ignore_errors=True)
        write_run_directory(params, raw)
        t_raw, t_drv, meta = side_by_side(raw, ["-in", "in.pour"], params, drv)
        raw_stats = parse_log(RunDirectory(raw).file(RunDirectory.LOG))
        raw_rate = raw_stats["atom_steps"] / raw_stats["lammps_loop_seconds"]
        out[f"n{n}"] = row = {
            "n": n, "preset": params.preset, "steps": meta["steps"], "settled": meta["settled"],
            "driver_wall_s": t_drv, "lmp_in_wall_s": t_raw, "driver_overhead": t_drv / t_raw - 1,
            "atom_steps_per_second": meta["atom_steps_per_second"], "lmp_in_atom_steps_per_second": raw_rate,
            "driver_atom_step_cost_over_lmp_in": raw_rate / meta["atom_steps_per_second"],
            "same_final_file": RunDirectory(drv).final.read_bytes() == RunDirectory(raw).final.read_bytes(),
        }  # fmt: skip
        print(json.dumps(row), flush=True)
    return out


def bench_plain(mode: str, work: Path, seeds=(1,), caps=(None, 40_000)) -> dict:
    """Row 8d. A plain LAMMPS deck of the paper's protocol (bench/plain/in.plain: one fix pour template,
    region 35-55 d, flat wall, fix halt on KE) and `dimerviz pour --floor flat`, N = 2000, alpha 1.4,
    side by side, per seed: to a settled packing (different insertion heights, so different step
    counts: the wall time to a settled packing compares), and both capped at 40,000 steps (the same
    steps, so LAMMPS' atom-steps per second of the two decks compare one step's cost)."""
    from step_cost import timing

    import sim

    if mode != "full":
        return {}
    out = {}
    for seed, cap in ((s, c) for s in seeds for c in caps):
        tag = f"s{seed}" + (f"-cap{cap}" if cap else "")
        d = work / f"plain-{tag}"
        shutil.rmtree(d, ignore_errors=True)
        d.mkdir(parents=True)
        for f in ("in.plain", "dimer.mol"):
            shutil.copy(HERE / "plain" / f, d / f)
        kw = {"max_steps": cap} if cap else {}
        params = sim.PourParams(alpha=1.4, n=2000, box=10.0, seed=seed, protocol="dimerviz-1", floor="flat", **kw)
        args = ["-in", "in.plain", "-var", "seed", str(seed), *(["-var", "steps", str(cap)] if cap else [])]
        t_plain, t_ours, meta = side_by_side(d, args, params, work / f"plain-ours-{tag}")
        log = (d / "log.lammps").read_text()
        plain_rate, ours_rate = timing(log)["atom_steps_per_second"], meta["atom_steps_per_second"]  # LAMMPS' loops
        out[tag] = {
            "n": 2000, "alpha": 1.4, "seeds": seed, "cap_steps": cap, "plain_wall_s": t_plain,
            "plain_steps": int(log.rsplit("PLAIN result step", 1)[1].split()[0]), "dimerviz_wall_s": t_ours,
            "dimerviz_steps": meta["steps"], "dimerviz_over_plain": t_ours / t_plain,
            "plain_atom_steps_per_second": plain_rate, "dimerviz_atom_steps_per_second": ours_rate,
            "atom_step_cost_over_plain": plain_rate / ours_rate,
        }  # fmt: skip
        print(json.dumps(out[tag]), file=sys.stderr, flush=True)
    return out


STUDY_N = {"full": 500, "quick": 100, "smoke": 120}


def bench_parallel(mode: str, work: Path) -> dict:
    """Row 4. A study of 4 soft pours with 1 and 2 concurrent pours (``dimerviz study --jobs``): what
    a second core gives a study. What ranks and threads give one pour: rows 8a (per step, N 2000,
    np 2 and 2 OpenMP threads) and 8e (N 12,000)."""
    from dimerviz.study import run_study
    from dimerviz.study_spec import StudySpec

    ns, out = STUDY_N[mode], {}
    for jobs in (1, 2):
        spec = StudySpec(alphas=(1.4, 2.0), seeds=2, n=ns, box=5.0, presets=("soft",), floor_cut=2.0, top_cut=2.0)
        root = work / f"study-jobs{jobs}-n{ns}"
        shutil.rmtree(root, ignore_errors=True)  # a timing must be of whole pours in this run, never resumed ones
        t0 = time.perf_counter()
        run_study(spec, root, jobs=jobs, progress=False, figures=False)
        out[f"study_jobs{jobs}"] = {"n": ns, "how": f"study of 4 pours, {jobs} concurrent",
                                    "wall_s": time.perf_counter() - t0}  # fmt: skip
    out["study_jobs2"]["speedup"] = out["study_jobs1"]["wall_s"] / out["study_jobs2"]["wall_s"]
    return out
