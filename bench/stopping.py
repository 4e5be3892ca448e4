"""When may a pour stop? Stopping rules measured, steps saved against error.

    python bench/stopping.py pour --work runs/stopping [--jobs 2]
    python bench/stopping.py rules --work runs/stopping [--json bench/stopping.json]

``pour`` runs the full protocol (the KE threshold of the preset) for N = 2000,
box 10, default preset, alpha 1.05 / 1.4 / 2, seeds 1-3, with a trajectory frame
(all atoms, full precision, velocities) every ``FRAME_EVERY`` steps. ``rules``
then replays each pour: for every frame it computes the structure (phi_j, z, z_c,
S, chi, type fractions; ``dimerviz.analysis.analyze``) and, for each candidate
rule, finds the first frame at which that rule would have stopped the pour. The
difference of the structure there from the pour's final state is the rule's
error, the steps after it its saving. Because every rule is read off the same
trajectory, the comparison is paired seed by seed: no seed scatter enters a
difference, and the seeds' standard error of the metric itself is the yardstick.

Rules (all evaluated at frame resolution; a rule checked more often can only stop earlier):
- ``ke < X``: kinetic energy per particle (mgd, thermo every 1,000 steps) below X.
- ``bulk ke < X``: the same over dimers in the analysis bulk only (5 d from floor and top).
- ``frozen K``: the bulk's contact network (pairs of touching dimers) and phi_j (to 1e-5)
  unchanged over the last K frames.
- ``quench below X``: not a stopping rule but a change of the late dynamics (viscous drag on
  every atom once KE < X, ``PourParams.quench_below``), so it needs pours of its own
  (``pour --quench``): the same seeds, identical to the full pour until the quench starts;
  its final state is compared with the full pour's.
"""

from __future__ import annotations

import argparse
import json
import statistics
import sys
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent))

ALPHAS = (1.05, 1.4, 2.0)
SEEDS = (1, 2, 3)
FRAME_EVERY = 5000
METRICS = ("phi_j", "z", "z_c", "S", "chi", "f1", "f2", "f3")
KE_RULES = (1e-5, 1e-6, 1e-7)
QUENCH_BELOW = 1e-6
FROZEN_RULES = (2, 3, 4)


def run_dir(work: Path, alpha: float, seed: int) -> Path:
    return work / f"a{alpha:g}-s{seed}"


def pour_one(args) -> str:
    import sim

    work, alpha, seed, *quench = args
    if quench:
        p = sim.PourParams(
            alpha=alpha, n=2000, box=10.0, seed=seed, preset="default", protocol="dimerviz-1", quench_below=QUENCH_BELOW
        )
        out = work / f"a{alpha:g}-s{seed}-quench"
    else:
        p = sim.PourParams(
            alpha=alpha, n=2000, box=10.0, seed=seed, preset="default", protocol="dimerviz-1", traj_every=FRAME_EVERY
        )
        out = run_dir(work, alpha, seed)
    meta = sim.pour(p, out, resume=True, progress=False)
    return f"alpha {alpha:g} seed {seed}: {meta['steps']} steps, {meta['wall_seconds']:.0f} s"


def frame_structure(path: Path, timestep: int) -> dict:
    """Structure and bulk kinetic energy of one trajectory frame."""
    from dimerviz.analysis import analyze
    from dimerviz.readers import read_dump_frame, read_packing

    p = read_packing(path, timestep=timestep)
    res = analyze(p, degrees=(6,))
    fr = read_dump_frame(path, timestep)
    c = fr.columns
    v2 = c["vx"] ** 2 + c["vy"] ** 2 + c["vz"] ** 2
    mol = c["mol"].astype(np.int64)
    keep = mol > 0
    # per dimer: sum over its two spheres of 1/2 m v^2, m = pi/6; in mgd
    ids, inv = np.unique(mol[keep], return_inverse=True)
    ke = np.bincount(inv, weights=0.5 * v2[keep])  # 1/2 m v^2 in units of mgd: m cancels
    order_ = np.searchsorted(ids, p.body_id)
    bulk_ke = float(ke[order_][res.bulk].mean())
    c_ = res.contacts
    both = res.bulk[c_.pair_a] & res.bulk[c_.pair_b]
    pairs = set(zip(p.body_id[c_.pair_a[both]].tolist(), p.body_id[c_.pair_b[both]].tolist()))
    return {
        "step": timestep,
        **headline(res),
        "bulk_ke": bulk_ke,
        "pairs": sorted(pairs),
    }


