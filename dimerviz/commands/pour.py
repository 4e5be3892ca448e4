"""``dimerviz pour`` and ``dimerviz snapshot``: the LAMMPS side, loaded when they run."""

from __future__ import annotations

import sys
from pathlib import Path

from dimerbase.errors import DimervizError
from dimerbase.rundir import RunDirectory

from .args import (
    FORCE_FLAG,
    add_pour_flags,
    as_flags,
    np_arg,
    output,
    positive_int,
)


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
        raise DimervizError(as_flags(str(e))) from e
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
    output(args, args.o, "-o")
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


def add(cmd) -> None:
    """The pour, snapshot commands: their flags, beside the code they drive."""
    p = cmd("pour", "pour a packing with LAMMPS into a run directory")
    add_pour_flags(p)
    p.add_argument(
        "--np",
        type=np_arg,
        default=1,
        help="MPI ranks (mpirun -np K lmp), or auto: 2 from the measured crossover up, else 1",
    )
    p.add_argument("--omp", type=positive_int, default=1, help="OpenMP threads per rank")
    p.add_argument("--resume", action="store_true", help="continue an interrupted pour from its checkpoint")
    p.add_argument("--quiet", action="store_true", help="no progress on stderr")
    p.add_argument("--out", required=True, help="run directory")
    p.set_defaults(func=_pour)

    sn = cmd("snapshot", "a pour's last checkpoint as a dump, to analyse or render a pour still settling")
    sn.add_argument("source", help="run directory (running, stopped or finished)")
    sn.add_argument("-o", required=True, metavar="FILE.dump", help="the dump to write (final.dump's columns)")
    sn.add_argument(*FORCE_FLAG[0], **FORCE_FLAG[1])
    sn.set_defaults(func=_snapshot)
