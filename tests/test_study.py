"""Studies: local pool and Dask LocalCluster give identical summaries; a SIGKILLed study resumes."""
import json
import os
import signal
import subprocess
import sys
import time

import numpy as np
import pytest

from dimerviz.errors import DimervizError
from dimerviz.study import StudySpec, run_study

TINY = dict(alphas=(1.0, 1.4, 2.0), seeds=2, n=150, box=5.0, presets=("soft",), floor_cut=1.5, top_cut=2.0)


def _strip(summary):
    """Summary without wall times (which differ between runs of the same study)."""
    s = json.loads(json.dumps(summary))
    for p in s["points"]:
        for k in [k for k in p if k.startswith("wall_seconds")]:
            p.pop(k)
        p.pop("runs")
    return s


@pytest.fixture(scope="module")
def local_study(tmp_path_factory):
    root = tmp_path_factory.mktemp("study-local")
    return root, run_study(StudySpec(**TINY), root, jobs=2, progress=False)


@pytest.mark.slow
def test_local_study_writes_summary_and_report(local_study):
    root, summary = local_study
    assert len(summary["points"]) == 3 and all(p["n_seeds"] == 2 for p in summary["points"])
    csv = (root / "summary.csv").read_text().splitlines()
    assert csv[0].startswith("preset,alpha,n_seeds,") and len(csv) == 4
    p14 = next(p for p in summary["points"] if p["alpha"] == 1.4)
    per_run = [json.loads((root / "runs" / f"soft-a1.4-s{s}" / "analysis.json").read_text())["phi_j"] for s in (1, 2)]
    assert p14["phi_j"] == pytest.approx(np.mean(per_run), rel=1e-12)
    assert p14["phi_j_se"] == pytest.approx(np.std(per_run, ddof=1) / np.sqrt(2), rel=1e-12)
    html = (root / "report.html").read_text()
    assert html.count("data:image/png;base64,") >= 9 and "Provenance" in html
    # spheres in the study: z - z_s is drawn
    assert (root / "figures" / "z_minus_zs.png").stat().st_size > 5000


@pytest.mark.slow
def test_rerun_reuses_everything_and_a_dask_cluster_gives_the_same_summary(local_study, tmp_path):
    root, summary = local_study
    t0 = time.perf_counter()
    again = run_study(StudySpec(**TINY), root, jobs=2, progress=False, figures=False)
    assert time.perf_counter() - t0 < 20 and _strip(again) == _strip(summary)
    from dask.distributed import Client, LocalCluster
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, host="127.0.0.1",
                      dashboard_address=None) as cluster, Client(cluster) as client:
        dask_summary = run_study(StudySpec(**TINY), tmp_path / "dask", scheduler=client, progress=False,
                                 figures=False)
    assert _strip(dask_summary) == _strip(summary)


def test_a_different_spec_in_the_same_directory_is_refused(tmp_path):
    (tmp_path / "study.json").write_text(json.dumps(StudySpec(**TINY).to_dict()))
    with pytest.raises(DimervizError, match="other parameters"):
        run_study(StudySpec(**{**TINY, "n": 151}), tmp_path, progress=False)


@pytest.mark.parametrize("kw, match", [(dict(alphas=(0.9,)), "outside"), (dict(alphas=()), "at least one"),
                                       (dict(seeds=0), "integer >= 1"), (dict(presets=("wet",)), "choose from"),
                                       (dict(alphas=(1.2, 1.2)), "repeat")])
def test_bad_spec_is_a_clear_error(kw, match):
    with pytest.raises(DimervizError, match=match):
        StudySpec(**{**TINY, **kw})


def test_toml_spec(tmp_path):
    f = tmp_path / "s.toml"
    f.write_text('alphas = [1.2, 1.4]\nseeds = 2\nn = 100\nbox = 5.0\npresets = ["soft"]\n')
    s = StudySpec.from_toml(f)
    assert s.alphas == (1.2, 1.4) and s.n == 100
    f.write_text('alphas = [1.2]\nspeed = 3\n')
    with pytest.raises(DimervizError, match="unknown keys"):
        StudySpec.from_toml(f)


@pytest.mark.slow
def test_sigkill_midway_then_rerun_completes_with_identical_finished_runs(tmp_path):
    args = [sys.executable, "-m", "dimerviz.cli", "study", "--alphas", "1.4,2", "--seeds", "2", "--n", "150",
            "--box", "6", "--preset", "soft", "--floor-cut", "2", "--top-cut", "2", "--jobs", "1", "--quiet"]
    ref, cut = tmp_path / "ref", tmp_path / "cut"
    subprocess.run(args + ["--out", str(ref)], check=True, capture_output=True)
    proc = subprocess.Popen(args + ["--out", str(cut)], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                            start_new_session=True)
    deadline = time.time() + 300
    while time.time() < deadline and len(list(cut.glob("runs/*/analysis.json"))) < 1:
        time.sleep(0.2)
    time.sleep(1.0)  # into the next pour
    os.killpg(proc.pid, signal.SIGKILL)
    proc.wait()
    finished = {p.parent.name for p in cut.glob("runs/*/analysis.json")}
    assert 1 <= len(finished) < 4
    assert not (cut / "summary.json").exists()
    r = subprocess.run(args + ["--out", str(cut)], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    for name in finished:  # runs finished before the kill are untouched and equal the reference
        a = json.loads((cut / "runs" / name / "analysis.json").read_text())
        b = json.loads((ref / "runs" / name / "analysis.json").read_text())
        for k in ("phi_j", "z", "z_c", "S", "Q6", "type_fractions"):
            assert a[k] == b[k], (name, k)
    assert len(json.loads((cut / "summary.json").read_text())["points"]) == 2
