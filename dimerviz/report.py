"""A study's figures (from ``summary.json``) and its self-contained ``report.html``.

Figures (matplotlib, Agg), error bars = standard error over seeds:
phi_j(alpha); z and z_c(alpha) with P(z); type fractions(alpha); S(alpha) with
S2(r); chi(alpha); Q4, Q6, <qbar4>, <qbar6>(alpha); g(r) for several alpha;
double and cusp fractions(alpha) per preset; z - z_s against alpha - 1 on log
axes per preset (z_s: that preset's spheres, alpha = 1, when the study has them);
P(|cos theta|). A candidate study (several points at 1 to 4 alphas: the orientation
study's arms) draws each scalar against the point instead, a series per alpha, and
P(|cos theta|) in a panel per alpha.
"""

from __future__ import annotations

import base64
import html
import json
from pathlib import Path

import numpy as np

from dimerbase.atomic import write_text

from .analysis import metrics
from .panels import pyplot, save_png_figure
from .study_summary import BASE_NAME, point_name

__all__ = ["study_figures", "summary_table", "write_report"]

PAPER = {"phi_j_peak": (1.4, 0.707), "z_spheres": 6.14, "z_dimers": 10.28}
PRESET_STYLE = {"soft": ("#4477aa", "o"), "default": ("#cc3311", "s"), "hard": ("#228833", "^")}


def _series(points, group, key):
    ps = sorted((p for p in points if _group(p) == group), key=lambda p: p["alpha"])
    a = np.array([p["alpha"] for p in ps])
    v = np.array([np.nan if p.get(key) is None else p[key] for p in ps], float)
    e = np.array([np.nan if p.get(f"{key}_se") is None else p[f"{key}_se"] for p in ps], float)
    return a, v, np.nan_to_num(e)


def _group(p: dict) -> tuple:
    """A line of the by-alpha figures: one preset at one point of the grid or variant."""
    return (p["preset"], p.get("point", ""))


def _presets(summary):
    """The groups (preset, point) of the summary's points, in order."""
    return list(dict.fromkeys(_group(p) for p in summary["points"]))


def _style(groups, group, k):
    preset, point = group
    colour, marker = PRESET_STYLE[preset]
    if len({g[1] for g in groups}) > 1:  # several points: a colour each
        colour = f"C{k % 10}"
    return colour, marker


def _name(groups, group) -> str:
    """A group's legend name: its preset where the study has several, its point ("base": the study's own)."""
    points = len({g[1] for g in groups}) > 1
    parts = ([group[0]] if len({g[0] for g in groups}) > 1 else []) + ([group[1] or BASE_NAME] if points else [])
    return ", ".join(parts)


def _by_point(summary) -> bool:
    """Whether the study is a candidate study: several points (variants or grid values) at 1 to 4
    alphas, whose scalars read best against the point, one series per alpha, not against alpha."""
    alphas = {p["alpha"] for p in summary["points"]}
    return len({p.get("point", "") for p in summary["points"]}) > 1 and 1 <= len(alphas) <= 4


def _by_alpha(ax, summary, keys, ylabel, labels=None, ref=None, hline=None):
    """Each of ``keys`` against alpha, a line per group (preset, point); in a candidate study
    (:func:`_by_point`) against the point instead, a series per alpha and key. ``ref`` draws on the
    alpha axis only (the paper's peak); ``hline``, a horizontal reference, on either."""
    if _by_point(summary):
        _against_point(ax, summary, keys, ylabel, labels)
    else:
        groups = _presets(summary)
        for g, preset in enumerate(groups):
            colour, marker = _style(groups, preset, g)
            for k, key in enumerate(keys):
                a, v, e = _series(summary["points"], preset, key)
                lab = (labels[k] if labels else key) + (f" ({_name(groups, preset)})" if len(groups) > 1 else "")
                ax.errorbar(
                    a,
                    v,
                    yerr=e,
                    marker=marker if len(keys) == 1 else "os^vD"[k % 5],
                    capsize=3,
                    color=colour if len(keys) == 1 else None,
                    label=lab,
                )
        if ref:
            ref(ax)
        ax.set_xlabel("alpha")
    if hline is not None:
        ax.axhline(hline, color="gray", ls=":", lw=1)
    ax.set_ylabel(ylabel)
    if not ax.get_legend_handles_labels()[0]:
        ax.text(0.5, 0.5, "undefined at every point", ha="center", va="center", transform=ax.transAxes)
    elif _by_point(summary):  # beside the axes: a row of points leaves no free corner
        ax.legend(frameon=False, fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0))
    else:
        ax.legend(frameon=False, fontsize=8)


