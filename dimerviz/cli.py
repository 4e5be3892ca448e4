"""``dimerviz`` command line: pour, analyze, export, render, study, view.

Errors in input print ``Error: ...`` and exit 1; ``--debug`` shows the traceback.
"""
from __future__ import annotations

import argparse
import sys

from .errors import DimervizError


def _pour(args) -> int:
    try:
        import sim
    except ImportError as e:  # dimerviz itself never needs LAMMPS
        raise DimervizError(f"`dimerviz pour` needs the sim package and LAMMPS ({e}); run `make demo` once") from None
    kw = dict(alpha=args.alpha, n=args.n, box=args.box, seed=args.seed, preset=args.preset,
              floor=args.floor, max_steps=args.max_steps, traj_every=args.traj_every)
    for k in ("kn", "gamma_n", "dt", "ke_threshold", "slab_lo", "slab_hi"):
        if getattr(args, k) is not None:
            kw[k] = getattr(args, k)
    try:
        params = sim.PourParams(**kw)
        meta = sim.pour(params, args.out, np=args.np, omp_threads=args.omp, resume=args.resume,
                        progress=not args.quiet)
    except sim.PourInputError as e:
        raise DimervizError(str(e)) from e
    except sim.PourError as e:
        raise DimervizError(str(e)) from e
    state = "settled" if meta["settled"] else "NOT settled (step limit)"
    print(f"pour alpha={params.alpha:g} n={params.n} box={params.box:g} seed={params.seed} "
          f"preset={params.preset}: {state} after {meta['steps']} steps, {meta['wall_seconds']:.1f} s, "
          f"KE/particle {meta['final_ke_per_particle']:.2e} mgd, max overlap {meta['max_overlap']:.2e} d "
          f"-> {args.out}")
    return 0


def _analyze(args) -> int:
    from .analysis import analyze
    from .readers import read_packing
    from .atomic import write_json

    packing = read_packing(args.source, alpha=args.alpha, timestep=args.timestep,
                           allow_low_precision=args.allow_low_precision)
    res = analyze(packing, floor_cut=args.floor_cut, top_cut=args.top_cut, ls=args.l, dr=args.dr,
                  r_max=args.r_max)
    d = res.to_dict()
    bo = res.bond_order
    rows = [("alpha", f"{res.alpha:g}"), ("dimers (bulk)", f"{res.n_dimers} ({res.n_bulk})"),
            ("phi_j", f"{res.phi_j:.4f}"), ("z", f"{res.z:.3f}"), ("z_c", f"{res.z_c:.3f}"),
            ("types 1-5", " ".join(f"{f:.3f}" for f in res.type_fractions)),
            ("double / cusp", f"{res.double_fraction:.4f} / {res.cusp_fraction:.4f}"),
            ("z adjusted", f"{res.z_adjusted:.3f}"),
            ("types adjusted", " ".join(f"{f:.3f}" for f in res.type_fractions_adjusted)),
            ("S / chi", f"{res.nematic.S:.4f} / {res.nematic.chi:.4f}"),
            *[(f"Q{l} / q{l}bar", f"{b.order:.4f} / {b.qbar_tilde_mean:.4f}") for l, b in bo.items()],
            ("rattlers", f"{res.n_rattlers}"),
            ("g(r), S2(r)", f"{len(res.radial.r)} shells of {d['inputs']['dr']:g} d to {d['inputs']['r_max']:g} d")]
    for k, v in rows:
        print(f"{k:>15}  {v}")
    if args.json:
        write_json(args.json, d)
        print(f"{'json':>15}  {args.json}")
    return 0


def _read_and_analyze(args):
    from .analysis import analyze
    from .readers import read_packing
    packing = read_packing(args.source, alpha=args.alpha, timestep=args.timestep,
                           allow_low_precision=args.allow_low_precision)
    return packing, analyze(packing, floor_cut=args.floor_cut, top_cut=args.top_cut)


def _export(args) -> int:
    from pathlib import Path
    from .export import export_all
    packing, res = _read_and_analyze(args)
    src = Path(args.source)
    written = export_all(packing, res, args.out, run_dir=src if src.is_dir() else None, progress=not args.quiet)
    for name, path in written.items():
        print(f"{name:>10}  {path}")
    return 0


