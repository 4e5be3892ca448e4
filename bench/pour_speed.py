"""Bench stages: what a pour step costs, what two ranks pay, when a pour may stop.

Each stage (called by bench/run.py) returns rows for results.json; its docstring says what it measures.
"""

from __future__ import annotations

import json
import statistics
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent))
sys.path.insert(0, str(HERE))

import step_cost  # noqa: E402
import stopping  # noqa: E402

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


def _row(phase, n, name, r) -> dict:
    bd = r.get("breakdown_percent", {})
    return {"n": n, "phase": phase, "choice": name, "np": r["np"], "omp": r["omp"], "steps": r["steps"],
            "loop_s": r["loop_seconds"], "atom_steps_per_second": r["atom_steps_per_second"],
            **{f"{k.lower()}_pct": bd.get(k) for k in ("Pair", "Modify", "Neigh", "Comm")}}  # fmt: skip


def _variants(names, parallel: bool) -> dict:
    v = {k: step_cost.VARIANTS[k] for k in names}
    if parallel:
        v.update(PARALLEL_VARIANTS)
    return v


def _measure(phase, variants, repeats, fn) -> dict:
    rows = {}
    for name, (vs, np_, omp) in variants.items():
        runs = [fn(name, dict(vs), np_, omp) for _ in range(repeats)]
        r = dict(runs[-1], loop_seconds=statistics.median(x["loop_seconds"] for x in runs))
        r["atom_steps_per_second"] *= runs[-1]["loop_seconds"] / r["loop_seconds"]  # the median loop's, as its time
        r.update(variables=vs, np=np_, omp=omp)
        rows[name] = r
        print(f"# steps {phase} {name}: {r['loop_seconds']:.2f} s", file=sys.stderr, flush=True)
    return rows


def bench_steps(mode: str, work: Path, paper_run: Path | None = None) -> dict:
    """Row 8a. Cost of one pour step per deck setting (bench/step_cost.py): LAMMPS' loop time of the
    insertion phase (a fresh alpha 2 pour's first steps) and of the settling phase (continued from a
    settled pile's checkpoint; at N 12,000 from ``paper_run``, --settled), medians of repeats, as
    speed-up over the deck before 2026-12-14 (shear history, 3 d ghost cutoff, LAMMPS' default MPI
    layout). Pair/Modify/Neigh/Comm: LAMMPS' own breakdown (settling runs only). The physics of every
    row is the same; the 'current' row is the default deck."""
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
    for name, r in ins.items():
        row = out[f"insertion-n{n}-{name}"] = _row("insertion", n, name, r)
        row["speedup_vs_before"] = ins["before"]["loop_seconds"] / r["loop_seconds"]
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
        sources.append((12000, paper_run, sz["paper_settle_steps"], sz["repeats"][2]))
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
        for name, r in rows.items():
            row = out[f"settling-n{nn}-{name}"] = _row("settling", nn, name, r)
            row["speedup_vs_before"] = rows["before"]["loop_seconds"] / r["loop_seconds"]
    return out


RANKS = {"full": (12000, 20.0, 157_000), "quick": (2000, 10.0, 20_000), "smoke": (200, 5.0, 3000)}


def bench_ranks(mode: str, work: Path, settled: Path | None = None) -> dict:
    """Row 8e. Two MPI ranks against one at the paper's scale (issue 31): today's paper protocol, alpha 2,
    12,000 dimers in a 20 d box, seed 1, the same deck; the whole insertion phase from a fresh start
    (157,000 steps at rate 0.2; the rows of 2026-12-21 stopped at 60,000, 4,788 dimers in), then 4,000
    settling steps from a checkpoint: ``settled``'s (a run directory of that size), or by default the
    one-rank insertion's own, written when the last dimer was in.
    LAMMPS' own loop time and atom-steps per second; ``over_np1``: that choice's speed over one rank's."""
    import sim

    n, box, steps = RANKS[mode]
    params = sim.PourParams(alpha=2.0, n=n, box=box, seed=1, preset="default", max_steps=steps)
    choices = {"np 1": ({}, 1, 1), "np 2 (x-y split)": ({}, 2, 1)}  # LAMMPS' own z-split: 1.05x (2026-12-21)
    out = {}
    ins = _measure("insertion", choices, 1, lambda name, vs, np_, omp: step_cost.insertion_variant(
        params, work / f"ranks-ins-n{n}", name, vs, np_, omp))  # fmt: skip
    phases = [("insertion", ins)]
    if settled is None:  # the one-rank insertion's own checkpoint: every dimer in, the pile settling
        settled = work / f"ranks-ins-n{n}" / "np_1"
    if (settled / "checkpoint.restart").exists():

        def settle(name, vs, np_, omp):
            return step_cost.settling_variant(settled, work / f"ranks-set-n{n}", name, vs, np_, omp, 4000)

        phases.append(("settling", _measure("settling", choices, 1, settle)))
    for phase, rows in phases:
        for name, r in rows.items():
            row = out[f"{phase}-n{n}-{name}"] = _row(phase, n, name, r)
            row["over_np1"] = r["atom_steps_per_second"] / rows["np 1"]["atom_steps_per_second"]
            print(json.dumps(row), file=sys.stderr, flush=True)
    return out


def bench_stopping(mode: str, work: Path) -> dict:
    """Row 8b. Stopping rules (bench/studies/stopping.toml, bench/stopping.py), N = 2000, box 10, seeds
    1-3: each rule read off the same full-protocol trajectory (frames every 5,000 steps), so the
    differences are paired by seed. steps_fraction: steps to the rule's stop over the full protocol's;
    *_max_diff: worst |difference| over seeds from the final state; *_over_se: that over the seeds'
    standard error of the metric."""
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
