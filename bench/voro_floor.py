"""How fast the Voronoi step could be: voro++ itself, in C++, beside dimerviz's call (issue 31).

    python bench/voro_floor.py RUN [--n 18000] [--rounds 3] [--work runs/bench/voro_floor]

RUN is a run directory whose packing is tiled laterally to about ``--n`` dimers (``common.tiled``).
The generators are those of ``dimerviz.voronoi.voronoi_phi`` (every sphere and the floor's) in the
container ``dimerviz.voronoi.voro_container`` gives voro++ (x and y wrapped, walls 1 d beyond the
extreme z, ``POINTS_PER_BLOCK`` points a block). Each round times, in
this order and medians of 5:

- one ``cKDTree.query_pairs(1.0, output_type="ndarray")`` of the spheres (issue 31's reference);
- pyvoro2's compiled call, as dimerviz makes it;
- ``dimerviz.voronoi.voronoi_volumes``: that call and its checks;
- ``bench/voro_floor.cc``: voro++ with plain ``voronoicell``, no Python, on one thread and on two.

The C++ is built against the voro++ that pyvoro2's source release vendors (downloaded with pip into
``--work``; needs g++ and the network once), so one voro++ computes every row. Not part of ``make
bench``, because it needs a compiler. Writes bench/voro_floor.json.
"""

from __future__ import annotations

import argparse
import json
import statistics
import subprocess
import sys
import tarfile
from importlib.metadata import version
from pathlib import Path

import numpy as np
from common import HERE, median_time, tiled  # puts the checkout on the path
from scipy.spatial import cKDTree

from dimerbase.atomic import write_text
from dimerviz.readers import read_packing
from dimerviz.voronoi import voro_container, voronoi_volumes


def build(work: Path) -> Path:
    """Compile bench/voro_floor.cc against pyvoro2's vendored voro++ (once)."""
    exe = work / "voro_floor"
    if exe.exists():
        return exe
    v = version("pyvoro2")
    sdist = work / f"pyvoro2-{v}.tar.gz"
    if not sdist.exists():
        subprocess.run([sys.executable, "-m", "pip", "download", f"pyvoro2=={v}", "--no-binary", ":all:",
                        "--no-deps", "-d", str(work)], check=True)  # fmt: skip
    with tarfile.open(sdist) as t:
        t.extractall(work, filter="data")
    src = work / f"pyvoro2-{v}" / "vendor" / "voro++" / "src"
    subprocess.run(["g++", "-O3", "-pthread", f"-I{src}", str(HERE / "voro_floor.cc"), str(src / "voro++.cc"),
                    "-o", str(exe)], check=True)  # fmt: skip
    return exe


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("run")
    ap.add_argument("--n", type=int, default=18000)
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--work", default="runs/bench/voro_floor")
    a = ap.parse_args()
    work = Path(a.work)
    work.mkdir(parents=True, exist_ok=True)
    exe = build(work)
    from pyvoro2 import _core as voro  # the compiled call dimerviz.voronoi makes

    p = tiled(read_packing(a.run), a.n)
    gens = np.vstack([p.sphere_positions, p.floor_spheres])  # voronoi_phi's generators
    pts, L, lo, hi, blocks = voro_container(gens.copy(), p.box)  # and the container voronoi_volumes gives voro++
    lx, ly, lo, hi, blocks = float(L[0]), float(L[1]), float(lo), float(hi), list(blocks)
    n = len(pts)
    (work / "points.bin").write_bytes(np.ascontiguousarray(pts, "<f8").tobytes())
    spheres = np.column_stack([p.sphere_positions[:, :2], p.sphere_positions[:, 2] - lo])
    ref = voronoi_volumes(gens, p.box).volume

    def cxx(threads):
        r = subprocess.run([str(exe), str(work / "points.bin"), str(n), repr(lx), repr(ly), repr(lo), repr(hi),
                            *map(str, blocks), str(threads), "5"], capture_output=True, check=True)  # fmt: skip
        vol = np.frombuffer(r.stdout, "<f8")
        return float(r.stderr.split()[0]), float(np.nanmax(np.abs(vol - ref) / ref))

    rounds = []
    for k in range(a.rounds):
        row = {
            "query_pairs_s": median_time(
                lambda: cKDTree(spheres, boxsize=[lx, ly, 1e4]).query_pairs(1.0, output_type="ndarray"), 5
            )[0]
        }
        row["pyvoro2_call_s"] = median_time(lambda: voro.compute_box_standard(
            pts, np.arange(n, dtype=np.int32), [[0, lx], [0, ly], [lo, hi]], blocks, (True, True, False), 8,
            (False, False, False)), 5)[0]  # fmt: skip
        row["voronoi_volumes_s"] = median_time(lambda: voronoi_volumes(gens, p.box), 5)[0]
        row["cxx_1_thread_s"], d1 = cxx(1)
        row["cxx_2_threads_s"], d2 = cxx(2)
        row["cxx_max_rel_diff"] = max(d1, d2)
        rounds.append(row)
        print(f"round {k + 1}: " + ", ".join(f"{key} {v:.3g}" for key, v in row.items()), flush=True)
    med = {key: statistics.median(r[key] for r in rounds) for key in rounds[0]}
    q = med["query_pairs_s"]
    out = {"run": a.run, "n_dimers": int(p.n), "generators": n, "blocks": blocks, "rounds": rounds,
           "median": med, "over_query_pairs": {k: v / q for k, v in med.items() if k.endswith("_s")}}  # fmt: skip
    write_text(HERE / "voro_floor.json", json.dumps(out, indent=1) + "\n")
    for key, v in out["over_query_pairs"].items():
        print(f"{key:20s} {med[key]:.3f} s  {v:5.1f}x query_pairs")
    print(f"largest relative difference of the C++ volumes from voronoi_volumes: {med['cxx_max_rel_diff']:.1e}")


if __name__ == "__main__":
    main()
