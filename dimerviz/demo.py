"""``make demo``: pour the small embedded default packing, analyse it, export it, draw its gallery
and film the pour (``out/demo/pour.mp4``).

Default: 600 dimers at alpha = 1.4 in an 8 x 8 box, default preset (the paper's
Kn = 2e5 mg/d), the default (paper) protocol, seed 1. About a minute serial on 2 cores; every
stage is reused when its output exists (the pour resumes from its checkpoint).
"""

from __future__ import annotations

import argparse
import json
import shutil
import sys
from pathlib import Path
from typing import TYPE_CHECKING

from dimerbase.rundir import RunDirectory  # noqa: E402

if TYPE_CHECKING:
    from .analysis import PackingAnalysis
    from .packing import Packing

DEFAULT = dict(alpha=1.4, n=600, box=8.0, seed=1, preset="default", traj_every=2000)  # a frame every 2 sqrt(d/g)


def gallery(packing: Packing, res: PackingAnalysis, out: Path) -> list[Path]:
    """Images of one packing: overview, bulk slab, contact network, its Types 1-5, and the JSON plots."""
    from . import panels
    from .configurations import bulk_pairs_of_type, pose_pair, typical_pair
    from .render import render, render_pair
    from .scene import bulk_slab_view

    out.mkdir(parents=True, exist_ok=True)
    L = float(packing.box[0])
    render(packing, res, out / "packing.png", size=(1600, 1200), color_by="angle_to_gravity")
    render(packing, res, out / "bulk_slab.png", size=(1200, 1200), **bulk_slab_view(L))
    render(
        packing,
        res,
        out / "contacts_slab.png",
        size=(1200, 1200),
        show=("contacts",),
        slab=("y", L / 2 - 1.0, L / 2 + 1.0),
        camera="front",
        parallel=True,
        cull=False,
    )
    c = res.contacts
    cells = []
    for t in range(1, 6):
        k = typical_pair(packing, c, bulk_pairs_of_type(res, t))
        cells.append((None, f"no Type {t} pair") if k is None else (render_pair(pose_pair(packing, c, k)), f"Type {t}"))
    paths = [out / n for n in ("packing.png", "bulk_slab.png", "contacts_slab.png")]
    paths.append(
        panels.image_grid(
            cells,
            1,
            5,
            out / "contact_types.png",
            title=f"Typical neighbour pairs of each type, alpha = {packing.alpha:g}",
        )
    )
    d = res.to_dict()
    paths += [
        panels.structure_panels(d, out / "structure.png"),
        panels.qbar_scatter(d, out / "qbar_scatter.png"),
        panels.bond_angle_panels(d, out / "bond_angles.png"),
    ]
    return paths


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="python -m dimerviz.demo", description=__doc__.splitlines()[0])
    ap.add_argument("--out", default="out/demo")
    args = ap.parse_args(argv)
    out = Path(args.out)
    import sim

    params = sim.PourParams(**DEFAULT)
    run = out / "pour"
    old = RunDirectory(run).file(RunDirectory.PARAMS)
    if old.exists() and json.loads(old.read_text()) != params.to_dict():
        # the demo's own output from another dimerviz (e.g. the protocol before 2026-12-15): pour it anew
        print(f"{run} holds a pour of other parameters (an older demo); pouring the current default there")
        shutil.rmtree(run)
    meta = sim.pour(params, run, resume=run.exists())  # resume only what an earlier demo left
    print(
        f"pour: {'settled' if meta['settled'] else 'NOT settled'} after {meta['steps']} steps "
        f"in {meta['wall_seconds']:.1f} s ({meta['atom_steps_per_second']:.3g} atom-steps/s)"
    )
    print(f"run directory: {run}  (final.dump, bodies.dump, run.json, log.lammps)")
    from dimerbase.atomic import write_json

    from .analysis import analyze
    from .export import export_all
    from .readers import read_packing

    packing = read_packing(run)
    # the demo pile is ~9 d deep: a 3 d floor cut and 2 d top cut leave a bulk
    res = analyze(packing, floor_cut=3.0, top_cut=2.0)
    write_json(out / "analysis.json", res.to_dict())
    print(
        f"analysis: phi_j = {res.phi_j:.4f}, z = {res.z:.3f}, z_c = {res.z_c:.3f}, S = {res.nematic.S:.3f}, "
        f"Q6 = {res.bond_order[6].order:.3f} over {res.n_bulk} bulk dimers "
        f"(paper at alpha 1.4: phi_j ~ 0.707, z ~ 10.28) -> {out / 'analysis.json'}"
    )
    written = export_all(packing, res, out / "vtu", run_dir=run)
    print(f"export: {len(written)} ParaView files in {out / 'vtu'} ({', '.join(p.name for p in written.values())})")
    for p in gallery(packing, res, out / "gallery"):
        print(f"gallery: {p}")
    film = out / "pour.mp4"
    if not film.exists() or film.stat().st_mtime < RunDirectory(run).trajectory.stat().st_mtime:
        from .animate import animate

        r = animate(run, film, color_by="height", size=(720, 720), fps=15)
        print(f"film: {film} ({r['frames']} frames, {r['bytes'] / 1e6:.2f} MB, {r['seconds_per_frame']:.2f} s a frame)")
    else:
        print(f"film: {film} (kept: newer than the trajectory)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
