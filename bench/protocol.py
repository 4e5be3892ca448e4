"""What moves the numbers: a reference protocol, and one pouring choice changed at a time.

    python bench/protocol.py pour  [--reference paper|first] --work runs/protocol [--alphas 1.4,2,1] [--jobs 2]
                                   [--only NAME,...] [--queue F]
    python bench/protocol.py table [--reference paper|first] --work runs/protocol [--json F] [--readme] [--figure F]

``pour`` runs, for each alpha and seeds 1-3, a reference protocol and each of its ``VARIANTS_OF``:
the reference with one choice changed. Two references, every choice spelt out (so a later change
of ``sim.params.PROTOCOLS`` cannot change what a run directory holds): ``paper`` (``PAPER``,
today's paper protocol, deposition rate 0.2) and ``first`` (``BASE``, the paper protocol as
first written, fix pour's own batches; its table of 2026-12-15 is bench/protocol.json). N = 2000,
box 10, default preset, the paper's stopping rule. Each pour is a ``dimerviz pour`` process (its
own import of sim: the deck and the parameters it runs are read together), resumable, under
``WORK/<reference>/a<alpha>/<variant>-s<seed>``; its structure (the analysis bulk, 5 d from floor
and top) is cached in ``structure.json`` beside it and kept in ``bench/protocol/<reference>/``
(committed: the table rebuilds, and the queue resumes, without the run directories).

``table`` pairs each variant with the base seed by seed (same seed, same fix pour random
stream where the choice leaves it the same) and reports the mean difference of phi_j, z,
z_c, S, chi and Q6 with the standard error of the paired differences (n = 3 seeds: s.d. /
sqrt(3)), the base's own mean and seed s.e., and the cost (wall seconds and steps per pour,
medians). Variants that do not apply to spheres (orientation, fraction) are skipped there, and so
are ``box 14`` (2000 spheres in a 14 d box pile 8.5 d high: no bulk under the paper's 5 d cuts) and
``wall friction 0.5`` (spheres on a frictional wall never settle: the pile drifts on its rolling
floor layer; see VARIANTS).
"""

from __future__ import annotations

import argparse
import json
import statistics
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(HERE))

from common import (  # noqa: E402
    mean_se,
    pour_queue,
    write_between,  # noqa: E402
)
from common import read_queue as read_queue_lines  # noqa: E402
from common import structure as bulk_structure  # noqa: E402

README_MARKS = {  # where each reference's table goes in docs/protocol.md
    "first": ("<!-- protocol table: bench/protocol.py table --readme -->", "<!-- /protocol table -->"),
    "paper": (
        "<!-- protocol table: bench/protocol.py table --reference paper --readme -->",
        "<!-- /protocol table paper -->",
    ),
}
SEEDS = (1, 2, 3)
ALPHAS = (1.4, 2.0, 1.0)
METRICS = ("phi_j", "z", "z_c", "S", "chi", "Q6")
COMMON = dict(n=2000, box=10.0, preset="default")
CUTS = (5.0, 5.0)  # the analysis bulk: d from the floor and from the top (the paper's)
# The reference of the table: the paper protocol as first written, before its silent choices were
# measured (PROTOCOLS["paper"] is this with fraction="true"). Every choice spelt out.
BASE = dict(
    protocol="paper",
    floor="wall-hertz",
    wall_friction=0.0,
    insertion="floor",
    insert_lo=30.0,
    insert_hi=40.0,
    fraction="lammps",
    insert_fraction=0.3,
    orientation="lammps",
    template_axis="x",
    rate=0.0,  # fix pour's own batch (insert_fraction): the table predates the deposition rate (bench/rate.py)
    insert_every=0,
)
# The reference of the second table: today's paper protocol (sim.params.PROTOCOLS["paper"]), the
# first table's with the true fraction and the deposition rate 0.2 sqrt(gd), spelt out as well.
PAPER = {**BASE, "fraction": "true", "rate": 0.2}
REFERENCES = {"first": BASE, "paper": PAPER}
# name -> (what changes, the change, applies to spheres)
VARIANTS = {
    "floor flat": ("floor", dict(floor="flat"), True),
    "floor rough": ("floor", dict(floor="rough"), True),
    # not for spheres: on a frictional wall the floor layer rolls without slipping and the frictionless
    # pile rides on it; the lateral momentum the wall gave it is never damped, so the pile drifts as a
    # whole (seed 1: every sphere at v = (0.0009, 0.0051, 0) sqrt(gd), KE 1.4e-5 mgd at 3,000,000 steps)
    # and never meets the stopping rule. Dimers cannot roll: they settle.
    "wall friction 0.5": ("floor (silent: wall friction)", dict(wall_friction=0.5), False),
    "insert just above pile": ("insertion height", dict(insertion="pile"), True),
    "insert twice as high": ("insertion height", dict(insert_lo=60.0, insert_hi=80.0), True),
    "fraction true": ("insertion fraction (silent: vol)", dict(fraction="true"), False),
    "batches every 1000 steps": ("insertion schedule", dict(insert_every=1000), True),
    "orientation xyz": ("orientation", dict(orientation="xyz"), False),
    "orientation uniform": ("orientation", dict(orientation="uniform"), False),
    "template axis z": ("orientation (silent: template axis)", dict(template_axis="z"), False),
    "N 4000": ("pile height", dict(n=4000), True),
    # not for spheres: 2000 spheres in a 14 d box pile 8.5 d high, less than the 10 d of the cuts (no bulk)
    "box 14": ("pile height", dict(box=14.0), False),
    # only against "paper": the rate's alternative, fix pour's own batch of 0.3 of the true volume
    # (the dimerviz-2 protocol)
    "fix pour's batch": ("deposition rate", dict(rate=0.0), True),
}
# Which variants each reference takes: with a rate, fix pour's vol comes from it (so the fraction is
# unused) and its own schedule is required (so no batches every 1000 steps).
VARIANTS_OF = {
    "first": [v for v in VARIANTS if v != "fix pour's batch"],
    "paper": [v for v in VARIANTS if v not in ("fraction true", "batches every 1000 steps")],
}


