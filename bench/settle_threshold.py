"""The settling threshold: steps and structure against the kinetic energy a pour stops at.

    python bench/settle_threshold.py pour  --work runs/threshold [--rate 0.2] [--jobs 2]
    python bench/settle_threshold.py table --work runs/threshold [--json bench/settle_threshold.json]

The paper stops "when the kinetic energy per particle is less than 1e-8 mgd for small K_n and up
to three orders of magnitude less for large K_n" and says that at K_n = 2e5 mg/d "the simulation
takes 3-8 x 10^6 Delta t". ``pour`` runs the paper protocol at alpha 1.4 (N 2000, box 10,
default preset, K_n 2e5, seeds 1-3) at deposition rate ``--rate`` down to KE 1e-11 (or
``MAX_STEPS``), with a trajectory frame every ``FRAME_EVERY`` steps. ``table`` reads, for each
threshold X of ``THRESHOLDS``, the first thermo step (every 1,000 steps) with KE per particle < X
and the structure of the first frame at or after it (phi_j, z, z_c, S, chi), read off the same
trajectory seed by seed (as bench/stopping.py, row 8b): paired differences, no seed scatter.
A pour at threshold 1e-8 is the same trajectory up to its stop, so its row is the paper
default's. The rule for the paper's step count is then: insertion N V / (L^2 R dt) steps plus
the settling steps to X, measured here and at the paper's scale (bench/paper/).
"""

from __future__ import annotations

import argparse
import json
import statistics
import sys
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(HERE))

from common import pour_queue, write_between  # noqa: E402
from common import structure as bulk_structure  # noqa: E402
from protocol import BASE  # noqa: E402
from stopping import frame_structure, thermo  # noqa: E402

SEEDS = (1, 2, 3)
THRESHOLDS = (1e-8, 1e-9, 1e-10, 1e-11)
FRAME_EVERY = 2000
# KE per particle plateaus at 3-4e-11 from about 360,000 steps at rate 0.2 (seed 1: 3.6e-11 at
# 361,000, 4.1e-11 at 421,000), so 1e-11 is not reached in reasonable time: pours stop here, and
# seed 1 (started with a limit of 1,000,000) was stopped by hand at 431,000 (its trajectory to
# there is the one a 450,000-step limit gives: the limit does not change the dynamics).
MAX_STEPS = 450_000
METRICS = ("phi_j", "z", "z_c", "S", "chi")


def run_dir(work: Path, rate: float, seed: int) -> Path:
    return work / f"a1.4-r{rate:g}-s{seed}"


def params_of(rate: float, seed: int) -> dict:
    return {
        **BASE,
        "fraction": "true",
        "alpha": 1.4,
        "n": 2000,
        "box": 10.0,
        "preset": "default",
        "seed": seed,
        "rate": rate,
        "ke_threshold": min(THRESHOLDS),
        "max_steps": MAX_STEPS,
        "traj_every": FRAME_EVERY,
    }


def pour_all(work: Path, rate: float, n_jobs: int, seeds=SEEDS) -> None:
    """Pour the seeds not yet kept, ``n_jobs`` at a time (common.pour_queue)."""
    pour_queue(
        work,
        n_jobs,
        lambda: [
            (s,) for s in seeds if not kept_path(rate, s).exists() or (run_dir(work, rate, s) / "run.json").exists()
        ],
        lambda s: run_dir(work, rate, s),
        lambda s: params_of(rate, s),
        lambda job, d: f"seed {job[0]}: done, {json.loads((d / 'run.json').read_text())['steps']} steps",
        layout="a1.4-r*-s*",
    )


KEPT = HERE / "threshold"  # one committed JSON per finished seed: the table rebuilds without the trajectories


def kept_path(rate: float, seed: int) -> Path:
    return KEPT / f"a1.4-r{rate:g}-s{seed}.json"


def read_off(d: Path) -> dict:
    """Per threshold: the stop step and the structure there (cached in ``d/thresholds.json``)."""
    cache = d / "thresholds.json"
    if cache.exists():
        return json.loads(cache.read_text())
    from dimerbase.atomic import write_json
    from dimerviz.readers import dump_headers
    from sim.log import insertion_counts

    finished = (d / "run.json").exists()  # else a pour stopped by hand at its limit: the log says it all
    th = thermo(d / "log.lammps")
    steps, ke = th["Step"], th["v_keper"]
    frames = sorted({ts for ts, _, _ in dump_headers(d / "traj.dump")})
    n = json.loads((d / "params.json").read_text())["n"]
    end = next(step for step, k in insertion_counts(d / "log.lammps") if k >= n)
    out = {"insertion_end": end, "steps": int(steps[-1]), "finished": finished}
    rows = {}
    for x in THRESHOLDS:
        below = np.nonzero(ke < x)[0]
        if not len(below):
            rows[f"{x:g}"] = None
            continue
        stop = int(steps[below[0]])
        frame = next((f for f in frames if f >= stop), None)
        if frame is None and finished and stop == out["steps"]:  # the pour's own stop: its final state
            frame, st = "final", bulk_structure(d)[0]
        elif frame is None:
            rows[f"{x:g}"] = {"step": stop, "frame": None}
            continue
        else:
            st = frame_structure(d / "traj.dump", frame)
        rows[f"{x:g}"] = {"step": stop, "frame": frame, **{m: st[m] for m in METRICS}}
    out["thresholds"] = rows
    out["ke_last"] = float(ke[-1])
    out["ke_series"] = [[int(s), float(k)] for s, k in zip(steps[::10], ke[::10])]
    if finished or int(steps[-1]) >= 430_000:
        write_json(cache, out)
    return out


