"""The pour as a film (``dimerviz animate RUN -o pour.mp4``): the run's trajectory rendered
off-screen frame by frame into MP4, WebM or GIF.

The trajectory is ``traj.dump`` (a pour with ``--traj-every N``), streamed one frame at a time.
One render window serves every frame: the spheres' points and colours are replaced, the camera
stays where the first frame put it, fixed on the whole box (the floor to the top of the insertion
region), so the pile grows in a still picture. Colours: ``height`` (of the particle's centre
above the floor, d, 0 to the region's top) or ``angle_to_gravity`` (of the long axis, degrees, 0
to 90). The caption gives the time (step x dt, in sqrt(d/g)), the step and the particles in the
box. The settled packing (``final.dump``) is the last frame when it is later than the
trajectory's last. MP4 (H.264) and WebM (VP9) go through the ffmpeg that imageio-ffmpeg's wheel ships; GIF
through pillow. The film is written to a temporary file and renamed when complete.
"""

from __future__ import annotations

import itertools
import time
from pathlib import Path

import numpy as np

from dimerbase.atomic import atomic_path
from dimerbase.errors import DimervizError
from dimerbase.progress import progress_bar
from dimerbase.rundir import RunDirectory

from .order import angle_to_gravity
from .readers.columns import DumpFrame
from .readers.frame import trajectory_packing

__all__ = ["animate", "COLOR_BY", "FORMATS", "frame_particles"]

COLOR_BY = {"height": ("height / d", "viridis"), "angle_to_gravity": ("angle to g / deg", "coolwarm")}
FORMATS = {".mp4": dict(codec="libx264", quality=7), ".webm": dict(codec="libvpx-vp9", quality=7), ".gif": {}}


def frame_particles(frame: DumpFrame, alpha: float) -> tuple[np.ndarray, np.ndarray]:
    """Whole particles of one trajectory frame: (n, s, 3) sphere centres, each dimer's second sphere
    at the nearest image of its first (``Packing.whole_spheres``), and (n, 3) unit axes (NaN for
    spheres); n = 0 before the first particle is in. Floor spheres are left out."""
    p = trajectory_packing(frame, alpha)
    if p is None:
        return np.empty((0, 1 if alpha == 1.0 else 2, 3)), np.empty((0, 3))
    return p.whole_spheres, p.axes


