"""Bench stages: what a pour step costs, when a pour may stop, and a paper-scale pour.

Stages (called by bench/run.py; each returns rows for results.json):

``steps``     cost of one step under each deck setting (bench/step_cost.py), in the insertion
              phase (a fresh pour's first steps) and the settling phase (continued from a
              checkpoint), at N = 2000 and, from a paper-scale checkpoint, at N = 12,000;
              serial, MPI (2 ranks, LAMMPS' default layout and dimerviz's x-y split) and
              2 OpenMP threads.
``stopping``  each stopping rule's saving against its error (bench/stopping.py), over 3 seeds
              at alpha 1.05, 1.4 and 2.
``paper``     the 12,000-dimer alpha = 2 pour in a 20 x 20 box (default preset, flat floor,
              fix pour's own insertion schedule) with the deck before 2026-12-14 and with today's
              defaults, both --np 2, one after the other in the same bench run; structure of both.
``plain``     a plain LAMMPS deck of the paper's protocol (bench/plain/in.plain) and
              ``dimerviz pour`` at N = 2000, alpha = 1.4, run at the same time, one per core.
"""

from __future__ import annotations

import json
import shutil
import statistics
import subprocess
import sys
import time
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent))
sys.path.insert(0, str(HERE))

import step_cost  # noqa: E402
import stopping  # noqa: E402

from dimerbase.rundir import RunDirectory  # noqa: E402
from sim.params import PRESETS  # noqa: E402

# the protocol these rows were measured with (dimerviz-1 on a flat wall), pinned so its rows stay comparable
PAPER = dict(alpha=2.0, n=12000, box=20.0, preset="default", protocol="dimerviz-1", floor="flat", seed=1)
STEP_VARIANTS = (
    "before",
    "current",
    "shear history kept",
    "ghost cutoff 3 d",
    "skin 0.2",
    "skin 0.5",
    "omp styles 1 thread",
)
PARALLEL_VARIANTS = {  # name -> (variables, np, omp)
    "before, np 2 (LAMMPS' layout)": (dict(step_cost.BEFORE), 2, 1),
    "current, np 2 (LAMMPS' layout)": ({"procs_z": "*"}, 2, 1),
    "current, np 2 (x-y split)": ({}, 2, 1),
    "current, 2 OpenMP threads": ({}, 1, 2),
}
SIZES = {
    "full": dict(insert_steps=60_000, settle_steps=5000, paper_settle_steps=2000, repeats=(1, 3, 2)),
    "quick": dict(insert_steps=20_000, settle_steps=1000, paper_settle_steps=0, repeats=(1, 1, 1)),
    "smoke": dict(insert_steps=4000, settle_steps=500, paper_settle_steps=0, repeats=(1, 1, 1)),
}


def _row(phase, n, name, r, base) -> dict:
    np_, omp = r["np"], r["omp"]
    bd = r.get("breakdown_percent", {})
    return {
        "n": n,
        "phase": phase,
        "choice": name,
        "np": np_,
        "omp": omp,
        "steps": r["steps"],
        "loop_s": r["loop_seconds"],
        "speedup_vs_before": base / r["loop_seconds"],
        "atom_steps_per_second": r["atom_steps_per_second"],
        "pair_pct": bd.get("Pair"),
        "modify_pct": bd.get("Modify"),
        "neigh_pct": bd.get("Neigh"),
        "comm_pct": bd.get("Comm"),
    }


def _variants(names, parallel: bool) -> dict:
    v = {k: step_cost.VARIANTS[k] for k in names}
    if parallel:
        v.update(PARALLEL_VARIANTS)
    return v


def _measure(phase, variants, repeats, fn) -> dict:
    rows = {}
    for name, (vs, np_, omp) in variants.items():
        runs = [fn(name, dict(vs), np_, omp) for _ in range(repeats)]
        r = dict(runs[-1])
        r["loop_seconds"] = statistics.median(x["loop_seconds"] for x in runs)
        r.update(variables=vs, np=np_, omp=omp)
        rows[name] = r
        print(f"# steps {phase} {name}: {r['loop_seconds']:.2f} s", file=sys.stderr, flush=True)
    return rows


