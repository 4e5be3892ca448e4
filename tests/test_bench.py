"""The benchmark keeps working: every stage runs in its smallest (smoke) mode and reports."""

import json
import subprocess
import sys
from pathlib import Path

import pytest

pytestmark = pytest.mark.lammps  # every test here runs LAMMPS

BENCH = Path(__file__).resolve().parent.parent / "bench" / "run.py"
STAGES = ["presets", "threshold", "sizes", "parallel", "steps", "protocol", "analysis", "order", "render", "export"]


@pytest.mark.slow
def test_bench_smoke_runs_every_stage(tmp_path, poured):
    out, _, _ = poured  # any poured run serves as the packing the analysis rows tile
    r = subprocess.run(
        [
            sys.executable,
            str(BENCH),
            "--smoke",
            "--out",
            str(tmp_path),
            "--work",
            str(tmp_path / "w"),
            "--run",
            str(out),
            "--only",
            ",".join(STAGES),
        ],
        capture_output=True,
        text=True,
        timeout=1500,
    )
    assert r.returncode == 0, r.stderr[-3000:]
    res = json.loads((tmp_path / "results.json").read_text())
    for stage in STAGES:
        assert res[stage], stage
        assert all(row["mode"] == "smoke" for row in res[stage].values())
    # rows 1-3 are the studies of bench/studies/{presets,threshold,sizes}.toml at smoke size
    pre = res["presets"]
    assert {(r["point"], r["preset"]) for r in pre.values()} == {("baseline", p) for p in ("soft", "default", "hard")}
    assert all(0.5 < r["phi_j"] < 0.8 and r["seeds"] == 2 and r["steps"] > 0 for r in pre.values())
    loose = res["threshold"]["ke < 1e-6 soft a1.4"]
    strict = res["threshold"]["baseline soft a1.4"]
    assert loose["steps"] < strict["steps"] and abs(loose["d_phi_j"]) < 0.05 and loose["d_phi_j_se"] >= 0
    # equal pours are one run: the threshold's and the sizes' baselines are the presets' soft pours, adopted
    assert strict["phi_j"] == res["sizes"]["baseline soft a1.4"]["phi_j"] == pre["baseline soft a1.4"]["phi_j"]
    assert (tmp_path / "w" / "sizes" / "runs" / "preset-soft_a1.4_s1" / "final.dump").exists()
    # the analysis rows agree with their references, not only time them
    a = next(r for k, r in res["analysis"].items() if k.startswith("n"))
    assert a["contact_pairs_not_in_both"] == 0
    assert a["max_rel_diff_vs_lammps_voronoi_atom"] < 1e-10 and a["max_rel_diff_vs_ovito"] < 1e-10
    o = next(r for k, r in res["order"].items() if k.startswith("n"))
    assert o["max_abs_diff_q4_q6_vs_freud"] < 1e-4  # freud is float32
    assert o["shell_counts_moved_vs_freud"] <= 1e-3 * o["shell_pairs_total"]
    # the step-cost rows: every deck setting in both phases, each against the deck before 2026-12-14
    steps = res["steps"]
    assert {r["phase"] for r in steps.values()} == {"insertion", "settling"}
    assert all(r["speedup_vs_before"] > 0 and r["steps"] > 0 for r in steps.values())
    for key in {(r["phase"], r["n"]) for r in steps.values()}:  # like for like: each setting ran the same steps
        assert len({r["steps"] for r in steps.values() if (r["phase"], r["n"]) == key}) == 1, key
    # the protocol rows (bench/studies/protocol.toml): the baseline and one change of it, paired by seed
    base, flat = res["protocol"]["baseline soft a1.4"], res["protocol"]["floor flat soft a1.4"]
    assert 0.5 < base["phi_j"] < 0.8 and base["steps"] > 0 and flat["steps"] > 0
    assert 0 < abs(flat["d_phi_j"]) < 0.05 and flat["point"] == "floor flat"
    w = tmp_path / "w" / "protocol" / "runs"  # a study of bench/studies/protocol.toml: today's paper protocol
    flat_params = json.loads((w / "floor-flat_preset-soft_a1.4_s1" / "params.json").read_text())
    assert flat_params["floor"] == "flat" and flat_params["rate"] == 0.2
    assert json.loads((w / "preset-soft_a1.4_s1" / "params.json").read_text())["floor"] == "wall-hertz"
    imp = next(row for k, row in res["render"].items() if k.startswith("impostor_culled"))
    assert imp["psnr_vs_glyph48_ssaa_dB"] > 20 and imp["seconds"] > 0
    report = (tmp_path / "REPORT.md").read_text()
    assert all(f"## {s}" in report for s in STAGES) and "mode smoke" in report
    assert "## Headline" in report and "| presets study, alpha 1.4, hard (2 seeds) | baseline |" in report
    assert "Bench row 1: the presets" in report  # each stage's description: its study file's comment


@pytest.mark.slow
def test_the_stopping_rules_read_a_replayed_study(tmp_path):
    # bench/stopping.py tabulates the stopping study (bench/studies/stopping.toml) from its replay.json
    (tmp_path / "s.toml").write_text(
        'alphas = [1.4]\nseeds = 2\nn = 150\nbox = 5.0\npresets = ["soft"]\nreplay = 1\nfloor_cut = 2.0\n'
        'top_cut = 2.0\npour = {protocol = "dimerviz-1", traj_every = 1000}\n'
        '[[variant]]\nname = "quench"\nseeds = 1\nquench_below = 1e-6\n'
    )
    study = tmp_path / "study"
    dv = str(Path(sys.executable).parent / "dimerviz")
    r = subprocess.run([dv, "study", "--config", str(tmp_path / "s.toml"), "--out", str(study), "--quiet"],
                       capture_output=True, text=True, timeout=600)  # fmt: skip
    assert r.returncode == 0, r.stderr[-3000:]
    sys.path.insert(0, str(BENCH.parent))
    import stopping  # bench/stopping.py

    t = stopping.rules(study)["1.4"]
    assert (
        t["n_seeds"] == 2 and len(t["rules"]["ke < 1e-05"]["S"]) == 2 and len(t["rules"]["quench below 1e-6"]["S"]) == 1
    )
    for rule, row in t["rules"].items():
        assert all(0 < f <= 1 for f in row["steps_fraction"]), rule
        # a looser rule stops no later than a stricter one, on the same trajectory
    assert all(
        a <= b for a, b in zip(t["rules"]["ke < 1e-05"]["steps_fraction"], t["rules"]["ke < 1e-07"]["steps_fraction"])
    )
    strict = t["rules"]["bulk ke < 1e-08"]
    assert all(f == 1 or abs(d) < 1e-3 for f, d in zip(strict["steps_fraction"], strict["phi_j"]))