def _against_point(ax, summary, keys, ylabel, labels):
    """``keys`` at each point by name (the study's order; "base" for its own), a colour per key and a
    marker per alpha (and preset), offset a little so that the error bars do not overlap."""
    pts = summary["points"]
    names = list(dict.fromkeys(point_name(p) for p in pts))
    series = list(dict.fromkeys((p["preset"], p["alpha"]) for p in pts))
    presets = len({s[0] for s in series}) > 1
    n = len(series) * len(keys)
    for j, (preset, alpha) in enumerate(series):
        ps = [p for p in pts if (p["preset"], p["alpha"]) == (preset, alpha)]
        for k, key in enumerate(keys):
            x = np.array([names.index(point_name(p)) for p in ps]) + 0.1 * (j * len(keys) + k - (n - 1) / 2)
            v = np.array([np.nan if p.get(key) is None else p[key] for p in ps], float)
            if not np.isfinite(v).any():  # undefined for this alpha (S of spheres): no series, no legend entry
                continue
            e = np.nan_to_num(np.array([np.nan if p.get(f"{key}_se") is None else p[f"{key}_se"] for p in ps], float))
            what = (labels[k] if labels else key) if len(keys) > 1 else ""
            label = ", ".join(t for t in (what, preset if presets else "", f"alpha {alpha:g}") if t)
            ax.errorbar(x, v, yerr=e, marker="os^vDPX"[j % 7], color=f"C{k % 10}" if len(keys) > 1 else f"C{j % 10}",
                        ls="none", capsize=3, label=label)  # fmt: skip
    ax.set_xticks(range(len(names)), names, rotation=30, ha="right", fontsize=8)
    ax.set_xlabel("point")


def _curves(ax, summary, key, ylabel, preset):
    ps = sorted((p for p in summary["points"] if _group(p) == preset), key=lambda p: p["alpha"])
    pick = ps if len(ps) <= 5 else [ps[i] for i in np.linspace(0, len(ps) - 1, 5).astype(int)]
    for p in pick:
        r = np.array(p[key]["r"])
        v = np.array([np.nan if x is None else x for x in p[key]["value"]], float)
        ax.plot(r, v, label=f"alpha = {p['alpha']:g}")
    ax.set_xlabel("r / d")
    ax.set_ylabel(ylabel)
    ax.legend(frameon=False, fontsize=8)


