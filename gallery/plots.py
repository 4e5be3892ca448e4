"""Plots from an analysis JSON: P(z), P(z_c), g(r), S2(r); the (qbar-tilde_4, qbar-tilde_6) scatter
with the liquid reference; bond-angle PDFs overall and per contact type.

    python gallery/plots.py --out out/gallery [--json ANALYSIS.json | --run RUN] [--quick]
"""

import argparse
import json
import sys
from pathlib import Path

import _common

from dimerviz import panels


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", required=True)
    ap.add_argument("--json", help="analysis JSON from `dimerviz analyze --json`")
    ap.add_argument("--run", help="run directory to analyse instead")
    ap.add_argument("--quick", action="store_true")
    args = ap.parse_args()
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    if args.json:
        d = json.loads(Path(args.json).read_text())
    else:
        args.out = out
        run = Path(args.run) if args.run else _common.poured(args, 1.4)
        d = _common.analysed(run)[1].to_dict()
    for fn, name in (
        (panels.structure_panels, "structure.png"),
        (panels.qbar_scatter, "qbar_scatter.png"),
        (panels.bond_angle_panels, "bond_angles.png"),
    ):
        _common.check_image(fn(d, out / name))
    return 0


if __name__ == "__main__":
    sys.exit(main())
