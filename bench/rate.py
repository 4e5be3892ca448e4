"""The deposition rate: structure and cost of a pour against how fast particles arrive.

    python bench/rate.py pour  --work runs/rate [--jobs 2] [--queue runs/rate/queue.txt]
    python bench/rate.py table --work runs/rate [--json bench/rate.json] [--figure bench/rate.png]

``pour`` runs, at alpha 1.4, 1 and 2 and seeds 1-3, the paper protocol (every choice spelt
out, as bench/protocol.py's ``BASE``, with the true fraction) at each deposition rate of
``RATES`` (``PourParams.rate``, particle volume per d^2 per sqrt(d/g)), and at fix pour's own
fraction 0.3 ("fraction": the default before the rate, saturated), N = 2000, box 10, default
preset. Each pour is a resumable ``dimerviz pour`` process under
``WORK/a<alpha>/<rate>-s<seed>``; with ``--queue`` the job list (one ``alpha | rate | seed``
per line, rate a number or "fraction") is re-read whenever a slot frees, so it can be
reordered while it runs. Each finished pour's structure is cached in ``structure.json``.

``table`` gives, per alpha and rate, the mean and seed s.e. of phi_j, z, z_c, S, chi, Q6,
qbar6, the type fractions, the steps and seconds, against the realised rate (run.json's
``deposition_rate``), and the collapse test: phi_j(alpha, R) = a_alpha + b x + c x^2 with x =
log10 of the volume rate or of the number rate, fitted to every pour; the measure whose fit
leaves the smaller residual is the one that puts the alphas on one curve. For spheres it
adds Q6 and qbar6 in 2 d height bands, to tell a floor crystal from order in the bulk.
"""

from __future__ import annotations

import argparse
import json
import math
import statistics
import sys
from pathlib import Path

import numpy as np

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
from protocol import BASE  # noqa: E402  (the table's reference: every choice spelt out)

ALPHAS = (1.4, 1.0, 2.0)
SEEDS = (1, 2, 3)
RATES = (0.25, 0.2, 0.15, 0.1, 0.05, 0.025, 0.0125)  # sqrt(gd), particle volume per d^2 per sqrt(d/g)
COMMON = dict(n=2000, box=10.0, preset="default")
METRICS = ("phi_j", "z", "z_c", "S", "chi", "Q6", "qbar6", "f1", "f2", "f3", "f4", "f5")
BAND = 2.0  # d, the height bands of Q6 and qbar6
DOCS_MARK = ("<!-- rate table: bench/rate.py table --docs -->", "<!-- /rate table -->")


def params_of(alpha: float, rate: float | None, seed: int) -> dict:
    """A pour's parameters; ``rate`` None: fix pour's fraction 0.3 of the true volume (no rate)."""
    return {**COMMON, **BASE, "fraction": "true", "alpha": alpha, "seed": seed, "rate": rate or 0.0}


def run_dir(work: Path, alpha: float, rate: float | None, seed: int) -> Path:
    return work / f"a{alpha:g}" / (f"r{rate:g}-s{seed}" if rate else f"fraction-s{seed}")


def jobs() -> list[tuple[float, float | None, int]]:
    """Seed-major, fast rates first: a partial sweep has whole seeds and the cheap points."""
    return [(a, r, s) for s in SEEDS for r in (None, *RATES) for a in ALPHAS]


def read_queue(path: Path) -> list[tuple[float, float | None, int]]:
    """Jobs from a queue file, one per line: ``alpha | rate | seed`` (rate "fraction" for fix pour's own batch)."""
    return read_queue_lines(path, lambda a, r, s: (float(a), None if r == "fraction" else float(r), int(s)))


