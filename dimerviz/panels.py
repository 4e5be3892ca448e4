"""Figure panels from an analysis JSON (``dimerviz analyze --json``), with matplotlib.

One function a figure; each takes the JSON dict and writes a PNG atomically.
matplotlib's Agg backend is used, so no display is needed.
"""

from __future__ import annotations

import io
from collections.abc import Sequence
from pathlib import Path
from types import ModuleType
from typing import TYPE_CHECKING

import numpy as np

from .scene import TYPE_COLOURS

if TYPE_CHECKING:
    from matplotlib.figure import Figure

__all__ = [
    "pyplot",
    "save_png_figure",
    "structure_panels",
    "qbar_scatter",
    "bond_angle_panels",
    "image_grid",
    "LIQUID_QBAR",
]

# Eslami et al. (2018) via the paper (section 3.3): liquid means and the liquid region
LIQUID_QBAR = (0.06, 0.2)
LIQUID_REGION = ((-0.05, 0.3), (0.0, 0.4))


def pyplot() -> ModuleType:
    """matplotlib.pyplot on the Agg backend (no display needed), imported on first use."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def save_png_figure(fig: Figure, path: Path | str) -> Path:
    """Write ``fig`` as a PNG at 120 dpi atomically, close it, return the path."""
    from dimerbase.atomic import write_bytes

    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=120, bbox_inches="tight")
    pyplot().close(fig)
    write_bytes(path, buf.getvalue())
    return Path(path)


def _values(profile):
    return np.array(profile["r"]), np.array([np.nan if v is None else v for v in profile["value"]], float)


def structure_panels(d: dict, path: Path | str) -> Path:
    """P(z), P(z_c), P(|cos theta|) (axis to gravity and to the director), g(r), S2(r) of one analysis."""
    plt = pyplot()
    fig, ax = plt.subplots(2, 3, figsize=(13, 6.5))
    for a, key, label in ((ax[0, 0], "P_z", "contact points z"), (ax[0, 1], "P_zc", "neighbours z_c")):
        a.bar(d[key]["value"], d[key]["p"], color="#4477aa")
        a.set_xlabel(label)
        a.set_ylabel("P")
        mean = d["z"] if key == "P_z" else d["z_c"]
        a.axvline(mean, color="k", ls="--", lw=1, label=f"mean {mean:.2f}")
        a.legend(frameon=False)
    r, g = _values(d["g_r"])
    ax[1, 0].plot(r, g, color="#4477aa")
    ax[1, 0].axhline(1, color="gray", lw=0.8)
    ax[1, 0].set_xlabel("r / d")
    ax[1, 0].set_ylabel("g(r)")
    r, s2 = _values(d["S2_r"])
    ax[1, 1].plot(r, s2, color="#aa3377")
    ax[1, 1].axhline(0, color="gray", lw=0.8)
    ax[1, 1].set_xlabel("r / d")
    ax[1, 1].set_ylabel("S2(r)")
    h, a = d.get("P_cos_theta") or {}, ax[0, 2]
    if h.get("n"):
        e = np.array(h["edges"])
        for key, label, colour in (("density", "to gravity", "#4477aa"), ("director_density", "to the director",
                                                                          "#aa3377")):  # fmt: skip
            if key in h:
                a.step(e, np.r_[h[key], h[key][-1]], where="post", color=colour, label=label)
        a.axhline(1, color="gray", ls=":", lw=1, label="uniform axes")
        a.legend(frameon=False, fontsize=8)
    else:
        a.text(0.5, 0.5, "no axes (spheres)", ha="center", va="center", transform=a.transAxes)
    a.set_xlabel("|cos theta| of the long axis")
    a.set_ylabel("P(|cos theta|)")
    ax[1, 2].axis("off")
    fig.suptitle(f"alpha = {d['alpha']:g}: phi_j = {d['phi_j']:.4f}, {d['n_bulk']} bulk dimers")
    fig.tight_layout()
    return save_png_figure(fig, path)


def qbar_scatter(d: dict, path: Path | str) -> Path:
    """(qbar-tilde_4, qbar-tilde_6) of every bulk dimer, with the liquid reference (paper, Fig. q4andq6)."""
    plt = pyplot()
    q4 = np.array([np.nan if v is None else v for v in d["bulk_qbar"]["4"]], float)
    q6 = np.array([np.nan if v is None else v for v in d["bulk_qbar"]["6"]], float)
    fig, a = plt.subplots(figsize=(5.5, 5))
    a.scatter(q4, q6, s=6, alpha=0.5, color="#4477aa", label=f"bulk dimers (alpha = {d['alpha']:g})")
    (x0, x1), (y0, y1) = LIQUID_REGION
    a.add_patch(
        plt.Rectangle(
            (x0, y0), x1 - x0, y1 - y0, fill=False, ls="--", color="gray", label="liquid region (Eslami 2018)"
        )
    )
    a.plot(*LIQUID_QBAR, "k*", ms=14, label="liquid mean")
    a.plot(d["q4bar_mean"], d["q6bar_mean"], "o", mfc="none", mec="#cc3311", ms=12, mew=2, label="this packing")
    a.set_xlabel("qbar-tilde 4")
    a.set_ylabel("qbar-tilde 6")
    a.legend(frameon=False, fontsize=8, loc="upper left")
    return save_png_figure(fig, path)


def bond_angle_panels(d: dict, path: Path | str) -> Path:
    """theta and phi PDFs of the neighbour bonds, overall and per contact type."""
    plt = pyplot()
    ba = d["bond_angles"]
    fig, ax = plt.subplots(1, 2, figsize=(10, 4))
    for a, key in ((ax[0], "theta"), (ax[1], "phi")):
        e = np.array(ba[key]["edges"])
        a.stairs(ba[key]["pdf"], e, color="k", lw=2, label="all")
        for t, v in ba["by_type"].items():
            if v["n_bonds"]:
                a.stairs(
                    [np.nan if x is None else x for x in v[key]["pdf"]],
                    e,
                    color=TYPE_COLOURS[int(t)],
                    label=f"Type {t} ({v['n_bonds']})",
                )
        a.set_xlabel(f"{key} (degrees)")
        a.set_ylabel("PDF")
    ax[1].legend(frameon=False, fontsize=8)
    fig.suptitle(f"bond angles in the reference dimer's frame, alpha = {d['alpha']:g}")
    fig.tight_layout()
    return save_png_figure(fig, path)


def image_grid(
    cells: list,
    rows: int,
    cols: int,
    path: Path | str,
    title: str = "",
    row_labels: Sequence[str] = (),
    col_labels: Sequence[str] = (),
    cell_inches: tuple[float, float] = (2.6, 3.0),
) -> Path:
    """Compose rendered images into one labelled PNG: ``cells`` row-major [(image (H, W, 3) or None, caption)]."""
    plt = pyplot()
    fig, ax = plt.subplots(rows, cols, figsize=(cell_inches[0] * cols, cell_inches[1] * rows), squeeze=False)
    for k, a in enumerate(ax.ravel()):
        a.set_xticks([])
        a.set_yticks([])
        for s in a.spines.values():
            s.set_visible(False)
        img, label = cells[k] if k < len(cells) else (None, "")
        if img is None:
            a.text(0.5, 0.5, label or "none found", ha="center", va="center", color="gray", transform=a.transAxes)
        else:
            a.imshow(img)
            a.set_xlabel(label, fontsize=9)
    for r, lab in enumerate(row_labels):
        ax[r, 0].set_ylabel(lab, fontsize=11)
    for c, lab in enumerate(col_labels):
        ax[0, c].set_title(lab, fontsize=11)
    if title:
        fig.suptitle(title)
    fig.tight_layout()
    return save_png_figure(fig, path)
