"""A study's results: its runs' rows aggregated over seeds (``summary.json``, ``summary.csv``), as one
table, as paired differences, and any metric against any axis (``dimerviz study table|plot``).

The tables and plots read a study folder: its runs' ``analysis.json`` aggregated anew when
``study.json`` holds a spec (so a study still running is tabled and plotted from what has finished),
else its ``summary.json``. A point is one combination of the grid's axes or one variant, at one
preset and alpha; each value is the mean over its seeds with the standard error s / sqrt(k) (sample
standard deviation s, ddof 1; NaN for one seed).
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from dimerbase.atomic import write_json, write_text
from dimerbase.errors import DimervizError
from dimerbase.rundir import RunDirectory

from .study_spec import SCALARS, VARIANT_KEYS, Run, StudySpec

__all__ = [
    "aggregate",
    "finished_runs",
    "summary_csv",
    "run_row",
    "fall_height",
    "with_drop_height",
    "mean_se",
    "columns",
    "load_summary",
    "load_spec",
    "differences",
    "key_columns",
    "table",
    "plot_series",
    "plot",
    "DEFAULT_METRICS",
    "BASE_NAME",
    "point_name",
]

DEFAULT_METRICS = ("phi_j", "z", "z_c", "S", "chi", "Q6", "steps")


# The study's base point (the grid's first values) has no variant name of its own (its "point" is "");
# tables, plots and the report call it this, and ``study plot --point base`` names it so.
BASE_NAME = "base"


def point_name(point: dict) -> str:
    """A summary point's name: its variant's, or :data:`BASE_NAME` for the study's base point."""
    return point.get("point") or BASE_NAME


RUN_SCALARS = ("fall_height",)  # of the pour, not of the packing: read from run.json's record


def fall_height(drop: dict | None) -> float | None:
    """The mean fall of a pour's particles (d): halfway between the first's, from the insertion
    region's top onto the floor, and the last's, onto the final pile (``run.json``'s ``drop_height``,
    :func:`sim.driver.drop_height`). fix pour starts each particle at the speed of a fall from its
    region's top, and the pile grows at a steady rate, so halfway is the mean; a region that rises
    with the pile gives the same fall at both ends. None where the run recorded no drop height."""
    if not drop:
        return None
    return 0.5 * (drop["onto_floor"] + drop["onto_pile"])


def with_drop_height(d: dict, folder: Path) -> dict:
    """A run's analysis.json ``d`` with its pour's ``drop_height`` in its ``run`` block: from there, or
    from the run folder's run.json (runs analysed before the study copied it, and adopted ones)."""
    if "drop_height" not in d.get("run", {}):
        f = folder / RunDirectory.RUN
        d.setdefault("run", {})["drop_height"] = json.loads(f.read_text()).get("drop_height") if f.exists() else None
    return d


def run_row(d: dict, run: Run, reused: bool) -> dict:
    row = {"point": run.point, "variant": run.variant, **run.fields, "preset": run.preset, "alpha": run.alpha,
           "seed": run.seed, "reused": reused}  # fmt: skip
    row.update({k: d.get(k) for k in SCALARS})
    for k, f in enumerate(d["type_fractions"]):
        row[f"type{k + 1}_fraction"] = f
    for k, f in enumerate(d["type_fractions_adjusted"]):
        row[f"type{k + 1}_fraction_adjusted"] = f
    rate = d["run"].get("deposition_rate") or {}
    row["rate_realised"] = rate.get("realised")  # sqrt(gd), what fix pour delivered (sim.log.deposition_rate)
    row["short_batches"] = rate.get("short_batches")
    row["steps"] = d["run"]["steps"]
    row["fall_height"] = fall_height(d["run"].get("drop_height"))
    row["wall_seconds"] = d["run"]["pour_wall_seconds"] + d["run"]["analysis_seconds"]
    row["settled"] = d["run"]["settled"]
    row["resumed"] = d["run"].get("resumed", False)
    row["resume_exact"] = d["run"].get("resume_exact", True)
    return row


