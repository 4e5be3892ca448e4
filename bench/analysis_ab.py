"""Two checkouts' whole analysis side by side: time and numbers (docs/performance.md, issue 31).

    python bench/analysis_ab.py OLD NEW RUN [--n 18000] [--rounds 3] [--out runs/bench/ab]

OLD and NEW are checkouts of this repository (``git worktree add /tmp/old COMMIT``), RUN a run
directory whose packing is tiled laterally to about ``--n`` dimers (``common.tiled``) and written as
a dump. Each round runs OLD, then NEW, each in its own process with that checkout first on the
path, timing in one process run what bench row 5 times (``analysis_rows._whole_analysis``): one
``cKDTree.query_pairs(1.0)`` of the spheres and ``read_packing`` + ``analyze(floor_cut=3,
top_cut=2)`` of the dump, medians of 5, and their ratio. Alternating the two checkouts is what
makes the ratio of their figures fair on a shared machine whose speed drifts. At the end: the
largest relative difference between the two analysis.json (timings left out) and the key it is at.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import subprocess
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent

# The child is self-contained: it imports only the checkout under test (bench/common.median_time would
# do its timing, but importing bench/common puts the checkout it lies in first on the path).
CHILD = r"""
import json, sys, time, warnings
import numpy as np
warnings.simplefilter("ignore")
from scipy.spatial import cKDTree
import dimerviz
from dimerviz.analysis import analyze
from dimerviz.readers import read_packing

path, out = sys.argv[1], sys.argv[2]
p = read_packing(path)
pos = p.sphere_positions
pts = np.column_stack([pos[:, :2], pos[:, 2] - pos[:, 2].min()])

def median(f, k=5):
    ts = []
    for _ in range(k):
        t = time.perf_counter(); r = f(); ts.append(time.perf_counter() - t)
    return float(np.median(ts)), r

tq, _ = median(lambda: cKDTree(pts, boxsize=[p.box[0], p.box[1], 1e4]).query_pairs(1.0, output_type="ndarray"))
ta, res = median(lambda: analyze(read_packing(path), floor_cut=3.0, top_cut=2.0))
with open(out, "w") as f:
    json.dump(res.to_dict(), f, default=float)
print(json.dumps({"code": dimerviz.__file__, "query_pairs_s": tq, "read_analyze_s": ta, "ratio": ta / tq,
                  "timings": res.timings}))
"""


def largest_difference(a, b, key: str = "") -> tuple[float, str]:
    """The largest relative difference between two analysis.json trees (timings left out)."""
    if isinstance(a, dict):
        pairs = [largest_difference(a[k], b.get(k), f"{key}.{k}") for k in a if "timings" not in k]
        return max(pairs, default=(0.0, ""))
    if isinstance(a, list):
        if not isinstance(b, list) or len(a) != len(b):
            return math.inf, key
        return max((largest_difference(u, v, key) for u, v in zip(a, b)), default=(0.0, ""))
    if isinstance(a, float) and isinstance(b, (int, float)):
        if math.isnan(a) or math.isnan(b):
            return (0.0, "") if math.isnan(a) and math.isnan(b) else (math.inf, key)
        d = abs(a - b) / abs(a) if a else abs(b)
        return d, (key if d else "")
    return (0.0, "") if a == b else (math.inf, key)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("old", type=Path)
    ap.add_argument("new", type=Path)
    ap.add_argument("run", type=Path)
    ap.add_argument("--n", type=int, default=18000)
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--out", type=Path, default=Path("runs/bench/ab"))
    args = ap.parse_args()
    for root in (args.old, args.new):
        if not (root / "dimerviz" / "__init__.py").exists():
            raise SystemExit(f"Error: {root} is not a checkout of dimerviz (no dimerviz/__init__.py)")
    sys.path.insert(0, str(HERE))
    from common import tiled

    from dimerviz.exchange import write_dump
    from dimerviz.readers import read_packing

    args.out.mkdir(parents=True, exist_ok=True)
    dump = args.out / f"tiled-{args.n}.dump"
    write_dump(tiled(read_packing(args.run), args.n), dump)
    child = args.out / "analysis_ab_child.py"
    child.write_text(CHILD)
    rows = []
    for k in range(args.rounds):
        for name, root in (("old", args.old), ("new", args.new)):
            env = {**os.environ, "PYTHONPATH": str(root.resolve())}
            js = args.out / f"{name}.json"
            # the child's script lies in --out, its working directory too: neither puts this checkout
            # ahead of PYTHONPATH on the child's path (``python -c`` would put the working directory first)
            r = subprocess.run([sys.executable, str(child), str(dump.resolve()), str(js.resolve())], env=env,
                               cwd=args.out, check=True, capture_output=True, text=True)  # fmt: skip
            row = {"round": k + 1, "checkout": name, **json.loads(r.stdout.strip().splitlines()[-1])}
            if not Path(row["code"]).resolve().is_relative_to(root.resolve()):
                raise SystemExit(f"Error: the {name} run imported {row['code']}, not {root}'s dimerviz")
            rows.append(row)
            t = {key: round(v, 3) for key, v in row["timings"].items()}
            print(f"round {k + 1} {name}: {row['ratio']:.1f}x ({row['read_analyze_s']:.3f} s over "
                  f"{row['query_pairs_s']:.4f} s) {t}", flush=True)  # fmt: skip
    d, key = largest_difference(*(json.loads((args.out / f"{n}.json").read_text()) for n in ("old", "new")))
    print(f"largest relative difference of the analysis.json: {d:.2g} at {key or '-'}")
    (args.out / "ab.json").write_text(json.dumps({"rows": rows, "largest_difference": [d, key]}, indent=1) + "\n")


if __name__ == "__main__":
    main()