def bench_steps(mode: str, work: Path, paper_run: Path | None = None) -> dict:
    import sim

    sz = SIZES[mode]
    n = 2000 if mode == "full" else 200
    box = 10.0 if mode == "full" else 5.0
    out = {}
    params = sim.PourParams(alpha=2.0, n=n, box=box, protocol="dimerviz-1", floor="flat", max_steps=sz["insert_steps"])
    ins = _measure(
        "insertion",
        _variants(STEP_VARIANTS, mode != "smoke"),
        sz["repeats"][0],
        lambda name, vs, np_, omp: step_cost.insertion_variant(params, work / "steps-ins", name, vs, np_, omp),
    )
    base = ins["before"]["loop_seconds"]
    for name, r in ins.items():
        out[f"insertion-n{n}-{name}"] = _row("insertion", n, name, r, base)
    src = work / "stopping" / "runs" / "a2_s1"  # a settled pile of the same size to continue from: the stopping stage's
    if mode != "full" or not (src / "checkpoint.restart").exists():
        src = work / f"steps-src-n{n}"
        preset = "default" if mode == "full" else "soft"  # smoke/quick: any settled pile will do, soon
        sim.pour(
            sim.PourParams(alpha=2.0, n=n, box=box, protocol="dimerviz-1", floor="flat", preset=preset),
            src,
            resume=True,
            progress=False,
        )
    sources = [(n, src, sz["settle_steps"], sz["repeats"][1])]
    if paper_run is not None and (paper_run / "checkpoint.restart").exists() and sz["paper_settle_steps"]:
        sources.append((PAPER["n"], paper_run, sz["paper_settle_steps"], sz["repeats"][2]))
    for nn, s, steps, reps in sources:
        names = STEP_VARIANTS if nn == n else ("before", "current")  # at the paper's size: the parallel choices
        rows = _measure(
            "settling",
            _variants(names, mode != "smoke"),
            reps,
            lambda name, vs, np_, omp: step_cost.settling_variant(
                s, work / f"steps-set-n{nn}", name, vs, np_, omp, steps
            ),
        )
        base = rows["before"]["loop_seconds"]
        for name, r in rows.items():
            out[f"settling-n{nn}-{name}"] = _row("settling", nn, name, r, base)
    return out


RANKS = {"full": (12000, 20.0, 60_000), "quick": (2000, 10.0, 20_000), "smoke": (200, 5.0, 3000)}


def bench_ranks(mode: str, work: Path, settled: Path | None = None) -> dict:
    """Two MPI ranks against one at the paper's scale (issue 31): today's paper protocol, alpha 2,
    12,000 dimers in a 20 d box, seed 1, the same deck; the insertion phase from a fresh start capped
    at 60,000 steps (4,788 dimers in by then), and, given a settled run directory of that size
    (``settled``, its checkpoint), 2,000 settling steps from it. LAMMPS' own loop time and
    atom-steps per second; ``over_np1``: the speed of that choice over one rank's."""
    import sim

    n, box, steps = RANKS[mode]
    params = sim.PourParams(alpha=2.0, n=n, box=box, seed=1, preset="default", max_steps=steps)
    choices = {"np 1": ({}, 1, 1), "np 2 (x-y split)": ({}, 2, 1), "np 2 (LAMMPS' layout)": ({"procs_z": "*"}, 2, 1)}
    out = {}
    ins = _measure("insertion", choices, 1, lambda name, vs, np_, omp: step_cost.insertion_variant(
        params, work / f"ranks-ins-n{n}", name, vs, np_, omp))  # fmt: skip
    phases = [("insertion", ins)]
    if settled is not None and (settled / "checkpoint.restart").exists():

        def settle(name, vs, np_, omp):
            return step_cost.settling_variant(settled, work / f"ranks-set-n{n}", name, vs, np_, omp, 2000)

        phases.append(("settling", _measure("settling", choices, 1, settle)))
    for phase, rows in phases:
        base = rows["np 1"]["atom_steps_per_second"]
        for name, r in rows.items():
            out[f"{phase}-n{n}-{name}"] = {
                "n": n, "phase": phase, "choice": name, "np": r["np"], "steps": r["steps"],
                "loop_s": r["loop_seconds"], "atom_steps_per_second": r["atom_steps_per_second"],
                "over_np1": r["atom_steps_per_second"] / base, "comm_pct": r.get("breakdown_percent", {}).get("Comm"),
            }  # fmt: skip
            print(json.dumps(out[f"{phase}-n{n}-{name}"]), file=sys.stderr, flush=True)
    return out