def mean_se(values) -> tuple[float, float]:
    """Mean and standard error (s / sqrt(k), ddof 1; NaN for one value) of the finite values (None: skipped)."""
    v = np.array([np.nan if x is None else x for x in values], float)
    v = v[np.isfinite(v)]
    if not len(v):
        return float("nan"), float("nan")
    se = float(v.std(ddof=1) / np.sqrt(len(v))) if len(v) > 1 else float("nan")
    return float(v.mean()), se


def _mean_curve(curves: list[dict]) -> dict:
    r = curves[0]["r"]
    vals = np.array([[np.nan if x is None else x for x in c["value"]] for c in curves if c["r"] == r], float)
    import warnings

    with warnings.catch_warnings():  # an all-NaN shell (S2 at alpha = 1) stays NaN
        warnings.simplefilter("ignore", RuntimeWarning)
        m = np.nanmean(vals, axis=0) if len(vals) else np.full(len(r), np.nan)
    return {"r": r, "value": [None if not np.isfinite(x) else float(x) for x in m]}


def _mean_hist(hs: list[dict]) -> dict:
    n = max(len(h["p"]) for h in hs)
    p = np.zeros(n)
    for h in hs:
        p[: len(h["p"])] += np.array(h["p"])
    return {"value": list(range(n)), "p": (p / len(hs)).tolist()}


def _mean_binned(hs: list[dict]) -> dict | None:
    """Mean density of a binned curve ({"edges", "density", ...}) over runs with the same bins."""
    hs = [h for h in hs if h]
    if not hs:
        return None
    e = hs[0]["edges"]
    dens = np.array([h["density"] for h in hs if h["edges"] == e], float)
    return {"edges": e, "density": dens.mean(axis=0).tolist(), "n_runs": len(dens)}


def _resolved(pour: dict, k: str):
    """Field ``k`` of a run's PourParams as it ran: a preset's value where the field is None (kn, ...)."""
    if pour.get(k) is None and k in ("kn", "gamma_n", "dt", "ke_threshold"):
        import sim

        return getattr(sim.PourParams(**pour).resolved, k)
    return pour.get(k)


FLAGS = ("point", "variant", "preset", "alpha", "seed", "reused", "settled", "resumed", "resume_exact")


def columns(spec: StudySpec) -> list[str]:
    """The key columns of a study's table: the point, one per grid axis and variant key, preset, alpha."""
    keys = list(spec.grid)
    for v in spec.variants:
        keys += [k for k in v if k not in VARIANT_KEYS and k not in keys]
    return ["point", "variant", *keys, "preset", "alpha"]


def finished_runs(root: Path | str, spec: StudySpec) -> list[tuple[Run, dict]]:
    """Each finished run of the study in ``root`` (its analysis.json exists), in the spec's order,
    with its analysis.json (the pour's drop height added from run.json where it was analysed before
    the analysis copied it: :func:`with_drop_height`)."""
    out = []
    for run in spec.runs():
        f = Path(root) / "runs" / run.name / RunDirectory.ANALYSIS
        if f.exists():
            out.append((run, with_drop_height(json.loads(f.read_text()), f.parent)))
    return out


