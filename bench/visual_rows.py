"""Bench rows of what is drawn and written: rendering choices (row 7), the film (row 8) and the export files."""

from __future__ import annotations

import json
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent))

from common import median_time, tiled  # noqa: E402

RENDER_SIZE = {"full": 15000, "quick": 2000, "smoke": 600}


def bench_render(mode: str, run_dir: Path) -> dict:
    """Row 6. A whole-packing view at 1920x1080 (640x360 in smoke mode): each drawing choice, its time
    (median of 3) and its foreground PSNR against 48x48 glyphs (unculled), anti-aliased by SSAA (the
    best image) and by pyvista's default MSAA."""
    from dimerviz.images import psnr
    from dimerviz.readers import read_packing
    from dimerviz.render import render

    base = read_packing(run_dir)
    target = RENDER_SIZE[mode]
    p = tiled(base, target)
    size = (1920, 1080) if mode != "smoke" else (640, 360)
    render(base, size=(320, 200))  # EGL start-up, not charged to any choice
    t0 = time.perf_counter()
    ref_ssaa = render(p, size=size, spheres="mesh", resolution=48, cull=False, anti_aliasing="ssaa")
    t_ref_ssaa = time.perf_counter() - t0
    t0 = time.perf_counter()
    ref_msaa = render(p, size=size, spheres="mesh", resolution=48, cull=False, anti_aliasing="msaa")
    t_ref_msaa = time.perf_counter() - t0
    choices = {
        "glyph16_plain": dict(spheres="mesh", resolution=16, cull=False, anti_aliasing="msaa"),
        "glyph_lod": dict(spheres="mesh", cull=False),
        "glyph_lod_culled": dict(spheres="mesh", cull=True),
        "impostor": dict(spheres="impostor", cull=False),
        "impostor_culled": dict(spheres="impostor", cull=True),
    }
    rows = {"reference_glyph48_ssaa": {"seconds": t_ref_ssaa}, "reference_glyph48_msaa": {"seconds": t_ref_msaa}}
    for name, kw in choices.items():
        img = render(p, size=size, **kw)
        t, _ = median_time(lambda: render(p, size=size, **kw), repeats=1 if name == "glyph16_plain" else 3)
        rows[name] = {
            "seconds": t,
            "psnr_vs_glyph48_ssaa_dB": psnr(img, ref_ssaa),
            "psnr_vs_glyph48_msaa_dB": psnr(img, ref_msaa),
        }
    base_t = rows["glyph16_plain"]["seconds"]
    for r in rows.values():
        r["time_over_glyph16_plain"] = r["seconds"] / base_t
    out = {f"{k}_n{p.n}": {"n_dimers": p.n, "size": f"{size[0]}x{size[1]}", "choice": k, **v} for k, v in rows.items()}
    for r in out.values():
        print(json.dumps(r), flush=True)
    return out


FILM = {"full": ([600, 15000], 20), "quick": ([600, 15000], 8), "smoke": ([600], 3)}  # sizes, frames