def bench_stopping(mode: str, work: Path) -> dict:
    """Rows per (alpha, rule): steps as a fraction of the full protocol's, worst |difference| over seeds
    of each metric, and that difference over the seeds' standard error of the metric."""
    from dimerviz.study import run_study
    from dimerviz.study_spec import StudySpec

    root = work / "stopping"
    if mode == "full":  # the study of bench/studies/stopping.toml, replayed frame by frame
        run_study(StudySpec.from_toml(HERE / "studies" / "stopping.toml"), root, jobs=2, figures=False)
    table = stopping.rules(root)
    out = {}
    for alpha, t in table.items():
        se = t["seed_standard_error"]
        for rule, r in t["rules"].items():
            row = {
                "alpha": float(alpha),
                "choice": rule,
                "seeds": t["n_seeds"],
                "steps_fraction": statistics.mean(r["steps_fraction"]),
            }
            worst_ratio = 0.0
            for m in stopping.METRICS:
                w = max(abs(x) for x in r[m])
                row[f"{m}_max_diff"] = w
                if se.get(m):
                    row[f"{m}_over_se"] = w / se[m]
                    worst_ratio = max(worst_ratio, w / se[m])
            row["worst_over_se"] = worst_ratio
            out[f"a{alpha}-{rule}"] = row
    return out


def pour_before(params, run: Path, np_: int) -> dict:
    """The deck as it was before 2026-12-14 (step_cost.BEFORE), run by lmp directly in ``run``."""
    from sim.deck import write_run_directory
    from sim.log import parse_log

    if not RunDirectory(run).final.exists():
        shutil.rmtree(run, ignore_errors=True)
        write_run_directory(params, run)
        t0 = time.perf_counter()
        step_cost.lmp(run, "in.pour", dict(step_cost.BEFORE), np_, 1)
        (run / "wall_seconds").write_text(repr(time.perf_counter() - t0))
    stats = parse_log(RunDirectory(run).file(RunDirectory.LOG))
    log = (RunDirectory(run).file(RunDirectory.LOG)).read_text()
    step = int(log.rsplit("DIMERVIZ result settled", 1)[1].split()[2])
    return {"wall_seconds": float((run / "wall_seconds").read_text()), "steps": step, **stats}


def rule_read_off(run: Path, column: str, threshold: float) -> dict | None:
    """Where a pour that stopped on ``column < threshold`` would have stopped, read off a longer pour.

    The stop is the first settling thermo step below the threshold (fix halt checks every 250
    steps, so the real stop is at most 750 steps earlier); its wall time is LAMMPS' loop time up
    to there (whole chunks, plus the share of the chunk it falls in); its structure is that of the
    last trajectory frame at or before it (less settled, so any error is if anything overstated).
    """
    import re

    from dimerviz.readers import read_dump_frames

    th = stopping.thermo(RunDirectory(run).file(RunDirectory.LOG))
    log = (RunDirectory(run).file(RunDirectory.LOG)).read_text()
    end = json.loads(RunDirectory(run).file(RunDirectory.RUN).read_text())["insertion"]["end_step"]
    ok = (th["Step"] > end) & (th[column] < threshold)
    if not ok.any():
        return None
    stop = int(th["Step"][ok][0])
    head, _, tail = log.partition("\nDIMERVIZ phase settle")
    wall = sum(float(t) for t in re.findall(r"Loop time of (\S+)", head))
    at = end
    for t, n in re.findall(r"Loop time of (\S+) on \d+ procs for (\d+) steps", tail):
        t, n = float(t), int(n)
        if at + n >= stop:
            wall += t * (stop - at) / max(n, 1)
            break
        wall, at = wall + t, at + n
    frames = sorted({f.timestep for f in read_dump_frames(RunDirectory(run).trajectory)})
    frame = max(f for f in frames if f <= stop)
    return {"stop_step": stop, "loop_s_to_stop": wall, "frame": frame,
            **stopping.run_structure(RunDirectory(run).trajectory, timestep=frame)}  # fmt: skip


