"""How many particles fix pour places per batch: the largest deposition rate it can deliver.

    python bench/rate_limit.py --work runs/rate_limit [--json bench/rate_limit.json]

fix pour draws each particle's height as h = hi - u^2 H (u uniform: a stream uniform in time),
so a batch is densest at the region's top, and its attempts (100 per particle, pooled over the
batch) run out first there: the batch then stops short ("Fewer insertions than requested"). For
a batch of k particles the particle volume in the top 2 R_mol of the region, as a fraction of
that layer, is ``PourParams.top_fraction`` = rate / sqrt(g R_mol) for the rate the batch stands
for. This pours three batches (N = 3 k) for a ladder of top fractions at alpha 1, 1.4 and 2
(N 2000's box 10, region 30-40 d, default preset, seeds 1-5) and counts what each batch placed,
so the rate check (``sim.params.RATE_MAX``) is a measurement, not a guess.
"""

from __future__ import annotations

import argparse
import math
import statistics
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent))

from dimerbase.rundir import RunDirectory  # noqa: E402

ALPHAS = (1.0, 1.4, 2.0)
TOPS = (0.1, 0.15, 0.2, 0.25, 0.3, 0.35, 0.4, 0.5, 0.6)
SEEDS = (1, 2, 3, 4, 5)


def batch_counts(alpha: float, top: float, seed: int, work: Path) -> dict | None:
    """Pour three batches of the size whose top fraction is ``top``; what each placed (None: vol > 1).

    A finished run directory is reused (``sim.pour`` returns it), so a rerun only pours what is missing."""
    import sim
    from sim.log import insertion_counts
    from sim.params import PourParams

    probe = PourParams(alpha=alpha, n=2000, box=10.0, seed=seed, fraction="lammps", insert_fraction=0.01)
    lo, hi = probe.slab
    # top = k sqrt(2 R / H) V / (L^2 2 R)  ->  k
    r, h = probe.r_mol, hi - lo
    k = max(1, round(top * probe.box**2 * 2 * r / (math.sqrt(2 * r / h) * probe.particle_volume)))
    vol = (k + 0.5) * probe.bounding_volume / (probe.box**2 * h)
    if vol > 1:  # fix pour's vol is at most 1
        return None
    nfreq = probe.batch_steps
    p = PourParams(
        alpha=alpha,
        n=3 * k,
        box=10.0,
        seed=seed,
        fraction="lammps",
        insert_fraction=vol,
        slab_lo=lo,
        slab_hi=hi,
        max_steps=2 * nfreq + 1000,
        thermo_every=nfreq,
    )
    assert p.batch_size == k, (p.batch_size, k)
    out = work / f"a{alpha:g}-top{top:g}-s{seed}"
    sim.pour(p, out, progress=False)
    counts = [c for _, c in insertion_counts(RunDirectory(out).file(RunDirectory.LOG))]
    per_batch = [b - a for a, b in zip([0, *counts], counts)][:3]
    return {"k": k, "top_fraction": p.top_fraction, "rate": p.scheduled_rate, "placed": per_batch}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--work", type=Path, default=Path("runs/rate_limit"))
    ap.add_argument("--json", type=Path, default=None)
    a = ap.parse_args()
    rows = []
    for alpha in ALPHAS:
        for top in TOPS:
            res = [batch_counts(alpha, top, s, a.work) for s in SEEDS]
            if None in res:
                continue
            k = res[0]["k"]
            placed = [c / k for r in res for c in r["placed"]]
            row = {
                "alpha": alpha,
                "top_fraction": res[0]["top_fraction"],
                "rate": res[0]["rate"],
                "k": k,
                "placed_min": min(placed),
                "placed_median": statistics.median(placed),
                "short_batches": sum(c < k for r in res for c in r["placed"]),
                "batches": len(placed),
            }
            rows.append(row)
            print(
                f"alpha {alpha:g} top {row['top_fraction']:.3f} rate {row['rate']:.3f} k {k}: placed "
                f"median {row['placed_median']:.3f} min {row['placed_min']:.3f}, "
                f"{row['short_batches']}/{row['batches']} batches short",
                flush=True,
            )
    if a.json:
        from dimerbase.atomic import write_json

        write_json(a.json, {"rows": rows, "seeds": list(SEEDS), "n_box_region": [2000, 10.0, "30-40 d"]})


if __name__ == "__main__":
    main()
