"""When may a pour stop? Each stopping rule's saving against its error, read off the stopping study.

    .venv/bin/dimerviz study --config bench/studies/stopping.toml --out runs/bench/stopping
    python bench/run.py --only stopping --work runs/bench      (row 8b: rules(runs/bench/stopping))

The study pours the full protocol (the preset's KE threshold) at alpha 1.05 / 1.4 / 2, seeds 1-3,
with a trajectory frame every 5,000 steps, and replays every frame into the run's replay.json
(``dimerviz.replay``: phi_j, z, z_c, S, chi, the bulk's kinetic energy and a digest of its contact
network); its quench variant pours the same seeds with the opt-in drag. For each rule below this
finds the first frame at which the rule would have stopped the pour: the difference of the
structure there from the pour's final state is the rule's error, the steps after it its saving.
Every rule is read off the same trajectory, so the comparison is paired seed by seed, and the
seeds' standard error of the metric itself is the yardstick.

Rules (at frame resolution; a rule checked more often can only stop earlier):
- ``ke < X``: kinetic energy per particle (mgd, thermo every 1,000 steps) below X.
- ``bulk ke < X``: the same over the analysis bulk only (5 d from floor and top).
- ``frozen K``: the bulk's contact network and phi_j (to 1e-5) unchanged over the last K frames.
- ``quench below X``: not a rule but other late dynamics (``PourParams.quench_below``): its own
  pours, whose final state is compared with the full pour's.
"""

from __future__ import annotations

import json
import statistics
import sys
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent))

METRICS = ("phi_j", "z", "z_c", "S", "chi")
KE_RULES = (1e-5, 1e-6, 1e-7)
FROZEN_RULES = (2, 3, 4)


def thermo(log: Path) -> dict[str, np.ndarray]:
    """Columns of the thermo lines of the settling phase, by name
    ({"Step": ..., "v_keper": ...}); NaN where a row lacks a column (a pour resumed on a deck that
    logs more). A step that ends one run and starts the next is listed twice."""
    text = log.read_text(errors="replace")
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


def _final(d: Path) -> dict:
    """The final packing's METRICS, as the study analysed it (its analysis.json: the replay's cuts)."""
    a = json.loads((d / "analysis.json").read_text())
    return {m: a[m] for m in METRICS}


def stop_frames(frames: list[dict], log: Path) -> dict:
    """Index into ``frames`` (replay.json's, from the end of insertion) at which each rule stops
    (None: not before the end). A rule read from the thermo log stops at its first thermo step past
    the threshold, with the structure of the last frame at or before it (less settled: the error is
    if anything overstated). The bulk KE is the deck's ``v_kebulk`` where logged, else the frames'."""
    steps = np.array([f["step"] for f in frames])
    th = thermo(log)

    def at_or_before(step):
        return None if step is None else max(0, int(np.searchsorted(steps, step, side="right")) - 1)

    bulk = np.array([f["bulk_ke_per_particle"] for f in frames], float)
    logged = th["Step"][np.isfinite(th["v_kebulk"])] if "v_kebulk" in th else np.array([])
    first_logged = logged[0] if len(logged) else np.inf
    out = {}
    for thr in KE_RULES:
        below = th["Step"][th["v_keper"] < thr]
        out[f"ke < {thr:g}"] = at_or_before(below[0] if len(below) else None)
    for thr in (*KE_RULES, 1e-8):  # 1e-8: the preset's own threshold, on the bulk only
        cand = [int(k) for k in np.flatnonzero((bulk < thr) & (steps < first_logged))[:1]]
        below = th["Step"][th["v_kebulk"] < thr] if "v_kebulk" in th else []
        cand += [at_or_before(below[0])] if len(below) else []
        out[f"bulk ke < {thr:g}"] = min(cand) if cand else None
    for K in FROZEN_RULES:
        out[f"frozen {K}"] = next(
            (k for k in range(K, len(frames))
             if len({w["contacts_digest"] for w in frames[k - K : k + 1]}) == 1
             and np.ptp([w["phi_j"] for w in frames[k - K : k + 1]]) < 1e-5),
            None,
        )  # fmt: skip
    return out


def rules(root: Path) -> dict:
    """Per alpha: the seeds' standard error of each metric, the full pours' mean, and per rule the
    steps it takes (fraction of the full pour's) and its difference from the full pour, seed by seed."""
    runs = {}
    for d in sorted((root / "runs").glob("*/replay.json")):
        d = d.parent
        p = json.loads((d / "params.json").read_text())
        runs[(p["alpha"], p["seed"], bool(p.get("quench_below")))] = d
    table = {}
    for alpha in sorted({a for a, _, q in runs if not q}):
        per_rule, finals = {}, []
        for (a, seed, q), d in sorted(runs.items()):
            if a != alpha or q:
                continue
            run = json.loads((d / "run.json").read_text())
            final, total = _final(d), run["steps"]
            finals.append(final)
            frames = [f for f in json.loads((d / "replay.json").read_text())["frames"]
                      if f["step"] >= run["insertion"]["end_step"]]  # fmt: skip
            stops = {
                r: (frames[k] if k is not None else None) for r, k in stop_frames(frames, d / "log.lammps").items()
            }
            if (alpha, seed, True) in runs:  # the quench pour of this seed, against the full one
                qd = runs[(alpha, seed, True)]
                stops["quench below 1e-6"] = {"step": json.loads((qd / "run.json").read_text())["steps"],
                                              **_final(qd)}  # fmt: skip
            for rule, fr in stops.items():
                row = per_rule.setdefault(rule, {"steps_fraction": [], **{m: [] for m in METRICS}})
                row["steps_fraction"].append((fr["step"] if fr else total) / total)
                for m in METRICS:
                    row[m].append((fr[m] if fr else final[m]) - final[m])
        se = {m: statistics.stdev([f[m] for f in finals]) / len(finals) ** 0.5 if len(finals) > 1 else None
              for m in METRICS}  # fmt: skip
        full = {m: statistics.mean(f[m] for f in finals) for m in METRICS}
        table[f"{alpha:g}"] = {"n_seeds": len(finals), "seed_standard_error": se, "full": full, "rules": per_rule}
    return table
