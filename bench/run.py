"""Benchmarks (not tests): what each stage costs against how accurate it is.

    python bench/run.py [--quick | --smoke] [--only STAGE,...] [--out DIR] [--work DIR]

Full (`make bench`) writes bench/results.json, bench/REPORT.md and docs/performance.md's headline;
quick (a few minutes) and smoke (what tests/test_bench.py runs) write under bench/quick/ and
bench/smoke/ unless --out says otherwise. Stages not rerun keep their rows, each dated. Timings are
medians of repeats, every comparison a ratio to a reference measured in the same run (the machine is
shared and noisy). Rows 1-3 and 9 are studies (bench/studies/*.toml, `dimerviz study`); with --work
their pours persist, so an interrupted bench resumes.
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
from pour_rows import STUDIES, bench_parallel, bench_plain, bench_pour, bench_study, study_about  # noqa: E402
from report import write_report  # noqa: E402  (bench/report.py: the reporting half)
from visual_rows import bench_animate, bench_export, bench_render  # noqa: E402

from dimerbase.atomic import write_text  # noqa: E402
from dimerbase.rundir import RunDirectory  # noqa: E402

# rows 1-4 and the driver's row pour with the default protocol (the others pin theirs, or pour nothing)
DEFAULT_PROTOCOL_STAGES = ("presets", "threshold", "sizes", "parallel", "pour")


# every stage in reading order; "pour" (the driver's overhead), "protocol" (93 pours of N 2000, hours on
# 2 cores) and "ranks" (12,000 dimers) run only when asked for
STAGES = ("presets", "threshold", "sizes", "parallel", "pour", "stopping", "steps", "plain", "ranks", "protocol",
          "analysis", "order", "render", "export", "animate")  # fmt: skip
ON_REQUEST = {"pour", "protocol", "ranks"}


def about(fn) -> str:
    """A stage's description in REPORT.md: the first paragraph of its function's docstring."""
    return " ".join((fn.__doc__ or "").strip().split("\n\n")[0].split())


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="smaller sizes, a few minutes")
    ap.add_argument("--smoke", action="store_true", help="tiniest sizes (what the test runs)")
    ap.add_argument("--only", help=f"comma-separated stages of {', '.join(STAGES)}")
    ap.add_argument("--out", help="where results.json and REPORT.md go (default: bench/ for the full bench, "
                    "bench/quick/ or bench/smoke/ otherwise: a quick run never replaces full figures)")  # fmt: skip
    ap.add_argument("--work", help="where the bench's pours go (default: a temporary directory); with a "
                    "directory, an interrupted bench reuses the pours it finished")  # fmt: skip
    ap.add_argument("--run", default="out/demo/pour", help="poured run to analyse/replicate")
    ap.add_argument("--no-pour", action="store_true", help="study rows (1-3, 9) from their finished runs only")
    ap.add_argument("--settled", type=Path, help="steps and ranks rows: a settled 12,000-dimer run to continue")
    ap.add_argument("--pour-sizes", type=lambda s: [int(v) for v in s.split(",")], help="e.g. 500,2000")
    args = ap.parse_args()
    only = set(args.only.split(",")) if args.only else set(STAGES) - ON_REQUEST
    if only - set(STAGES):
        ap.error(f"unknown stages {sorted(only - set(STAGES))}; choose from {', '.join(STAGES)}")
    mode = "smoke" if args.smoke else "quick" if args.quick else "full"
    out = Path(args.out) if args.out else HERE if mode == "full" else HERE / mode
    out.mkdir(parents=True, exist_ok=True)
    # stages not run this time keep their last figures (each row says when it was measured)
    old = out / "results.json"
    res = json.loads(old.read_text()) if old.exists() else {}
    today = time.strftime("%Y-%m-%d")
    work_tmp = None if args.work else tempfile.TemporaryDirectory()
    work = Path(args.work or work_tmp.name)
    run = Path(args.run)
    if not RunDirectory(run).file(RunDirectory.RUN).exists():  # the analysis rows tile a packing: the demo's
        import sim
        from dimerviz.demo import DEFAULT

        sim.pour(sim.PourParams(**DEFAULT), run, resume=True, progress=False)
    import pour_speed

    jobs = {  # stage -> (function, its arguments)
        **{s: (bench_study, s, mode, work, not args.no_pour) for s in STUDIES},
        "parallel": (bench_parallel, mode, work),
        "pour": (bench_pour, mode, work, args.pour_sizes),
        "steps": (pour_speed.bench_steps, mode, work, args.settled),
        "stopping": (pour_speed.bench_stopping, mode, work),
        "plain": (bench_plain, mode, work),
        "ranks": (pour_speed.bench_ranks, mode, work, args.settled),
        "analysis": (bench_analysis, mode, run),
        "order": (bench_order, mode, run),
        "render": (bench_render, mode, run),
        "export": (bench_export, mode, run),
        "animate": (bench_animate, mode, run, work),
    }
    meta = res.setdefault("_meta", {})
    meta["about"] = {s: study_about(s) if s in STUDIES else about(jobs[s][0]) for s in STAGES}

    from sim.params import PROTOCOLS

    # the rows that pour with the default protocol say which it was (it changes: docs/protocol.md)
    default_protocol = f"paper (rate {PROTOCOLS['paper'].rate:g})"
    for stage in [s for s in STAGES if s in only]:
        t0 = time.perf_counter()
        fn, *a = jobs[stage]
        rows = fn(*a)
        stamp = {"protocol": default_protocol} if stage in DEFAULT_PROTOCOL_STAGES else {}
        res[stage] = {k: {**r, **stamp, "measured": today, "mode": mode} for k, r in rows.items()}
        print(f"# {stage}: {time.perf_counter() - t0:.0f} s", file=sys.stderr, flush=True)
        # after every stage, so an interrupted bench keeps what it measured
        m = meta.setdefault(mode, {})
        m.setdefault("stage_wall_s", {})[stage] = time.perf_counter() - t0
        m["measured"] = today
        write_text(out / "results.json", json.dumps(res, indent=2) + "\n")  # rows keep their build order
        write_report(res, out)
    if work_tmp is not None:
        work_tmp.cleanup()


if __name__ == "__main__":
    main()