def height_profile(p, res) -> list[dict]:
    """Mean q6(i) and qbar6(i) of the particles in BAND-thick height bands (centre heights above the floor)."""
    b = res.bond_order[6]
    z = p.centres[:, 2]
    edges = np.arange(0.0, z.max() + BAND, BAND)
    out = []
    for lo, hi in zip(edges[:-1], edges[1:]):
        m = (z >= lo) & (z < hi) & np.isfinite(b.particle_order)
        if m.sum() >= 10:
            out.append(
                {
                    "z_lo": float(lo),
                    "n": int(m.sum()),
                    "q6": float(np.mean(b.particle_order[m])),
                    "qbar6": float(np.mean(b.particle_qbar_tilde[m])),
                }
            )
    return out


def structure(d: Path) -> dict:
    """The bulk's numbers (5 d from floor and top), the cost and the realised rate, cached in structure.json."""
    from sim.log import deposition_rate
    from sim.params import PourParams

    cache = d / "structure.json"
    if cache.exists():
        out = json.loads(cache.read_text())
        # the rate is read from the log each time, by this checkout's reader (sweeps poured before its
        # warning count was fixed then count short batches all the same)
        params = PourParams.from_dict(json.loads((d / "params.json").read_text()))
        out["rate"] = deposition_rate(params, (d / "log.lammps").read_text(errors="replace"))
        return out
    from dimerbase.atomic import write_json

    out, p, res = bulk_structure(d)
    run = json.loads((d / "run.json").read_text())
    out["rate"] = run["deposition_rate"]
    out["height_profile"] = height_profile(p, res)
    write_json(cache, out)
    return out


def _line(a, r, s, st) -> str:
    rr = st["rate"]
    return (
        f"alpha {a:g} rate {r or 'fraction'} seed {s}: realised {rr['realised']:.4f} ({rr['short_batches']} short "
        f"batches), phi_j {st['phi_j']:.4f} z {st['z']:.3f} z_c {st['z_c']:.3f} S {st['S']:.4f} Q6 {st['Q6']:.4f} "
        f"qbar6 {st['qbar6']:.4f}, {st['steps']} steps, {st['wall_seconds']:.0f} s"
    )


KEPT = HERE / "rate"  # one committed JSON per finished pour: the table rebuilds without the run directories


def kept_path(alpha: float, rate: float | None, seed: int) -> Path:
    return KEPT / f"a{alpha:g}-{f'r{rate:g}' if rate else 'fraction'}-s{seed}.json"


def pour_all(work: Path, n_jobs: int, queue: Path | None) -> None:
    """Run the jobs ``n_jobs`` at a time (common.pour_queue), printing each as it lands and keeping
    its structure in bench/rate/ at once (commit it: a session may end before the sweep does). Jobs
    already kept there are not poured again, so the sweep resumes on a machine without ``work``."""

    def todo():
        listed = read_queue(queue) if queue and queue.exists() else jobs()
        return [j for j in listed if not kept_path(*j).exists() or (run_dir(work, *j) / "run.json").exists()]

    def landed(job, d):
        from dimerbase.atomic import write_json

        st = structure(d)
        write_json(kept_path(*job), st)
        return _line(*job, st)

    pour_queue(work, n_jobs, todo, lambda *job: run_dir(work, *job), params_of, landed)


def collect(work: Path) -> dict:
    """Every finished pour's structure, by alpha and rate label: from its run directory (and then kept
    in bench/rate/), else from what bench/rate/ kept of it."""
    from dimerbase.atomic import write_json

    out: dict = {}
    for a in ALPHAS:
        for r in (None, *RATES):
            got = {}
            for s in SEEDS:
                d, kept = run_dir(work, a, r, s), kept_path(a, r, s)
                if (d / "run.json").exists():
                    got[s] = structure(d)
                    write_json(kept, got[s])
                elif kept.exists():
                    got[s] = json.loads(kept.read_text())
            if got:
                out.setdefault(f"{a:g}", {})[f"{r:g}" if r else "fraction"] = got
    return out


def qbar6_level(q: list[float]) -> tuple[float, float]:
    """The disordered level of a pour's bulk qbar6 from the fastest pours' seeds ``q`` (fix pour's
    saturated "fraction", the most disordered): their mean and the spread a pour may lie above it,
    3 of their standard deviations and at least 0.02."""
    return statistics.fmean(q), max(3 * (statistics.stdev(q) if len(q) > 1 else 0.0), 0.02)


