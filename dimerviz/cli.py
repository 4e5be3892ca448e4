"""``dimerviz`` command line: pour, snapshot, analyze, export, animate, render, study, view.

Errors in input print ``Error: ...`` and exit 1; ``--debug`` shows the traceback.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import NoReturn

from dimerbase.errors import DimervizError
from dimerbase.rundir import RunDirectory


def _pour(args) -> int:
    try:
        import sim
    except ImportError as e:  # dimerviz itself never needs LAMMPS
        raise DimervizError(f"`dimerviz pour` needs the sim package and LAMMPS ({e}); run `make demo` once") from None
    from sim.params import PourParams  # every field with a flag, as typed (None: not given)

    kw = {name: getattr(args, name) for name, *_ in PourParams.flags() if getattr(args, name) is not None}
    try:
        params = sim.PourParams(**kw)
        np_ = sim.auto_np(params) if args.np == "auto" else args.np
        if args.np == "auto" and not args.quiet:
            print(f"--np auto: {np_} MPI rank{'s' * (np_ > 1)} for {params.n} particles", file=sys.stderr)
        meta = sim.pour(params, args.out, np=np_, omp_threads=args.omp, resume=args.resume, progress=not args.quiet)
    except sim.PourInputError as e:  # a DimervizError naming fields: named as the user typed them
        raise DimervizError(_as_flags(str(e))) from e
    state = "settled" if meta["settled"] else "NOT settled (step limit)"
    what = f"pour alpha={params.alpha:g} n={params.n} box={params.box:g} seed={params.seed} preset={params.preset}"
    if meta.get("reused"):
        print(
            f"{what}: reused the finished run in {args.out} ({state} after {meta['steps']} steps); "
            "nothing was poured. Choose a new --out to pour again."
        )
        return 0
    print(
        f"{what}: {state} after {meta['steps']} steps, {meta['wall_seconds']:.1f} s"
        f"{' (resumed)' if meta['resumed'] else ''}, KE/particle {meta['final_ke_per_particle']:.2e} mgd, "
        + (f"max overlap {meta['max_overlap']:.2e} d" if meta["max_overlap"] is not None else "no contacts")
        + f" -> {args.out}"
    )
    rate = meta.get("deposition_rate") or {}
    if rate.get("requested") and rate.get("short_batches"):  # near sim.params.RATE_MAX fix pour may fall short
        k = rate["short_batches"]
        print(
            f"Warning: {args.out}: fix pour placed {k} batch{'es' * (k > 1)} short of --rate {rate['requested']:g}: "
            f"realised {rate['realised']:.3f} sqrt(gd) (run.json, deposition_rate); a lower --rate fills every batch",
            file=sys.stderr,
        )
    return 0


def _snapshot(args) -> int:
    try:
        import sim
    except ImportError as e:
        raise DimervizError(
            f"`dimerviz snapshot` needs the sim package and LAMMPS ({e}); run `make demo` once"
        ) from None
    if Path(args.o).suffix.lower() != ".dump":
        raise DimervizError(f"-o {args.o}: the file name must end in .dump (a LAMMPS dump, final.dump's columns)")
    if not Path(args.source).is_dir():
        raise DimervizError(f"{args.source}: not a run directory (dimerviz pour --out)")
    _output(args, args.o, "-o")
    step = sim.snapshot(args.source, args.o)
    run = RunDirectory(Path(args.source)).run
    if run is not None and run.get("settled"):
        state = f"the pour has finished, settled at step {run['steps']}"
    elif run is not None:
        state = f"the pour has finished NOT settled (step limit {run['steps']})"
    else:
        state = "unfinished: running or stopped, NOT settled"
    print(f"{args.source}: its last checkpoint, step {step} ({state}) -> {args.o}")
    return 0


def _output(args, path, flag: str) -> None:
    """Refuse, before any work, an output that cannot be written or that would replace an input: the file
    read (``args.source``, ``args.run``) or a run directory's own file (unless ``--force``)."""
    from dimerbase.atomic import check_writable

    check_writable(path, flag)
    if getattr(args, "force", False):
        return
    out = Path(path).resolve()
    for src in (getattr(args, "source", None), getattr(args, "run", None)):
        if src is not None and Path(src).is_file() and Path(src).resolve() == out:
            raise DimervizError(f"{flag} {path} is the file being read; writing it would replace the input. "
                                "Choose another name (or --force)")  # fmt: skip
    rd = RunDirectory.owner_of(out)
    if rd is not None:
        raise DimervizError(
            f"{flag} {path} is {Path(path).name} of the run directory {rd.path}, a file the run needs; writing it "
            "would change the run for good. Choose a file outside the run's own (or --force)"
        )


