"""What every bench stage uses: timing by medians, peak memory, growth with N, packings tiled laterally."""

from __future__ import annotations

import statistics
import sys
import time
import tracemalloc
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent))


def median_time(fn, repeats=3):
    ts = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        ts.append(time.perf_counter() - t0)
    return statistics.median(ts), ts


def peak_mb(fn) -> float:
    """Peak memory allocated through Python and numpy while ``fn`` runs (MB); allocations inside C++
    libraries (voro++, LAMMPS, freud) are not seen."""
    tracemalloc.start()
    try:
        fn()
        return tracemalloc.get_traced_memory()[1] / 2**20
    finally:
        tracemalloc.stop()


def growth(out: dict) -> dict:
    """Growth exponent of every timing and memory figure: slope of log(figure) against log(N dimers),
    least squares over the sizes measured."""
    rows = [r for r in out.values()]
    if len(rows) < 2:
        return {}
    n = np.log([r["n_dimers"] for r in rows])
    keys = [k for k in rows[0] if (k.endswith("_s") or k.endswith("_MB")) and all(k in r for r in rows)]
    g = {"n_dimers": "growth exponent"}
    for k in keys:
        g[k] = float(np.polyfit(n, np.log([r[k] for r in rows]), 1)[0])
    return {"growth_exponent": g}


def tiled(p, n: int):
    """Packing ``p`` (unsplit dimers) tiled k x k laterally, k the whole number that brings it nearest
    ``n`` dimers: a larger packing built from a poured one, tile by tile (i outer, j inner)."""
    from dimerviz.packing import Packing

    k = max(1, int(round(np.sqrt(n / p.n))))
    i, j = np.divmod(np.arange(k * k), k)
    shift = np.column_stack([i * p.box[0], j * p.box[1], np.zeros(k * k)])
    whole = p.whole_spheres  # unsplit dimers at the boundary
    return Packing(
        spheres=(whole[None] + shift.reshape(-1, *[1] * (whole.ndim - 1), 3)).reshape(-1, *whole.shape[1:]),
        alpha=p.alpha,
        box=p.box * k,
        body_id=np.arange(1, p.n * k * k + 1),  # ids from 1: a dump reads body 0 as no body
        floor_spheres=(p.floor_spheres[None] + shift[:, None]).reshape(-1, 3),
        source="replicated",
    )


def write_between(path: Path, marks: tuple[str, str], text: str) -> None:
    """Replace what lies between the marker lines ``marks`` in ``path`` (a doc's generated table) by
    ``text``, atomically; an ``Error:`` naming the file and markers when either is missing or they
    are out of order."""
    from dimerbase.atomic import write_text

    old = path.read_text()
    i, j = old.find(marks[0]), old.find(marks[1])
    if not 0 <= i < j:
        raise SystemExit(f"Error: {path} has no {marks[0]} ... {marks[1]} markers")
    write_text(path, old[:i] + marks[0] + "\n" + text + "\n" + old[j:])
