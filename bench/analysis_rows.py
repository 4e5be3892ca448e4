"""Bench rows of the analysis: contacts, Voronoi and phi_j against their references (row 5) and the
order metrics (row 6)."""

from __future__ import annotations

import json
import os
import sys
import tempfile
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent))

from common import growth, median_time, peak_mb, tiled  # noqa: E402

ANALYSIS_SIZES = {"full": [2000, 18000, 72000], "quick": [2000, 15000], "smoke": [600]}


def bench_analysis(mode: str, run_dir: Path) -> dict:
    """Row 5a. Contacts and Voronoi on the demo pour tiled laterally, medians of 3, against
    cKDTree.query_pairs (the pair search alone), OVITO's and freud's Voronoi and LAMMPS' compute
    voronoi/atom; the differences are of the results (pair sets, volumes of exact cells); read +
    analyze of a dump against query_pairs. Peak memory: what Python and numpy allocate (tracemalloc;
    C++ inside voro++ is not seen), and the whole analysis' rise of the resident set in a fresh process
    (everything). The last row is the growth exponent of each figure with N."""
    from scipy.spatial import cKDTree

    from dimerviz.contacts import find_contacts, sphere_pairs
    from dimerviz.packing import bulk_mask
    from dimerviz.readers import read_packing
    from dimerviz.voronoi import voronoi_phi

    base = read_packing(run_dir)
    out = {}
    for target in ANALYSIS_SIZES[mode]:
        p = tiled(base, target)
        pos = p.sphere_positions
        z0 = pos[:, 2].min()
        pts = np.column_stack([pos[:, :2], pos[:, 2] - z0])

        def tree_pairs():
            return cKDTree(pts, boxsize=[p.box[0], p.box[1], 1e4]).query_pairs(1.0, output_type="ndarray")

        ref_pairs, _ = median_time(tree_pairs)
        t_cont, _ = median_time(lambda: find_contacts(p))
        bulk = bulk_mask(p, 3.0, 2.0)
        t_vor, _ = median_time(lambda: voronoi_phi(p, bulk), repeats=3)  # one thread, as OVITO's
        t_vor_all, _ = median_time(lambda: voronoi_phi(p, bulk, threads=os.cpu_count()), repeats=3)
        _, _, sphere_vol = voronoi_phi(p, bulk)
        row = {
            "n_dimers": p.n,
            "contacts_s": t_cont,
            "cKDTree_query_pairs_s": ref_pairs,
            "contacts_over_query_pairs": t_cont / ref_pairs,
            "voronoi_phi_s": t_vor,
            f"voronoi_phi_{os.cpu_count()}thr_s": t_vor_all,
            "contacts_peak_MB": peak_mb(lambda: find_contacts(p)),
            "voronoi_phi_peak_MB": peak_mb(lambda: voronoi_phi(p, bulk)),
        }
        # the same sub-task's result: the sphere pairs of different dimers within d (a set difference)
        ref = tree_pairs()
        sp = p.spheres_per_particle
        ref = {tuple(q) for q in ref[ref[:, 0] // sp != ref[:, 1] // sp]}
        ours = {tuple(q) for q in sphere_pairs(p)[0]}
        row["contact_pairs_not_in_both"] = len(ref ^ ours)
        row.update(_ovito_reference(p, t_vor, sphere_vol))  # ovito and freud: the test extra (pyproject.toml)
        row.update(_freud_voronoi_reference(p, {1: t_vor, os.cpu_count(): t_vor_all}, sphere_vol))
        if target <= 15000:
            row["max_rel_diff_vs_lammps_voronoi_atom"] = _lammps_voronoi_difference(p, bulk, sphere_vol)
        row.update(_whole_analysis(p, ref_pairs))
        out[f"n{p.n}"] = row
        print(json.dumps(row), flush=True)
    return {**out, **growth(out)}


def _whole_analysis(p, query_pairs_s: float) -> dict:
    """What `dimerviz analyze` does to a dump of ``p`` (read it, then every number), against query_pairs."""
    from dimerviz.analysis import analyze
    from dimerviz.exchange import write_dump
    from dimerviz.readers import read_packing

    with tempfile.TemporaryDirectory() as d:
        path = Path(d) / "packing.dump"
        write_dump(p, path)
        t_read, _ = median_time(lambda: read_packing(path))
        q = read_packing(path)
        t_an, _ = median_time(lambda: analyze(q, floor_cut=3.0, top_cut=2.0))  # the cuts of the rows above
        rss = _analysis_rss_mb(path)
    return {
        "read_dump_s": t_read,
        "analyze_s": t_an,
        "read_and_analyze_over_query_pairs": (t_read + t_an) / query_pairs_s,
        "analyze_rss_rise_MB": rss,
        "analyze_rss_rise_kB_per_dimer": rss * 1024 / p.n,
    }


# the peak resident set of this process' memory (VmHWM, Linux): ru_maxrss would not do, a child
# inherits its parent's peak at fork and keeps it through exec
RSS_CHILD = """
import re, sys, warnings
warnings.simplefilter("ignore")
from dimerviz.analysis import analyze
from dimerviz.readers import read_packing
def peak_kb():
    return int(re.search(r"VmHWM:\\s+(\\d+)", open("/proc/self/status").read()).group(1))
p = read_packing(sys.argv[1])
before = peak_kb()
analyze(p, floor_cut=3.0, top_cut=2.0)
print((peak_kb() - before) / 1024)
"""


def _analysis_rss_mb(path: Path) -> float:
    """How far the resident set's peak rises while ``analyze`` runs on the dump at ``path`` (MB), in a
    fresh process: everything, voro++'s C++ and every thread included (tracemalloc sees only Python's)."""
    import subprocess

    r = subprocess.run([sys.executable, "-c", RSS_CHILD, str(path)], capture_output=True, text=True, check=True,
                       cwd=HERE.parent)  # fmt: skip
    return float(r.stdout.strip().splitlines()[-1])


def _ovito_reference(p, t_vor, sphere_vol) -> dict:
    """OVITO's VoronoiAnalysisModifier (voro++ too) on the same generators: time, and the largest relative
    difference of the cells dimerviz counts as exact."""
    os.environ.setdefault("OVITO_THREAD_COUNT", "1")
    from ovito.data import DataCollection
    from ovito.modifiers import VoronoiAnalysisModifier
    from ovito.pipeline import Pipeline, StaticSource

    gens = np.vstack([p.sphere_positions, p.floor_spheres])
    dc = DataCollection()
    zlo, zhi = gens[:, 2].min() - 1, gens[:, 2].max() + 1
    cell = dc.create_cell([[p.box[0], 0, 0], [0, p.box[1], 0], [0, 0, zhi - zlo]], pbc=(True, True, False))
    cell[:, 3] = (0, 0, zlo)
    dc.create_particles(count=len(gens)).create_property("Position", data=gens)

    def run():
        pipe = Pipeline(source=StaticSource(data=dc))
        pipe.modifiers.append(VoronoiAnalysisModifier())
        return pipe.compute()

    t, _ = median_time(run)
    vol = np.asarray(run().particles["Atomic Volume"])[: len(sphere_vol)]
    ok = np.isfinite(sphere_vol)
    return {
        "ovito_voronoi_s": t,
        "voronoi_over_ovito": t_vor / t,
        "max_rel_diff_vs_ovito": float(np.max(np.abs(sphere_vol[ok] / vol[ok] - 1))),
    }


def _freud_box(p, pts):
    """freud's box and float32 points for packing ``p``'s points ``pts``: periodic in x, y as ours, and
    in z over the pile plus 6 d of empty space each side (freud has no open axis; the cells dimerviz
    counts exact are inside, where the two agree)."""
    import freud

    H = pts[:, 2].max() - pts[:, 2].min() + 12
    box = freud.box.Box(p.box[0], p.box[1], H)
    q = np.column_stack([np.mod(pts[:, :2], p.box), pts[:, 2] - pts[:, 2].min() + 6])
    return box, (q - [p.box[0] / 2, p.box[1] / 2, H / 2]).astype(np.float32)


def _freud_voronoi_reference(p, t_vor: dict, sphere_vol) -> dict:
    """freud's Voronoi (voro++ under TBB, float32 positions) on the same generators, 1 thread and all
    threads: times, and the largest relative difference of the cells dimerviz counts as exact."""
    import freud

    gens = np.vstack([p.sphere_positions, p.floor_spheres])
    box, pts = _freud_box(p, gens)
    vor = freud.locality.Voronoi()
    out = {}
    for threads in (1, os.cpu_count()):
        freud.parallel.set_num_threads(threads)
        t, _ = median_time(lambda: vor.compute((box, pts)))
        out[f"freud_voronoi_{threads}thr_s"] = t
        out[f"voronoi_over_freud_{threads}thr"] = t_vor[threads] / t  # dimerviz on as many threads
    freud.parallel.set_num_threads(1)
    vol = np.asarray(vor.compute((box, pts)).volumes)[: len(sphere_vol)]
    ok = np.isfinite(sphere_vol)
    out["max_rel_diff_vs_freud_voronoi"] = float(np.max(np.abs(sphere_vol[ok] / vol[ok] - 1)))
    return out


def _lammps_voronoi_difference(p, bulk, sphere_vol) -> float:
    """Largest relative difference of bulk sphere cells against LAMMPS' compute voronoi/atom."""
    from sim.reference import lammps_voronoi_volumes

    gens = np.vstack([p.sphere_positions, p.floor_spheres])
    ref = lammps_voronoi_volumes(gens, p.box, gens[:, 2].min() - 1, gens[:, 2].max() + 5)
    m = np.repeat(bulk, p.spheres_per_particle)
    ref = ref[: len(sphere_vol)]
    return float(np.max(np.abs(sphere_vol[m] / ref[m] - 1)))


def bench_order(mode: str, run_dir: Path) -> dict:
    """Row 5b. The whole order analysis (S, chi, Steinhardt + Eslami l = 4, 6, g(r) and S2(r), bond
    angles), medians of 3, against freud (float32, 1 thread and all) on the sub-tasks it also does: RDF
    pair counts per shell, Steinhardt q4, q6 on dimerviz's bond list, the nematic tensor. The last row
    is the growth exponent of each figure with N."""
    from dimerviz import order
    from dimerviz.contacts import find_contacts, neighbour_bonds
    from dimerviz.order import bond_angle_pdfs
    from dimerviz.packing import bulk_mask
    from dimerviz.readers import read_packing
    from dimerviz.voronoi import voronoi_phi

    base = read_packing(run_dir)
    out = {}
    for target in ANALYSIS_SIZES[mode]:
        p = tiled(base, target)
        bulk = bulk_mask(p, 3.0, 2.0)
        W, _, _ = voronoi_phi(p, bulk)
        c = find_contacts(p)
        rho = bulk.sum() / W[bulk].sum()
        axes, centres = p.axes, p.centres

        def nematic():
            return order.nematic_order(axes[bulk])

        def steinhardt():
            i, j, b, _ = neighbour_bonds(p, c)
            return [order.bond_order(l, i, j, b, p.n, select=bulk) for l in (4, 6)]

        r_max = min(5.0, 0.45 * float(p.box.min()))  # freud needs r_max < L/2

        def radial():
            return order.radial_profiles(centres, p.box, bulk, rho, axes=axes, r_max=r_max)

        def g_only():
            return order.radial_profiles(centres, p.box, bulk, rho, r_max=r_max)

        def angles():
            i, j, b, t = neighbour_bonds(p, c)
            return bond_angle_pdfs(p.axes, bulk, i, b, t)

        def whole():
            nematic(), steinhardt(), radial(), angles()

        row = {"n_dimers": p.n, "n_bulk": int(bulk.sum())}
        stages = (
            ("nematic", nematic),
            ("steinhardt_eslami_l4_l6", steinhardt),
            ("g_and_S2", radial),
            ("g_only", g_only),
            ("bond_angles", angles),
            ("order_total", whole),
        )
        for name, fn in stages:
            row[f"{name}_s"], _ = median_time(fn)
        for name, fn in stages:
            row[f"{name}_peak_MB"] = peak_mb(fn)
        q = [bo.particle_order for bo in steinhardt()]  # dimerviz's own q4, q6, compared with freud's
        row.update(_freud_order_reference(p, bulk, c, r_max, g_only().counts, q))
        row["g_only_over_freud_rdf"] = row["g_only_s"] / row["freud_rdf_s"]
        row["steinhardt_q_only_over_freud"] = row["steinhardt_q_only_s"] / row["freud_steinhardt_l4_l6_s"]
        out[f"n{p.n}"] = row
        print(json.dumps(row), flush=True)
    return {**out, **growth(out)}


def _freud_order_reference(p, bulk, c, r_max, counts, q) -> dict:
    """freud (1 thread, float32) on the sub-tasks it shares with dimerviz: the RDF's pair counts per shell
    and Steinhardt q4, q6 on dimerviz's own bond list; times, and the largest differences from dimerviz's
    results (``counts``: its shell pair counts; ``q``: its per-particle q4, q6 from `order.bond_order`)."""
    import freud
    import scipy.sparse as sp

    from dimerviz import order
    from dimerviz.contacts import neighbour_bonds

    freud.parallel.set_num_threads(1)
    box, pts = _freud_box(p, p.centres)
    qp = pts[bulk]
    rdf = freud.density.RDF(bins=len(counts), r_max=r_max)
    i, j, b, _ = neighbour_bonds(p, c)
    o = np.argsort(i, kind="stable")
    nl = freud.locality.NeighborList.from_arrays(p.n, p.n, i[o], j[o], b[o].astype(np.float32))
    sts = [freud.order.Steinhardt(l) for l in (4, 6)]

    def q_only():  # our Steinhardt alone (no Eslami), on the same bonds, for a like-for-like time ratio
        deg = np.bincount(i, minlength=p.n)
        m = sp.csr_matrix((1.0 / deg[i], (i, np.arange(len(i)))), shape=(p.n, len(i)))
        for l in (4, 6):
            np.sqrt(4 * np.pi / (2 * l + 1) * (np.abs(m @ order.spherical_harmonics(l, b)) ** 2) @ order.m_weights(l))

    t_q, _ = median_time(q_only)
    # Lechner-Dellago averaged q_l: freud's average=True; dimerviz computes Eslami's qbar-tilde instead
    # (the paper's), so this row is a time only
    avg = [freud.order.Steinhardt(l, average=True) for l in (4, 6)]
    u = p.axes[bulk]
    nem = freud.order.Nematic()
    threads = {}
    for k in (1, os.cpu_count()):
        freud.parallel.set_num_threads(k)
        threads[f"freud_rdf_{k}thr_s"], _ = median_time(
            lambda: rdf.compute((box, pts), query_points=qp, neighbors={"r_max": r_max}, reset=True)
        )
        threads[f"freud_steinhardt_l4_l6_{k}thr_s"], _ = median_time(
            lambda: [st.compute((box, pts), neighbors=nl) for st in sts]
        )
        threads[f"freud_steinhardt_averaged_l4_l6_{k}thr_s"], _ = median_time(
            lambda: [st.compute((box, pts), neighbors=nl) for st in avg]
        )
        threads[f"freud_nematic_{k}thr_s"], _ = median_time(lambda: nem.compute(u.astype(np.float32)))
    freud.parallel.set_num_threads(1)  # the results compared: of one thread
    nem.compute(u.astype(np.float32))
    rdf.compute((box, pts), query_points=qp, neighbors={"r_max": r_max}, reset=True)
    # with query points apart from points, freud counts each query point's self pair (r = 0) in the first
    # shell; dimerviz leaves it out
    fc = np.asarray(rdf.bin_counts, float)
    fc[0] -= len(qp)
    has = np.isfinite(q[0])  # rattlers (no bonds) are NaN in dimerviz
    dq = max(float(np.max(np.abs(ql[has] - np.asarray(st.compute((box, pts), neighbors=nl).particle_order)[has])))
             for ql, st in zip(q, sts))  # fmt: skip
    threads["max_abs_diff_nematic_tensor_vs_freud"] = float(
        np.max(np.abs(order.nematic_order(u).Q - np.asarray(nem.nematic_tensor)))
    )
    return {
        **threads,
        "freud_rdf_s": threads["freud_rdf_1thr_s"],
        "freud_steinhardt_l4_l6_s": threads["freud_steinhardt_l4_l6_1thr_s"],
        "steinhardt_q_only_s": t_q,
        "max_abs_diff_q4_q6_vs_freud": dq,
        "shell_counts_moved_vs_freud": int(np.abs(counts - fc).sum() / 2),
        "shell_pairs_total": int(counts.sum()),
    }