def _as_flags(message: str) -> str:
    """``message`` (of sim, which names PourParams fields) with each field named as the user typed it:
    ``insert_lo`` -> ``--insert-lo``; one-word fields only where a value follows (``n = 0``)."""
    import re

    from sim.params import PourParams

    for dest, *_ in PourParams.flags():  # the pour flags are these fields (_add_pour_flags)
        flag = "--" + dest.replace("_", "-")
        pattern = rf"(?<![-\w]){dest}(?![\w])" if "_" in dest else rf"(?<![-\w]){dest}(?= = )"
        message = re.sub(pattern, flag, message)
    return re.sub(r"(--[\w-]+) = ", r"\1 ", message)  # "--n 0", as typed


def _read(args):
    """The packing of ``args.source``; doubts about it (unsettled, unfinished, resumed) go to stderr."""
    import warnings

    from .readers import DoubtfulInputWarning, read_packing

    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", DoubtfulInputWarning)
        from .readers.table import parse_box, parse_columns

        packing = read_packing(
            args.source,
            alpha=args.alpha,
            timestep=args.timestep,
            allow_low_precision=args.allow_low_precision,
            allow_overlaps=args.allow_overlaps,
            columns=parse_columns(args.columns) if args.columns else None,
            box=parse_box(args.box) if args.box else None,
            floor_z=args.floor_z,
        )
    for w in caught:
        print(f"Warning: {w.message}", file=sys.stderr)
    return packing


def _analyze(args) -> int:
    from dimerbase.atomic import write_json

    from . import order
    from .analysis import analyze, metrics
    from .contacts import check_gap

    for deg in args.l:  # checked before the (slow) reading, Voronoi and contact steps
        order.check_degree(deg)
    order.check_shells(args.dr, args.r_max if args.r_max is not None else 5.0)
    check_gap(args.contact_gap)
    if args.json:
        _output(args, args.json, "--json")  # before the work, not after it
    packing = _read(args)
    res = analyze(packing, floor_cut=args.floor_cut, top_cut=args.top_cut, degrees=args.l, dr=args.dr,
                  r_max=args.r_max, contact_gap=args.contact_gap)  # fmt: skip
    d = res.to_dict()
    m = {x.key: x for x in metrics(tuple(res.bond_order))}  # labels and formats: declared once

    def row(*keys):
        return (" / ".join(m[k].label for k in keys), " / ".join(format(m[k].value(res), m[k].fmt) for k in keys))

    rows = [
        ("alpha", f"{res.alpha:g}"),
        ("particles (bulk)", f"{res.n_particles} ({res.n_bulk})"),
        ("floor", f"z = {res.floor_z:.6g} d ({res.floor_rule})"),
        row("phi_j"),
        row("z"),
        row("z_c"),
        ("types 1-5", " ".join(f"{f:.3f}" for f in res.type_fractions)),
        row("double_fraction", "cusp_fraction"),
        row("z_adjusted"),
        ("types adjusted", " ".join(f"{f:.3f}" for f in res.type_fractions_adjusted)),
        row("S", "chi"),
        *[row(f"Q{l}", f"q{l}bar_mean") for l in res.bond_order],
        row("n_rattlers"),
        ("g(r), S2(r)", f"{len(res.radial.r)} shells of {d['inputs']['dr']:g} d to {d['inputs']['r_max']:g} d"),
    ]
    if args.json:  # the file the user asked for first: stdout may be a pipe that closes (| head)
        write_json(args.json, d)
    for k, v in rows:
        print(f"{k:>15}  {v}")
    if args.json:
        print(f"{'json':>15}  {args.json}")
    return 0


