"""The paper's Table 2: contact configuration Types 1-5 at alpha = 1.2 and 2, from real pours.

Each cell is the most typical bulk neighbour pair of that type (see
dimerviz.configurations), drawn in the reference dimer's frame (its axis along
x, gravity projected into the picture's vertical plane); contact points are the
black dots. A type a pour does not contain is left empty and says so.

    python gallery/table2.py --out out/gallery [--run RUN_1.2 RUN_2] [--quick]
"""

import _common

from dimerviz.configurations import bulk_pairs_of_type, pose_pair, typical_pair
from dimerviz.render import render_pair

ALPHAS = (1.2, 2.0)


def cell(p, res, t):
    c = res.contacts
    cand = bulk_pairs_of_type(res, t)
    k = typical_pair(p, c, cand)
    if k is None:
        return None, f"no Type {t} pair"
    pp = pose_pair(p, c, k)
    return render_pair(pp), f"{len(cand)} bulk pairs; {len(pp.contact_points)} contact point(s)"


def main():
    args = _common.parse(__doc__.splitlines()[0], runs=2)
    runs = args.run or [_common.poured(args, a) for a in ALPHAS]
    cells = []
    for run in runs:
        p, res = _common.analysed(run)
        cells += [cell(p, res, t) for t in range(1, 6)]
    alphas = [_common.analysed(r)[0].alpha for r in runs] if args.run else ALPHAS
    _common.grid_figure(
        cells,
        2,
        5,
        args.out / "table2_contact_types.png",
        title="Contact configurations (paper, Table 2) from poured packings",
        row_labels=[f"alpha = {a:g}" for a in alphas],
        col_labels=[f"Type {t}" for t in range(1, 6)],
    )


if __name__ == "__main__":
    main()
