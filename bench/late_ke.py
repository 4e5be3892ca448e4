"""Where the kinetic energy of a late pour sits: read it off the trajectory.

    python bench/late_ke.py RUN_DIR [--every K]

For each trajectory frame after insertion (``traj.dump`` holds velocities) it
splits the kinetic energy (1/2 m v^2 of the spheres, so spin about a dimer's own
axis is not in it, as in the pour's threshold) by

- height: the share in the top 5 d of the pile and the mean per dimer in five
  height bands from the floor to the top;
- carriers: the share carried by the 5% most energetic dimers (and how deep below the top they
  sit, and how many neighbours they touch), and by rattlers
  (dimers without a contact: sphere centres farther than d from every other dimer's);
- motion: the share in each dimer's centre-of-mass translation (the rest is its
  rotation about axes normal to its own), and the share in the collective part,
  the mean centre-of-mass velocity of 1 d thick horizontal layers (a column that
  breathes or rocks as a whole puts its energy there; rattlers and rocking dimers do not).
"""

from __future__ import annotations

import argparse
import json
import re
import sys
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent))

from dimerbase.rundir import RunDirectory  # noqa: E402


def frame_split(path: Path, timestep: int) -> dict:
    from dimerviz.contacts import find_contacts
    from dimerviz.readers import read_dump_frame, read_packing

    p = read_packing(path, timestep=timestep)
    fr = read_dump_frame(path, timestep)
    c = fr.columns
    mol = c["mol"].astype(np.int64)
    keep = mol > 0
    order = np.argsort(mol[keep], kind="stable")
    v = np.column_stack([c["vx"], c["vy"], c["vz"]])[keep][order].reshape(-1, 2, 3)  # (N, 2, 3), by mol
    ids = np.unique(mol[keep])
    assert np.array_equal(ids, np.sort(p.body_id)), "trajectory and packing disagree on the bodies"
    idx = np.searchsorted(ids, p.body_id)
    v = v[idx]
    ke = 0.5 * (v**2).sum(axis=(1, 2))  # per dimer, in units of m (m cancels against mgd's)
    vcm = v.mean(axis=1)
    ke_trans = (vcm**2).sum(axis=1)  # 1/2 (2m) vcm^2
    z = p.centres[:, 2] - p.floor_z
    top = z.max()
    layer = np.floor(z).astype(int)
    nl = layer.max() + 1
    cnt = np.bincount(layer, minlength=nl)
    mean_v = (
        np.stack([np.bincount(layer, weights=vcm[:, k], minlength=nl) for k in range(3)], 1)
        / np.maximum(cnt, 1)[:, None]
    )
    ke_coll = (mean_v[layer] ** 2).sum(axis=1)
    zc = find_contacts(p).particle_zc
    tot = ke.sum()
    srt = np.sort(ke)[::-1]
    hot = np.argsort(ke)[::-1][: max(1, len(ke) // 20)]  # the 5% most energetic
    bands = np.linspace(0, top, 6)
    band = np.clip(np.digitize(z, bands) - 1, 0, 4)
    return {
        "step": timestep,
        "ke_per_dimer": float(ke.mean()),
        "top5_share": float(ke[z > top - 5].sum() / tot),
        "band_mean": [float(ke[band == b].mean()) for b in range(5)],
        "top5pct_share": float(srt[: max(1, len(ke) // 20)].sum() / tot),
        "hot_depth_median": float(np.median(top - z[hot])),
        "hot_zc_mean": float(zc[hot].mean()),
        "all_zc_mean": float(zc.mean()),
        "rattler_share": float(ke[zc == 0].sum() / tot),
        "rattler_fraction": float((zc == 0).mean()),
        "translation_share": float(ke_trans.sum() / tot),
        "collective_share": float(ke_coll.sum() / tot),
    }


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("run", type=Path)
    ap.add_argument("--every", type=int, default=1, help="use every K-th frame")
    ap.add_argument("--json", type=Path)
    a = ap.parse_args(argv)
    from dimerviz.readers import read_dump_frames

    log = RunDirectory(a.run).file(RunDirectory.LOG).read_text(errors="replace")
    inserted = re.findall(r"^DIMERVIZ inserted (\S+) of (\d+) step (\d+)", log, re.M)
    end = next((int(s) for k, n, s in inserted if int(float(k)) == int(n)), None)
    if end is None:
        sys.exit(f"Error: {a.run}: insertion is not complete yet")
    steps = sorted({f.timestep for f in read_dump_frames(RunDirectory(a.run).trajectory) if f.timestep >= (end or 0)})
    rows = []
    print(
        "step      KE/dimer   top5d  bands(floor->top) mean KE/dimer                    top5%  "
        "hot:depth,zc  rattlers(frac)  transl  collective"
    )
    for s in steps[:: a.every]:
        r = frame_split(RunDirectory(a.run).trajectory, s)
        rows.append(r)
        print(
            f"{r['step']:8d}  {r['ke_per_dimer']:.2e}  {r['top5_share']:.2f}  "
            + " ".join(f"{b:.1e}" for b in r["band_mean"])
            + f"  {r['top5pct_share']:.2f}  {r['hot_depth_median']:4.1f},{r['hot_zc_mean']:.1f}"
            f"  {r['rattler_share']:.2f}({r['rattler_fraction']:.3f})"
            f"  {r['translation_share']:.2f}  {r['collective_share']:.2f}",
            flush=True,
        )
    if a.json:
        a.json.write_text(json.dumps(rows, indent=1))


if __name__ == "__main__":
    main()
