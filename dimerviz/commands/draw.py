"""``dimerviz render`` and ``dimerviz animate``: pictures and films, off-screen."""

from __future__ import annotations

from pathlib import Path

from dimerbase.errors import DimervizError

from .args import (
    FORCE_FLAG,
    add_source_args,
    output,
    read_and_analyze,
    size_arg,
)


def _animate(args) -> int:
    from ..animate import animate

    output(args, args.out, "-o")

    r = animate(args.run, args.out, color_by=args.color_by, size=size_arg(args.size), fps=args.fps,
                every=args.every, progress=not args.quiet, anti_aliasing=args.anti_aliasing)  # fmt: skip
    print(
        f"{args.out}: {r['frames']} frame{'s' * (r['frames'] != 1)} of up to {r['max_particles']} particles, "
        f"{r['size']}, "
        f"{r['bytes'] / 1e6:.2f} MB, {r['seconds_per_frame']:.2f} s a frame"
    )
    return 0


def _render(args) -> int:
    from ..render import render
    from ..scene import Scene

    slab = None
    if args.slab:
        try:
            ax, lo, hi = args.slab.split(":")
            slab = (ax, float(lo), float(hi))
        except ValueError:
            raise DimervizError(f"--slab {args.slab!r}: expected AXIS:LO:HI, e.g. y:3:5") from None
    w, h = size_arg(args.size)
    scene = Scene(
        show=tuple(args.show),
        color_by=args.color_by,
        slab=slab,
        camera=args.camera,
        parallel=args.parallel,
        size=(w, h),
        spheres=args.spheres,
        resolution=args.resolution,
        cull=not args.no_cull,
        zoom=args.zoom,
    )  # checked before the (slower) analysis
    from ..images import IMAGE_SUFFIXES

    if Path(args.out).suffix.lower() not in IMAGE_SUFFIXES:
        raise DimervizError(f"-o {args.out}: the image's suffix must be one of {', '.join(IMAGE_SUFFIXES)}")
    output(args, args.out, "-o")
    packing, res = read_and_analyze(args)
    render(packing, res, args.out, scene=scene)
    print(f"image  {args.out}  ({w}x{h}, {', '.join(scene.show)})")
    return 0


def add(cmd) -> None:
    """The animate, render commands: their flags, beside the code they drive."""
    an = cmd("animate", "the pour as a film (MP4, WebM or GIF) from its trajectory")
    an.add_argument("run", help="run directory with traj.dump (dimerviz pour ... --traj-every N)")
    an.add_argument("-o", "--out", required=True, help="film: .mp4, .webm or .gif")
    an.add_argument("--color-by", dest="color_by", default="height", choices=["height", "angle_to_gravity"],
                    help="colour: height above the floor, or the long axis' angle to gravity")  # fmt: skip
    an.add_argument("--size", default="720x720", help="WxH in pixels (multiples of 16 for MP4 and WebM)")
    an.add_argument("--fps", type=int, default=15, help="frames per second")
    an.add_argument("--every", type=int, default=1, help="film every k-th trajectory frame")
    an.add_argument("--anti-aliasing", dest="anti_aliasing", default="ssaa", choices=["ssaa", "none"],
                    help="ssaa: smooth edges; none: about 3x faster a frame (bench row 8)")  # fmt: skip
    an.add_argument("--quiet", action="store_true", help="no progress on stderr")
    an.add_argument(*FORCE_FLAG[0], **FORCE_FLAG[1])
    an.set_defaults(func=_animate)

    r = cmd("render", "render a packing off-screen to a PNG or JPEG")
    add_source_args(r)
    r.add_argument("-o", "--out", required=True, help="image file: .png or .jpg")
    r.add_argument("--show", nargs="+", default=["dimers"], help="parts: dimers contacts cusps voronoi bulk floor")
    r.add_argument(
        "--color-by",
        dest="color_by",
        help="per-dimer field, e.g. angle_to_gravity, local_phi, q6bar, z_c; default: one colour",
    )
    r.add_argument("--slab", help="keep dimers with AXIS:LO:HI, e.g. y:3:5 (z measured from the floor); default: all")
    r.add_argument("--camera", default="iso", help="iso, front, side or top")
    r.add_argument("--parallel", action="store_true", help="orthographic projection")
    r.add_argument("--size", default="1920x1080", help="WIDTHxHEIGHT in pixels")
    r.add_argument(
        "--spheres", default="impostor", choices=["impostor", "mesh"], help="ray-cast impostors, or glyph meshes"
    )
    r.add_argument("--resolution", type=int, help="mesh segments per sphere; default: from the size in pixels")
    r.add_argument("--no-cull", dest="no_cull", action="store_true", help="draw hidden spheres too")
    r.add_argument("--zoom", type=float, default=1.0, help="camera zoom factor (> 1 comes closer)")
    r.set_defaults(func=_render)
