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
    assert res["presets"]["n60-hard"]["phi_j_minus_hard"] == 0.0
    assert 0.5 < res["presets"]["n60-default"]["phi_j"] < 0.8
    # equal pours are one run: the strictest threshold and the default size row are row 1's default pours
    strict, loose = res["threshold"]["a1.4-ke1e-08"], res["threshold"]["a1.4-ke1e-06"]
    assert loose["steps"] < strict["steps"]
    assert loose["steps_over_strictest"] == pytest.approx(loose["steps"] / strict["steps"])
    assert loose["phi_j_drift"] == pytest.approx(loose["phi_j"] - strict["phi_j"], abs=1e-15)
    assert res["sizes"]["default-n60"]["phi_j"] == res["presets"]["n60-default"]["phi_j"]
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
    # the protocol rows: the reference pour and one change of it, paired by seed
    prot = res["protocol"]
    base, flat = prot["alpha 1.4 paper"], prot["alpha 1.4 floor flat"]
    assert 0.5 < base["phi_j"] < 0.8 and base["steps"] > 0 and flat["steps"] > 0
    assert 0 < abs(flat["d_phi_j"]) < 0.05 and flat["change"] == "floor flat"
    w = tmp_path / "w" / "protocol" / "runs"  # a study of bench/studies/protocol.toml: today's paper protocol
    flat_params = json.loads((w / "floor-flat_preset-soft_a1.4_s1" / "params.json").read_text())
    assert flat_params["floor"] == "flat" and flat_params["rate"] == 0.2
    assert json.loads((w / "preset-soft_a1.4_s1" / "params.json").read_text())["floor"] == "wall-hertz"
    imp = next(row for k, row in res["render"].items() if k.startswith("impostor_culled"))
    assert imp["psnr_vs_glyph48_ssaa_dB"] > 20 and imp["seconds"] > 0
    report = (tmp_path / "REPORT.md").read_text()
    assert all(f"## {s}" in report for s in STAGES) and "mode smoke" in report
    assert "## Headline" in report and "| pour preset, N = 60" in report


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
    out = str(tmp_path / "t.json")
    r = subprocess.run([sys.executable, str(BENCH.parent / "stopping.py"), str(study), "--json", out],
                       capture_output=True, text=True, timeout=600)  # fmt: skip
    assert r.returncode == 0, r.stderr[-3000:]
    t = json.loads((tmp_path / "t.json").read_text())["1.4"]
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