def animate(
    run: Path | str,
    out: Path | str,
    color_by: str = "height",
    size: tuple[int, int] = (720, 720),
    fps: int = 15,
    every: int = 1,
    progress: bool = True,
    anti_aliasing: str = "ssaa",
) -> dict:
    """Render ``run``'s trajectory into the film ``out`` (.mp4, .webm or .gif); module docs.

    Parameters
    ----------
    run : a run directory with ``traj.dump`` (``dimerviz pour --traj-every N``).
    out : the film; its suffix picks the format (FORMATS).
    color_by : "height" or "angle_to_gravity" (COLOR_BY).
    size : (width, height) in pixels; multiples of 16 for MP4 and WebM (the codecs' blocks).
    fps : frames per second of the film; every : use every k-th trajectory frame.
    anti_aliasing : "ssaa" (supersampling: smooth impostor edges) or "none" (2.7x faster a
        frame at 15,000 dimers, foreground PSNR 23 dB against SSAA; bench row 8).
    progress : a progress bar (plain lines when stderr is not a terminal).

    Returns
    -------
    dict: frames, seconds (wall), seconds_per_frame, bytes, size, format, max_particles.
    """
    import imageio.v2 as imageio
    import pyvista as pv

    from . import render as R
    from .readers import dump_headers, iter_dump_frames, read_dump_frame
    from .scene import CAMERAS, Scene

    rd = RunDirectory(run)
    run, out = rd.path, Path(out)
    traj = rd.trajectory
    if not traj.exists():
        raise DimervizError(
            f"{run}: no traj.dump; pour with --traj-every N (e.g. dimerviz pour ... --traj-every 2000) to film it"
        )
    fmt = out.suffix.lower()
    if fmt not in FORMATS:
        raise DimervizError(f"-o {out}: the film's suffix must be one of {', '.join(FORMATS)}")
    if anti_aliasing not in ("ssaa", "none"):
        raise DimervizError(f"--anti-aliasing {anti_aliasing!r}: choose ssaa or none")
    if color_by not in COLOR_BY:
        raise DimervizError(f"--color-by {color_by!r}: choose one of {', '.join(COLOR_BY)}")
    w, h = size
    if fmt != ".gif" and (w % 16 or h % 16):
        raise DimervizError(f"--size {w}x{h}: MP4 and WebM need multiples of 16 (e.g. 720x720)")
    if not (isinstance(every, int) and every >= 1 and fps >= 1):
        raise DimervizError(f"--every {every}, --fps {fps}: both must be whole numbers >= 1")
    params = rd.params
    if params is None:
        raise DimervizError(f"{run}: no {rd.PARAMS}; animate films a run directory of dimerviz pour")
    meta = rd.run or {}  # unfinished: none
    alpha = float(params["alpha"])
    dt = rd.dt  # None: not known (the caption then gives steps alone)
    n_total = params.get("n")
    title, cmap = COLOR_BY[color_by]
    if color_by == "angle_to_gravity" and alpha == 1.0:
        raise DimervizError(f"{run}: spheres have no axis; colour a sphere pour by height")
    scene = Scene(size=size, color_by=title, cmap=cmap, spheres="impostor")

    n_frames = -(-len(dump_headers(traj)) // every)
    final = rd.final  # the settled packing closes the film when it is later than the last frame
    if n_frames == 0:
        raise DimervizError(f"{traj}: no frames")
    pl = R.plotter(size)
    pl.set_background("white")
    if anti_aliasing == "ssaa":  # impostor silhouettes need supersampling (MSAA cannot; FXAA is not in EGL builds)
        pl.enable_anti_aliasing("ssaa")
    else:
        pl.disable_anti_aliasing()
    frames = iter_dump_frames(traj)
    first = next(frames)
    box = first.bounds[:2, 1] - first.bounds[:2, 0]
    top = float(meta.get("slab", [None, None])[1] or first.bounds[2, 1])
    clim = (0.0, top) if color_by == "height" else (0.0, 90.0)
    R.set_camera(pl, *CAMERAS["iso"], [0, box[0], 0, box[1], 0, top], size)
    pl.add_mesh(pv.Plane(center=(box[0] / 2, box[1] / 2, 0), i_size=box[0], j_size=box[1]), color="lightgray")
    pl.add_mesh(pv.Box([0, box[0], 0, box[1], 0, top]), style="wireframe", color="gray", line_width=1)
    R.add_scalar_bar(pl, scene, clim)
    caption = pl.add_text("", position=(10, h - 10 - max(8, w // 64) * 2), font_size=max(8, w // 64), color="black")
    actor = None
    t0 = time.perf_counter()
    count, most = 0, 0
    bar = progress_bar(total=n_frames + final.exists(), desc="animate", unit="frame") if progress else None

    def draw(fr) -> None:
        nonlocal actor, count, most
        sph, axes = frame_particles(fr, alpha)
        n = len(sph)
        value = sph.mean(axis=1)[:, 2] if color_by == "height" else angle_to_gravity(axes)
        if actor is not None:
            pl.remove_actor(actor, render=False)
        actor = (
            R.add_spheres(pl, sph.reshape(-1, 3), np.repeat(value, sph.shape[1]), scene, "tan", clim, 12) if n else None
        )
        what = "spheres" if alpha == 1.0 else "dimers"
        of = f" of {n_total}" if n_total else ""
        t = f"t = {fr.timestep * dt:.1f} sqrt(d/g), " if dt is not None else "t unknown (no run.json or in.pour), "
        caption.SetInput(f"{t}step {fr.timestep}, {n}{of} {what}")
        pl.render()  # the caption and spheres of this frame: screenshot() alone reuses the last render
        writer.append_data(pl.screenshot(return_img=True))
        count, most = count + 1, max(most, n)
        if bar is not None:
            bar.update()

    try:
        with atomic_path(out, suffix=f".tmp{fmt}") as tmp:
            kw = {"fps": fps, **FORMATS[fmt]} if fmt != ".gif" else {"duration": 1000 / fps, "loop": 0}
            with imageio.get_writer(tmp, **kw) as writer:
                last = -1
                for k, fr in enumerate(itertools.chain([first], frames)):
                    last = fr.timestep
                    if k % every == 0:
                        draw(fr)
                if final.exists():
                    settled = read_dump_frame(final)
                    if settled.timestep > last:
                        draw(settled)
    finally:
        pl.close()
        if bar is not None:
            bar.close()
    seconds = time.perf_counter() - t0
    return {
        "frames": count,
        "seconds": seconds,
        "seconds_per_frame": seconds / max(count, 1),
        "bytes": out.stat().st_size,
        "size": f"{w}x{h}",
        "format": fmt[1:],
        "max_particles": most,
    }