def collect(work: Path, rate: float) -> dict:
    """Each seed's read-off: from its trajectory (and then kept in bench/threshold/), else from what
    bench/threshold/ kept of it."""
    from dimerbase.atomic import write_json

    got = {}
    for s in SEEDS:
        d, kept = run_dir(work, rate, s), kept_path(rate, s)
        if (d / "traj.dump").exists():
            got[s] = read_off(d)
            if got[s].get("finished") or got[s]["steps"] >= 430_000:
                write_json(kept, got[s])
        elif kept.exists():
            got[s] = json.loads(kept.read_text())
    return got


def table(work: Path, rate: float) -> dict:
    got = collect(work, rate)
    rows = []
    ref = "1e-08"
    for x in THRESHOLDS:
        k = f"{x:g}"
        seeds = [s for s in got if got[s]["thresholds"].get(k) and got[s]["thresholds"][k].get("frame")]
        if not seeds:
            rows.append({"threshold": x, "seeds": []})
            continue
        row = {
            "threshold": x,
            "seeds": seeds,
            "steps": statistics.median(got[s]["thresholds"][k]["step"] for s in seeds),
            "settling_steps": statistics.median(
                got[s]["thresholds"][k]["step"] - got[s]["insertion_end"] for s in seeds
            ),
        }
        for m in METRICS:
            vals = [got[s]["thresholds"][k][m] for s in seeds]
            row[m] = statistics.fmean(vals)
            diffs = [got[s]["thresholds"][k][m] - got[s]["thresholds"][ref][m] for s in seeds]
            row[f"d{m}"] = statistics.fmean(diffs)
            row[f"d{m}_max"] = max(abs(v) for v in diffs)
        rows.append(row)
    return {"rate": rate, "rows": rows, "frame_every": FRAME_EVERY, "max_steps": MAX_STEPS}


DOCS_MARK = ("<!-- threshold table: bench/settle_threshold.py table --docs -->", "<!-- /threshold table -->")


def markdown(tab: dict) -> str:
    """The table of docs/protocol.md: per threshold, the seeds that reached it, the median stop and
    settling steps, the mean structure and its paired change from 1e-8 (mean, and worst seed)."""
    lines = [
        "| KE below (mgd) | seeds | stop (step, median) | settling steps | phi_j | z | z_c | S | chi "
        "| Δz from 1e-8 (worst seed) | Δphi_j, ΔS (worst seed) |",
        "|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for r in tab["rows"]:
        if not r["seeds"]:
            lines.append(f"| {r['threshold']:g} | none | not reached | | | | | | | | |")
            continue
        lines.append(
            f"| {r['threshold']:g} | {', '.join(map(str, r['seeds']))} "
            f"| {r['steps']:,.0f} | {r['settling_steps']:,.0f} "
            f"| {r['phi_j']:.4f} | {r['z']:.3f} | {r['z_c']:.3f} | {r['S']:.4f} | {r['chi']:.4f} "
            f"| {r['dz']:+.4f} ({r['dz_max']:.4f}) | {r['dphi_j_max']:.0e}, {r['dS_max']:.0e} |"
        )
    return "\n".join(lines)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    sub = ap.add_subparsers(dest="cmd", required=True)
    for name in ("pour", "table"):
        p = sub.add_parser(name)
        p.add_argument("--work", type=Path, default=Path("runs/threshold"))
        p.add_argument("--rate", type=float, default=0.2)
        if name == "pour":
            p.add_argument("--jobs", type=int, default=2)
            p.add_argument("--seeds", default=",".join(map(str, SEEDS)))
        else:
            p.add_argument("--json", type=Path, default=None)
            p.add_argument("--docs", type=Path, default=None, help="write the table into this file between its markers")
    a = ap.parse_args()
    if a.cmd == "pour":
        pour_all(a.work, a.rate, a.jobs, [int(v) for v in a.seeds.split(",")])
        return
    tab = table(a.work, a.rate)
    for r in tab["rows"]:
        if r["seeds"]:
            print(
                f"KE < {r['threshold']:g}: {len(r['seeds'])} seeds, stop at step {r['steps']:,.0f} "
                f"(settling {r['settling_steps']:,.0f}); phi_j {r['phi_j']:.4f} ({r['dphi_j']:+.5f}), "
                f"z {r['z']:.3f} ({r['dz']:+.4f}), z_c {r['z_c']:.3f} ({r['dz_c']:+.4f}), "
                f"S {r['S']:.4f} ({r['dS']:+.5f})"
            )
        else:
            print(f"KE < {r['threshold']:g}: not reached")
    if a.json:
        from dimerbase.atomic import write_json

        write_json(a.json, tab)
    if a.docs:
        write_between(a.docs, DOCS_MARK, markdown(tab))


if __name__ == "__main__":
    main()