def bench_paper(mode: str, work: Path, settle_on: str = "all") -> dict:
    import sim

    if mode != "full":
        return {}
    params = sim.PourParams(**PAPER, traj_every=10000)
    out = {}
    before = pour_before(params, work / "paper-before-np2", 2)
    after_params = sim.PourParams(**{**params.to_dict(), "settle_on": settle_on})
    after = sim.pour(after_params, work / f"paper-after-np2-{settle_on}", np=2, resume=True, progress=False)
    for name, meta, run in (
        ("before 2026-12-14", before, work / "paper-before-np2"),
        (f"today (settle_on {settle_on})", after, work / f"paper-after-np2-{settle_on}"),
    ):
        ph = meta["phases"]
        out[name] = {
            "n": PAPER["n"],
            "alpha": PAPER["alpha"],
            "choice": name,
            "np": 2,
            "loop_s": meta["lammps_loop_seconds"],
            "wall_s": meta["wall_seconds"],
            "resumed": bool(meta.get("resumed")),
            "steps": meta["steps"],
            "insertion_steps": ph["insertion"]["steps"],
            "insertion_s": ph["insertion"]["lammps_loop_seconds"],
            "settling_steps": ph["settling"]["steps"],
            "settling_s": ph["settling"]["lammps_loop_seconds"],
            **stopping.run_structure(run),
        }
    b = out["before 2026-12-14"]
    run = work / f"paper-after-np2-{settle_on}"
    r = rule_read_off(run, "v_kebulk", PRESETS[PAPER["preset"]].ke_threshold) if settle_on == "all" else None
    if r is not None:  # the bulk rule on the same trajectory: identical up to its stop
        overhead = max(0.0, b["wall_s"] - b["loop_s"])  # outside LAMMPS' loops, as in the uninterrupted pour
        out["today, settle_on bulk (read off the same run)"] = {
            "n": PAPER["n"],
            "alpha": PAPER["alpha"],
            "choice": "today, settle_on bulk (read off the same run)",
            "np": 2,
            "loop_s": r["loop_s_to_stop"],
            "wall_s": r["loop_s_to_stop"] + overhead,
            "steps": r["stop_step"],
            "frame": r["frame"],
            **{m: r[m] for m in ("phi_j", "z", "z_c", "S", "chi", "f1", "f2", "f3")},
        }
    for row in list(out.values())[1:]:  # LAMMPS' loop time: a resumed run's wall time has only its last part
        row["loop_over_before"] = row["loop_s"] / b["loop_s"]
        for m in ("phi_j", "z", "z_c", "S", "chi"):
            row[f"{m}_minus_before"] = row[m] - b[m]
    return out


def bench_plain(mode: str, work: Path, seeds=(1,), cap: int | None = None) -> dict:
    """The plain deck and dimerviz pour at the same time, one per core, per seed: to a settled packing,
    or with ``cap`` both stopped after that many steps (the same steps, so LAMMPS' atom-steps per
    second of the two decks compare one step's cost, whatever their protocols insert)."""
    import sim
    from sim import lammps_env
    from sim.log import parse_log

    if mode != "full":
        return {}
    out = {}
    for seed in seeds:
        tag = f"s{seed}" + (f"-cap{cap}" if cap else "")
        d = work / f"plain-{tag}"
        shutil.rmtree(d, ignore_errors=True)
        d.mkdir(parents=True)
        for f in ("in.plain", "dimer.mol"):
            shutil.copy(HERE / "plain" / f, d / f)
        ours = work / f"plain-ours-{tag}"
        shutil.rmtree(ours, ignore_errors=True)
        extra = ["-var", "steps", str(cap)] if cap else []

        def plain():
            t0 = time.perf_counter()
            subprocess.run(
                lammps_env.lmp_command()
                + ["-in", "in.plain", "-var", "seed", str(seed), *extra, "-log", "log.lammps", "-screen", "none"],
                cwd=d,
                env=lammps_env.subprocess_env(),
                check=True,
            )
            return time.perf_counter() - t0

        def mine():
            t0 = time.perf_counter()
            kw = {"max_steps": cap} if cap else {}
            params = sim.PourParams(alpha=1.4, n=2000, box=10.0, seed=seed, protocol="dimerviz-1", floor="flat", **kw)
            meta = sim.pour(params, ours, progress=False)
            return time.perf_counter() - t0, meta

        with ThreadPoolExecutor(2) as ex:
            fp, fm = ex.submit(plain), ex.submit(mine)
            t_plain, (t_ours, meta) = fp.result(), fm.result()
        log = (d / "log.lammps").read_text()
        steps = int(log.rsplit("PLAIN result step", 1)[1].split()[0])
        plain_rate = step_cost.timing(log)["atom_steps_per_second"]
        ours_rate = parse_log(ours / "log.lammps")["atom_steps"] / meta["lammps_loop_seconds"]
        out[tag] = {
            "n": 2000,
            "alpha": 1.4,
            "seeds": seed,
            "cap_steps": cap,
            "plain_wall_s": t_plain,
            "plain_steps": steps,
            "dimerviz_wall_s": t_ours,
            "dimerviz_steps": meta["steps"],
            "dimerviz_over_plain": t_ours / t_plain,
            "plain_atom_steps_per_second": plain_rate,
            "dimerviz_atom_steps_per_second": ours_rate,
            "atom_step_cost_over_plain": plain_rate / ours_rate,
        }
        print(json.dumps(out[tag]), file=sys.stderr, flush=True)
    return out