def slug(name: str) -> str:
    return name.replace(" ", "-")


def params_of(ref: str, alpha: float, variant: str | None, seed: int) -> dict:
    p = {**COMMON, **REFERENCES[ref], "alpha": alpha, "seed": seed}
    if variant is not None:
        p.update(VARIANTS[variant][1])
    return p


def run_dir(work: Path, ref: str, alpha: float, variant: str | None, seed: int) -> Path:
    return work / ref / f"a{alpha:g}" / f"{slug(variant or 'paper')}-s{seed}"


# One committed JSON per finished pour (bench/protocol/<reference>/): the tables rebuild without the
# run directories. Against "paper", the reference and "fix pour's batch" are bench/rate.py's pours at
# rate 0.2 and at fix pour's fraction (the same parameters: params_of("paper", ...) is rate.py's
# params_of), kept in bench/rate/ and not poured twice.
KEPT = HERE / "protocol"
RATE_KEPT = HERE / "rate"  # bench/rate.py's KEPT
IN_RATE_SWEEP = {None: "r0.2", "fix pour's batch": "fraction"}


def kept_path(ref: str, alpha: float, variant: str | None, seed: int) -> Path:
    if ref == "paper" and variant in IN_RATE_SWEEP:
        return RATE_KEPT / f"a{alpha:g}-{IN_RATE_SWEEP[variant]}-s{seed}.json"
    return KEPT / ref / f"a{alpha:g}-{slug(variant or 'paper')}-s{seed}.json"


def structure(d: Path) -> dict:
    """The analysis bulk's numbers (common.structure) and the drop height, cached in structure.json."""
    cache = d / "structure.json"
    if cache.exists():
        return json.loads(cache.read_text())
    from dimerbase.atomic import write_json

    out, _, _ = bulk_structure(d, CUTS)
    out["drop_height"] = json.loads((d / "run.json").read_text()).get("drop_height")
    write_json(cache, out)
    return out


def finished(work: Path, ref: str, *job) -> dict | None:
    """A pour's structure: from its run directory (then kept), else from what was kept, else None."""
    d, kept = run_dir(work, ref, *job), kept_path(ref, *job)
    if (d / "run.json").exists():
        st = structure(d)
        if not kept.exists():
            from dimerbase.atomic import write_json

            write_json(kept, st)
        return st
    return json.loads(kept.read_text()) if kept.exists() else None


def applies(ref: str, alpha: float, variant: str | None) -> bool:
    return variant is None or (variant in VARIANTS_OF[ref] and (alpha != 1.0 or VARIANTS[variant][2]))


