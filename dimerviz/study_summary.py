"""A study's results as one table and any metric against any axis (``dimerviz study table|plot``).

Both read a study folder: its runs' ``analysis.json`` aggregated anew when ``study.json`` holds a
spec (so a study still running is tabled and plotted from what has finished), else its
``summary.json``. A point is one combination of the grid's axes or one variant, at one preset
and alpha; each value is the mean over its seeds with the standard error (``dimerviz.study``).
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from dimerbase.errors import DimervizError
from dimerbase.rundir import RunDirectory

__all__ = ["load_summary", "load_spec", "differences", "key_columns", "table", "plot_series", "plot", "DEFAULT_METRICS"]

DEFAULT_METRICS = ("phi_j", "z", "z_c", "S", "chi", "Q6", "steps")


def load_spec(folder: Path | str):
    """The StudySpec of study ``folder`` (its study.json), or None for a folder of an older dimerviz."""
    from .study import StudySpec

    sj = Path(folder) / "study.json"
    if not sj.exists():
        return None
    d = json.loads(sj.read_text())
    d.pop("provenance", None)
    try:
        return StudySpec(**d, where=f"{sj}: ")
    except (TypeError, DimervizError):
        return None


def differences(folder: Path | str, metrics=None) -> dict:
    """Each point's change from the study's baseline (its first point: the grid's first values), paired
    seed by seed: for every other point, preset and alpha, the mean over the seeds both have of
    (point - baseline) of each metric, ``d_<m>``, and its standard error ``d_<m>_se`` = s.d. of the
    paired differences / sqrt(k) (ddof 1; NaN for one pair), with ``n_seeds`` the pairs. Pairing takes
    out the seed's own scatter where the change leaves fix pour's random stream alone. Returns a
    summary-shaped dict (``columns``, ``points``) that :func:`table` prints."""
    from .study import SCALARS, mean_se

    spec = load_spec(folder)
    if spec is None:
        raise DimervizError(f"{folder}: no study.json of this dimerviz; differences need the study's spec")
    metrics = list(metrics or [m for m in DEFAULT_METRICS if m != "steps"])
    bad = [m for m in metrics if m not in SCALARS]
    if bad:
        raise DimervizError(
            f"metric {', '.join(bad)} is not a scalar of the analysis; choose from {', '.join(SCALARS)}"
        )
    runs, values = spec.runs(), {}
    for run in runs:
        f = Path(folder) / "runs" / run.name / RunDirectory.ANALYSIS
        if f.exists():
            d = json.loads(f.read_text())
            values[(run.point, run.preset, run.alpha, run.seed)] = {m: d.get(m) for m in metrics}
    base = runs[0].point
    s = load_summary(folder)
    points = []
    for p in s["points"]:
        if p["point"] == base:
            continue
        pairs = [(values[(p["point"], p["preset"], p["alpha"], k)], values[(base, p["preset"], p["alpha"], k)])
                 for k in spec.seeds if (p["point"], p["preset"], p["alpha"], k) in values
                 and (base, p["preset"], p["alpha"], k) in values]  # fmt: skip
        if not pairs:
            continue
        q = {c: p.get(c) for c in s["columns"]}
        q["n_seeds"] = len(pairs)
        for m in metrics:
            diff = [None if a[m] is None or b[m] is None else a[m] - b[m] for a, b in pairs]
            q[f"d_{m}"], q[f"d_{m}_se"] = mean_se(diff)
        points.append(q)
    return {"columns": s["columns"], "points": points, "baseline": base or "(the base)"}


def load_summary(folder: Path | str) -> dict:
    """The summary of study ``folder``: aggregated from its finished runs, or its summary.json."""
    from .study import aggregate

    folder = Path(folder)
    if not folder.is_dir():
        raise DimervizError(f"{folder}: not a study folder (dimerviz study --out FOLDER)")
    spec = load_spec(folder)
    if spec is not None:
        s = aggregate(folder, spec, write=False)
        if s["points"] or not (folder / "summary.json").exists():
            return s
    if (folder / "summary.json").exists():
        s = json.loads((folder / "summary.json").read_text())
        s.setdefault("columns", ["preset", "alpha"])
        return s
    raise DimervizError(f"{folder}: no study.json or summary.json; is it a study folder (dimerviz study --out)?")


def key_columns(summary: dict) -> list[str]:
    """The key columns whose value differs between points (a constant column says nothing)."""
    pts = summary["points"]
    cols = [c for c in summary["columns"] if len({json.dumps(p.get(c)) for p in pts}) > 1]
    if "variant" in cols and len([c for c in cols if c not in ("point", "variant")]) and "point" in cols:
        cols.remove("point")  # the axes' columns say what the point label says
    elif "point" in cols and "variant" in cols:
        cols.remove("variant")
    return cols or ["point"]  # one point: its name ("" is the study's base)


def _check(summary: dict, names, what: str, allowed) -> None:
    bad = [n for n in names if n not in allowed]
    if bad:
        raise DimervizError(f"{what} {', '.join(bad)} not in this study; choose from {', '.join(allowed)}")


def _metrics_of(summary: dict) -> list[str]:
    p = summary["points"][0]
    return [k for k in p if f"{k}_se" in p]


def _cell(v, e, digits: int) -> str:
    if v is None or not np.isfinite(v):
        return ""
    s = f"{v:.{digits}f}"
    return s + (f" ± {e:.{digits}f}" if e is not None and np.isfinite(e) else "")


def _digits(key: str) -> int:
    key = key.removeprefix("d_")
    return 0 if key in ("steps", "wall_seconds", "n_bulk", "n_rattlers") else (3 if key in ("z", "z_c") else 4)


def _key(v) -> str:
    if v is None:
        return "-"
    if v == "":
        return "base"
    return f"{v:g}" if isinstance(v, float) else str(v)


def table(summary: dict, by: str | None = None, metrics=None, fmt: str = "md") -> str:
    """The summary as a markdown or CSV table: a row per point, the key columns that vary, then
    mean ± s.e. of each metric (CSV: two columns, ``m`` and ``m_se``). ``by``: one column per value of
    that key column and metric (``--by alpha``: phi_j at alpha 1.4 beside phi_j at 2)."""
    if fmt not in ("md", "csv"):
        raise DimervizError(f"--format {fmt!r}: choose md or csv")
    if not summary["points"]:
        return "(no finished runs yet)\n"
    have = _metrics_of(summary)
    metrics = list(metrics or [m for m in DEFAULT_METRICS if m in have] or [m for m in have if m.startswith("d_")])
    if all(m not in have and f"d_{m}" in have for m in metrics):  # a table of differences: --metric S means d_S
        metrics = [f"d_{m}" for m in metrics]
    _check(summary, metrics, "metric", _metrics_of(summary))
    keys = key_columns(summary) + ["n_seeds"]
    if by is not None:
        _check(summary, [by], "--by", summary["columns"])
        keys = [k for k in keys if k != by]
        if keys == ["n_seeds"]:
            keys = ["point", "n_seeds"]
    groups: dict[tuple, dict] = {}
    byvals: list = []
    for p in summary["points"]:
        g = groups.setdefault(tuple(_key(p.get(k)) for k in keys if k != "n_seeds"), {"_keys": p})
        b = p.get(by) if by else None
        if b not in byvals:
            byvals.append(b)
        g[_key(b)] = p
    if by is not None and all(isinstance(b, (int, float)) for b in byvals):
        byvals.sort()
    head = [k for k in keys if k != "n_seeds" or by is None]
    if by is not None:
        head.append("n_seeds")
    cols = [(m, b) for m in metrics for b in (byvals if by else [None])]

    def name(m, b):
        return m if by is None else f"{m} ({by} {_key(b)})"

    rows = []
    for g in groups.values():
        p0 = g["_keys"]
        cells = [_key(p0.get(k)) for k in head if k != "n_seeds"]
        seeds = sorted({g[_key(b)]["n_seeds"] for b in byvals if _key(b) in g})
        cells.append("/".join(map(str, seeds)))
        for m, b in cols:
            p = g.get(_key(b))
            if fmt == "md":
                cells.append("" if p is None else _cell(p.get(m), p.get(f"{m}_se"), _digits(m)))
            else:
                cells += ["", ""] if p is None else [_csv(p.get(m)), _csv(p.get(f"{m}_se"))]
        rows.append(cells)
    hk = [k for k in head if k != "n_seeds"] + ["seeds"]
    if fmt == "csv":
        hc = hk + [x for m, b in cols for x in (name(m, b), name(m, b) + "_se")]
        return "\n".join(",".join(_quote(c) for c in r) for r in [hc, *rows]) + "\n"
    hc = hk + [name(m, b) for m, b in cols]
    lines = ["| " + " | ".join(hc) + " |", "|" + "---|" * len(hc)] + ["| " + " | ".join(r) + " |" for r in rows]
    return "\n".join(lines) + "\n"


def _csv(v) -> str:
    return "" if v is None or (isinstance(v, float) and not np.isfinite(v)) else repr(v)


def _quote(s: str) -> str:
    return f'"{s}"' if "," in s else s


def plot_series(summary: dict, x: str, y: str, by: str | None = None) -> list[dict]:
    """The lines ``plot`` draws: one per value of ``by`` and of every other key column that varies,
    each {"label", "x", "y", "yerr", "n_seeds"} sorted by x. With x an axis of the grid, variants
    (which are not on it) are left out; ``x = "point"`` or ``"variant"`` draws every point by name."""
    if not summary["points"]:
        raise DimervizError("no finished runs yet: nothing to plot")
    _check(summary, [x] + ([by] if by else []), "column", summary["columns"])
    _check(summary, [y], "metric", _metrics_of(summary))
    pts = summary["points"]
    if x not in ("point", "variant"):
        pts = [p for p in pts if p.get("variant") is None] or pts  # a variant is not on the grid's axes
    others = [k for k in key_columns({**summary, "points": pts}) if k not in (x, by, "point", "variant")]
    if x in ("point", "variant"):  # the point's name says its axes' values
        others = [k for k in others if k == "preset"]
    lines: dict[tuple, list] = {}
    for p in pts:
        lines.setdefault(((p.get(by) if by else None), *[_key(p.get(k)) for k in others]), []).append(p)
    out = []
    for key, ps in sorted(lines.items(), key=lambda kv: tuple(str(v) for v in kv[0])):
        label = ", ".join(
            ([f"{by} {_key(key[0])}"] if by else []) + [f"{k} {v}" for k, v in zip(others, key[1:]) if v != "-"]
        )
        xs = [p.get(x) if p.get(x) is not None else p.get("point") for p in ps]
        xs = [v if v != "" else "base" for v in xs]  # the study's base point has no name of its own
        if all(isinstance(v, (int, float)) for v in xs):
            order_ = np.argsort(xs)
            ps, xs = [ps[i] for i in order_], [xs[i] for i in order_]
        ys = [np.nan if p.get(y) is None else p[y] for p in ps]
        es = [0.0 if p.get(f"{y}_se") is None or not np.isfinite(p[f"{y}_se"]) else p[f"{y}_se"] for p in ps]
        out.append({"label": label or y, "x": xs, "y": ys, "yerr": es, "n_seeds": [p["n_seeds"] for p in ps]})
    return out


def plot(summary: dict, x: str, y: str, out: Path | str, by: str | None = None) -> tuple[Path, list[dict]]:
    """``y`` against ``x`` with standard-error bars, one line per ``plot_series``; a log x axis where
    the positive values span a decade or more; returns the PNG's path and the series drawn."""
    from .panels import pyplot, save_png_figure

    series = plot_series(summary, x, y, by)
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(6.4, 4.4))
    xs = [v for s in series for v in s["x"]]
    numeric = all(isinstance(v, (int, float)) for v in xs)
    names = list(dict.fromkeys(map(str, xs))) if not numeric else None
    for k, s in enumerate(series):
        xv = s["x"] if numeric else [names.index(str(v)) + 0.08 * (k - (len(series) - 1) / 2) for v in s["x"]]
        ax.errorbar(xv, s["y"], yerr=s["yerr"], marker="os^vDPX"[k % 7], capsize=3, label=s["label"],
                    ls="-" if numeric else "none")  # fmt: skip
    if numeric and min(xs) > 0 and max(xs) / min(xs) >= 10:
        ax.set_xscale("log")
    if not numeric:
        ax.set_xticks(range(len(names)), names, rotation=30, ha="right")
    ax.set_xlabel(x)
    ax.set_ylabel(f"{y} (mean ± s.e. over seeds)")
    if len(series) > 1 or by:
        ax.legend(frameon=False, fontsize=8)
    fig.tight_layout()
    return save_png_figure(fig, out), series