def aggregate(root: Path, spec: StudySpec, write: bool = True, finished=None) -> dict:
    """Mean and standard error over seeds from the runs' analysis.json; ``write``: also summary.json/.csv.

    Runs absent from ``root`` are left out (a point's ``n_seeds`` says how many it holds), so a study
    still running can be summarised from what has finished. ``finished``: :func:`finished_runs` of
    ``root``, where the caller has read them already.
    """
    root = Path(root)
    keys = columns(spec)
    groups: dict[tuple, list] = {}
    for run, d in finished_runs(root, spec) if finished is None else finished:
        groups.setdefault((run.point, run.preset, run.alpha), []).append((run, d))
    points = []
    for (label, preset, alpha), rds in groups.items():
        run0 = rds[0][0]
        rows = [run_row(d, run, True) for run, d in rds]
        ds = [d for _, d in rds]
        base = {k: vs[0] for k, vs in spec.grid.items()}
        point = {"point": label, "variant": run0.variant}
        for k in keys[2:-2]:  # a variant's row shows the baseline's value of every axis it leaves alone
            point[k] = run0.fields.get(k, base.get(k, _resolved(run0.pour, k)))
        point.update({"preset": preset, "alpha": alpha, "n_seeds": len(rds)})
        for k in [k for k in rows[0] if k not in FLAGS and k not in point]:
            point[k], point[f"{k}_se"] = mean_se([r[k] for r in rows])
        point["all_settled"] = all(r["settled"] for r in rows)
        point["n_unsettled"] = sum(not r["settled"] for r in rows)
        point["n_resumed"] = sum(bool(r["resumed"]) for r in rows)
        point["n_resumed_inexact"] = sum(bool(r["resumed"]) and not r["resume_exact"] for r in rows)
        point["g_r"] = _mean_curve([d["g_r"] for d in ds])
        point["S2_r"] = _mean_curve([d["S2_r"] for d in ds])
        point["P_z"] = _mean_hist([d["P_z"] for d in ds])
        point["P_zc"] = _mean_hist([d["P_zc"] for d in ds])
        point["P_cos_theta"] = _mean_binned([d.get("P_cos_theta") for d in ds])
        point["runs"] = [
            {
                "name": run.name,
                "seed": run.seed,
                **{k: d["run"][k] for k in ("steps", "settled", "pour_wall_seconds", "analysis_seconds")},
                "resumed": d["run"].get("resumed", False),
                "resume_exact": d["run"].get("resume_exact", True),
            }
            for run, d in rds
        ]
        points.append(point)
    from . import __version__

    summary = {
        "spec": spec.to_dict(),
        "columns": keys,
        "dimerviz_version": __version__,
        "points": points,
        "n_runs": sum(p["n_seeds"] for p in points),
        "n_runs_planned": len(spec.runs()),
        "n_unsettled": sum(p["n_unsettled"] for p in points),
        "n_resumed": sum(p["n_resumed"] for p in points),
        "n_resumed_inexact": sum(p["n_resumed_inexact"] for p in points),
    }
    sj = root / "study.json"
    summary["provenance"] = json.loads(sj.read_text()).get("provenance", {}) if sj.exists() else {}
    if not write:
        return summary
    write_json(root / "summary.json", summary)
    write_text(root / "summary.csv", summary_csv(summary))
    return summary


CURVES = ("g_r", "S2_r", "P_z", "P_zc", "P_cos_theta", "runs")


def summary_csv(summary: dict) -> str:
    """The summary's points as CSV: the key columns, n_seeds, then every mean and standard error."""
    points = summary["points"]
    if not points:
        return ""
    keys = summary["columns"]
    cols = [*keys, "n_seeds"] + [k for k in points[0] if k not in CURVES and k not in keys and k != "n_seeds"]
    return "\n".join([",".join(cols)] + [",".join(_csv(p.get(c)) for c in cols) for p in points]) + "\n"


def _csv(v) -> str:
    if v is None:
        return ""
    if isinstance(v, float):
        return "" if not np.isfinite(v) else repr(v)
    s = str(v)
    return f'"{s}"' if "," in s else s