def jobs(ref: str, alphas, only=None) -> list[tuple[float, str | None, int]]:
    """Every (alpha, variant, seed), seed-major within an alpha so a partial run has whole seeds."""
    out = []
    for a in alphas:
        for s in SEEDS:
            for v in [None, *VARIANTS_OF[ref]]:
                if applies(ref, a, v) and not (only and (v or "paper") not in only):
                    out.append((a, v, s))
    return out


def read_queue(path: Path) -> list[tuple[float, str | None, int]]:
    """Jobs from a queue file, one per line: ``alpha | variant | seed`` (variant "paper" for the base)."""
    return read_queue_lines(path, lambda a, v, s: (float(a), None if v == "paper" else v, int(s)))


def _line(job, st) -> str:
    a, v, s = job
    return (
        f"alpha {a:g} {v or 'paper'} seed {s}: phi_j {st['phi_j']:.4f} z {st['z']:.3f} z_c {st['z_c']:.3f} "
        f"S {st['S']:.4f} chi {st['chi']:.4f} Q6 {st['Q6']:.4f} {st['wall_seconds']:.0f} s {st['steps']} steps"
    )


def pour_all(work: Path, ref: str, alphas, n_jobs: int, only=None, queue: Path | None = None) -> None:
    """Run the jobs ``n_jobs`` at a time (common.pour_queue), keeping each one's structure as it lands;
    with ``queue`` the job list is re-read from that file whenever a slot frees, so the order can be
    changed while it runs; without it, ``jobs(ref, alphas, only)``. Kept pours are not poured again."""

    def todo():
        listed = read_queue(queue) if queue else jobs(ref, alphas, only)
        for a, v, _ in listed:
            if not applies(ref, a, v):
                raise SystemExit(f"Error: {queue}: {v!r} does not apply at alpha {a:g} against {ref!r}")
        return [j for j in listed if not kept_path(ref, *j).exists() or (run_dir(work, ref, *j) / "run.json").exists()]

    pour_queue(
        work / ref,
        n_jobs,
        todo,
        lambda *job: run_dir(work, ref, *job),
        lambda *job: params_of(ref, *job),
        lambda job, d: _line(job, finished(work, ref, *job)),
    )


def table(work: Path, ref: str, alphas=ALPHAS) -> dict:
    """Base means and paired differences per alpha and variant, from the finished pours (run
    directories or what was kept of them)."""
    out = {}
    for a in alphas:
        base = {s: st for s in SEEDS if (st := finished(work, ref, a, None, s))}
        if not base:
            continue
        row = {
            "base": {m: mean_se([b[m] for b in base.values()]) for m in METRICS},
            "base_cost": {
                "wall_seconds": statistics.median(b["wall_seconds"] for b in base.values()),
                "steps": statistics.median(b["steps"] for b in base.values()),
            },
            "seeds": sorted(base),
            "variants": {},
        }
        for v in VARIANTS_OF[ref]:
            group, change, _ = VARIANTS[v]
            if not applies(ref, a, v):
                continue
            got = {s: st for s in base if (st := finished(work, ref, a, v, s))}
            if not got:
                continue
            diff = {m: mean_se([got[s][m] - base[s][m] for s in got]) for m in METRICS}
            row["variants"][v] = {
                "group": group,
                "change": change,
                "seeds": sorted(got),
                "diff": diff,
                "mean": {m: statistics.fmean(g[m] for g in got.values()) for m in METRICS},
                "wall_seconds": statistics.median(g["wall_seconds"] for g in got.values()),
                "steps": statistics.median(g["steps"] for g in got.values()),
                "all_settled": all(g["settled"] for g in got.values()),
            }
        out[f"{a:g}"] = row
    return out


# What the paper states at alpha = 1.4 (section 3) and how far off counts as one unit: the
# acceptance tolerances set when the protocol was chosen for phi_j and S, chi ~ -2 S so twice S's, z's seed scatter x 5.
PAPER_AT = {
    "1.4": {"phi_j": (0.707, 0.002), "z": (10.28, 0.05), "S": (-0.16, 0.01), "chi": (0.32, 0.02)},
    # at alpha = 2 the paper states z (10.28 for alpha > 1.2) and S (about -0.16 beyond alpha_max)
    "2": {"z": (10.28, 0.05), "S": (-0.16, 0.01)},
}
SPHERES_NOT_MEASURED = (
    "Not for spheres: the orientation and fraction rows (no axis; the same `vol`), *box 14* (2000 spheres "
    "in a 14 d box pile 8.5 d high: no bulk under the 5 d cuts) and *wall friction 0.5*: on a frictional "
    "wall the spheres' pile never settles. Seed 1 ran to its 3,000,000-step limit with every sphere "
    "drifting at the same v = (0.0009, 0.0051, 0) sqrt(gd) (KE 1.4e-5 mgd): the floor layer rolls "
    "without slipping (measured from its checkpoint: contact-point slip 1e-9 against the drift's 5e-3 "
    "sqrt(gd)) and the frictionless pile rides on it, so the lateral momentum the wall gave it is "
    "never damped. Dimers cannot roll, and settle."
)
SILENT = ("wall friction 0.5", "fraction true", "template axis z")