def study_figures(summary: dict, out_dir: Path | str) -> list[Path]:
    """Every figure of the module docs into ``out_dir``; returns their paths."""
    plt = pyplot()
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    main = _presets(summary)[0]  # the first (preset, point): its curves are drawn
    made = []

    def fig(name, draw, w=6.0, h=4.2, ncols=1):
        f, ax = plt.subplots(1, ncols, figsize=(w * ncols, h), squeeze=False)
        draw(*ax[0])
        f.tight_layout()
        made.append(save_png_figure(f, out / name))

    fig(
        "phi_j.png",
        lambda a: _by_alpha(
            a,
            summary,
            ["phi_j"],
            "phi_j",
            ref=lambda ax: ax.plot(*PAPER["phi_j_peak"], "k*", ms=12, label="paper, alpha 1.4"),
        ),
    )

    def z_panel(a1, a2):
        _by_alpha(
            a1,
            summary,
            ["z", "z_c"],
            "contacts per dimer",
            labels=["z", "z_c"],
            hline=PAPER["z_dimers"],
        )
        for p in sorted((p for p in summary["points"] if _group(p) == main), key=lambda p: p["alpha"]):
            a2.plot(p["P_z"]["value"], p["P_z"]["p"], marker=".", label=f"alpha = {p['alpha']:g}")
        a2.set_xlabel("z")
        a2.set_ylabel("P(z)")
        a2.legend(frameon=False, fontsize=7)

    fig("z_zc.png", z_panel, ncols=2)
    fig(
        "type_fractions.png",
        lambda a: _by_alpha(
            a,
            summary,
            [f"type{k}_fraction" for k in range(1, 6)],
            "fraction of neighbour pairs",
            labels=[f"Type {k}" for k in range(1, 6)],
        ),
    )

    def s_panel(a1, a2):
        _by_alpha(a1, summary, ["S"], "S")
        if not _by_point(summary):  # S = 0 at alpha 1; beside a row of candidates it only squeezes them
            a1.axhline(0, color="gray", lw=0.8)
        _curves(a2, summary, "S2_r", "S2(r)", main)

    fig("S_S2.png", s_panel, ncols=2)
    fig("chi.png", lambda a: _by_alpha(a, summary, ["chi"], "chi = -2 S_z"))
    fig(
        "bond_order.png",
        lambda a: _by_alpha(
            a,
            summary,
            ["Q4", "Q6", "q4bar_mean", "q6bar_mean"],
            "bond order",
            labels=["Q4", "Q6", "<qbar4>", "<qbar6>"],
        ),
    )
    fig("g_r.png", lambda a: _curves(a, summary, "g_r", "g(r)", main))
    fig(
        "double_cusp.png",
        lambda a: _by_alpha(
            a, summary, ["double_fraction", "cusp_fraction"], "fraction of neighbour pairs", labels=["double", "cusp"]
        ),
    )

    def zs_panel(a):
        any_drawn = False
        groups = _presets(summary)
        for g, preset in enumerate(groups):
            al, z, e = _series(summary["points"], preset, "z")
            if not (al == 1.0).any():
                continue
            zs = z[al == 1.0][0]
            keep = (al > 1.0) & (z - zs > 0)
            colour, marker = _style(groups, preset, g)
            a.errorbar(
                al[keep] - 1,
                z[keep] - zs,
                yerr=e[keep],
                marker=marker,
                color=colour,
                capsize=3,
                label=f"{_name(groups, preset) or preset[0]} (z_s = {zs:.2f})",
            )
            any_drawn = True
        if any_drawn:
            a.set_xscale("log")
            a.set_yscale("log")
            a.legend(frameon=False, fontsize=8)
        else:
            a.text(0.5, 0.5, "needs alpha = 1 in the study", ha="center", va="center", transform=a.transAxes)
        a.set_xlabel("alpha - 1")
        a.set_ylabel("z - z_s")

    fig("z_minus_zs.png", zs_panel)

    # P(|cos theta|): one line per alpha where the study has one point; with several points (a
    # candidate study: 10 arms at 2 alphas; up to 4 alphas) one panel per alpha, the base in black, a colour per point
    # (tab20: no colour repeats below 20 points) and the legend beside the last panel, off the curves.
    cos_points = [p for p in summary["points"] if p.get("P_cos_theta") and p["alpha"] != 1.0]
    groups = _presets(summary)
    several = _by_point(summary) and bool(cos_points)
    panel_alphas = sorted({p["alpha"] for p in cos_points}) if several else [None]

    def cos_panels(*axes):
        colours = plt.get_cmap("tab20").colors
        for a, alpha in zip(axes, panel_alphas):
            for p in cos_points:
                if alpha is not None and p["alpha"] != alpha:
                    continue
                h, g = p["P_cos_theta"], groups.index(_group(p))
                e = np.array(h["edges"])
                y = np.r_[h["density"], h["density"][-1]]
                if alpha is None:
                    label = ", ".join(t for t in (_name(groups, _group(p)), f"alpha = {p['alpha']:g}") if t)
                    a.step(e, y, where="post", label=label)
                elif g == 0:
                    a.step(e, y, where="post", color="black", lw=2.2, label=_name(groups, _group(p)), zorder=3)
                else:
                    a.step(e, y, where="post", color=colours[(g - 1) % 20], lw=1.2, label=_name(groups, _group(p)))
            a.axhline(1.0, color="gray", ls=":", lw=1)
            a.set_xlabel("|cos theta| (axis to gravity)")
            a.set_ylabel("P(|cos theta|)")
            if alpha is not None:
                a.set_title(f"alpha = {alpha:g}", fontsize=10)
            if not cos_points:
                why = (
                    "spheres only: no axes"
                    if all(p["alpha"] == 1.0 for p in summary["points"])
                    else ("no P(|cos theta|) in these runs' analysis.json\n(analysed before dimerviz computed it)")
                )
                a.text(0.5, 0.5, why, ha="center", va="center", transform=a.transAxes)
        if cos_points and several:  # every panel's points in one legend (a point has one colour in all)
            labelled = {}
            for a in axes:
                labelled.update(zip(*a.get_legend_handles_labels()[::-1]))
            names = [n for n in (_name(groups, g) for g in groups) if n in labelled]  # the study's order
            axes[-1].legend([labelled[n] for n in names], names, frameon=False, fontsize=7, loc="upper left",
                            bbox_to_anchor=(1.02, 1.0))  # fmt: skip
        elif cos_points:
            axes[0].legend(frameon=False, fontsize=7)

    fig("P_cos_theta.png", cos_panels, w=5.0 if several else 6.0, ncols=len(panel_alphas))
    return made


