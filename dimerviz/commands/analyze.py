"""``dimerviz analyze`` and ``dimerviz export``: numbers and files of a packing."""

from __future__ import annotations

import sys
from pathlib import Path

from dimerbase.errors import DimervizError
from dimerbase.rundir import RunDirectory

from .args import (
    add_source_args,
    output,
    read,
    read_and_analyze,
)


def _analyze(args) -> int:
    from dimerbase.atomic import write_json

    from .. import order
    from ..analysis import analyze, metrics
    from ..contacts import check_gap

    for deg in args.l:  # checked before the (slow) reading, Voronoi and contact steps
        order.check_degree(deg)
    order.check_shells(args.dr, args.r_max if args.r_max is not None else 5.0)
    check_gap(args.contact_gap)
    if args.json:
        output(args, args.json, "--json")  # before the work, not after it
    packing = read(args)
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


def _export(args) -> int:
    from ..export import export_all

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
        output(args, Path(args.out) / "packing.vtu", "-o")
    for flag, f in (("--gsd", args.gsd), ("--xyz", args.xyz), ("--dump", args.dump)):
        if f:
            output(args, f, flag)
    packing, res = read_and_analyze(args)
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
        from ..exchange import write_dump, write_gsd, write_xyz

        if args.dump:
            written["dump"] = write_dump(packing, args.dump)

        if args.gsd:
            written["gsd"] = write_gsd(packing, res, args.gsd)
        if args.xyz:
            written["xyz"] = write_xyz(packing, res, args.xyz)
    for name, path in written.items():
        print(f"{name:>10}  {path}")
    return 0


def add(cmd) -> None:
    """The analyze, export commands: their flags, beside the code they drive."""
    a = cmd("analyze", "packing fraction, contacts, contact types and order of a packing")
    add_source_args(a)
    a.add_argument("--l", type=int, nargs="+", default=[4, 6], help="Steinhardt degrees, 0..100")
    a.add_argument("--dr", type=float, default=0.025, help="shell width of g(r) and S2(r) (d)")
    a.add_argument(
        "--r-max", dest="r_max", type=float, help="range of g(r) and S2(r) (d); default: 5, or half the box if smaller"
    )
    a.add_argument("--json", help="also write the results to this JSON file; default: none")
    a.set_defaults(func=_analyze)

    e = cmd("export", "ParaView-ready VTU meshes of a packing and its analysis; GSD and extended XYZ files")
    add_source_args(e)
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