def _render(args) -> int:
    from .render import Scene, render
    slab = None
    if args.slab:
        try:
            ax, lo, hi = args.slab.split(":")
            slab = (ax, float(lo), float(hi))
        except ValueError:
            raise DimervizError(f"--slab {args.slab!r}: expected AXIS:LO:HI, e.g. y:3:5") from None
    try:
        w, h = (int(v) for v in args.size.lower().split("x"))
    except ValueError:
        raise DimervizError(f"--size {args.size!r}: expected WIDTHxHEIGHT, e.g. 1920x1080") from None
    scene = Scene(show=tuple(args.show), color_by=args.color_by, slab=slab, camera=args.camera,
                  parallel=args.parallel, size=(w, h), spheres=args.spheres, resolution=args.resolution,
                  cull=not args.no_cull, zoom=args.zoom)  # checked before the (slower) analysis
    packing, res = _read_and_analyze(args)
    render(packing, res, args.out, scene=scene)
    print(f"image  {args.out}  ({w}x{h}, {', '.join(scene.show)})")
    return 0


def _study(args) -> int:
    from .study import StudySpec, run_study
    if args.config:
        spec = StudySpec.from_toml(args.config)
    else:
        if not args.alphas:
            raise DimervizError("give --alphas (e.g. 1,1.2,1.4) or a TOML study file with --config")
        try:
            alphas = [float(v) for v in args.alphas.split(",") if v.strip()]
        except ValueError:
            raise DimervizError(f"--alphas {args.alphas!r}: expected numbers separated by commas") from None
        pour = {"floor": args.floor} if args.floor else {}
        spec = StudySpec(alphas=alphas, seeds=args.seeds, n=args.n, box=args.box,
                         presets=tuple(args.preset.split(",")), floor_cut=args.floor_cut, top_cut=args.top_cut,
                         pour=pour)
    summary = run_study(spec, args.out, jobs=args.jobs, scheduler=args.scheduler, progress=not args.quiet)
    print(f"summary  {args.out}/summary.csv, {args.out}/summary.json ({len(summary['points'])} points)")
    print(f"report   {args.out}/report.html")
    return 0


def _view(args) -> int:
    packing, res = _read_and_analyze(args)
    from .viewer import PackingViewer
    viewer = PackingViewer(packing, res, save_dir=args.save_dir)
    print(f"dimerviz view: open http://{args.host}:{args.port}/ in a browser (Ctrl-C stops)", flush=True)
    try:
        viewer.start(host=args.host, port=args.port)
    except KeyboardInterrupt:
        pass
    print("dimerviz view: stopped", flush=True)
    return 0


def _add_source_args(a) -> None:
    a.add_argument("source", help="run directory, LAMMPS dump (plain or .gz) or data file")
    a.add_argument("--alpha", type=float, help="aspect ratio (default: inferred and checked)")
    a.add_argument("--timestep", type=int, help="dump frame (default: the last)")
    a.add_argument("--floor-cut", dest="floor_cut", type=float, default=5.0, help="bulk starts this far above the floor (d)")
    a.add_argument("--top-cut", dest="top_cut", type=float, default=5.0, help="bulk ends this far below the top (d)")
    a.add_argument("--allow-low-precision", dest="allow_low_precision", action="store_true",
                   help="accept coordinates that cannot resolve 1e-6 d overlaps")


