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
import sys
import tempfile
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent))
from analysis_rows import bench_analysis, bench_order  # noqa: E402  (one module per kind of row)
from pour_rows import (  # noqa: E402
    bench_parallel,
    bench_pour,
    bench_presets,
    bench_protocol,
    bench_sizes,
    bench_threshold,
    pour_plan,
    pour_pool,
)
from report import write_report  # noqa: E402  (bench/report.py: the reporting half)
from visual_rows import bench_animate, bench_export, bench_render  # noqa: E402

from dimerbase.atomic import write_text  # noqa: E402
from dimerbase.rundir import RunDirectory  # noqa: E402

# rows 1-4 and the driver's row pour with the default protocol (the others pin theirs, or pour nothing)
DEFAULT_PROTOCOL_STAGES = ("presets", "threshold", "sizes", "parallel", "pour")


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
        "ranks",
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
    ap.add_argument("--settled", type=Path, help="ranks row: a settled 12,000-dimer run directory to continue")
    ap.add_argument("--pour-sizes", type=lambda s: [int(v) for v in s.split(",")], help="e.g. 500,2000")
    args = ap.parse_args()
    # "pour": the driver-overhead row; "paper" (two 12,000-dimer pours, about an hour) and "protocol"
    # (105 pours of N = 2000-4000, several hours on 2 cores): only when asked for
    only = set(args.only.split(",")) if args.only else set(stages) - {"pour", "paper", "protocol", "ranks"}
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
    if (
        not RunDirectory(run).file(RunDirectory.RUN).exists()
    ):  # the analysis rows tile a poured packing: pour the demo's if missing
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
        "plain": lambda: {**pour_speed.bench_plain(mode, work), **pour_speed.bench_plain(mode, work, cap=40_000)},
        "ranks": lambda: pour_speed.bench_ranks(mode, work, args.settled),
        "protocol": lambda: bench_protocol(mode, work, args.protocol_alphas, not args.protocol_no_pour),
        "analysis": lambda: bench_analysis(mode, run),
        "order": lambda: bench_order(mode, run),
        "render": lambda: bench_render(mode, run),
        "export": lambda: bench_export(mode, run),
        "animate": lambda: bench_animate(mode, run, work),
    }
    rows_of = {"presets": bench_presets, "threshold": bench_threshold, "sizes": bench_sizes}
    meta = res.setdefault("_meta", {})

    from sim.params import PROTOCOLS

    # the rows that pour with the default protocol say which it was (it changes: docs/protocol.md)
    default_protocol = f"paper (rate {PROTOCOLS['paper'].rate:g})"

    def finish(stage, rows, t0):
        stamp = {"protocol": default_protocol} if stage in DEFAULT_PROTOCOL_STAGES else {}
        res[stage] = {k: {**r, **stamp, "measured": today, "mode": mode} for k, r in rows.items()}
        print(f"# {stage}: {time.perf_counter() - t0:.0f} s", file=sys.stderr, flush=True)
        # after every stage, so an interrupted bench keeps what it measured
        m = meta.setdefault(mode, {})
        m.pop("stages", None), m.pop("wall_s", None), m.pop("pour_pool_wall_s", None)  # an older layout
        m.setdefault("stage_wall_s", {})[stage] = time.perf_counter() - t0
        m["measured"] = today
        write_text(out / "results.json", json.dumps(res, indent=2) + "\n")  # rows keep their build order
        write_report(res, out)

    plan = pour_plan(mode, only)
    if plan:  # rows 1-3: all their pours in one pool first, then each row reads its runs
        pool = pour_pool(plan, work)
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