def load_spec(folder: Path | str):
    """The StudySpec of study ``folder`` (its study.json), or None for a folder of an older dimerviz."""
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
    summary-shaped dict (``columns``, ``points``) that :func:`table` prints; ``base_points``, the
    baseline's own rows (every change 0), are what :func:`plot_series` draws for ``points=["base"]``."""
    spec = load_spec(folder)
    if spec is None:
        raise DimervizError(f"{folder}: no study.json of this dimerviz; differences need the study's spec")
    metrics = list(metrics or [m for m in DEFAULT_METRICS if m != "steps"])
    bad = [m for m in metrics if m not in SCALARS and m not in RUN_SCALARS]
    if bad:
        raise DimervizError(
            f"metric {', '.join(bad)} is not a scalar of the analysis or the pour; choose from "
            f"{', '.join(SCALARS + list(RUN_SCALARS))}"
        )
    finished = finished_runs(folder, spec)
    values = {}
    for run, d in finished:  # run_row reads each scalar as the summary does, fall_height among them
        row = run_row(d, run, True)
        values[(run.point, run.preset, run.alpha, run.seed)] = {m: row[m] for m in metrics}
    base = spec.runs()[0].point
    s = aggregate(folder, spec, write=False, finished=finished)
    points, base_points = [], []
    for p in s["points"]:
        if p["point"] == base:  # its change from itself: zero, drawn by plot where it is named
            base_points.append({**{c: p.get(c) for c in s["columns"]}, "n_seeds": p["n_seeds"],
                                **{f"d_{m}": 0.0 for m in metrics}, **{f"d_{m}_se": 0.0 for m in metrics}})  # fmt: skip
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
    return {"columns": s["columns"], "points": points, "baseline": base or "(the base)", "base_points": base_points}


def load_summary(folder: Path | str) -> dict:
    """The summary of study ``folder``: aggregated from its finished runs, or its summary.json."""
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
        return BASE_NAME
    return f"{v:g}" if isinstance(v, float) else str(v)


def table(summary: dict, by: str | None = None, metrics=None, fmt: str = "md") -> str:
    """The summary as a markdown or CSV table: a row per point, the key columns that vary, then
    mean ± s.e. of each metric (CSV: two columns, ``m`` and ``m_se``). ``by``: one column per value of
    that key column and metric (``--by alpha``: phi_j at alpha 1.4 beside phi_j at 2); its ``seeds``
    cell is then one count, or one per value in the columns' order where they differ (``22/16``)."""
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
        seeds = [g[_key(b)]["n_seeds"] for b in byvals if _key(b) in g]  # in the columns' order of `by`
        cells.append("/".join(map(str, seeds)) if len(set(seeds)) > 1 else str(seeds[0]))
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


def _quote(s: str) -> str:
    return f'"{s}"' if "," in s else s


def _x_value(point: dict, x: str):
    v = point.get(x) if point.get(x) is not None else point.get("point")
    return v if v != "" else BASE_NAME


