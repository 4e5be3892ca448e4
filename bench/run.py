"""Benchmarks (not tests): pour cost and analysis cost against public references.

    python bench/run.py [--quick] [--only pour|analysis]

Writes bench/results.json and bench/REPORT.md. Every timing is the median of
repeats measured in this run; comparisons are ratios to a reference measured
side by side, since this machine is shared and noisy.
"""
from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time
import tracemalloc
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent))
from dimerviz.atomic import write_json, write_text  # noqa: E402


def median_time(fn, repeats=3):
    ts = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        ts.append(time.perf_counter() - t0)
    return statistics.median(ts), ts


def bench_pour(quick: bool, sizes=None) -> dict:
    import sim
    from sim import lammps_env
    from sim.driver import write_run_directory
    out = {}
    sizes = sizes or ([500] if quick else [500, 2000])
    for n in sizes:
        box = 10.0 if n >= 2000 else 8.0
        params = sim.PourParams(alpha=1.4, n=n, box=box, seed=1, preset="default")
        with tempfile.TemporaryDirectory() as d:
            t0 = time.perf_counter()
            meta = sim.pour(params, Path(d) / "drv", progress=False)
            t_drv = time.perf_counter() - t0
            write_run_directory(params, Path(d) / "raw")
            t0 = time.perf_counter()
            subprocess.run(lammps_env.lmp_command() + ["-in", "in.pour", "-log", "none", "-screen", "none"],
                           cwd=Path(d) / "raw", env=lammps_env.subprocess_env(), check=True)
            t_raw = time.perf_counter() - t0
            row = {"n": n, "preset": params.preset, "steps": meta["steps"], "settled": meta["settled"],
                   "driver_wall_s": t_drv, "lmp_in_wall_s": t_raw, "driver_overhead": t_drv / t_raw - 1,
                   "atom_steps_per_second": meta["atom_steps_per_second"]}
            if n >= 500:
                t0 = time.perf_counter()
                sim.pour(params, Path(d) / "np2", np=2, progress=False)
                row["np2_wall_s"] = time.perf_counter() - t0
                row["np2_speedup"] = t_drv / row["np2_wall_s"]
        out[f"n{n}"] = row
        print(json.dumps(row), flush=True)
    return out


def _replicate(p, k):
    """Tile a packing k x k laterally (a larger packing built from a poured one)."""
    from dimerviz.packing import Packing, minimum_image
    whole = p.spheres.copy()
    whole[:, 1] = whole[:, 0] + minimum_image(whole[:, 1] - whole[:, 0], p.box)  # unsplit dimers at the boundary
    sp, fl = [], []
    for i in range(k):
        for j in range(k):
            sh = np.array([i * p.box[0], j * p.box[1], 0.0])
            sp.append(whole + sh)
            fl.append(p.floor_spheres + sh)
    return Packing(spheres=np.concatenate(sp), alpha=p.alpha, box=p.box * k,
                   body_id=np.arange(p.n * k * k), floor_spheres=np.concatenate(fl), source="replicated")


def bench_analysis(quick: bool, run_dir: Path) -> dict:
    from scipy.spatial import cKDTree
    from dimerviz.analysis import bulk_mask, voronoi_phi
    from dimerviz.contacts import find_contacts
    from dimerviz.readers import read_packing
    base = read_packing(run_dir)
    out = {}
    targets = [2000, 15000] if quick else [2000, 15000, 60000]
    for target in targets:
        k = max(1, int(round(np.sqrt(target / base.n))))
        p = _replicate(base, k)
        pos = p.sphere_positions
        z0 = pos[:, 2].min()
        pts = np.column_stack([pos[:, :2], pos[:, 2] - z0])
        ref_pairs, _ = median_time(lambda: cKDTree(pts, boxsize=[p.box[0], p.box[1], 1e4]).query_pairs(1.0, output_type="ndarray"))
        t_cont, _ = median_time(lambda: find_contacts(p))
        bulk = bulk_mask(p, 3.0, 2.0)
        t_vor, _ = median_time(lambda: voronoi_phi(p, bulk), repeats=3)
        _, _, sphere_vol = voronoi_phi(p, bulk)
        tracemalloc.start()
        voronoi_phi(p, bulk)
        find_contacts(p)
        peak = tracemalloc.get_traced_memory()[1]
        tracemalloc.stop()
        row = {"n_dimers": p.n, "contacts_s": t_cont, "cKDTree_query_pairs_s": ref_pairs,
               "contacts_over_query_pairs": t_cont / ref_pairs, "voronoi_phi_s": t_vor,
               "peak_python_alloc_MB": peak / 2**20}
        try:
            row.update(_ovito_reference(p, t_vor))
        except ImportError:
            pass
        if target <= 15000:
            row["max_rel_diff_vs_lammps_voronoi_atom"] = _lammps_voronoi_difference(p, bulk, sphere_vol)
        out[f"n{p.n}"] = row
        print(json.dumps(row), flush=True)
    return out