def summary_table(summary: dict) -> str:
    """The report's HTML table: per preset and alpha, each declared scalar with ``table`` (mean +- s.e.)."""
    shown = [m for m in metrics((4, 6)) if m.table]  # the analysis' metrics, declared once
    keys = [m.key for m in shown]
    head = "".join(f"<th>{k}</th>" for k in ["point", "preset", "alpha", "seeds"] + [m.label for m in shown])
    rows = []
    for p in summary["points"]:
        cells = [html.escape(p.get("point") or "-"), p["preset"], f"{p['alpha']:g}", str(p["n_seeds"])]
        for k in keys:
            v, e = p.get(k), p.get(f"{k}_se")
            cells.append(
                ""
                if v is None or not np.isfinite(v)
                else (f"{v:.4f}" + (f" &plusmn; {e:.4f}" if e is not None and np.isfinite(e) else ""))
            )
        rows.append("<tr>" + "".join(f"<td>{c}</td>" for c in cells) + "</tr>")
    return f"<table><tr>{head}</tr>{''.join(rows)}</table>"


def _resumed(run: dict) -> str:
    if not run.get("resumed"):
        return "no"
    return "yes, bitwise exact" if run.get("resume_exact", True) else "yes, NOT exact (MPI/OpenMP)"


def _run_counts(summary: dict) -> str:
    """One sentence on the runs behind the means: how many, how many unsettled or resumed."""
    n = summary.get("n_runs", sum(p["n_seeds"] for p in summary["points"]))
    parts = [f"{n} runs"]
    bad = summary.get("n_unsettled", 0)
    parts.append(f"<b>{bad} not settled (their numbers are in the means; see the table)</b>" if bad else "all settled")
    res = summary.get("n_resumed", 0)
    if res:
        inexact = summary.get("n_resumed_inexact", 0)
        parts.append(
            f"{res} resumed after an interruption"
            + (
                f", <b>{inexact} of them not bitwise the uninterrupted pour</b>"
                if inexact
                else ", all bitwise the uninterrupted pour"
            )
        )
    else:
        parts.append("none resumed")
    return "; ".join(parts) + "."


def write_report(root: Path | str, summary: dict) -> Path:
    """``figures/*.png`` and a self-contained ``report.html`` (images embedded) in ``root``."""
    root = Path(root)
    figs = study_figures(summary, root / "figures")
    imgs = "".join(
        f'<figure><img src="data:image/png;base64,{base64.b64encode(p.read_bytes()).decode()}">'
        f"<figcaption>{html.escape(p.stem)}</figcaption></figure>"
        for p in figs
    )
    runs = "".join(
        f"<tr><td>{html.escape(r.get('name', ''))}</td><td>{p['preset']}</td><td>{p['alpha']:g}</td>"
        f"<td>{r['seed']}</td><td>{r['steps']}</td>"
        f"<td>{'yes' if r['settled'] else 'NO'}</td>"
        f"<td>{_resumed(r)}</td><td>{r['pour_wall_seconds']:.1f}</td>"
        f"<td>{r['analysis_seconds']:.2f}</td></tr>"
        for p in summary["points"]
        for r in p["runs"]
    )
    total = sum(r["pour_wall_seconds"] + r["analysis_seconds"] for p in summary["points"] for r in p["runs"])
    doc = f"""<!doctype html><html><head><meta charset="utf-8"><title>dimerviz study</title>
<style>body{{font-family:sans-serif;max-width:1100px;margin:2em auto}}table{{border-collapse:collapse;font-size:12px}}
td,th{{border:1px solid #ccc;padding:3px 6px;text-align:right}}figure{{display:inline-block;margin:6px}}
img{{max-width:520px}}</style></head><body>
<h1>dimerviz study</h1>
<p>Mean &plusmn; standard error over seeds. dimerviz {html.escape(summary["dimerviz_version"])};
total run time {total:.0f} s (sum over runs).</p>
<p>{_run_counts(summary)}</p>
<h2>Summary</h2>{summary_table(summary)}
<h2>Figures</h2>{imgs}
<h2>Provenance</h2><pre>{html.escape(json.dumps(summary["spec"], indent=2))}</pre>
<pre>{html.escape(json.dumps(summary.get("provenance", {}), indent=2))}</pre>
<table><tr><th>run</th><th>preset</th><th>alpha</th><th>seed</th><th>steps</th><th>settled</th><th>resumed</th>
<th>pour s</th><th>analysis s</th></tr>{runs}</table>
</body></html>"""
    path = root / "report.html"
    write_text(path, doc)
    return path
