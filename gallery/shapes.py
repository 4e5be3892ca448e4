"""Illustrations: dimer shapes at alpha = 1.05, 1.4 and 2; the bulk region in an x-z slab of a
real packing; the cusp test of appendix B (cusp circle, sphere, intersection circle).

    python gallery/shapes.py --out out/gallery [--run RUN] [--quick]
"""

import _common
import numpy as np

from dimerviz.render import render, render_figure
from dimerviz.scene import bulk_slab_view


def dimer_shapes(out):
    cells = []
    for a in (1.05, 1.4, 2.0):
        l = a - 1
        c = np.array([[-l / 2, 0, 0], [l / 2, 0, 0]])
        img = render_figure(
            spheres=[(c, "tan", 1.0)],
            size=(420, 300),
            view=(0.0, -1.0, 0.25),
            bounds=(-1.05, 1.05, -0.55, 0.55, -0.55, 0.55),
        )  # one scale for all three
        cells.append((img, f"alpha = {a:g}: l = {l:g} d"))
    return _common.grid_figure(
        cells,
        1,
        3,
        out / "dimer_shapes.png",
        cell_inches=(3.4, 2.8),
        title="Dimers: two overlapping spheres of diameter d, alpha = 1 + l/d",
    )


def circle(centre, normal, r, k=96):
    from dimerviz.packing import perpendicular_frame

    e1, e2 = perpendicular_frame(np.asarray(normal, float) / np.linalg.norm(normal))
    t = 2 * np.pi * np.arange(k) / k
    return np.asarray(centre) + r * (np.cos(t)[:, None] * e1 + np.sin(t)[:, None] * e2)


def cusp_test(out):
    """Dimer D along x at alpha 1.2; sphere s near the waist. Its intersection with the plane of the
    cusp circle (centre c_p, radius r_p = sqrt(R^2 - d_cs^2)) overlaps the cusp circle: a cusp contact."""
    l, R = 0.2, 0.5
    D = np.array([[-l / 2, 0, 0], [l / 2, 0, 0]])
    r_c = np.sqrt(R * R - (l / 2) ** 2)
    s = np.array([0.03, 0.0, 0.98])  # touches both spheres of D, close to the waist
    d_cs = abs(s[0])
    r_p = np.sqrt(R * R - d_cs * d_cs)
    c_p = np.array([0.0, s[1], s[2]])
    img = render_figure(
        spheres=[(D, "tan", 0.35), (s, "crimson", 0.3)],
        markers=[(np.vstack([D.mean(axis=0), c_p]), "black", 0.025)],
        rings=[(circle([0, 0, 0], [1, 0, 0], r_c), "black", 5), (circle(c_p, [1, 0, 0], r_p), "crimson", 5)],
        size=(640, 560),
        view=(1.0, -0.45, 0.2),
    )
    return _common.grid_figure(
        [
            (
                img,
                f"black: D's cusp circle, r_c = {r_c:.3f} d\nred: sphere s cut by that plane, "
                f"r_p = {r_p:.3f} d\nthe circles overlap: a cusp contact",
            )
        ],
        1,
        1,
        out / "cusp_test.png",
        title="Appendix B: the cusp test",
        cell_inches=(6, 6),
    )


def bulk_slab(out, p, res):
    L = p.box[0]
    img = render(p, res, size=(900, 900), **bulk_slab_view(L))
    return _common.grid_figure(
        [
            (
                img,
                f"x-z slab 1.5 d thick; bulk (yellow, framed): {res.floor_cut:g} d above "
                f"the floor\nto {res.top_cut:g} d below the top",
            )
        ],
        1,
        1,
        out / "bulk_region.png",
        title=f"The bulk region, alpha = {p.alpha:g}",
        cell_inches=(7, 7.5),
    )


def main():
    args = _common.parse(__doc__.splitlines()[0])
    dimer_shapes(args.out)
    cusp_test(args.out)
    run = args.run[0] if args.run else _common.poured(args, 1.4)
    p, res = _common.analysed(run)
    bulk_slab(args.out, p, res)


if __name__ == "__main__":
    main()