def _read_and_analyze(args):
    from .analysis import analyze

    packing = _read(args)
    return packing, analyze(packing, floor_cut=args.floor_cut, top_cut=args.top_cut, contact_gap=args.contact_gap)


def _export(args) -> int:
    from .export import export_all

    if args.out is None and not (args.gsd or args.xyz or args.dump):
        raise DimervizError("export needs -o FOLDER (VTU meshes), --gsd FILE.gsd or --xyz FILE.xyz")
    for flag, f, ext in (("--gsd", args.gsd, ".gsd"), ("--xyz", args.xyz, ".xyz"), ("--dump", args.dump, ".dump")):
        if f and Path(f).suffix.lower() != ext:
            raise DimervizError(f"{flag} {f}: the file name must end in {ext}")
    if args.out is not None and Path(args.out).exists() and not Path(args.out).is_dir():
        raise DimervizError(
            f"-o {args.out} is an existing file; export writes a folder of VTU files: "
            "give a folder name (it is created)"
        )
    if args.out is not None:
        _output(args, Path(args.out) / "packing.vtu", "-o")
    for flag, f in (("--gsd", args.gsd), ("--xyz", args.xyz), ("--dump", args.dump)):
        if f:
            _output(args, f, flag)
    packing, res = _read_and_analyze(args)
    src = Path(args.source)
    written = {}
    if args.out is not None and src.is_dir() and RunDirectory(src).trajectory.exists():
        if RunDirectory(src).dt is None:
            print(
                f"Warning: {src}: the pour's timestep is not known (no run.json or in.pour); time = step",
                file=sys.stderr,
            )
    if args.out is not None:
        written = export_all(
            packing,
            res,
            args.out,
            run_dir=src if src.is_dir() else None,
            progress=not args.quiet,
            voronoi_union=args.voronoi_union,
        )
    if args.gsd or args.xyz or args.dump:
        from .exchange import write_dump, write_gsd, write_xyz

        if args.dump:
            written["dump"] = write_dump(packing, args.dump)

        if args.gsd:
            written["gsd"] = write_gsd(packing, res, args.gsd)
        if args.xyz:
            written["xyz"] = write_xyz(packing, res, args.xyz)
    for name, path in written.items():
        print(f"{name:>10}  {path}")
    return 0


def _size(text: str) -> tuple[int, int]:
    """``--size WIDTHxHEIGHT`` in pixels (the range is Scene's to check)."""
    try:
        w, h = (int(v) for v in text.lower().split("x"))
    except ValueError:
        raise DimervizError(f"--size {text!r}: expected WIDTHxHEIGHT, e.g. 1920x1080") from None
    return w, h


def _animate(args) -> int:
    from .animate import animate

    _output(args, args.out, "-o")

    r = animate(args.run, args.out, color_by=args.color_by, size=_size(args.size), fps=args.fps,
                every=args.every, progress=not args.quiet, anti_aliasing=args.anti_aliasing)  # fmt: skip
    print(
        f"{args.out}: {r['frames']} frame{'s' * (r['frames'] != 1)} of up to {r['max_particles']} particles, "
        f"{r['size']}, "
        f"{r['bytes'] / 1e6:.2f} MB, {r['seconds_per_frame']:.2f} s a frame"
    )
    return 0