def distance_to_paper(values: dict, alpha: str = "1.4") -> float:
    """sum over the paper's stated numbers at ``alpha`` of ((value - paper) / tolerance)^2 (PAPER_AT):
    the rule that picks the paper protocol's silent choices (the option with the smaller distance,
    summed over the alphas where both options were measured)."""
    return sum(((values[m] - ref) / tol) ** 2 for m, (ref, tol) in PAPER_AT[alpha].items())


def silent_choices(tab: dict) -> list[str]:
    """The rule applied: the reference's distance and each silent alternative's (reference + its paired
    difference), per alpha and summed over the alphas measured for both."""
    out = []
    for v in SILENT:
        parts = {}
        for a in PAPER_AT:
            row = tab.get(a)
            if row and v in row["variants"]:
                base = {m: row["base"][m][0] for m in PAPER_AT[a]}
                alt = {m: base[m] + row["variants"][v]["diff"][m][0] for m in PAPER_AT[a]}
                parts[a] = (distance_to_paper(base, a), distance_to_paper(alt, a))
        if parts:
            each = ", ".join(f"alpha {a}: {b:.2f} against {c:.2f}" for a, (b, c) in parts.items())
            tot = (sum(b for b, _ in parts.values()), sum(c for _, c in parts.values()))
            out.append(f"{v}: reference against it {each}; sum {tot[0]:.2f} against {tot[1]:.2f}")
    return out


REFERENCE_TEXT = {
    "first": "Reference: the paper's explicit choices (`wall-hertz` floor, region 30-40 d above the floor, one "
    "fix pour template, fix pour's schedule) with its silent ones at wall friction 0, fix pour's `vol` "
    "as LAMMPS counts it and the template along x. The `dimerviz-2` protocol is the reference "
    'with `--fraction true` (the row "fraction true"; for spheres the two are the same).',
    "paper": "Reference: today's `paper` protocol (the default): the first table's reference with the true "
    "fraction and particles arriving at the deposition rate 0.2 sqrt(gd). Its pours and those of the row "
    "\"fix pour's batch\" (the `dimerviz-2` protocol) are bench/rate.py's at rate 0.2 and at fix pour's "
    "fraction. Not here: the fraction (a rate sets fix pour's `vol`) and batches every 1000 steps (a rate "
    "needs fix pour's own schedule).",
}


def markdown(tab: dict, ref: str = "first") -> str:
    """The sensitivity table as Markdown: one block per alpha, differences from the reference."""
    lines = [REFERENCE_TEXT[ref], ""]
    for a, row in tab.items():
        b = row["base"]
        lines.append(
            f"**alpha = {a}{' (spheres: no axis, so no S or chi; z_c = z)' if a == '1' else ''}** "
            f"(reference, seeds {', '.join(map(str, row['seeds']))}: "
            + ", ".join(f"{m} {b[m][0]:.4f} ± {b[m][1]:.4f}" for m in METRICS if b[m][0] == b[m][0])
            + f"; {row['base_cost']['wall_seconds']:.0f} s, {row['base_cost']['steps']:.0f} steps per pour)"
        )
        lines.append("")
        lines.append(
            "| change from the reference | " + " | ".join(f"Δ{m}" for m in METRICS) + " | s per pour | steps |"
        )
        lines.append("|---|" + "---|" * (len(METRICS) + 2))
        for v, r in row["variants"].items():
            cells = []
            for m in METRICS:
                d, se = r["diff"][m]
                big = abs(d) > 3 * se if se == se and se > 0 else False
                cell = "—" if d != d else (f"{d:+.4f} ± {se:.4f}" if se == se else f"{d:+.4f}")
                cells.append(f"**{cell}**" if big else cell)
            k = len(r["seeds"])
            n = "" if k == len(row["seeds"]) else f" ({k} seed{'s' * (k > 1)})"
            lines.append(f"| {v}{n} | " + " | ".join(cells) + f" | {r['wall_seconds']:.0f} | {r['steps']:.0f} |")
        if a == "1":
            lines += ["", SPHERES_NOT_MEASURED]
        lines.append("")
    lines.append("Bold: the difference exceeds 3 standard errors of the paired (same-seed) differences.")
    sc = silent_choices(tab)
    if sc:
        lines += [
            "",
            "Silent choices (the paper protocol takes the option nearer the paper's stated numbers; "
            "distance as in `bench/protocol.py` PAPER_AT): " + "; ".join(sc) + ".",
        ]
    return "\n".join(lines)


