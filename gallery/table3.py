"""The paper's Table 3: pairs with double and cusp contacts, and the type each is re-assigned to.

From a small-alpha pour (default alpha = 1.05): every kind of pair with a
double or cusp incidence that the pour holds (raw type, what it holds,
adjusted type), one typical example of each. Drawn in the reference dimer's
frame: the offending sphere in red, the cusp circle of the dimer it touches
twice in black, contact points as dots. Double contacts need alpha - 1 below
the overlaps (about 1e-3 d with the soft preset); pass such a pour with --run.

    python gallery/table3.py --out out/gallery [--run RUN] [--quick]
"""

import _common
import numpy as np

from dimerviz.configurations import incidence_of, pose_pair, typical_pair
from dimerviz.packing import cusp_circles, minimum_image
from dimerviz.render import render_figure

ALPHA = 1.05


def example(p, res, k):
    c = res.contacts
    pp = pose_pair(p, c, k)
    A = c.pair_a[k]
    frame_centre = p.centres[A]
    from dimerviz.configurations import canonical_rotation

    R = canonical_rotation(p.axes[A])
    rings, red, view = [], [], None
    for sph, dim in incidence_of(c, k):
        if view is None:  # look along the touched dimer's axis, tilted, so its cusp circle shows open
            ax = R @ p.axes[dim]
            side = np.cross(ax, [0.0, 0.0, 1.0]) if abs(ax[2]) < 0.9 else np.array([1.0, 0.0, 0.0])
            view = ax + 0.45 * side / np.linalg.norm(side)
        ring = cusp_circles(p)[dim]
        ring = frame_centre + minimum_image(ring - frame_centre, p.box)
        rings.append(((ring - frame_centre) @ R.T, "black", 5))
        s = p.sphere_positions[sph]
        red.append((frame_centre + minimum_image(s - frame_centre, p.box) - frame_centre) @ R.T)
    up = np.cross(view, [0.0, 1.0, 0.0])
    return render_figure(
        spheres=[(pp.a, "tan", 0.3), (pp.b, "steelblue", 0.3), (np.array(red), "crimson", 0.45)],
        markers=[(pp.contact_points, "black", 0.06)],
        rings=rings,
        size=(360, 360),
        view=tuple(view),
        up=tuple(up / np.linalg.norm(up)),
    )


def main():
    args = _common.parse(__doc__.splitlines()[0])
    run = args.run[0] if args.run else _common.poured(args, ALPHA)
    p, res = _common.analysed(run)
    c = res.contacts
    flagged = np.flatnonzero((c.double | c.cusp) & (res.bulk[c.pair_a] | res.bulk[c.pair_b]))
    kinds = {}
    for k in flagged:
        what = "+".join(n for n, f in (("double", c.double[k]), ("cusp", c.cusp[k])) if f)
        kinds.setdefault((int(c.type[k]), what, int(c.adjusted_type[k])), []).append(k)
    cells = []
    for (t, what, adj), ks in sorted(kinds.items()):
        k = typical_pair(p, c, np.array(ks))
        cells.append((example(p, res, k), f"Type {t} with {what} -> Type {adj} ({len(ks)} pairs)"))
    if not cells:
        cells = [(None, f"no double or cusp contact at alpha = {p.alpha:g}")]
    cols = min(4, len(cells))
    rows = int(np.ceil(len(cells) / cols))
    _common.grid_figure(
        cells,
        rows,
        cols,
        args.out / "table3_double_cusp.png",
        title=f"Double and cusp contacts and their re-assigned types (paper, Table 3), alpha = {p.alpha:g}",
    )


if __name__ == "__main__":
    main()