def plot_series(summary: dict, x: str, y: str, by: str | None = None, points=None) -> list[dict]:
    """The lines ``plot`` draws: one per value of ``by`` and of every other key column that varies,
    each {"label", "x", "y", "yerr", "n_seeds"} sorted by x; a group whose ``y`` is undefined at
    every point (NaN: S of spheres) draws no line. With x an axis of the grid, variants
    (which are not on it) are left out; ``x = "point"`` or ``"variant"`` draws every point by name.

    ``points``: names of the points to draw ("base" for the study's base point), variants among them;
    then ``x`` may be any pour field they differ in (one candidate's values, e.g. gamma_n of the base
    and of the arms that halve and double it), and the lines are split by ``by`` and the preset only
    (the names say the rest)."""
    if not summary["points"]:
        raise DimervizError("no finished runs yet: nothing to plot")
    _check(summary, [x] + ([by] if by else []), "column", summary["columns"])
    _check(summary, [y], "metric", _metrics_of(summary))
    pts = summary["points"]
    if points:
        pts = pts + summary.get("base_points", [])  # a difference study's base: 0 +- 0 where it is named
        _check({}, list(points), "point", list(dict.fromkeys(str(_x_value(p, "point")) for p in pts)))
        pts = [p for p in pts if str(_x_value(p, "point")) in points]
    elif x not in ("point", "variant"):
        pts = [p for p in pts if p.get("variant") is None] or pts  # a variant is not on the grid's axes
    others = [k for k in key_columns({**summary, "points": pts}) if k not in (x, by, "point", "variant")]
    if points or x in ("point", "variant"):  # the point's name says its axes' values
        others = [k for k in others if k == "preset"]
    lines: dict[tuple, list] = {}
    for p in pts:
        lines.setdefault(((p.get(by) if by else None), *[_key(p.get(k)) for k in others]), []).append(p)
    out = []
    for key, ps in sorted(lines.items(), key=lambda kv: tuple(str(v) for v in kv[0])):
        label = ", ".join(
            ([f"{by} {_key(key[0])}"] if by else []) + [f"{k} {v}" for k, v in zip(others, key[1:]) if v != "-"]
        )
        xs = [_x_value(p, x) for p in ps]
        if all(isinstance(v, (int, float)) for v in xs):
            order_ = np.argsort(xs)
            ps, xs = [ps[i] for i in order_], [xs[i] for i in order_]
        ys = [np.nan if p.get(y) is None else p[y] for p in ps]
        if not np.isfinite(ys).any():  # undefined for the whole group (S of spheres): no line
            continue
        es = [0.0 if p.get(f"{y}_se") is None or not np.isfinite(p[f"{y}_se"]) else p[f"{y}_se"] for p in ps]
        out.append({"label": label or y, "x": xs, "y": ys, "yerr": es, "n_seeds": [p["n_seeds"] for p in ps]})
    if not out:
        raise DimervizError(f"{y} is undefined at every finished point (S of spheres is): nothing to plot")
    return out


def plot(
    summary: dict, x: str, y: str, out: Path | str, by: str | None = None, ref: float | None = None, points=None
) -> tuple[Path, list[dict]]:
    """``y`` against ``x`` with standard-error bars, one line per ``plot_series``; a log x axis where
    the positive values span a decade or more; ``ref``: a dotted horizontal line at that value (a
    paper's number); ``points``: only those points (:func:`plot_series`); returns the PNG's path and
    the series drawn. A summary of :func:`differences`
    (its ``baseline`` set) is drawn as the change from that baseline, with a line at zero."""
    from .panels import pyplot, save_png_figure

    series = plot_series(summary, x, y, by, points)
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(6.4, 4.4))
    xs = [v for s in series for v in s["x"]]
    numeric = all(isinstance(v, (int, float)) for v in xs)
    drawn = set(map(str, xs))  # named points in the study's order, whichever line has them first
    order = dict.fromkeys(str(_x_value(p, x)) for p in summary.get("base_points", []) + summary["points"])
    names = None if numeric else [v for v in order if v in drawn]
    for k, s in enumerate(series):
        xv = s["x"] if numeric else [names.index(str(v)) + 0.08 * (k - (len(series) - 1) / 2) for v in s["x"]]
        ax.errorbar(xv, s["y"], yerr=s["yerr"], marker="os^vDPX"[k % 7], capsize=3, label=s["label"],
                    ls="-" if numeric else "none")  # fmt: skip
    if numeric and min(xs) > 0 and max(xs) / min(xs) >= 10:
        ax.set_xscale("log")
    if not numeric:
        ax.set_xticks(range(len(names)), names, rotation=30, ha="right")
    if ref is not None:
        ax.axhline(ref, color="gray", ls=":", lw=1.2, label=f"{y} = {ref:g} (reference)")
    ax.set_xlabel(x)
    if "baseline" in summary:  # paired differences: y is d_<metric>
        ax.axhline(0.0, color="black", lw=0.6)
        base = summary["baseline"].strip("()")  # "(the base)": the study's base point
        ax.set_ylabel(f"change of {y[2:]} from {base}\n(paired by seed: mean ± s.e.)")
    else:
        ax.set_ylabel(f"{y} (mean ± s.e. over seeds)")
    if len(series) > 1 or by or ref is not None:
        ax.legend(frameon=False, fontsize=8)
    fig.tight_layout()
    return save_png_figure(fig, out), series