def figure(tab: dict, path: Path, ref: str = "first") -> Path:
    """One panel per metric: each change's paired difference from the reference, +-2 s.e., per alpha."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    names = VARIANTS_OF[ref]
    fig, axes = plt.subplots(1, len(METRICS), figsize=(3.1 * len(METRICS), 0.36 * len(names) + 1.6), sharey=True)
    colours = {"1.4": "tab:blue", "2": "tab:red", "1": "tab:green"}
    for k, (ax, m) in enumerate(zip(axes, METRICS)):
        for j, (a, row) in enumerate(tab.items()):
            ys, xs, es = [], [], []
            for i, v in enumerate(names):
                if v in row["variants"]:
                    d, se = row["variants"][v]["diff"][m]
                    ys.append(i + 0.22 * (j - 1)), xs.append(d), es.append(2 * se if se == se else 0.0)
            ax.errorbar(
                xs,
                ys,
                xerr=es,
                fmt="o",
                ms=4,
                capsize=2,
                color=colours.get(a, "k"),
                label=f"alpha = {a}" if k == 0 else None,
            )
        ax.axvline(0, color="0.5", lw=0.8)
        ax.set_title(f"\u0394{m}")
        ax.grid(axis="x", alpha=0.3)
    axes[0].set_yticks(range(len(names)), names)
    axes[0].invert_yaxis()
    fig.legend(loc="upper left", fontsize=8, frameon=False)
    fig.suptitle(
        f"Change from the {'paper protocol (rate 0.2)' if ref == 'paper' else 'first reference protocol'} "
        "(same-seed mean difference, bars +-2 s.e.; N = 2000, box 10)",
        fontsize=10,
    )
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("what", choices=["pour", "table"])
    ap.add_argument(
        "--work", type=Path, default=ROOT / "runs" / "protocol", help="run directories go in WORK/REFERENCE/"
    )
    ap.add_argument(
        "--reference",
        choices=REFERENCES,
        default="paper",
        help="the protocol the variants change: today's paper protocol, or the first table's (before the rate)",
    )
    ap.add_argument("--alphas", default=",".join(f"{a:g}" for a in ALPHAS))
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--only", help="comma-separated variant names ('paper' for the base)")
    ap.add_argument("--queue", type=Path, help="job list re-read as slots free: lines 'alpha | variant | seed'")
    ap.add_argument("--json", type=Path)
    ap.add_argument("--readme", action="store_true", help="write the table into docs/protocol.md between its markers")
    ap.add_argument("--figure", type=Path, help="write the differences as a PNG figure")
    a = ap.parse_args(argv)
    alphas = [float(x) for x in a.alphas.split(",")]
    if a.what == "pour":
        pour_all(a.work, a.reference, alphas, a.jobs, set(a.only.split(",")) if a.only else None, a.queue)
        return 0
    tab = table(a.work, a.reference, alphas)
    if not tab:
        raise SystemExit(
            f"Error: no finished pour of reference {a.reference!r} under {a.work / a.reference} or in "
            f"{KEPT / a.reference}: pour them first (`pour --reference {a.reference}`)"
            + ("; the table of 2026-12-15 is bench/protocol.json" if a.reference == "first" else "")
        )
    print(markdown(tab, a.reference))
    if a.json:
        a.json.write_text(json.dumps(tab, indent=1) + "\n")
    if a.figure:
        figure(tab, a.figure, a.reference)
    if a.readme:
        write_between(ROOT / "docs" / "protocol.md", README_MARKS[a.reference], markdown(tab, a.reference))
    return 0


if __name__ == "__main__":
    sys.exit(main())