def disordered_qbar6(data: dict, alpha: str) -> tuple[float, float] | None:
    """``qbar6_level`` of ``alpha``'s fastest pours; None when those pours are missing."""
    q = [st["qbar6"] for st in data.get(alpha, {}).get("fraction", {}).values()]
    return qbar6_level(q) if q else None


def ordered(st: dict, level: tuple[float, float] | None) -> bool:
    """A pour whose bulk qbar6 lies above the disordered level (``disordered_qbar6``): its bulk holds a
    crystal (spheres at low rates: the floor's crystal grown into it), not a random packing."""
    return level is not None and st["qbar6"] - level[0] > level[1]


def collapse(data: dict) -> dict:
    """Fit phi_j = a_alpha + b x + c x^2 to every disordered pour, x = log10(volume rate) or
    log10(number rate).

    The residual's r.m.s. says which measure puts the alphas on one curve (the offsets a_alpha take
    the alphas' own densities); with one alpha, or fewer pours than parameters, nothing is said.
    Pours whose bulk is ordered (``ordered``) are left out and listed: a crystal's phi_j (up to 0.70
    for spheres) is not on the random packings' curve.
    """
    rows, left_out = [], []
    for a, by in data.items():
        level = disordered_qbar6(data, a)
        for r, sts in by.items():
            for seed, st in sts.items():
                if ordered(st, level):
                    left_out.append({"alpha": a, "rate": r, "seed": seed, "phi_j": st["phi_j"], "qbar6": st["qbar6"]})
                else:
                    rows.append((a, st["rate"]["realised"], st["rate"]["realised_number"], st["phi_j"]))
    alphas = sorted({r[0] for r in rows})
    if len(alphas) < 2 or len(rows) < len(alphas) + 3:
        return {}
    out = {}
    for name, col in (("volume", 1), ("number", 2)):
        x = np.log10([r[col] for r in rows])
        A = np.column_stack([[float(r[0] == a) for r in rows] for a in alphas] + [x, x**2])
        y = np.array([r[3] for r in rows])
        coef, *_ = np.linalg.lstsq(A, y, rcond=None)
        resid = y - A @ coef
        out[name] = {
            "rms": float(np.sqrt(np.mean(resid**2))),
            "b": float(coef[len(alphas)]),
            "c": float(coef[len(alphas) + 1]),
            "offsets": dict(zip(alphas, map(float, coef[: len(alphas)]))),
        }
    # each alpha's own slope d phi_j / d log10(rate) (a straight line; the same for both measures, which
    # differ by a factor per alpha): equal slopes put the alphas on one curve under either measure
    out["slopes"] = {}
    for a in alphas:
        mine = [r for r in rows if r[0] == a]
        if len(mine) >= 3:
            x = np.log10([r[1] for r in mine])
            y = np.array([r[3] for r in mine])
            (b, a0), cov = np.polyfit(x, y, 1, cov=True)
            out["slopes"][a] = {
                "b": float(b),
                "se": float(np.sqrt(cov[0, 0])),
                "pours": len(mine),
                "rates": [float(min(r[1] for r in mine)), float(max(r[1] for r in mine))],
            }
    out["pours"] = len(rows)
    out["left_out"] = left_out
    return out


