"""``make demo``: pour the small embedded default packing, then analyse it.

Default: 600 dimers at alpha = 1.4 in an 8 x 8 box, default preset (the paper's
Kn = 2e5 mg/d), rough floor, seed 1. About a minute serial on 2 cores.
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

DEFAULT = dict(alpha=1.4, n=600, box=8.0, seed=1, preset="default")


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="python -m dimerviz.demo", description=__doc__.splitlines()[0])
    ap.add_argument("--out", default="out/demo")
    args = ap.parse_args(argv)
    out = Path(args.out)
    import sim
    params = sim.PourParams(**DEFAULT)
    run = out / "pour"
    meta = sim.pour(params, run, resume=True)
    print(f"pour: {'settled' if meta['settled'] else 'NOT settled'} after {meta['steps']} steps "
          f"in {meta['wall_seconds']:.1f} s ({meta['atom_steps_per_second']:.3g} atom-steps/s)")
    print(f"run directory: {run}  (final.dump, bodies.dump, run.json, log.lammps)")
    from .analysis import analyze
    from .atomic import write_json
    from .readers import read_packing
    # the demo pile is ~9 d deep: a 3 d floor cut and 2 d top cut leave a bulk
    res = analyze(read_packing(run), floor_cut=3.0, top_cut=2.0)
    write_json(out / "analysis.json", res.to_dict())
    print(f"analysis: phi_j = {res.phi_j:.4f}, z = {res.z:.3f}, z_c = {res.z_c:.3f} over {res.n_bulk} bulk "
          f"dimers (paper at alpha 1.4: phi_j ~ 0.707, z ~ 10.28) -> {out / 'analysis.json'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
