"""``dimerviz study``: sweeps, and ``study table`` / ``study plot`` of their results."""

from __future__ import annotations

import sys

from dimerbase.errors import DimervizError

from .args import (
    FORCE_FLAG,
    Help,
    add_pour_flags,
    names,
    output,
    positive_int,
)


def _study_flags(args) -> dict:
    """The StudySpec fields given on the command line (flags not given are absent)."""
    given = {}
    if "alphas" in args:
        try:
            given["alphas"] = [float(v) for v in args.alphas.split(",") if v.strip()]
        except ValueError:
            raise DimervizError(f"--alphas {args.alphas!r}: expected numbers separated by commas") from None
    for k in ("seeds", "n", "box", "floor_cut", "top_cut"):
        if k in args:
            given[k] = getattr(args, k)
    if "preset" in args:
        given["presets"] = [p.strip() for p in args.preset.split(",") if p.strip()]
    from sim.params import PROTOCOL_FIELDS

    pour = {k: getattr(args, k) for k in ("protocol", *PROTOCOL_FIELDS) if k in args}
    if pour:
        given["pour"] = pour
    return given


def _study(args) -> int:
    if args.study_command == "table":
        from ..study_summary import differences, load_summary, table

        s = differences(args.study, names(args.metric)) if args.diff else load_summary(args.study)
        if args.diff:
            print(f"change from the baseline {s['baseline']}, paired by seed (mean ± s.e. of the differences)")
        print(table(s, by=args.by, metrics=names(args.metric), fmt=args.format), end="")
        return 0
    if args.study_command == "plot":
        from ..study_summary import differences, load_summary, plot

        output(args, args.o, "-o")
        summary = differences(args.study, [args.y]) if args.diff else load_summary(args.study)
        y = f"d_{args.y}" if args.diff else args.y  # differences name each metric d_<metric>
        path, series = plot(summary, args.x, y, args.o, by=args.by, ref=args.ref, points=args.point)
        print(f"figure  {path}  ({y} against {args.x}: {len(series)} line(s), "
              f"{sum(len(line['x']) for line in series)} points)")  # fmt: skip
        return 0
    from ..study import plan, run_study
    from ..study_spec import StudySpec

    if args.out is None:
        raise DimervizError("study needs --out FOLDER (the study folder), or: study table STUDY, study plot STUDY")
    flags = _study_flags(args)
    if args.config:
        spec = StudySpec.from_toml(args.config, overrides=flags)
    else:
        if "alphas" not in flags:
            raise DimervizError("give --alphas (e.g. 1,1.2,1.4) or a TOML study file with --config")
        spec = StudySpec(**flags)
    provenance = {
        "config": str(args.config) if args.config else None,
        "command_line_overrides" if args.config else "command_line": flags,
    }
    p = plan(
        spec, args.out, tuple(args.adopt)
    )  # every run's parameters are checked, and changed finished runs refused, here
    todo = [r for r in p["runs"] if r["status"] != "done" and not r["status"].startswith("adopt")]
    hours = sum(r["seconds"] for r in todo) / 3600 / max(1, args.jobs)
    took = f"{hours:.1f} h" if hours >= 1 else f"{hours * 60:.0f} min"
    adopted = sum(r["status"].startswith("adopt") for r in p["runs"])
    print(
        f"study: {len(p['runs'])} runs, {len(p['runs']) - len(todo) - adopted} done, "
        + (f"{adopted} to adopt, " if adopted else "")
        + f"{len(todo)} to run (about {took} on {args.jobs} job(s) at {p['atom_steps_per_second']:.2g} atom-steps/s, "
        f"{p['rate_from']}) -> {args.out}",
        file=sys.stderr,
        flush=True,  # before the dry run's list on stdout
    )
    if args.dry_run:
        w = max(len(r["name"]) for r in p["runs"])
        for r in p["runs"]:
            diff = ", ".join(f"{k}={v}" for k, v in r["differs"].items()) or "(the base)"
            cost = "" if r["status"] == "done" else f"~{r['steps']:,} steps, ~{r['seconds'] / 60:.0f} min"
            print(f"{r['name']:<{w}}  {r['status']:<20}  {cost:<28}  {diff}")
        return 0
    summary = run_study(
        spec,
        args.out,
        jobs=args.jobs,
        scheduler=args.scheduler,
        progress=not args.quiet,
        provenance=provenance,
        adopt_from=tuple(args.adopt),
    )
    print(f"summary  {args.out}/summary.csv, {args.out}/summary.json ({len(summary['points'])} points)")
    print(f"report   {args.out}/report.html")
    if summary["n_unsettled"] or summary["n_resumed_inexact"]:
        print(
            f"Warning: {summary['n_unsettled']} runs not settled, {summary['n_resumed_inexact']} resumed "
            "inexactly; the summary counts them (n_unsettled, n_resumed_inexact)",
            file=sys.stderr,
        )
    return 0


