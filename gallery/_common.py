"""Shared plumbing of the gallery scripts: arguments, pours on demand, image checks.

Each script is executable documentation: ``python gallery/NAME.py --out DIR``.
Without ``--run`` a script pours the small packing it needs into
``DIR/runs/`` (reused and resumed on the next call); ``--quick`` makes those
pours smaller still (what CI runs).
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

# (n, box) of the pours the gallery makes: full and --quick
SIZES = {"full": (300, 6.0), "quick": (200, 5.0)}  # quick: a pile tall enough for 2 d cuts at every alpha


def parse(description: str, runs: int = 1) -> argparse.Namespace:
    ap = argparse.ArgumentParser(description=description)
    ap.add_argument("--out", required=True, help="directory for the images")
    ap.add_argument("--run", nargs=runs, help="existing run director(y/ies) instead of pouring")
    ap.add_argument("--quick", action="store_true", help="small pours (CI)")
    args = ap.parse_args()
    args.out = Path(args.out)
    args.out.mkdir(parents=True, exist_ok=True)
    return args


def poured(args, alpha: float, seed: int = 1) -> Path:
    """A settled soft pour at ``alpha`` in ``out/runs`` (made once, then reused)."""
    import sim

    n, box = SIZES["quick" if args.quick else "full"]
    run = args.out / "runs" / f"a{alpha:g}-n{n}-s{seed}"
    sim.pour(
        sim.PourParams(alpha=alpha, n=n, box=box, seed=seed, preset="soft"),
        run,
        resume=True,
        progress=sys.stderr.isatty(),
    )
    return run


def analysed(run: Path, cut: float = 2.0):
    from dimerviz.analysis import analyze
    from dimerviz.readers import read_packing

    p = read_packing(run)
    return p, analyze(p, floor_cut=cut, top_cut=cut)


def check_image(path: Path) -> Path:
    """Refuse a blank or uniform image (what CI checks of every gallery picture)."""
    import matplotlib.image as mpimg

    img = mpimg.imread(path)[..., :3]
    if img.std() < 0.02 or len(np.unique(img.reshape(-1, 3).round(2), axis=0)) < 16:
        raise SystemExit(f"{path}: the image is blank or uniform")
    print(path)
    return path


def grid_figure(cells, rows, cols, path, **kw):
    """dimerviz.panels.image_grid, then the blank-image check."""
    from dimerviz.panels import image_grid

    return check_image(image_grid(cells, rows, cols, path, **kw))