def _film_run(p, d: Path, frames: int) -> None:
    """A run directory whose traj.dump grows ``p`` in ``frames`` frames (the lowest dimers first), as a
    pour's trajectory looks; the film's cost does not depend on the physics between frames."""
    d.mkdir(parents=True, exist_ok=True)
    order = np.argsort(p.centres[:, 2], kind="stable")
    pos = p.spheres.reshape(-1, 3)
    top = float(pos[:, 2].max()) + 10
    (d / "params.json").write_text(json.dumps({"alpha": p.alpha, "n": p.n}))
    (d / "run.json").write_text(json.dumps({"resolved": {"dt": 0.001}, "slab": [top - 10, top]}))
    with open(d / "traj.dump", "w") as f:
        for j in range(1, frames + 1):
            keep = np.sort(order[: int(round(p.n * j / frames))])
            rows = np.column_stack([2 * keep + 1, 2 * keep + 2]).ravel()  # atom ids
            f.write(f"ITEM: TIMESTEP\n{1000 * j}\nITEM: NUMBER OF ATOMS\n{len(rows)}\nITEM: BOX BOUNDS pp pp ff\n")
            f.write(f"0 {p.box[0]:.17g}\n0 {p.box[1]:.17g}\n-1 {top:.17g}\nITEM: ATOMS id mol type x y z\n")
            xyz = pos[rows - 1]
            np.savetxt(
                f, np.column_stack([rows, (rows + 1) // 2, np.ones(len(rows)), xyz]), fmt="%d %d %d %.17g %.17g %.17g"
            )


def bench_animate(mode: str, run_dir: Path, work: Path) -> dict:
    """Row 8. The film (dimerviz animate): seconds and kB per frame of MP4 at 720x720 with SSAA and
    without anti-aliasing (PSNR of the last frame against SSAA), and the same frame drawn in a fresh
    window each time (what calling render() per frame costs) against one window for every frame."""
    import imageio.v3 as iio

    from dimerviz import render as R
    from dimerviz.animate import animate, frame_particles
    from dimerviz.images import psnr
    from dimerviz.readers import iter_dump_frames, read_packing
    from dimerviz.scene import CAMERAS, Scene

    base = read_packing(run_dir)
    sizes, frames = FILM[mode]
    out = {}
    R.plotter((320, 200)).close()  # EGL start-up, not charged
    for n in sizes:
        p = tiled(base, n)
        d = work / f"film-n{p.n}"
        _film_run(p, d, frames)
        film = {
            aa: animate(d, work / f"film-n{p.n}-{aa}.mp4", progress=False, anti_aliasing=aa) for aa in ("ssaa", "none")
        }
        last = {aa: iio.imread(work / f"film-n{p.n}-{aa}.mp4", index=None)[-1] for aa in film}
        # a fresh window per frame: the last frame drawn as animate draws it, window made and closed each time
        fr = list(iter_dump_frames(d / "traj.dump"))[-1]
        sph, _ = frame_particles(fr, p.alpha)
        scene = Scene(size=(720, 720), color_by="height / d", spheres="impostor")
        top = float(json.loads((d / "run.json").read_text())["slab"][1])

        def fresh_window():
            pl = R.plotter((720, 720))
            pl.set_background("white")
            pl.enable_anti_aliasing("ssaa")
            R.set_camera(pl, *CAMERAS["iso"], [0, p.box[0], 0, p.box[1], 0, top], (720, 720))
            R.add_scalar_bar(pl, scene, (0.0, top))
            R.add_spheres(pl, sph.reshape(-1, 3), np.repeat(sph.mean(axis=1)[:, 2], 2), scene, "tan", (0.0, top), 12)
            pl.screenshot(return_img=True)
            pl.close()

        t_fresh, _ = median_time(fresh_window, repeats=3)
        s_ssaa = film["ssaa"]["seconds_per_frame"]
        out[f"n{p.n}"] = {
            "n_dimers": p.n,
            "frames": film["ssaa"]["frames"],
            "size": film["ssaa"]["size"],
            "seconds_per_frame": s_ssaa,
            "kB_per_frame": film["ssaa"]["bytes"] / 1e3 / film["ssaa"]["frames"],
            "seconds_per_frame_no_aa": film["none"]["seconds_per_frame"],
            "ssaa_over_no_aa": s_ssaa / film["none"]["seconds_per_frame"],
            "psnr_no_aa_vs_ssaa_dB": psnr(last["none"], last["ssaa"]),
            "fresh_window_per_frame_s": t_fresh,
            "fresh_window_over_reuse": t_fresh / s_ssaa,
        }
        print(json.dumps(out[f"n{p.n}"]), flush=True)
    return out


def bench_export(mode: str, run_dir: Path) -> dict:
    """Row 7: VTU size and write time per file type, compressed and not (median of 3)."""
    from dimerviz import export
    from dimerviz.analysis import analyze
    from dimerviz.readers import read_packing

    base = read_packing(run_dir)
    p = tiled(base, RENDER_SIZE[mode])
    res = analyze(p, 3.0, 2.0)
    out = {}
    with tempfile.TemporaryDirectory() as d:
        for name, build in (
            ("spheres", export.spheres_grid),
            ("dimers", export.dimers_grid),
            ("contacts", export.contacts_grid),
            ("cusps", export.cusps_grid),
            ("voronoi", export.voronoi_grid),
        ):
            t_build, _ = median_time(lambda: build(p, res), repeats=1 if name == "voronoi" else 3)
            g = build(p, res)
            row = {"n_dimers": p.n, "file": f"{name}.vtu", "build_s": t_build}
            for comp in (True, False):
                path = Path(d) / f"{name}-{comp}.vtu"
                t, _ = median_time(lambda: export.write_vtu(path, g, compress=comp))
                tag = "zlib" if comp else "raw"
                row[f"write_s_{tag}"], row[f"MB_{tag}"] = t, path.stat().st_size / 2**20
            out[name] = row
            print(json.dumps(row), flush=True)
    return out