def add(cmd) -> None:
    """The study command: its flags, beside the code they drive."""
    import argparse

    from sim.params import PROTOCOLS

    st = cmd("study", "pour and analyse a sweep of any pour choices over alphas and seeds, then aggregate")
    st.add_argument(
        "--config",
        help="TOML study file (alphas, n and presets required; seeds, box, floor_cut, "
        "top_cut, pour optional). Flags given with it override the file's fields; study.json "
        "and the report record which",
    )
    S = argparse.SUPPRESS  # absent unless given, so that a flag overrides a config only when typed
    st.add_argument("--alphas", default=S, help="comma-separated aspect ratios, e.g. 1,1.05,1.1,1.2,1.4,2")
    st.add_argument("--seeds", type=positive_int, default=S, help="seeds 1..N per alpha (default: 3)")
    st.add_argument("--n", type=positive_int, default=S, help="particles per pour (default: 2000)")
    st.add_argument("--box", type=float, default=S, help="lateral box side in d (default: 10)")
    st.add_argument("--preset", default=S, help="preset, or several: soft,default,hard (default: default)")
    st.add_argument(
        "--protocol", choices=list(PROTOCOLS), default=S, help="pouring protocol of every pour (default: paper)"
    )
    from sim.params import PROTOCOL_FIELDS

    add_pour_flags(st, only=PROTOCOL_FIELDS, default=S)  # every pouring choice, for every pour of the study
    st.add_argument(
        "--floor-cut",
        dest="floor_cut",
        type=float,
        default=S,
        help="bulk starts this far above the floor, d (default: 5)",
    )
    st.add_argument(
        "--top-cut", dest="top_cut", type=float, default=S, help="bulk ends this far below the top, d (default: 5)"
    )
    st.add_argument("--jobs", type=positive_int, default=2, help="concurrent pours on this machine")
    st.add_argument("--scheduler", help="Dask scheduler address, e.g. tcp://10.0.0.5:8786; default: local processes")
    st.add_argument("--quiet", action="store_true", help="no progress on stderr")
    st.add_argument(
        "--dry-run",
        dest="dry_run",
        action="store_true",
        help="list every run (folder, what it differs by, done or not, estimated cost); pour nothing",
    )
    st.add_argument(
        "--adopt",
        action="append",
        default=[],
        metavar="DIR",
        help="copy in the finished pours of another study folder (or run directories) that have exactly a "
        "run's parameters, instead of pouring them again (repeatable; a folder committed without its dumps "
        "gives its analysis when it was made with the same --floor-cut and --top-cut)",
    )
    st.add_argument("--out", help="study folder (runs that finished there are kept; new ones are added)")
    st.set_defaults(func=_study, study_command=None)
    ss = st.add_subparsers(
        dest="study_command",
        metavar="{table,plot}",
        help="table or plot a study folder (a study still running: what has finished)",
    )
    t = ss.add_parser("table", help="the study's points as a markdown or CSV table", formatter_class=Help)
    t.add_argument("study", help="study folder (a running study: what has finished)")
    t.add_argument("--by", help="one column group per value of this column (e.g. alpha); default: a row per point")
    t.add_argument("--metric", help="comma-separated metrics (the analysis' scalars, and the pour's steps and "
                   "fall_height); default: " + ",".join(("phi_j", "z", "z_c", "S", "chi", "Q6", "steps")))  # fmt: skip
    t.add_argument("--format", default="md", choices=["md", "csv"], help="markdown or CSV")
    t.add_argument("--diff", action="store_true",
                   help="each point's change from the baseline (the first point), paired seed by seed")  # fmt: skip
    pl = ss.add_parser("plot", help="a metric against an axis, error bars = s.e. over seeds", formatter_class=Help)
    pl.add_argument("study", help="study folder (a running study: what has finished)")
    pl.add_argument(
        "--x",
        required=True,
        help="an axis of the study (rate, alpha, ...; point: every point by name; with --point, any pour field)",
    )
    pl.add_argument("--y", required=True, help="a metric (phi_j, z, S, ...)")
    pl.add_argument("--by", help="one line per value of this column (e.g. alpha)")
    pl.add_argument(
        "--ref", type=float, help="a dotted horizontal line at this value (e.g. the paper's); default: none"
    )
    pl.add_argument("--diff", action="store_true",
                    help="each point's change from the baseline (the first point), paired seed by seed")  # fmt: skip
    pl.add_argument("--point", action="append", metavar="NAME",
                    help="draw only this point (a variant's name, or base), repeatable; then --x may be any pour "
                    "field they differ in, e.g. --x gamma_n --point base --point 'gamma_n x0.5'")  # fmt: skip
    pl.add_argument("-o", required=True, metavar="FIG.png", help="the PNG to write")
    pl.add_argument(*FORCE_FLAG[0], **FORCE_FLAG[1])
