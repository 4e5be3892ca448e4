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

LAST = ("protocol", "measured", "mode")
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
        return [(k, r) for k, r in res.get(stage, {}).items() if all(n in r for n in needed)]

    for stage in ("presets", "threshold", "sizes"):  # study rows: one line per point (row 9 has its own page)
        for _, r in rows(stage, "point", "wall_s"):
            d = f"; d_phi_j {r['d_phi_j']:+.4f} ± {r['d_phi_j_se']:.4f}, d_z {r['d_z']:+.3f}" if "d_phi_j" in r else ""
            add(
                f"{stage} study, alpha {r['alpha']:g}, {r['preset']} ({r['seeds']} seeds)",
                r["point"],
                f"{r['wall_s']:.0f} s per pour ({r['steps']:.3g} steps)",
                f"phi_j {r['phi_j']:.4f} ± {r['phi_j_se']:.4f}, z {r['z']:.2f} ± {r['z_se']:.2f}{d}",
            )
    for _, r in rows("parallel", "speedup"):
        add(f"parallel, N = {r['n']}", r["how"], f"{r['speedup']:.2f}x the speed of one at a time", "")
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
        walls = meta.get("stage_wall_s", {}) if mode != "about" else None  # what each stage cost, last run
        if walls:
            lines.append(f"- mode {mode}, last run {meta['measured']}: {sum(walls.values()) / 60:.1f} min ("
                         + ", ".join(f"{k} {v:.0f} s" for k, v in walls.items()) + ")")  # fmt: skip
    head = headline(res)
    lines += ["", "## Headline", "", *head, ""]
    for stage, rows in res.items():
        if stage.startswith("_"):
            continue
        lines.append(f"## {stage}")
        about = res.get("_meta", {}).get("about", {}).get(stage)
        lines += ["", about, ""] if about else []
        keys = _columns(rows)
        lines += ["| " + " | ".join(keys) + " |", "|" + "---|" * len(keys)]
        lines += ["| " + " | ".join(_fmt(r.get(k)) for k in keys) + " |" for r in rows.values()] + [""]
    write_text(out / "REPORT.md", "\n".join(lines))
    readme = HERE.parent / "docs" / "performance.md"
    if out.resolve() == HERE and readme.exists():  # the real report: keep docs/performance.md's copy in step
        if 0 <= (text := readme.read_text()).find(README_MARK[0]) < text.find(README_MARK[1]):  # else left alone
            write_between(readme, README_MARK, "\n".join(head))


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description="rewrite REPORT.md (and docs/performance.md's headline) from results.json")
    ap.add_argument("--out", type=Path, default=HERE, help="folder holding results.json (default: bench/)")
    a = ap.parse_args(argv)
    write_report(json.loads((a.out / "results.json").read_text()), a.out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