def table(work: Path) -> dict:
    data = collect(work)
    levels = {a: disordered_qbar6(data, a) for a in data}
    rows = []
    for a, by in data.items():
        for r, sts in by.items():
            row = {"alpha": float(a), "rate": r, "seeds": sorted(sts)}
            for m in METRICS:
                row[m] = mean_se([st[m] for st in sts.values()])
            row["seed_values"] = {m: [st[m] for st in sts.values()] for m in ("Q6", "qbar6")}
            row["ordered_seeds"] = sorted(s for s, st in sts.items() if ordered(st, levels[a]))
            # the figure's: means over the disordered seeds, and each ordered seed's own values
            calm = [st for s, st in sts.items() if s not in row["ordered_seeds"]]
            row["disordered"] = {m: mean_se([st[m] for st in calm]) for m in ("phi_j", "z", "S", "qbar6")}
            row["ordered_values"] = [{m: sts[s][m] for m in ("phi_j", "z", "S", "qbar6")} for s in row["ordered_seeds"]]
            row["realised"] = statistics.fmean(st["rate"]["realised"] for st in sts.values())
            row["realised_number"] = statistics.fmean(st["rate"]["realised_number"] for st in sts.values())
            row["short_batches"] = sum(st["rate"]["short_batches"] for st in sts.values())
            row["steps"] = statistics.median(st["steps"] for st in sts.values())
            row["wall_seconds"] = statistics.median(st["wall_seconds"] for st in sts.values())
            row["all_settled"] = all(st["settled"] for st in sts.values())
            if a == "1":
                row["height_profile"] = {s: st["height_profile"] for s, st in sts.items()}
            rows.append(row)
    rows.sort(key=lambda r: (r["alpha"], -r["realised"]))
    tab = {"rows": rows, "collapse": collapse(data), "common": COMMON, "base": {**BASE, "fraction": "true"}}
    tab["choice"] = choose(tab)
    return tab


# What the paper states (section 3) and how far off counts as one unit (bench/protocol.py's
# tolerances; "about 0.64" for spheres: 0.005). Spheres have no S or chi.
PAPER_AT = {
    "1.4": {"phi_j": (0.707, 0.002), "z": (10.28, 0.05), "S": (-0.16, 0.01), "chi": (0.32, 0.02)},
    "2": {"z": (10.28, 0.05), "S": (-0.16, 0.01)},
    "1": {"phi_j": (0.64, 0.005), "z": (6.14, 0.05)},
}


def choose(tab: dict) -> dict:
    """The rule that sets the paper protocol's rate: one rate for every alpha.

    1. Disorder: a rate whose spheres (alpha 1) have a bulk Q6 or qbar6 above the fastest measured
       rate's (fix pour's saturated "fraction", the most disordered) by more than 3 standard errors
       of the difference (and at least 0.01 in Q6, 0.02 in qbar6), or one seed whose qbar6 lies
       beyond the fastest rate's seeds by more than 3 of their standard deviations (at least 0.02),
       orders the bulk: refused, whatever its phi_j (the paper reports no bulk crystal).
    2. Of the rest, measured at every alpha of ``PAPER_AT``, the rate with the smallest distance
       sum over alphas and stated numbers of ((mean - paper) / tolerance)^2.
    """
    rows = {(f"{r['alpha']:g}", r["rate"]): r for r in tab["rows"]}
    ref = rows.get(("1", "fraction"))
    out = {"candidates": {}, "chosen": None}
    rates = sorted({r["rate"] for r in tab["rows"]} - {"fraction"}, key=float)
    for rate in rates:
        if not all((a, rate) in rows for a in PAPER_AT):
            continue
        sph = rows[("1", rate)]
        why_ordered = []  # the reasons the spheres' bulk counts as ordered (none: disordered)
        if ref is not None:
            for m, floor in (("Q6", 0.01), ("qbar6", 0.02)):
                (v, se), (v0, se0) = sph[m], ref[m]
                se_d = math.hypot(se if se == se else 0.0, se0 if se0 == se0 else 0.0)
                if v - v0 > max(3 * se_d, floor):
                    why_ordered.append(f"{m} {v:.3f} against {v0:.3f}")
            # and no single pour ordered: every seed's qbar6 within the reference seeds' spread (3 s.d., at
            # least 0.02) of their mean; the paper reports no bulk crystal in any of its packings
            level, spread = qbar6_level(ref["seed_values"]["qbar6"])
            worst = max(sph["seed_values"]["qbar6"])
            if worst - level > spread:
                why_ordered.append(f"a seed's qbar6 {worst:.3f} against {level:.3f} +- {spread:.3f}")
        dist = {
            a: sum(((rows[(a, rate)][m][0] - ref_v) / tol) ** 2 for m, (ref_v, tol) in PAPER_AT[a].items())
            for a in PAPER_AT
        }
        out["candidates"][rate] = {
            "distance": sum(dist.values()),
            "by_alpha": dist,
            "ordered": why_ordered,
            "seeds": {a: len(rows[(a, rate)]["seeds"]) for a in PAPER_AT},
        }
    fine = {r: c for r, c in out["candidates"].items() if not c["ordered"]}
    if fine:
        out["chosen"] = min(fine, key=lambda r: fine[r]["distance"])
    return out