def _ovito_reference(p, t_vor) -> dict:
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
    return {"ovito_voronoi_s": t, "voronoi_over_ovito": t_vor / t}


def bench_order(quick: bool, run_dir: Path) -> dict:
    """The whole order analysis (S, chi, Steinhardt + Eslami l = 4, 6, g(r) and S2(r), bond angles)
    against freud single-threaded on the sub-tasks freud also does (RDF; Steinhardt on a given list)."""
    from dimerviz import order
    from dimerviz.analysis import bond_angle_pdfs, bulk_mask, neighbour_bonds, voronoi_phi
    from dimerviz.contacts import find_contacts
    from dimerviz.readers import read_packing
    base = read_packing(run_dir)
    out = {}
    for target in ([2000, 15000] if quick else [2000, 15000, 60000]):
        k = max(1, int(round(np.sqrt(target / base.n))))
        p = _replicate(base, k)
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

        def radial():
            return order.radial_profiles(centres, p.box, bulk, rho, axes=axes)

        def g_only():
            return order.radial_profiles(centres, p.box, bulk, rho)

        def angles():
            i, j, b, t = neighbour_bonds(p, c)
            return bond_angle_pdfs(p, bulk, i, b, t)

        def whole():
            nematic(), steinhardt(), radial(), angles()
        row = {"n_dimers": p.n, "n_bulk": int(bulk.sum())}
        for name, fn in (("nematic", nematic), ("steinhardt_eslami_l4_l6", steinhardt), ("g_and_S2", radial),
                         ("g_only", g_only), ("bond_angles", angles), ("order_total", whole)):
            row[f"{name}_s"], _ = median_time(fn)
        tracemalloc.start()
        whole()
        row["order_peak_python_alloc_MB"] = tracemalloc.get_traced_memory()[1] / 2**20
        tracemalloc.stop()
        try:
            row.update(_freud_order_reference(p, bulk, c))
            row["g_only_over_freud_rdf"] = row["g_only_s"] / row["freud_rdf_s"]
            row["steinhardt_q_only_over_freud"] = row["steinhardt_q_only_s"] / row["freud_steinhardt_l4_l6_s"]
        except ImportError:
            pass
        out[f"n{p.n}"] = row
        print(json.dumps(row), flush=True)
    return out


def bench_render(quick: bool, run_dir: Path) -> dict:
    """A whole-packing view at 1920x1080: each drawing choice, its time and its foreground PSNR against
    48x48 glyphs (unculled), anti-aliased by SSAA (the best image) and by pyvista's default MSAA."""
    from dimerviz.readers import read_packing
    from dimerviz.render import psnr, render
    base = read_packing(run_dir)
    target = 2000 if quick else 15000
    k = max(1, int(round(np.sqrt(target / base.n))))
    p = _replicate(base, k)
    size = (1920, 1080)
    render(base, size=(320, 200))  # EGL start-up, not charged to any choice
    t0 = time.perf_counter()
    ref_ssaa = render(p, size=size, spheres="mesh", resolution=48, cull=False, anti_aliasing="ssaa")
    t_ref_ssaa = time.perf_counter() - t0
    t0 = time.perf_counter()
    ref_msaa = render(p, size=size, spheres="mesh", resolution=48, cull=False, anti_aliasing="msaa")
    t_ref_msaa = time.perf_counter() - t0
    choices = {"glyph16_plain": dict(spheres="mesh", resolution=16, cull=False, anti_aliasing="msaa"),
               "glyph_lod": dict(spheres="mesh", cull=False),
               "glyph_lod_culled": dict(spheres="mesh", cull=True),
               "impostor": dict(spheres="impostor", cull=False),
               "impostor_culled": dict(spheres="impostor", cull=True)}
    rows = {"reference_glyph48_ssaa": {"seconds": t_ref_ssaa}, "reference_glyph48_msaa": {"seconds": t_ref_msaa}}
    for name, kw in choices.items():
        img = render(p, size=size, **kw)
        t, _ = median_time(lambda: render(p, size=size, **kw), repeats=1 if name == "glyph16_plain" else 3)
        rows[name] = {"seconds": t, "psnr_vs_glyph48_ssaa_dB": psnr(img, ref_ssaa),
                      "psnr_vs_glyph48_msaa_dB": psnr(img, ref_msaa)}
    base_t = rows["glyph16_plain"]["seconds"]
    for r in rows.values():
        r["time_over_glyph16_plain"] = r["seconds"] / base_t
    out = {f"{k}_n{p.n}": {"n_dimers": p.n, "choice": k, **v} for k, v in rows.items()}
    for r in out.values():
        print(json.dumps(r), flush=True)
    return out