def thermo(log: Path, settling_only: bool = True) -> dict[str, np.ndarray]:
    """Columns of the thermo lines of the settling phase (or of the whole pour), by name
    ({"Step": ..., "v_keper": ...}).

    A column missing from some rows (a pour resumed on a deck that logs more) is NaN there. A step
    that ends one run and starts the next is listed twice.
    """
    text = log.read_text(errors="replace")
    if settling_only:
        text = text.partition("DIMERVIZ phase settle")[2]
    cols, rows = None, []
    for line in text.splitlines():
        f = line.split()
        if f[:1] == ["Step"]:
            cols = f
            continue
        if cols and len(f) == len(cols):
            try:
                rows.append(dict(zip(cols, map(float, f))))
                continue
            except ValueError:
                pass
        cols = None
    names = {k for r in rows for k in r}
    return {k: np.array([r.get(k, np.nan) for r in rows]) for k in names}


def replay(d: Path) -> dict:
    """Every frame's structure after insertion, cached in ``d/frames.json``."""
    cache = d / "frames.json"
    from dimerviz.readers import read_dump_frames

    run = json.loads((d / "run.json").read_text())
    if cache.exists():
        return json.loads(cache.read_text())
    end = run["insertion"]["end_step"]
    steps = sorted({fr.timestep for fr in read_dump_frames(d / "traj.dump") if fr.timestep >= end})
    frames = [frame_structure(d / "traj.dump", s) for s in steps]
    final = run_structure(d)
    out = {
        "run": {"steps": run["steps"], "insertion_end": end, "wall_seconds": run["wall_seconds"]},
        "frames": frames,
        "final": final,
    }
    cache.write_text(json.dumps(out))
    return out


def run_structure(d: Path) -> dict:
    """phi_j, z, z_c, S, chi and type fractions 1-3 of a run directory's final packing (default bulk)."""
    from dimerviz.analysis import analyze
    from dimerviz.readers import read_packing

    return headline(analyze(read_packing(d), degrees=(6,)))


def headline(res) -> dict:
    """phi_j, z, z_c, S, chi and the fractions of contact Types 1-3 of an analysis."""
    f = res.type_fractions
    return {
        "phi_j": res.phi_j,
        "z": res.z,
        "z_c": res.z_c,
        "S": res.nematic.S,
        "chi": res.nematic.chi,
        "f1": f[0],
        "f2": f[1],
        "f3": f[2],
    }


def stop_frames(rep: dict, log: Path) -> dict:
    """Index of the frame at which each rule stops (None: not before the end).

    A rule read from the thermo log (every 1,000 steps) stops at the first thermo step past
    its threshold; its structure is that of the last frame at or before that step, which
    is less settled than the rule's own stop, so the error is if anything overstated.
    The bulk KE is the deck's own ``v_kebulk`` where the log has it, else the frames'.
    """
    frames = rep["frames"]
    steps = np.array([f["step"] for f in frames])
    th = thermo(log)

    def at_or_before(step):
        return None if step is None else max(0, int(np.searchsorted(steps, step, side="right")) - 1)

    bulk_frames = np.array([f["bulk_ke"] for f in frames])
    logged = th["Step"][np.isfinite(th["v_kebulk"])] if "v_kebulk" in th else np.array([])
    first_logged = logged[0] if len(logged) else np.inf

    def bulk_stop(thr):
        """First step with the bulk KE below thr: the deck's v_kebulk where logged, the frames' before."""
        cand = []
        if "v_kebulk" in th:
            below = th["Step"][th["v_kebulk"] < thr]
            if len(below):
                cand.append(at_or_before(below[0]))
        hit = np.flatnonzero((bulk_frames < thr) & (steps < first_logged))
        if len(hit):
            cand.append(int(hit[0]))
        return min(cand) if cand else None

    out = {}
    for thr in KE_RULES:
        below = th["Step"][th["v_keper"] < thr]
        out[f"ke < {thr:g}"] = at_or_before(below[0] if len(below) else None)
    for thr in (*KE_RULES, 1e-8):  # 1e-8: the preset's own threshold, on the bulk only
        out[f"bulk ke < {thr:g}"] = bulk_stop(thr)
    for K in FROZEN_RULES:
        hit = None
        for k in range(K, len(frames)):
            win = frames[k - K : k + 1]
            if (
                all(w["pairs"] == win[0]["pairs"] for w in win)
                and max(w["phi_j"] for w in win) - min(w["phi_j"] for w in win) < 1e-5
            ):
                hit = k
                break
        out[f"frozen {K}"] = hit
    return out