def build_parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(prog="dimerviz", description=__doc__.splitlines()[0])
    ap.add_argument("--debug", action="store_true", help="show the full traceback on errors")
    sub = ap.add_subparsers(dest="command", required=True)

    p = sub.add_parser("pour", help="pour a packing with LAMMPS into a run directory")
    p.add_argument("--alpha", type=float, required=True, help="aspect ratio 1 + l/d in [1, 2]")
    p.add_argument("--n", type=int, required=True, help="number of particles")
    p.add_argument("--box", type=float, required=True, help="lateral box side L in d")
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--preset", default="default", choices=["soft", "default", "hard"])
    p.add_argument("--floor", default="rough", choices=["rough", "flat"])
    p.add_argument("--kn", type=float, help="override the preset's stiffness (mg/d)")
    p.add_argument("--gamma-n", dest="gamma_n", type=float, help="override the preset's damping")
    p.add_argument("--dt", type=float, help="override the preset's timestep (sqrt(d/g))")
    p.add_argument("--ke-threshold", dest="ke_threshold", type=float, help="settled below this KE/particle (mgd)")
    p.add_argument("--max-steps", dest="max_steps", type=int, default=3_000_000)
    p.add_argument("--slab-lo", dest="slab_lo", type=float, help="bottom of the insertion slab (d)")
    p.add_argument("--slab-hi", dest="slab_hi", type=float, help="top of the insertion slab (d)")
    p.add_argument("--traj-every", dest="traj_every", type=int, default=0, help="trajectory frame every K steps")
    p.add_argument("--np", type=int, default=1, help="MPI ranks (mpirun -np K lmp)")
    p.add_argument("--omp", type=int, default=1, help="OpenMP threads per rank")
    p.add_argument("--resume", action="store_true", help="continue an interrupted pour from its checkpoint")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.add_argument("--out", required=True, help="run directory")
    p.set_defaults(func=_pour)

    a = sub.add_parser("analyze", help="packing fraction, contacts, contact types and order of a packing")
    _add_source_args(a)
    a.add_argument("--l", type=int, nargs="+", default=[4, 6], help="Steinhardt degrees (default: 4 6)")
    a.add_argument("--dr", type=float, default=0.025, help="shell width of g(r) and S2(r) (d)")
    a.add_argument("--r-max", dest="r_max", type=float,
                   help="range of g(r) and S2(r) (d; default 5, or half the box if smaller)")
    a.add_argument("--json", help="write the results to this JSON file")
    a.set_defaults(func=_analyze)

    e = sub.add_parser("export", help="ParaView-ready VTU meshes of a packing and its analysis")
    _add_source_args(e)
    e.add_argument("-o", "--out", required=True, help="output directory")
    e.add_argument("--quiet", action="store_true", help="no progress bar")
    e.set_defaults(func=_export)

    r = sub.add_parser("render", help="render a packing off-screen to a PNG")
    _add_source_args(r)
    r.add_argument("-o", "--out", required=True, help="PNG file")
    r.add_argument("--show", nargs="+", default=["dimers"],
                   help="parts: dimers contacts cusps voronoi bulk floor (default: dimers)")
    r.add_argument("--color-by", dest="color_by", help="per-dimer field, e.g. angle_to_gravity, local_phi, q6bar, z_c")
    r.add_argument("--slab", help="keep dimers with AXIS:LO:HI, e.g. y:3:5 (z measured from the floor)")
    r.add_argument("--camera", default="iso", help="iso, front, side or top")
    r.add_argument("--parallel", action="store_true", help="orthographic projection")
    r.add_argument("--size", default="1920x1080", help="WIDTHxHEIGHT in pixels")
    r.add_argument("--spheres", default="impostor", choices=["impostor", "mesh"])
    r.add_argument("--resolution", type=int, help="mesh segments per sphere (default: from the pixel size)")
    r.add_argument("--no-cull", dest="no_cull", action="store_true", help="draw hidden spheres too")
    r.add_argument("--zoom", type=float, default=1.0)
    r.set_defaults(func=_render)

    st = sub.add_parser("study", help="pour and analyse a sweep over alpha and seeds, then aggregate")
    st.add_argument("--config", help="TOML file with the study's fields (alphas, seeds, n, box, presets, ...)")
    st.add_argument("--alphas", help="comma-separated aspect ratios, e.g. 1,1.05,1.1,1.2,1.4,2")
    st.add_argument("--seeds", type=int, default=3, help="seeds 1..N per alpha (default 3)")
    st.add_argument("--n", type=int, default=2000, help="dimers per pour")
    st.add_argument("--box", type=float, default=10.0, help="lateral box side (d)")
    st.add_argument("--preset", default="default", help="preset, or several: soft,default,hard")
    st.add_argument("--floor", choices=["rough", "flat"])
    st.add_argument("--floor-cut", dest="floor_cut", type=float, default=5.0)
    st.add_argument("--top-cut", dest="top_cut", type=float, default=5.0)
    st.add_argument("--jobs", type=int, default=2, help="concurrent pours on this machine (default 2)")
    st.add_argument("--scheduler", help="Dask scheduler address, e.g. tcp://10.0.0.5:8786 (default: local)")
    st.add_argument("--quiet", action="store_true")
    st.add_argument("--out", required=True, help="study directory")
    st.set_defaults(func=_study)

    vw = sub.add_parser("view", help="interactive 3D view in a web browser (rendered on this machine)")
    _add_source_args(vw)
    vw.add_argument("--host", default="127.0.0.1", help="address to bind (default loopback only)")
    vw.add_argument("--port", type=int, default=8080)
    vw.add_argument("--save-dir", dest="save_dir", default=".", help="where the Save PNG button writes")
    vw.set_defaults(func=_view)
    return ap


def main(argv=None) -> int:
    ap = build_parser()
    args = ap.parse_args(argv)
    try:
        return args.func(args)
    except (DimervizError, FileNotFoundError, PermissionError, IsADirectoryError) as e:
        if args.debug:
            raise
        print(f"Error: {e}", file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        print("Error: interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:  # `dimerviz analyze ... | head`: the reader left, not an error
        import os
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 0


if __name__ == "__main__":
    sys.exit(main())
