"""A study's figures and report.html from its summary.json (what `dimerviz study` makes at its end).

python gallery/study_figures.py --out DIR --summary study/summary.json
python gallery/study_figures.py --out DIR --quick      # runs a tiny study first (CI)
"""

import argparse
import json
import sys
from pathlib import Path

import _common

from dimerviz.report import write_report


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", required=True)
    ap.add_argument("--summary", help="a study's summary.json")
    ap.add_argument("--quick", action="store_true", help="run a tiny study (2 alphas x 2 seeds, N = 200)")
    args = ap.parse_args()
    out = Path(args.out)
    if args.summary:
        summary = json.loads(Path(args.summary).read_text())
    else:
        from dimerviz.study import run_study
        from dimerviz.study_spec import StudySpec

        spec = StudySpec(alphas=(1.0, 1.4), seeds=2, n=200, box=5.0, presets=("soft",), floor_cut=1.5, top_cut=1.5)
        summary = run_study(spec, out / "study", jobs=2, progress=False, figures=False)
    report = write_report(out, summary)
    for p in sorted((out / "figures").glob("*.png")):
        _common.check_image(p)
    print(report)
    return 0


if __name__ == "__main__":
    sys.exit(main())
