"""A study's summary as the markdown table of bench/study/README.md, beside a reference study's.

    python bench/study_table.py runs/study17/summary.json [--ref bench/study/summary.json --ref-name dimerviz-2]

Prints one row per alpha (the first preset): mean +- standard error over seeds of phi_j, z, z_c, S,
chi and Q6, then the reference's phi_j and S and the difference in phi_j.
"""

from __future__ import annotations

import argparse
import json
import math
from pathlib import Path

COLUMNS = (("phi_j", 4), ("z", 3), ("z_c", 3), ("S", 4), ("chi", 4), ("Q6", 4))


def cell(point: dict, key: str, digits: int) -> str:
    v, e = point.get(key), point.get(f"{key}_se")
    if v is None or not math.isfinite(v):
        return "-"
    return f"{v:.{digits}f}" + (f" ± {e:.{digits}f}" if e is not None and math.isfinite(e) else "")


def table(summary: dict, ref: dict | None, ref_name: str) -> str:
    preset = summary["spec"]["presets"][0]
    points = sorted((p for p in summary["points"] if p["preset"] == preset), key=lambda p: p["alpha"])
    by_alpha = {p["alpha"]: p for p in ref["points"] if p["preset"] == preset} if ref else {}
    head = ["alpha", "seeds", *(k for k, _ in COLUMNS)]
    if ref:
        head += [f"phi_j, {ref_name}", "change in phi_j", f"S, {ref_name}"]
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for p in points:
        row = [f"{p['alpha']:g}", str(p["n_seeds"]), *(cell(p, k, d) for k, d in COLUMNS)]
        if ref:
            r = by_alpha.get(p["alpha"])
            row += (
                [f"{r['phi_j']:.4f}", f"{p['phi_j'] - r['phi_j']:+.4f}", cell(r, "S", 4).split(" ±")[0]]
                if r
                else ["-", "-", "-"]
            )
        lines.append("| " + " | ".join(row) + " |")
    return "\n".join(lines)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("summary", type=Path)
    ap.add_argument("--ref", type=Path)
    ap.add_argument("--ref-name", default="reference")
    a = ap.parse_args()
    ref = json.loads(a.ref.read_text()) if a.ref else None
    print(table(json.loads(a.summary.read_text()), ref, a.ref_name))


if __name__ == "__main__":
    main()