def _freud_order_reference(p, bulk, c) -> dict:
    import freud
    from dimerviz import order
    from dimerviz.analysis import neighbour_bonds
    freud.parallel.set_num_threads(1)
    cen = p.centres
    H = cen[:, 2].max() - cen[:, 2].min() + 12
    box = freud.box.Box(p.box[0], p.box[1], H)
    pts = (np.column_stack([np.mod(cen[:, :2], p.box), cen[:, 2] - cen[:, 2].min() + 6])
           - [p.box[0] / 2, p.box[1] / 2, H / 2]).astype(np.float32)
    qp = pts[bulk]
    rdf = freud.density.RDF(bins=200, r_max=5.0)
    t_rdf, _ = median_time(lambda: rdf.compute((box, pts), query_points=qp, neighbors={"r_max": 5.0}))
    i, j, b, _ = neighbour_bonds(p, c)
    o = np.argsort(i, kind="stable")
    nl = freud.locality.NeighborList.from_arrays(p.n, p.n, i[o], j[o], b[o].astype(np.float32))
    sts = [freud.order.Steinhardt(l) for l in (4, 6)]
    t_st, _ = median_time(lambda: [st.compute((box, pts), neighbors=nl) for st in sts])
    # our Steinhardt alone (no Eslami), on the same bonds, for a like-for-like ratio
    import scipy.sparse as sp
    def q_only():
        deg = np.bincount(i, minlength=p.n)
        m = sp.csr_matrix((1.0 / deg[i], (i, np.arange(len(i)))), shape=(p.n, len(i)))
        for l in (4, 6):
            qlm = m @ order.spherical_harmonics(l, b)
            np.sqrt(4 * np.pi / (2 * l + 1) * (np.abs(qlm) ** 2) @ order._m_weights(l))
    t_q, _ = median_time(q_only)
    return {"freud_rdf_s": t_rdf, "freud_steinhardt_l4_l6_s": t_st, "steinhardt_q_only_s": t_q}


def _lammps_voronoi_difference(p, bulk, sphere_vol) -> float:
    """Largest relative difference of bulk sphere cells against LAMMPS' compute voronoi/atom."""
    from sim import lammps_env
    lammps = lammps_env.import_lammps()
    gens = np.vstack([p.sphere_positions, p.floor_spheres])
    zlo, zhi = gens[:, 2].min() - 1, gens[:, 2].max() + 5
    lmp = lammps(cmdargs=["-log", "none", "-screen", "none", "-nocite"])
    lmp.commands_string(f"""units lj
atom_style atomic
boundary p p f
region box block 0 {float(p.box[0])!r} 0 {float(p.box[1])!r} {float(zlo)!r} {float(zhi)!r}
create_box 1 box
mass 1 1.0
comm_modify cutoff 3.0""")
    lmp.create_atoms(len(gens), list(range(1, len(gens) + 1)), [1] * len(gens), gens.ravel().tolist())
    lmp.commands_string("compute v all voronoi/atom\nrun 0")
    ids = lmp.numpy.extract_atom("id")[: len(gens)].copy()
    vol = lmp.numpy.extract_compute("v", 1, 2)[: len(gens), 0].copy()
    lmp.close()
    ref = np.empty(len(gens))
    ref[ids - 1] = vol
    m = np.repeat(bulk, p.spheres_per_particle)
    ref = ref[: len(sphere_vol)]
    return float(np.max(np.abs(sphere_vol[m] / ref[m] - 1)))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--only", choices=["pour", "analysis", "order", "render"])
    ap.add_argument("--run", default="out/demo/pour", help="poured run to analyse/replicate")
    ap.add_argument("--pour-sizes", type=lambda s: [int(v) for v in s.split(",")], help="e.g. 500,2000")
    args = ap.parse_args()
    # stages not run this time keep their last figures (each row says when it was measured)
    old = HERE / "results.json"
    res = json.loads(old.read_text()) if old.exists() else {}
    today = time.strftime("%Y-%m-%d")
    if args.only in (None, "pour"):
        res["pour"] = {k: {**r, "measured": today} for k, r in bench_pour(args.quick, args.pour_sizes).items()}
    if args.only in (None, "analysis"):
        res["analysis"] = {k: {**r, "measured": today} for k, r in bench_analysis(args.quick, Path(args.run)).items()}
    if args.only in (None, "order"):
        res["order"] = {k: {**r, "measured": today} for k, r in bench_order(args.quick, Path(args.run)).items()}
    if args.only in (None, "render"):
        res["render"] = {k: {**r, "measured": today} for k, r in bench_render(args.quick, Path(args.run)).items()}
    write_json(HERE / "results.json", res)
    write_report(res)


def write_report(res: dict) -> None:
    lines = ["# dimerviz benchmark report", "", "Medians of 3 repeats, measured in one run (`python bench/run.py`).", ""]
    for stage, rows in res.items():
        lines.append(f"## {stage}")
        keys = sorted({k for r in rows.values() for k in r})
        lines.append("| " + " | ".join(keys) + " |")
        lines.append("|" + "---|" * len(keys))
        for r in rows.values():
            lines.append("| " + " | ".join(f"{r.get(k):.4g}" if isinstance(r.get(k), float) else str(r.get(k, ""))
                                           for k in keys) + " |")
        lines.append("")
    write_text(HERE / "REPORT.md", "\n".join(lines))


if __name__ == "__main__":
    main()
