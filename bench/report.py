"""The bench's report: results.json -> REPORT.md, and the headline table in docs/performance.md.

Reporting only: nothing here measures. ``bench/run.py`` measures each stage and calls
:func:`write_report` after each one, so an interrupted bench still leaves a report of what
it measured; ``python bench/report.py [--out DIR]`` rewrites the report from a stored
``results.json`` alone.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent))
from common import write_between  # noqa: E402  (bench/common.py)

from dimerbase.atomic import write_text  # noqa: E402
from sim.params import PRESETS  # noqa: E402

PRESET_NAMES = tuple(PRESETS)  # soft, default, hard: the one list is sim.params.PRESETS


INTRO = {
    "presets": "Row 1. Presets (the paper's Table 1) at alpha 1.4, seeds 1..k: mean over seeds, sd = spread "
    "over seeds (sample sd), and the difference from the hard preset. Wall times per pour are of "
    "a machine running two pours at once (one per core), as `dimerviz study` runs them.",
    "threshold": "Row 2. Kinetic-energy stopping threshold (mgd per particle), default preset, seed 1, at "
    "alpha 1.4 and near spheres (alpha 1.05): steps and time, and the drift of phi_j and z from "
    "the strictest (1e-8, the default preset's own). Single pours, two at a time.",
    "sizes": "Row 3. System size at fixed pile aspect (box 8 d at N = 500, scaled as N^(1/3)), seeds 1..k: "
    "cost per pour against the spread of phi_j over seeds (sd) and its standard error (se = sd / "
    "sqrt(k)). The sweep runs the soft preset: three default pours at N = 4000 would cost about as "
    "much as all the other rows (the default costs 2-5x more per pour, row 1); the default rows are "
    "row 1's pours, read again.",
    "parallel": "Row 4. One default pour serial, under MPI (--np 2) and with 2 OpenMP threads, each alone on "
    "the machine, single runs; a study of 4 soft pours with 1 and 2 concurrent pours. The three "
    "single pours settle after different step counts (parallel force sums round differently), "
    "so `rate_speedup` (atom-steps per second) is the cost of a step and `speedup` that of a pour.",
    "pour": "Driver overhead: `dimerviz pour` against `lmp -in in.pour` on the same deck, run at the same "
    "time (one per core), single runs: wall time, and the cost of one atom-step (LAMMPS' loop time).",
    "steps": "Row 8a. Cost of one pour step per deck setting (bench/step_cost.py): LAMMPS loop time of the "
    "insertion phase (a fresh alpha = 2 pour's first steps) and of the settling phase (continued from "
    "a settled pile's checkpoint), medians of 3, as speed-up over the deck before 2026-12-14 (shear "
    "history, 3 d ghost cutoff, LAMMPS' default MPI layout). Pair/Modify/Neigh/Comm: LAMMPS' own "
    "breakdown (settling runs only). The physics of every row is the same; the 'current' row is the "
    "default deck.",
    "ranks": "Row 8e. Two MPI ranks against one at the paper's scale (bench/pour_speed.py bench_ranks; "
    "`python bench/run.py --only ranks --work runs/bench [--settled RUN]`): today's paper protocol, alpha 2, "
    "12,000 dimers in a 20 d box, seed 1; insertion from a fresh start capped at 60,000 steps, "
    "settling 2,000 steps from a settled run's checkpoint. over_np1: atom-steps per second over one rank's.",
    "stopping": "Row 8b. Stopping rules (bench/studies/stopping.toml, bench/stopping.py), N = 2000, box 10, "
    "default preset, seeds 1-3: "
    "each rule read off the same full-protocol trajectory (frames every 5,000 steps), so the "
    "differences are paired by seed. steps_fraction: steps of the pour to the rule's stop over "
    "the full protocol's; *_max_diff: worst |difference| over seeds from the final state; "
    "*_over_se: that over the seeds' standard error of the metric.",
    "paper": "Row 8c. The paper-scale pour (12,000 dimers, alpha = 2, 20 x 20 box, default preset, flat floor, "
    "fix pour's own insertion schedule), --np 2, with the deck before 2026-12-14 and with today's "
    "defaults, one after the other in the same bench run. Structure over the bulk (5 d cuts).",
    "plain": "Row 8d. A plain LAMMPS deck of the paper's protocol (bench/plain/in.plain: one fix pour template, "
    "region 35-55 d, flat wall, fix halt on KE) and `dimerviz pour --floor flat`, N = 2000, "
    "alpha = 1.4, run at the same time, one per core; different insertion heights, so different "
    "step counts: the comparison is of the wall time to a settled packing.",
    "protocol": "Row 9. What moves the numbers (the study bench/studies/protocol.toml): the reference protocol "
    "and one pouring choice "
    "changed at a time, N = 2000, box 10, default preset, seeds 1-3; d_*: mean same-seed difference "
    "from the reference (the row's `reference`: `paper`, today's paper protocol; rows of 2026-12-15 also "
    "`first`, "
    "`first` the protocol before the rate), d_*_se its standard error (s.d. of the 3 differences / sqrt 3).",
    "analysis": "Row 5a. Contacts and Voronoi on the demo pour tiled laterally, medians of 3, against "
    "cKDTree.query_pairs (the pair search alone), OVITO VoronoiAnalysis (1 thread) and LAMMPS "
    "compute voronoi/atom; the differences are of the results (pair sets, cell volumes of exact "
    "cells). Peak memory: what Python and numpy allocate (tracemalloc; C++ inside voro++ is not "
    "seen). The last row is the growth exponent of each figure with N.",
    "order": "Row 5b. Order analysis, medians of 3, against freud 3 (1 thread, float32) on the sub-tasks it "
    "shares: RDF pair counts per shell and Steinhardt q4, q6 on dimerviz's bond list. The last row is "
    "the growth exponent of each figure with N.",
    "render": "Row 6. Whole-packing view at 1920x1080 (640x360 in smoke mode): time (median of 3; one run for "
    "the 16x16 glyphs and the references) against foreground PSNR to 48x48 glyphs, anti-aliased by "
    "SSAA and by pyvista's default MSAA.",
    "export": "Row 7. VTU build and write time (median of 3) and size per file, zlib-compressed and raw.",
    "animate": "Row 8. The pour as a film (dimerviz animate, MP4 at 720x720, impostors): seconds and kB per "
    "frame with SSAA and without anti-aliasing (foreground PSNR of the last frame to SSAA), and the last frame "
    "drawn in a fresh window (median of 3) against one window for every frame.",
}
LAST = ("protocol", "measured", "mode")
PARALLEL_ORDER = ("serial", "mpi_np2", "omp_2threads", "study_jobs1", "study_jobs2")
ROW_ORDER = {  # rows stored by an older bench are sorted by key; the report shows every row in reading order
    "presets": lambda k, r: (r["n"], PRESET_NAMES.index(r["preset"])),
    "threshold": lambda k, r: (-r["alpha"], -r["ke_threshold"]),
    "sizes": lambda k, r: (r["preset"] != "soft", r["n"]),
    "parallel": lambda k, r: PARALLEL_ORDER.index(k),
    "analysis": lambda k, r: r["n_dimers"] if k.startswith("n") else float("inf"),
    "order": lambda k, r: r["n_dimers"] if k.startswith("n") else float("inf"),
}


def _ordered(stage: str, rows: dict) -> list:
    """(key, row) pairs of one stage in reading order; rows of an older layout go last."""
    fn = ROW_ORDER.get(stage)
    if fn is None:
        return list(rows.items())

    def key(item):
        try:
            return (0, fn(*item))
        except (KeyError, ValueError, TypeError):
            return (1, ())

    return sorted(rows.items(), key=key)


FIRST = ("n", "n_dimers", "alpha", "preset", "ke_threshold", "how", "choice", "file", "size", "seeds", "box")


def _columns(rows) -> list[str]:
    """What a row is first, then its figures in the order they were built, when and how measured last."""
    keys = [k for k in FIRST if any(k in r for r in rows.values())]
    for r in rows.values():
        keys += [k for k in r if k not in keys and k not in LAST]
    return keys + [k for k in LAST if any(k in r for r in rows.values())]


def _fmt(v) -> str:
    return f"{v:.4g}" if isinstance(v, float) else "" if v is None else str(v)


def headline(res: dict) -> list[str]:
    """The table a user chooses settings from: one line per choice, its cost and its error, from results."""
    out = ["| stage | choice | cost | error / agreement |", "|---|---|---|---|"]

    def add(stage, choice, cost, err):
        out.append(f"| {stage} | {choice} | {cost} | {err} |")

    def rows(stage, *needed):  # rows of an older layout (kept until their stage reruns) are left out
        return [(k, r) for k, r in _ordered(stage, res.get(stage, {})) if all(n in r for n in needed)]

    for _, r in rows("presets", "preset", "wall_s_per_pour"):
        add(
            f"pour preset, N = {r['n']}, alpha 1.4 ({r['seeds']} seeds)",
            r["preset"],
            f"{r['wall_s_per_pour']:.0f} s per pour ({r['steps']:.3g} steps)",
            f"phi_j {r['phi_j']:.4f} ± {r['phi_j_sd']:.4f} ({r['phi_j_minus_hard']:+.4f} vs hard), "
            f"z {r['z']:.2f} ({r['z_minus_hard']:+.2f})",
        )
    for _, r in rows("threshold", "alpha", "steps_over_strictest"):
        add(
            f"stop threshold, N = {r['n']}, alpha {r['alpha']:g}",
            f"KE < {r['ke_threshold']:g}",
            f"{r['steps']:.3g} steps ({r['steps_over_strictest']:.2f}x of 1e-8), {r['wall_s']:.0f} s",
            f"phi_j drift {r['phi_j_drift']:+.1e}, z drift {r['z_drift']:+.2f}",
        )
    for _, r in rows("sizes", "preset", "wall_s_per_pour"):
        add(
            f"system size ({r['preset']}, {r['seeds']} seeds)",
            f"N = {r['n']}",
            f"{r['wall_s_per_pour']:.0f} s per pour",
            f"phi_j sd {r['phi_j_sd']:.4f} over seeds",
        )
    for k, r in rows("parallel", "how"):
        if k != "serial" and "speedup" in r:
            rate = f", {r['rate_speedup']:.2f}x per step" if "rate_speedup" in r else ""
            base = "one at a time" if k.startswith("study") else "serial"
            add(f"parallel, N = {r['n']}", r["how"], f"{r['speedup']:.2f}x the speed of {base}{rate}", "")
    for _, r in rows("pour", "driver_atom_step_cost_over_lmp_in"):
        add(
            f"driver overhead, N = {r['n']}",
            "dimerviz pour against lmp -in, at the same time",
            f"wall {r['driver_overhead']:+.1%}, cost per atom-step {r['driver_atom_step_cost_over_lmp_in']:.3f}x",
            "bitwise the same final.dump" if r["same_final_file"] else "final files differ",
        )
    for _, r in rows("steps", "speedup_vs_before"):
        if r["choice"] != "before":
            par = f", np {r['np']}" if r["np"] > 1 else f", {r['omp']} threads" if r["omp"] > 1 else ""
            add(
                f"pour step cost, {r['phase']}, N = {r['n']}",
                r["choice"],
                f"{r['speedup_vs_before']:.2f}x the speed of the deck before 2026-12-14 (serial){par}",
                "same physics" + (" (bitwise, tested)" if r["choice"] == "current" and r["np"] == 1 else ""),
            )
    for _, r in rows("stopping", "worst_over_se"):
        add(
            f"stopping rule, N = 2000, alpha {r['alpha']:g} ({r['seeds']} seeds)",
            r["choice"],
            f"{r['steps_fraction']:.2f}x the steps of the full protocol",
            f"worst |diff| / seed s.e. {r['worst_over_se']:.2f} (phi_j {r['phi_j_max_diff']:.1e}, "
            f"z {r['z_max_diff']:.3f}, S {r['S_max_diff']:.4f})",
        )
    for _, r in rows("paper", "loop_s"):
        extra = f" ({r['loop_over_before']:.2f}x of before)" if "loop_over_before" in r else ""
        err = (
            (
                f"phi_j {r['phi_j_minus_before']:+.4f}, z {r['z_minus_before']:+.3f}, "
                f"z_c {r['z_c_minus_before']:+.3f}, "
                f"S {r['S_minus_before']:+.4f} vs before"
            )
            if "phi_j_minus_before" in r
            else f"phi_j {r['phi_j']:.4f}, z {r['z']:.3f}, S {r['S']:.4f}"
        )
        add(
            f"paper-scale pour, {r['n']} dimers, alpha {r['alpha']:g}, np {r['np']}",
            r["choice"],
            f"{r['loop_s'] / 60:.1f} min in LAMMPS' loops{extra}, {r['steps']:.3g} steps",
            err,
        )
    for _, r in rows("plain", "dimerviz_over_plain"):
        cost = [f"{r['dimerviz_over_plain']:.2f}x the plain deck's wall time"] if r["dimerviz_over_plain"] else []
        if "atom_step_cost_over_plain" in r:
            cost.append(f"{r['atom_step_cost_over_plain']:.2f}x its cost per atom-step")
        until = f"both capped at {r['cap_steps']:,} steps" if r.get("cap_steps") else "to settled"
        add(
            f"plain LAMMPS deck vs dimerviz pour, N = 2000, alpha 1.4, seed {r['seeds']}, one per core",
            f"dimerviz pour --floor flat, {until}",
            ", ".join(cost),
            f"{r['dimerviz_steps']:,} steps against {r['plain_steps']:,}",
        )
    for _, r in rows("ranks", "over_np1"):
        if r["np"] > 1:
            add(
                f"two ranks, {r['phase']}, N = {r['n']}, alpha 2 ({r['steps']:,} steps)",
                r["choice"],
                f"{r['over_np1']:.2f}x the atom-steps per second of one rank",
                "same deck",
            )
    an = {k: r for k, r in rows("analysis", "contacts_peak_MB") if k.startswith("n")}
    if an:
        r = an[max(an, key=lambda k: an[k]["n_dimers"] if an[k]["n_dimers"] <= 18000 else 0)]  # issue 31's size
        add(
            f"contacts + types, {r['n_dimers']} dimers",
            "dimerviz",
            f"{r['contacts_s']:.3g} s, {r['contacts_over_query_pairs']:.2f}x cKDTree.query_pairs",
            f"{r.get('contact_pairs_not_in_both', '?')} pairs differ",
        )
        if "read_and_analyze_over_query_pairs" in r:
            add(
                f"read + analyze (everything), {r['n_dimers']} dimers",
                "dimerviz analyze",
                f"{r['read_dump_s'] + r['analyze_s']:.3g} s, {r['read_and_analyze_over_query_pairs']:.1f}x "
                "cKDTree.query_pairs",
                "",
            )
        add(
            f"Voronoi + phi_j, {r['n_dimers']} dimers",
            "dimerviz (voro++)",
            f"{r['voronoi_phi_s']:.3g} s, {r.get('voronoi_over_ovito', float('nan')):.2f}x OVITO",
            f"max rel. diff {r.get('max_rel_diff_vs_lammps_voronoi_atom', float('nan')):.1e} vs LAMMPS, "
            f"{r.get('max_rel_diff_vs_ovito', float('nan')):.1e} vs OVITO",
        )
    od = {k: r for k, r in rows("order", "order_total_peak_MB") if k.startswith("n")}
    if od:
        r = od[max(od, key=lambda k: od[k]["n_dimers"] if od[k]["n_dimers"] <= 18000 else 0)]
        add(
            f"order (S, chi, q4/q6 + Eslami, g, S2, angles), {r['n_dimers']} dimers",
            "dimerviz",
            f"{r['order_total_s']:.3g} s; g(r) {r.get('g_only_over_freud_rdf', float('nan')):.2f}x freud, "
            f"Steinhardt {r.get('steinhardt_q_only_over_freud', float('nan')):.2f}x freud",
            f"max abs. diff q4/q6 {r.get('max_abs_diff_q4_q6_vs_freud', float('nan')):.1e} (freud float32), "
            f"{r.get('shell_counts_moved_vs_freud', '?')} of {r.get('shell_pairs_total', '?')} shell pairs moved",
        )
    for k, r in rows("render", "size"):
        if k.startswith("impostor_culled") or k.startswith("glyph16") or k.startswith("glyph_lod_culled"):
            add(
                f"render {r['size']}, {r['n_dimers']} dimers",
                r["choice"],
                f"{r['seconds']:.3g} s ({r['time_over_glyph16_plain']:.2f}x glyph16)",
                f"PSNR {r['psnr_vs_glyph48_ssaa_dB']:.1f} dB to 48x48 glyphs, SSAA",
            )
    for _, r in rows("animate", "seconds_per_frame"):
        add(
            f"film 720x720, {r['n_dimers']} dimers",
            "dimerviz animate, MP4, SSAA",
            f"{r['seconds_per_frame']:.2g} s a frame; a fresh window each: {r['fresh_window_over_reuse']:.2f}x that; "
            f"no anti-aliasing: {1 / r['ssaa_over_no_aa']:.2f}x",
            f"{r['kB_per_frame']:.0f} kB a frame; no AA: PSNR {r['psnr_no_aa_vs_ssaa_dB']:.1f} dB to SSAA",
        )
    for _, r in rows("export", "write_s_zlib"):
        add(
            f"export, {r['n_dimers']} dimers",
            r["file"],
            f"write {r['write_s_zlib']:.2g} s zlib / {r['write_s_raw']:.2g} s raw",
            f"{r['MB_zlib']:.3g} MB zlib / {r['MB_raw']:.3g} MB raw",
        )
    return out


def bench_cost(meta: dict) -> str:
    """What one mode of the bench costs, from its record: the pours of rows 1-3 and every other stage."""
    parts = []
    if "pour_core_s" in meta:
        parts.append(
            f"rows 1-3 pour {meta['pours']} packings, {meta['pour_core_s'] / 3600:.2f} core-hours "
            "(the sum of their wall times)"
        )
    if "pour_pool" in meta:
        p = meta["pour_pool"]
        parts.append(
            f"the pool that poured {p['poured']} of them took {p['wall_s'] / 60:.0f} min on 2 cores ({p['measured']})"
        )
    other = {k: v for k, v in meta.get("stage_wall_s", {}).items() if k not in ("presets", "threshold", "sizes")}
    if other:
        parts.append(
            f"the other stages {sum(other.values()) / 60:.1f} min ("
            + ", ".join(f"{k} {v:.0f} s" for k, v in other.items())
            + ")"
        )
    return "; ".join(parts) if parts else "no record"


README_MARK = ("<!-- bench headline: written by bench/run.py -->", "<!-- /bench headline -->")


def write_report(res: dict, out: Path = HERE) -> None:
    lines = [
        "# dimerviz benchmark report",
        "",
        "Written by `python bench/run.py` (`make bench`); every number below was measured by it, on this "
        "2-core machine, in the run its row's `measured`/`mode` names. Comparisons are ratios within "
        "one run.",
        "",
    ]
    for mode, meta in res.get("_meta", {}).items():
        lines.append(f"- mode {mode}, last run {meta['measured']}: " + bench_cost(meta))
    head = headline(res)
    lines += ["", "## Headline", "", *head, ""]
    for stage, rows in res.items():
        if stage.startswith("_"):
            continue
        lines.append(f"## {stage}")
        if stage in INTRO:
            lines += ["", INTRO[stage], ""]
        keys = _columns(rows)
        lines.append("| " + " | ".join(keys) + " |")
        lines.append("|" + "---|" * len(keys))
        for _, r in _ordered(stage, rows):
            lines.append("| " + " | ".join(_fmt(r.get(k)) for k in keys) + " |")
        lines.append("")
    write_text(out / "REPORT.md", "\n".join(lines))
    readme = HERE.parent / "docs" / "performance.md"
    if out.resolve() == HERE and readme.exists():  # the real report: keep docs/performance.md's copy in step
        text = readme.read_text()
        if 0 <= text.find(README_MARK[0]) < text.find(README_MARK[1]):  # a docs page without them is left alone
            write_between(readme, README_MARK, "\n".join(head))


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description="rewrite REPORT.md (and docs/performance.md's headline) from results.json")
    ap.add_argument("--out", type=Path, default=HERE, help="folder holding results.json (default: bench/)")
    a = ap.parse_args(argv)
    write_report(json.loads((a.out / "results.json").read_text()), a.out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