def _render(args) -> int:
    from .render import render
    from .scene import Scene

    slab = None
    if args.slab:
        try:
            ax, lo, hi = args.slab.split(":")
            slab = (ax, float(lo), float(hi))
        except ValueError:
            raise DimervizError(f"--slab {args.slab!r}: expected AXIS:LO:HI, e.g. y:3:5") from None
    w, h = _size(args.size)
    scene = Scene(
        show=tuple(args.show),
        color_by=args.color_by,
        slab=slab,
        camera=args.camera,
        parallel=args.parallel,
        size=(w, h),
        spheres=args.spheres,
        resolution=args.resolution,
        cull=not args.no_cull,
        zoom=args.zoom,
    )  # checked before the (slower) analysis
    from .images import IMAGE_SUFFIXES

    if Path(args.out).suffix.lower() not in IMAGE_SUFFIXES:
        raise DimervizError(f"-o {args.out}: the image's suffix must be one of {', '.join(IMAGE_SUFFIXES)}")
    _output(args, args.out, "-o")
    packing, res = _read_and_analyze(args)
    render(packing, res, args.out, scene=scene)
    print(f"image  {args.out}  ({w}x{h}, {', '.join(scene.show)})")
    return 0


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
        from .study_summary import differences, load_summary, table

        s = differences(args.study, _names(args.metric)) if args.diff else load_summary(args.study)
        if args.diff:
            print(f"change from the baseline {s['baseline']}, paired by seed (mean ± s.e. of the differences)")
        print(table(s, by=args.by, metrics=_names(args.metric), fmt=args.format), end="")
        return 0
    if args.study_command == "plot":
        from .study_summary import load_summary, plot

        _output(args, args.o, "-o")
        path, series = plot(load_summary(args.study), args.x, args.y, args.o, by=args.by)
        print(f"figure  {path}  ({args.y} against {args.x}: {len(series)} line(s), "
              f"{sum(len(s['x']) for s in series)} points)")  # fmt: skip
        return 0
    from .study import StudySpec, plan, run_study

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
    p = plan(spec, args.out)  # every run's parameters are checked, and changed finished runs refused, here
    todo = [r for r in p["runs"] if r["status"] != "done"]
    hours = sum(r["seconds"] for r in todo) / 3600 / max(1, args.jobs)
    print(
        f"study: {len(p['runs'])} runs, {len(p['runs']) - len(todo)} done, {len(todo)} to run "
        f"(about {hours:.1f} h on {args.jobs} job(s) at {p['atom_steps_per_second']:.2g} atom-steps/s, "
        f"{p['rate_from']}) -> {args.out}",
        file=sys.stderr,
    )
    if args.dry_run:
        w = max(len(r["name"]) for r in p["runs"])
        for r in p["runs"]:
            diff = ", ".join(f"{k}={v}" for k, v in r["differs"].items()) or "(the base)"
            cost = "" if r["status"] == "done" else f"~{r['steps']:,} steps, ~{r['seconds'] / 60:.0f} min"
            print(f"{r['name']:<{w}}  {r['status']:<20}  {cost:<28}  {diff}")
        return 0
    summary = run_study(
        spec, args.out, jobs=args.jobs, scheduler=args.scheduler, progress=not args.quiet, provenance=provenance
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


def _names(text: str | None) -> list[str] | None:
    return [t.strip() for t in text.split(",") if t.strip()] if text else None


def _check_bind(host: str, port: int) -> None:
    """Fail now, with a message, if the viewer could not listen on host:port."""
    import socket

    try:
        socket.getaddrinfo(host, port)
    except socket.gaierror as e:
        raise DimervizError(
            f"--host {host!r} is not a known address ({e.strerror}); "
            "use 127.0.0.1 (this machine only) or 0.0.0.0 (every interface)"
        ) from None
    try:
        with socket.create_server((host, port)):
            pass
    except OSError as e:
        if e.errno in (98, 48):  # EADDRINUSE (Linux, macOS)
            raise DimervizError(f"port {port} on {host} is in use by another program; choose another --port") from None
        raise DimervizError(f"cannot listen on {host}:{port} ({e.strerror}); choose another --host or --port") from None


def _view(args) -> int:
    _check_bind(args.host, args.port)
    from dimerbase.atomic import check_writable

    check_writable(Path(args.save_dir) / "dimerviz-view-000.png", "--save-dir")  # before serving
    packing, res = _read_and_analyze(args)
    from .viewer import PackingViewer

    src = Path(args.source)
    rd = RunDirectory(src)
    traj = rd.trajectory if src.is_dir() and rd.trajectory.exists() else None
    dt = None
    if traj is not None:
        dt = rd.dt
        if dt is None:
            print(
                f"Warning: {src}: the pour's timestep is not known (no run.json or in.pour); time = step",
                file=sys.stderr,
            )
    viewer = PackingViewer(packing, res, save_dir=args.save_dir, trajectory=traj, dt=dt if dt is not None else 1.0)
    viewer.server.controller.on_server_ready.add(
        lambda **_: print(
            f"dimerviz view: open http://{args.host}:{args.port}/ in a browser (Ctrl-C stops)", flush=True
        )
    )
    try:
        viewer.start(host=args.host, port=args.port)
    except KeyboardInterrupt:
        pass
    print("dimerviz view: stopped", flush=True)
    return 0


def _np(text: str):
    return "auto" if text == "auto" else _positive_int(text)


def _positive_int(text: str) -> int:
    try:
        v = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a whole number") from None
    if v < 1:
        raise argparse.ArgumentTypeError(f"{v} must be >= 1")
    return v


def _port(text: str) -> int:
    try:
        v = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a port number") from None
    if not 1 <= v <= 65535:
        raise argparse.ArgumentTypeError(f"{v} is outside 1..65535")
    return v


class _Parser(argparse.ArgumentParser):
    """argparse, with usage errors in dimerviz's form: ``Error: ...`` on stderr, exit status 1."""

    def error(self, message: str) -> NoReturn:
        self.exit(1, f"Error: {message} (see `{self.prog} --help`)\n")


class _Help(argparse.HelpFormatter):
    """Appends "(default: X)" to every option that has a value as default; options whose default
    is not a value (None: derived, or off) say what it is in their own help."""

    def _get_help_string(self, action):
        h = action.help or ""
        d = action.default
        if (
            d is None
            or d is argparse.SUPPRESS
            or isinstance(d, bool)
            or action.required
            or not action.option_strings
            or "default" in h
        ):
            return h
        shown = " ".join(map(str, d)) if isinstance(d, (list, tuple)) else d
        return f"{h} (default: {shown})"


FORCE_HELP = "write even where the output is an input or a run directory's own file"
FORCE_FLAG = (("--force",), {"action": "store_true", "help": FORCE_HELP})


def _add_source_args(a) -> None:
    a.add_argument(
        "source",
        help="run directory, LAMMPS or LIGGGHTS dump (plain or .gz), LAMMPS data file, GSD file, or a CSV or "
        "whitespace table of sphere rows (README, 'Formats')",
    )
    a.add_argument(
        "--alpha",
        type=float,
        help="aspect ratio; default: the run's, or inferred from the intra-dimer distance and checked",
    )
    a.add_argument("--timestep", type=int, help="dump or GSD frame to read; default: the last")
    a.add_argument(
        "--columns",
        help="a table's columns in order, e.g. body,x,y,z,radius (- skips one; later columns are ignored); "
        "default: its header row",
    )
    a.add_argument("--box", help="a table's periodic x-y box LX[,LY] in d (a table has none)")
    a.add_argument(
        "--floor-cut", dest="floor_cut", type=float, default=5.0, help="bulk starts this far above the floor (d)"
    )
    a.add_argument("--top-cut", dest="top_cut", type=float, default=5.0, help="bulk ends this far below the top (d)")
    a.add_argument(
        "--floor-z",
        dest="floor_z",
        type=float,
        help="the floor's height (d); default: a run directory's wall (z = 0), any other file's lowest sphere's bottom",
    )
    a.add_argument(
        "--contact-gap",
        dest="contact_gap",
        type=float,
        default=0.0,
        help="spheres closer than d + GAP touch (d; for packings with gaps); 0: touching within the positions' "
        "rounding",
    )
    a.add_argument(*FORCE_FLAG[0], **FORCE_FLAG[1])
    a.add_argument(
        "--allow-low-precision",
        dest="allow_low_precision",
        action="store_true",
        help="accept coordinates that cannot resolve 1e-6 d overlaps",
    )
    a.add_argument(
        "--allow-overlaps",
        dest="allow_overlaps",
        action="store_true",
        help="read a file whose spheres of different particles overlap by more than 0.05 d (refused by default: "
        "a wrong --box, a missing body column or other units)",
    )


def _add_pour_flags(p: argparse.ArgumentParser, only: tuple[str, ...] | None = None, **kw) -> None:
    """The flags of ``sim.PourParams``' fields, from their metadata (help, unit, choices, required): the
    pouring choices (``sim.params.PROTOCOL_FIELDS``) in a group of their own, each saying its value in
    every protocol. ``only``: these fields alone; ``kw``: passed to every add_argument (a study's
    ``default=SUPPRESS``)."""
    from sim.params import PROTOCOL_FIELDS, PROTOCOLS, PourParams

    g = p.add_argument_group("pouring choices (default: the protocol's; sim.params.Protocol documents each)")
    for name, kind, meta, default in PourParams.flags():
        if only is not None and name not in only:
            continue
        help = meta["help"] + (f" [{meta['unit']}]" if meta["unit"] else "")
        if name in PROTOCOL_FIELDS:
            by = ", ".join(f"{pn} {getattr(pr, name)!s}" for pn, pr in PROTOCOLS.items())
            help = f"{help} (default: the protocol's: {by})"
        args = dict(dest=name, type=kind, help=help, choices=meta["choices"], required=meta["required"])
        if default is not None:
            args["default"] = default
        args.update(kw)
        (g if name in PROTOCOL_FIELDS else p).add_argument("--" + name.replace("_", "-"), **args)


def build_parser() -> argparse.ArgumentParser:
    from sim.params import PROTOCOLS  # the one home of the pouring presets and protocols

    from . import __version__

    ap = _Parser(prog="dimerviz", description=__doc__.splitlines()[0], formatter_class=_Help)
    ap.add_argument("--version", action="version", version=f"dimerviz {__version__}")
    ap.add_argument("--debug", action="store_true", help="show the full traceback on errors")
    sub = ap.add_subparsers(dest="command", required=True)

    def cmd(name, help):
        return sub.add_parser(name, help=help, description=help, formatter_class=_Help)

    p = cmd("pour", "pour a packing with LAMMPS into a run directory")
    _add_pour_flags(p)
    p.add_argument(
        "--np",
        type=_np,
        default=1,
        help="MPI ranks (mpirun -np K lmp), or auto: 2 from the measured crossover up, else 1",
    )
    p.add_argument("--omp", type=_positive_int, default=1, help="OpenMP threads per rank")
    p.add_argument("--resume", action="store_true", help="continue an interrupted pour from its checkpoint")
    p.add_argument("--quiet", action="store_true", help="no progress on stderr")
    p.add_argument("--out", required=True, help="run directory")
    p.set_defaults(func=_pour)

    sn = cmd("snapshot", "a pour's last checkpoint as a dump, to analyse or render a pour still settling")
    sn.add_argument("source", help="run directory (running, stopped or finished)")
    sn.add_argument("-o", required=True, metavar="FILE.dump", help="the dump to write (final.dump's columns)")
    sn.add_argument(*FORCE_FLAG[0], **FORCE_FLAG[1])
    sn.set_defaults(func=_snapshot)

    a = cmd("analyze", "packing fraction, contacts, contact types and order of a packing")
    _add_source_args(a)
    a.add_argument("--l", type=int, nargs="+", default=[4, 6], help="Steinhardt degrees, 0..100")
    a.add_argument("--dr", type=float, default=0.025, help="shell width of g(r) and S2(r) (d)")
    a.add_argument(
        "--r-max", dest="r_max", type=float, help="range of g(r) and S2(r) (d); default: 5, or half the box if smaller"
    )
    a.add_argument("--json", help="also write the results to this JSON file; default: none")
    a.set_defaults(func=_analyze)

    e = cmd("export", "ParaView-ready VTU meshes of a packing and its analysis; GSD and extended XYZ files")
    _add_source_args(e)
    e.add_argument("-o", "--out", help="output folder of VTU meshes (created); needed unless --gsd or --xyz")
    e.add_argument("--gsd", help="also (or only) write the packing as a GSD file (HOOMD; OVITO, freud)")
    e.add_argument("--xyz", help="also (or only) write the packing as extended XYZ (OVITO, ASE)")
    e.add_argument("--dump", help="also (or only) write the packing as a LAMMPS text dump, %%.17g (OVITO, VMD, LAMMPS)")
    e.add_argument(
        "--voronoi-union",
        dest="voronoi_union",
        action="store_true",
        help="also write voronoi_union.vtu: each dimer's cell as one non-convex polyhedron "
        "(for looking at; VTK's Cell Size, Clip and Slice need voronoi.vtu's convex cells)",
    )
    e.add_argument("--quiet", action="store_true", help="no progress on stderr")
    e.set_defaults(func=_export)

    an = cmd("animate", "the pour as a film (MP4, WebM or GIF) from its trajectory")
    an.add_argument("run", help="run directory with traj.dump (dimerviz pour ... --traj-every N)")
    an.add_argument("-o", "--out", required=True, help="film: .mp4, .webm or .gif")
    an.add_argument("--color-by", dest="color_by", default="height", choices=["height", "angle_to_gravity"],
                    help="colour: height above the floor, or the long axis' angle to gravity")  # fmt: skip
    an.add_argument("--size", default="720x720", help="WxH in pixels (multiples of 16 for MP4 and WebM)")
    an.add_argument("--fps", type=int, default=15, help="frames per second")
    an.add_argument("--every", type=int, default=1, help="film every k-th trajectory frame")
    an.add_argument("--anti-aliasing", dest="anti_aliasing", default="ssaa", choices=["ssaa", "none"],
                    help="ssaa: smooth edges; none: about 3x faster a frame (bench row 8)")  # fmt: skip
    an.add_argument("--quiet", action="store_true", help="no progress on stderr")
    an.add_argument(*FORCE_FLAG[0], **FORCE_FLAG[1])
    an.set_defaults(func=_animate)

    r = cmd("render", "render a packing off-screen to a PNG or JPEG")
    _add_source_args(r)
    r.add_argument("-o", "--out", required=True, help="image file: .png or .jpg")
    r.add_argument("--show", nargs="+", default=["dimers"], help="parts: dimers contacts cusps voronoi bulk floor")
    r.add_argument(
        "--color-by",
        dest="color_by",
        help="per-dimer field, e.g. angle_to_gravity, local_phi, q6bar, z_c; default: one colour",
    )
    r.add_argument("--slab", help="keep dimers with AXIS:LO:HI, e.g. y:3:5 (z measured from the floor); default: all")
    r.add_argument("--camera", default="iso", help="iso, front, side or top")
    r.add_argument("--parallel", action="store_true", help="orthographic projection")
    r.add_argument("--size", default="1920x1080", help="WIDTHxHEIGHT in pixels")
    r.add_argument(
        "--spheres", default="impostor", choices=["impostor", "mesh"], help="ray-cast impostors, or glyph meshes"
    )
    r.add_argument("--resolution", type=int, help="mesh segments per sphere; default: from the size in pixels")
    r.add_argument("--no-cull", dest="no_cull", action="store_true", help="draw hidden spheres too")
    r.add_argument("--zoom", type=float, default=1.0, help="camera zoom factor (> 1 comes closer)")
    r.set_defaults(func=_render)

    st = cmd("study", "pour and analyse a sweep over alpha and seeds, then aggregate")
    st.add_argument(
        "--config",
        help="TOML study file (alphas, n and presets required; seeds, box, floor_cut, "
        "top_cut, pour optional). Flags given with it override the file's fields; study.json "
        "and the report record which",
    )
    S = argparse.SUPPRESS  # absent unless given, so that a flag overrides a config only when typed
    st.add_argument("--alphas", default=S, help="comma-separated aspect ratios, e.g. 1,1.05,1.1,1.2,1.4,2")
    st.add_argument("--seeds", type=_positive_int, default=S, help="seeds 1..N per alpha (default: 3)")
    st.add_argument("--n", type=_positive_int, default=S, help="particles per pour (default: 2000)")
    st.add_argument("--box", type=float, default=S, help="lateral box side in d (default: 10)")
    st.add_argument("--preset", default=S, help="preset, or several: soft,default,hard (default: default)")
    st.add_argument(
        "--protocol", choices=list(PROTOCOLS), default=S, help="pouring protocol of every pour (default: paper)"
    )
    from sim.params import PROTOCOL_FIELDS

    _add_pour_flags(st, only=PROTOCOL_FIELDS, default=S)  # every pouring choice, for every pour of the study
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
    st.add_argument("--jobs", type=_positive_int, default=2, help="concurrent pours on this machine")
    st.add_argument("--scheduler", help="Dask scheduler address, e.g. tcp://10.0.0.5:8786; default: local processes")
    st.add_argument("--quiet", action="store_true", help="no progress on stderr")
    st.add_argument(
        "--dry-run",
        dest="dry_run",
        action="store_true",
        help="list every run (folder, what it differs by, done or not, estimated cost); pour nothing",
    )
    st.add_argument("--out", help="study folder (runs that finished there are kept; new ones are added)")
    st.set_defaults(func=_study, study_command=None)
    ss = st.add_subparsers(
        dest="study_command",
        metavar="{table,plot}",
        help="table or plot a study folder (a study still running: what has finished)",
    )
    t = ss.add_parser("table", help="the study's points as a markdown or CSV table", formatter_class=_Help)
    t.add_argument("study", help="study folder (a running study: what has finished)")
    t.add_argument("--by", help="one column group per value of this column (e.g. alpha); default: a row per point")
    t.add_argument("--metric", help="comma-separated metrics; default: " + ",".join(("phi_j", "z", "z_c", "S", "chi",
                                                                                   "Q6", "steps")))  # fmt: skip
    t.add_argument("--format", default="md", choices=["md", "csv"], help="markdown or CSV")
    t.add_argument("--diff", action="store_true",
                   help="each point's change from the baseline (the first point), paired seed by seed")  # fmt: skip
    pl = ss.add_parser("plot", help="a metric against an axis, error bars = s.e. over seeds", formatter_class=_Help)
    pl.add_argument("study", help="study folder (a running study: what has finished)")
    pl.add_argument("--x", required=True, help="an axis of the study (rate, alpha, ...; point: every point by name)")
    pl.add_argument("--y", required=True, help="a metric (phi_j, z, S, ...)")
    pl.add_argument("--by", help="one line per value of this column (e.g. alpha)")
    pl.add_argument("-o", required=True, metavar="FIG.png", help="the PNG to write")
    pl.add_argument(*FORCE_FLAG[0], **FORCE_FLAG[1])

    vw = cmd("view", "interactive 3D view in a web browser (rendered on this machine)")
    _add_source_args(vw)
    vw.add_argument("--host", default="127.0.0.1", help="address to listen on (127.0.0.1: this machine only)")
    vw.add_argument("--port", type=_port, default=8080, help="port to listen on, 1..65535")
    vw.add_argument("--save-dir", dest="save_dir", default=".", help="where the Save PNG button writes")
    vw.set_defaults(func=_view)
    return ap


def main(argv: list[str] | None = None) -> int:
    ap = build_parser()
    args = ap.parse_args(argv)
    try:
        return args.func(args)
    except BrokenPipeError:  # `dimerviz analyze ... | head`: the reader left, not an error (an OSError too)
        import os

        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 0
    except ModuleNotFoundError as e:  # an optional part is missing: say which, not a traceback
        if args.debug:
            raise
        print(f"Error: `dimerviz {args.command}` needs the Python package {e.name!r}, which is not installed "
              f"({e}); reinstall dimerviz (make venv) or pip install {e.name}", file=sys.stderr)  # fmt: skip
        return 1
    except (DimervizError, OSError) as e:  # bad input, or the file system said no
        if args.debug:
            raise
        print(f"Error: {e}", file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        print("Error: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