def rules(work: Path) -> dict:
    table = {}
    for alpha in ALPHAS:
        per_rule = {}
        finals = []
        for seed in SEEDS:
            d = run_dir(work, alpha, seed)
            if not (d / "run.json").exists():
                continue
            rep = replay(d)
            finals.append(rep["final"])
            total = rep["run"]["steps"]
            q = work / f"a{alpha:g}-s{seed}-quench"
            if (q / "run.json").exists():
                qs = run_structure(q)
                row = per_rule.setdefault(
                    f"quench below {QUENCH_BELOW:g}", {"steps_fraction": [], **{m: [] for m in METRICS}}
                )
                row["steps_fraction"].append(json.loads((q / "run.json").read_text())["steps"] / total)
                for m in METRICS:
                    row[m].append(qs[m] - rep["final"][m])
            for rule, k in stop_frames(rep, d / "log.lammps").items():
                fr = rep["frames"][k] if k is not None else None
                stop = fr["step"] if fr else total
                row = per_rule.setdefault(rule, {"steps_fraction": [], **{m: [] for m in METRICS}})
                row["steps_fraction"].append(stop / total)
                for m in METRICS:
                    row[m].append((fr[m] if fr else rep["final"][m]) - rep["final"][m])
        if not finals:
            continue
        se = {
            m: statistics.stdev([f[m] for f in finals]) / len(finals) ** 0.5 if len(finals) > 1 else None
            for m in METRICS
        }
        table[f"{alpha:g}"] = {
            "n_seeds": len(finals),
            "seed_standard_error": se,
            "full": {m: statistics.mean(f[m] for f in finals) for m in METRICS},
            "rules": per_rule,
        }
    return table


def print_table(table: dict) -> None:
    for alpha, t in table.items():
        print(
            f"alpha {alpha} ({t['n_seeds']} seeds); seed standard error: "
            + ", ".join(f"{m} {v:.2g}" for m, v in t["seed_standard_error"].items() if v is not None)
        )
        for rule, r in t["rules"].items():
            worst = {m: max(abs(x) for x in r[m]) for m in METRICS}
            print(
                f"  {rule:16s} steps {statistics.mean(r['steps_fraction']):.2f} of full  max |diff| "
                + ", ".join(f"{m} {worst[m]:.1e}" for m in METRICS)
            )


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("what", choices=["pour", "rules"])
    ap.add_argument("--work", type=Path, default=Path("runs/stopping"))
    ap.add_argument("--jobs", type=int, default=1)
    ap.add_argument("--alphas", default=",".join(f"{a:g}" for a in ALPHAS))
    ap.add_argument("--json", type=Path)
    ap.add_argument("--quench", action="store_true", help="pour the quench variants (quench_below = QUENCH_BELOW)")
    a = ap.parse_args(argv)
    alphas = [float(x) for x in a.alphas.split(",")]
    if a.what == "pour":
        tasks = [(a.work, al, s, *(["quench"] if a.quench else [])) for al in alphas for s in SEEDS]
        with ProcessPoolExecutor(a.jobs) as ex:
            for line in ex.map(pour_one, tasks):
                print(line, flush=True)
    else:
        table = rules(a.work)
        print_table(table)
        if a.json:
            a.json.write_text(json.dumps(table, indent=1))


if __name__ == "__main__":
    main()