def markdown(tab: dict) -> str:
    def f(ms, k=4):
        m, se = ms
        if m != m:
            return "-"
        return f"{m:.{k}f}" + (f" ± {se:.{k}f}" if se == se else "")

    lines = [
        "| alpha | rate asked | realised (volume, number) | seeds | phi_j | z | z_c | S | chi | Q6 | qbar6 "
        "| f1 | f2 | steps | s/pour |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for r in tab["rows"]:
        lines.append(
            f"| {r['alpha']:g} | {r['rate']} | {r['realised']:.3f}, {r['realised_number']:.3f} | {len(r['seeds'])}"
            + (f" ({len(r['ordered_seeds'])} ordered)" if r.get("ordered_seeds") else "")
            + " | "
            f"{f(r['phi_j'])} | {f(r['z'], 3)} | {f(r['z_c'], 3)} | {f(r['S'], 3)} | {f(r['chi'], 3)} | "
            f"{f(r['Q6'], 3)} | {f(r['qbar6'], 3)} | "
            + ("- | - | " if r["alpha"] == 1.0 else f"{f(r['f1'], 3)} | {f(r['f2'], 3)} | ")  # spheres have no types
            + f"{r['steps']:,.0f} | "
            f"{r['wall_seconds']:.0f} |"
        )
    ch = tab.get("choice") or {}
    if ch.get("candidates"):
        lines.append("")
        lines.append("The rule (bench/rate.py, ``choose``): distance to the paper's stated numbers, rates that order")
        lines.append("the spheres' bulk refused.")
        lines.append("")
        lines.append("| rate | distance (1.4, 2, 1) | sum | seeds (1.4, 2, 1) | spheres' bulk |")
        lines.append("|---|---|---|---|---|")
        for rate, c in ch["candidates"].items():
            d = c["by_alpha"]
            lines.append(
                f"| {rate} | {d['1.4']:.1f}, {d['2']:.1f}, {d['1']:.1f} | {c['distance']:.1f} | "
                f"{c['seeds']['1.4']}, {c['seeds']['2']}, {c['seeds']['1']} | "
                f"{'ordered: ' + '; '.join(c['ordered']) if c['ordered'] else 'disordered'} |"
            )
        lines.append("")
        lines.append(f"Chosen: {ch['chosen']}.")
        # an ordered rate is refused whatever its seeds; the choice among the rest wants 3 each
        few = min((min(c["seeds"].values()) for c in ch["candidates"].values() if not c["ordered"]), default=0)
        if few < 3:
            lines.append(
                f"Provisional: some rates have {few} seed(s) where the rule wants 3 (a single N = 2000 pour "
                "scatters by 0.0004-0.0012 in phi_j and 0.015 in S, and the spheres' Q6 by up to 0.02); the "
                "queue in bench/rate_queue.txt pours the rest."
            )
    c = tab["collapse"]
    if c:
        lines.append("")
        lines.append(
            f"Collapse ({c['pours']} pours"
            + (
                "; left out, their bulk ordered (qbar6 above the saturated pours' level): "
                + ", ".join(
                    f"alpha {o['alpha']} rate {o['rate']} seed {o['seed']} (phi_j {o['phi_j']:.4f}, "
                    f"qbar6 {o['qbar6']:.3f})"
                    for o in c["left_out"]
                )
                if c.get("left_out")
                else ""
            )
            + "): phi_j = a_alpha + b x + c x^2, x = log10(rate); residual r.m.s. "
            f"{c['volume']['rms']:.6f} with the volume rate, {c['number']['rms']:.6f} with the number rate "
            f"(curvature c = {c['volume']['c']:.4f}, {c['number']['c']:.4f}). "
            + (
                "The measures differ by the factor V(alpha) per alpha, a constant shift of log10(rate) that the "
                "offsets a_alpha absorb except through the curve's bend (2 c shift per unit x): with a bend this "
                "small over the rates measured, phi_j cannot tell them apart, and volume, the quantity that "
                "buries a landed particle, is kept."
                if abs(c["volume"]["rms"] - c["number"]["rms"]) < 0.1 * c["volume"]["rms"]
                else f"The {'volume' if c['volume']['rms'] < c['number']['rms'] else 'number'} rate collapses "
                "the alphas better."
            )
        )
        if c.get("slopes"):
            lines.append("")
            lines.append(
                "Each alpha's own straight line, phi_j = a + b log10(rate) over its disordered pours (the slope is "
                "the same for either measure): "
                + "; ".join(
                    f"alpha {a}: b = {v['b']:+.4f} ± {v['se']:.4f} per decade ({v['pours']} pours, volume rate "
                    f"{v['rates'][0]:.3f}-{v['rates'][1]:.3f})"
                    for a, v in c["slopes"].items()
                )
                + "."
            )
    return "\n".join(lines)


def figure(tab: dict, path: Path) -> None:
    """phi_j's change from each alpha's fastest pour against the volume and the number rate (the
    collapse, side by side), then z, S and qbar6 against the volume rate; log rate axes. Lines: means
    and seed s.e. over the disordered pours; crosses: each pour whose bulk ordered (``ordered``),
    drawn at the panel's edge with its value written where it lies beyond the disordered range."""
    from dimerviz.panels import pyplot, save_png_figure

    plt = pyplot()
    colours = {1.0: "tab:blue", 1.4: "tab:orange", 2.0: "tab:green"}
    fig, axs = plt.subplots(1, 5, figsize=(19, 3.9))
    panels = (
        ("phi_j", "realised", "$\\Delta\\phi_j$ from the fastest pour", True),
        ("phi_j", "realised_number", "$\\Delta\\phi_j$ from the fastest pour", True),
        ("z", "realised", "$z$", False),
        ("S", "realised", "$S$", False),
        ("qbar6", "realised", "$\\bar{\\tilde q}_6$", False),
    )
    for ax, (m, xkey, lab, relative) in zip(axs, panels):
        crosses = []
        for a, colour in colours.items():
            rows = sorted((r for r in tab["rows"] if r["alpha"] == a), key=lambda r: r[xkey])
            rs = [r for r in rows if r["disordered"][m][0] == r["disordered"][m][0]]
            if not rs:
                continue
            y0 = rs[-1]["disordered"][m][0] if relative else 0.0  # the fastest: fix pour's saturated batch
            ax.errorbar(
                [r[xkey] for r in rs],
                [r["disordered"][m][0] - y0 for r in rs],
                yerr=[r["disordered"][m][1] if r["disordered"][m][1] == r["disordered"][m][1] else 0.0 for r in rs],
                marker="o",
                capsize=3,
                color=colour,
                label=f"$\\alpha$ = {a:g}",
            )
            crosses += [(r[xkey], v[m] - y0, colour) for r in rows for v in r["ordered_values"]]
        lo, hi = ax.get_ylim()
        off = []
        for x, y, colour in crosses:  # phi_j's panels keep the disordered range: a crystal's is off it
            edge = min(max(y, lo), hi) if relative else y
            ax.plot([x], [edge], marker="x", ms=8, mew=2, color=colour, ls="none")
            if edge != y:
                off.append(y)
        if off:
            ax.text(
                0.98,
                0.9,
                f"crosses at the top edge: off the scale,\n{min(off):+.3f} to {max(off):+.3f}",
                transform=ax.transAxes,
                ha="right",
                va="top",
                fontsize=7,
            )
        if relative:
            ax.set_ylim(lo, hi)
        ax.set_xlim(0.01, 0.8)
        ax.set_xscale("log")
        ticks = [0.0125, 0.05, 0.2, 0.8]
        ax.set_xticks(ticks, [f"{t:g}" for t in ticks])
        ax.minorticks_off()
        ax.set_xlabel(
            "volume rate ($d^3$ per $d^2\\sqrt{d/g}$)" if xkey == "realised" else "number rate (per $d^2\\sqrt{d/g}$)"
        )
        ax.set_ylabel(lab)
    axs[0].plot([], [], marker="x", mew=2, color="0.3", ls="none", label="a pour whose bulk ordered")
    fig.legend(*axs[0].get_legend_handles_labels(), fontsize=9, loc="lower center", ncol=4, frameon=False)
    fig.tight_layout(rect=(0, 0.07, 1, 1))  # room for the legend below the panels
    save_png_figure(fig, path)


def height_figure(work: Path, path: Path) -> None:
    """Spheres: mean qbar6(i) and q6(i) in 2 d height bands against the height, one line a rate (seeds
    averaged): the floor's crystal and how far it grows into the pile; the bulk's cuts (5 d) marked."""
    from dimerviz.panels import pyplot, save_png_figure

    plt = pyplot()
    data = collect(work).get("1", {})
    fig, axs = plt.subplots(1, 2, figsize=(10, 3.9), sharey=True)
    order = sorted(data, key=lambda r: -1.0 if r == "fraction" else -float(r))
    for r in order:
        bands: dict[float, list] = {}
        for st in data[r].values():
            for b in st["height_profile"]:
                bands.setdefault(b["z_lo"], []).append(b)
        z = sorted(bands)
        name = "fraction (fix pour saturated)" if r == "fraction" else f"rate {r}"
        for ax, m in zip(axs, ("qbar6", "q6")):
            x = [statistics.fmean(b[m] for b in bands[k]) for k in z]
            ax.plot(x, [k + BAND / 2 for k in z], marker="o", label=f"{name} ({len(data[r])} seeds)")
    for ax, lab in zip(axs, ("$\\bar{\\tilde q}_6(i)$, band mean", "$q_6(i)$, band mean")):
        ax.axhline(5.0, color="gray", lw=0.8, ls="--")
        ax.set_xlabel(lab)
    axs[0].set_ylabel("height above the floor (d)")
    fig.legend(*axs[0].get_legend_handles_labels(), fontsize=8, loc="lower center", ncol=4, frameon=False)
    fig.suptitle("spheres, N = 2000, box 10: order against height (dashed: the bulk's floor cut)", fontsize=9)
    fig.tight_layout(rect=(0, 0.12, 1, 1))  # room for the legend below
    save_png_figure(fig, path)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    sub = ap.add_subparsers(dest="cmd", required=True)
    p = sub.add_parser("pour")
    p.add_argument("--work", type=Path, default=Path("runs/rate"))
    p.add_argument("--jobs", type=int, default=2)
    p.add_argument("--queue", type=Path, default=None)
    t = sub.add_parser("table")
    t.add_argument("--work", type=Path, default=Path("runs/rate"))
    t.add_argument("--json", type=Path, default=None)
    t.add_argument("--figure", type=Path, default=None)
    t.add_argument("--docs", type=Path, default=None, help="write the table between the markers of this page")
    a = ap.parse_args()
    if a.cmd == "pour":
        pour_all(a.work, a.jobs, a.queue)
        return
    tab = table(a.work)
    print(markdown(tab))
    if a.json:
        from dimerbase.atomic import write_json

        write_json(a.json, tab)
    if a.figure:
        figure(tab, a.figure)
        height_figure(a.work, a.figure.with_name(a.figure.stem + "_height.png"))
    if a.docs:
        write_between(a.docs, DOCS_MARK, markdown(tab))


if __name__ == "__main__":
    main()
