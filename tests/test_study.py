"""Studies: local pool and Dask LocalCluster give identical summaries; a SIGKILLed study resumes."""

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from dimerbase.errors import DimervizError
from dimerviz.study import adoptable, finished_pours, plan, run_study, runs_left_out
from dimerviz.study_spec import StudySpec

pytestmark = pytest.mark.lammps  # every test here runs LAMMPS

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
@pytest.mark.xdist_group("local_study")  # one worker pours the shared study
def test_local_study_writes_summary_and_report(local_study):
    root, summary = local_study
    assert len(summary["points"]) == 3 and all(p["n_seeds"] == 2 for p in summary["points"])
    csv = (root / "summary.csv").read_text().splitlines()
    assert csv[0].startswith("point,variant,preset,alpha,n_seeds,") and len(csv) == 4
    p14 = next(p for p in summary["points"] if p["alpha"] == 1.4)
    runs = [root / "runs" / f"preset-soft_a1.4_s{s}" / "analysis.json" for s in (1, 2)]
    per_run = [json.loads(f.read_text())["phi_j"] for f in runs]
    assert p14["phi_j"] == pytest.approx(np.mean(per_run), rel=1e-12)
    assert p14["phi_j_se"] == pytest.approx(np.std(per_run, ddof=1) / np.sqrt(2), rel=1e-12)
    html = (root / "report.html").read_text()
    assert html.count("data:image/png;base64,") >= 9 and "Provenance" in html
    # spheres in the study: z - z_s is drawn, on log axes, one line of the two dimer alphas' points
    import dimerviz.report as report

    drawn = {}

    def spy(fig, path):
        ax = fig.axes[0]
        drawn[Path(path).name] = [(ax.get_xscale(), [len(c.lines[0].get_xdata()) for c in ax.containers])]
        return real(fig, path)

    real, report.save_png_figure = report.save_png_figure, spy
    try:
        report.study_figures(summary, root / "again")
    finally:
        report.save_png_figure = real
    assert drawn["z_minus_zs.png"] == [("log", [2])]
    assert drawn["phi_j.png"] == [("linear", [3])]  # alpha 1, 1.4 and 2


@pytest.mark.slow
@pytest.mark.xdist_group("local_study")  # one worker pours the shared study
def test_rerun_reuses_everything_and_a_dask_cluster_gives_the_same_summary(local_study, tmp_path):
    root, summary = local_study
    t0 = time.perf_counter()
    again = run_study(StudySpec(**TINY), root, jobs=2, progress=False, figures=False)
    assert time.perf_counter() - t0 < 20 and _strip(again) == _strip(summary)
    from dask.distributed import Client, LocalCluster

    with (
        LocalCluster(
            n_workers=2, threads_per_worker=1, processes=True, host="127.0.0.1", dashboard_address=None
        ) as cluster,
        Client(cluster) as client,
    ):
        dask_summary = run_study(StudySpec(**TINY), tmp_path / "dask", scheduler=client, progress=False, figures=False)
    assert _strip(dask_summary) == _strip(summary)


def test_a_spec_that_changes_what_finished_runs_were_poured_with_is_refused_before_anything_runs(tmp_path):
    spec = StudySpec(**TINY)
    run = spec.runs()[0]
    (tmp_path / "runs" / run.name).mkdir(parents=True)
    (tmp_path / "runs" / run.name / "params.json").write_text(json.dumps(run.pour))
    with pytest.raises(DimervizError, match=rf"already poured .*{run.name}.*n: 150 there, 151 now\)\. Put the old"):
        run_study(StudySpec(**{**TINY, "n": 151}), tmp_path, progress=False)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["runs"]  # no study.json, no lock, no new run


def test_finished_runs_a_narrower_study_leaves_out_are_named(tmp_path):
    # a folder poured at 3 seeds, then run again with --seeds 1: study.json would name seed 1 only, so
    # the runs of seeds 2 and 3 drop out of its tables; runs_left_out names them (run_study says so)
    full = StudySpec(**{**TINY, "seeds": 3})
    for run in full.runs():
        (tmp_path / "runs" / run.name).mkdir(parents=True)
        (tmp_path / "runs" / run.name / "analysis.json").write_text("{}")
    (tmp_path / "runs" / "unfinished").mkdir()  # no analysis.json: not a finished run
    narrow = StudySpec(**{**TINY, "seeds": 1})
    assert runs_left_out(full, tmp_path) == []
    left = runs_left_out(narrow, tmp_path)
    assert left == sorted(r.name for r in full.runs() if r.seed > 1) and left


@pytest.mark.parametrize(
    "kw, match",
    [
        (dict(alphas=(0.9,)), "outside"),
        (dict(alphas=()), "at least one"),
        (dict(seeds=0), "integer >= 1"),
        (dict(presets=("wet",)), "choose from"),
        (dict(alphas=(1.2, 1.2)), "repeat"),
    ],
)
def test_bad_spec_is_a_clear_error(kw, match):
    with pytest.raises(DimervizError, match=match):
        StudySpec(**{**TINY, **kw})


def test_toml_spec(tmp_path):
    f = tmp_path / "s.toml"
    f.write_text('alphas = [1.2, 1.4]\nseeds = 2\nn = 100\nbox = 5.0\npresets = ["soft"]\n')
    s = StudySpec.from_toml(f)
    assert s.alphas == (1.2, 1.4) and s.n == 100
    f.write_text("alphas = [1.2]\nspeed = 3\n")
    with pytest.raises(DimervizError, match="unknown keys"):
        StudySpec.from_toml(f)


STUDY_ARGS = [
    "study",
    "--alphas",
    "1.4,2",
    "--seeds",
    "2",
    "--n",
    "150",
    "--box",
    "6",
    "--preset",
    "soft",
    "--floor-cut",
    "2",
    "--top-cut",
    "2",
    "--quiet",
]


def _study_cmd(out, jobs=1):
    return [sys.executable, "-m", "dimerviz.cli", *STUDY_ARGS, "--jobs", str(jobs), "--out", str(out)]


def _wait_for_a_checkpoint_of_an_unfinished_run(root, proc, timeout=300):
    deadline = time.time() + timeout
    while time.time() < deadline:
        assert proc.poll() is None, "the study ended before it could be interrupted"
        if [
            r for r in root.glob("runs/*") if (r / "checkpoint.restart").exists() and not (r / "analysis.json").exists()
        ]:
            return
        time.sleep(0.05)
    raise AssertionError("no checkpoint appeared")


@pytest.mark.slow
def test_sigkill_midway_then_rerun_gives_the_uninterrupted_study_bitwise(tmp_path):
    ref, cut = tmp_path / "ref", tmp_path / "cut"
    subprocess.run(_study_cmd(ref), check=True, capture_output=True)
    proc = subprocess.Popen(
        _study_cmd(cut), stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True
    )
    deadline = time.time() + 300
    while time.time() < deadline and len(list(cut.glob("runs/*/analysis.json"))) < 1:
        time.sleep(0.2)
    _wait_for_a_checkpoint_of_an_unfinished_run(cut, proc)
    os.killpg(proc.pid, signal.SIGKILL)
    proc.wait()
    finished = {p.parent.name for p in cut.glob("runs/*/analysis.json")}
    assert 1 <= len(finished) < 4
    assert not (cut / "summary.json").exists()
    r = subprocess.run(_study_cmd(cut), capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    # every run, the resumed one included, is the uninterrupted study's to the last bit
    for run in (ref / "runs").iterdir():
        a = json.loads((cut / "runs" / run.name / "analysis.json").read_text())
        b = json.loads((run / "analysis.json").read_text())
        for k in ("phi_j", "z", "z_c", "S", "chi", "Q6", "type_fractions", "g_r"):
            assert a[k] == b[k], (run.name, k)
        assert (cut / "runs" / run.name / "final.dump").read_bytes() == (run / "final.dump").read_bytes()
    summary = json.loads((cut / "summary.json").read_text())
    assert len(summary["points"]) == 2
    assert summary["n_resumed"] == 1 and summary["n_resumed_inexact"] == 0 and summary["n_unsettled"] == 0
    assert "1 resumed after an interruption, all bitwise the uninterrupted pour" in (cut / "report.html").read_text()


def _children(pid: int) -> list[int]:
    out = []
    for d in os.listdir("/proc"):
        if d.isdigit():
            try:
                stat = open(f"/proc/{d}/stat").read()
            except OSError:
                continue
            if int(stat.rsplit(")", 1)[1].split()[1]) == pid:
                out.append(int(d))
    return out


def _alive(pid: int) -> bool:
    try:
        state = open(f"/proc/{pid}/stat").read().rsplit(")", 1)[1].split()[0]
    except OSError:
        return False
    return state not in ("Z", "X")


def _processes_working_in(root) -> list[int]:
    pids = []
    for d in os.listdir("/proc"):
        if d.isdigit():
            try:
                if os.readlink(f"/proc/{d}/cwd").startswith(str(root)) and _alive(int(d)):
                    pids.append(int(d))
            except OSError:
                pass
    return pids


@pytest.mark.slow
def test_killing_the_parent_ends_workers_and_lammps_and_the_folder_is_locked_meanwhile(tmp_path):
    root = tmp_path / "s"
    proc = subprocess.Popen(
        _study_cmd(root, jobs=2), stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True
    )
    try:
        deadline = time.time() + 120
        while not _processes_working_in(root):  # a LAMMPS run inside one of the study's run directories
            assert time.time() < deadline and proc.poll() is None
            time.sleep(0.05)
        # a second study on the same folder stops at once, naming the first
        r = subprocess.run(_study_cmd(root), capture_output=True, text=True, timeout=120)
        assert r.returncode == 1 and r.stderr.splitlines()[-1].startswith("Error: ") and "Traceback" not in r.stderr
        assert f"study folder {root} is in use by process {proc.pid}" in r.stderr
        # and so does a pour into one of its busy run directories
        busy = next(r for r in (root / "runs").iterdir() if _processes_working_in(r))
        workers = _children(proc.pid)
        assert workers
        os.kill(proc.pid, signal.SIGKILL)  # the parent only
        proc.wait()
        deadline = time.time() + 20
        while (_processes_working_in(root) or any(map(_alive, workers))) and time.time() < deadline:
            time.sleep(0.1)
        assert not _processes_working_in(root), "LAMMPS runs outlived the study"
        assert not any(map(_alive, workers)), "workers outlived the study"
        assert (root / ".dimerviz.lock").exists() and (busy / ".dimerviz.lock").exists()
    finally:
        try:
            os.killpg(proc.pid, signal.SIGKILL)
        except ProcessLookupError:
            pass
    # the dead study's locks are stale: a new study takes them over and finishes
    r = subprocess.run(_study_cmd(root, jobs=2), capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert len(json.loads((root / "summary.json").read_text())["points"]) == 2


def test_unsettled_runs_are_counted_in_the_summary_and_the_report(tmp_path, capfd):
    # a step limit that ends the pour before it settles: analysed all the same, and counted
    spec = StudySpec(
        alphas=(1.4,), seeds=1, n=150, box=5.0, presets=("soft",), floor_cut=1.5, top_cut=2.0, pour={"max_steps": 15000}
    )
    summary = run_study(spec, tmp_path, jobs=1, progress=False)
    err = capfd.readouterr().err
    assert "DoubtfulInputWarning" not in err and "poured fresh" not in err  # the row says it, once
    assert summary["n_runs"] == 1 and summary["n_unsettled"] == 1 and summary["n_resumed"] == 0
    point = summary["points"][0]
    assert point["n_unsettled"] == 1 and point["all_settled"] is False and point["runs"][0]["settled"] is False
    on_disk = json.loads((tmp_path / "summary.json").read_text())
    assert on_disk["n_unsettled"] == 1 and on_disk["provenance"] == {}
    html = (tmp_path / "report.html").read_text()
    assert "1 not settled" in html and "<td>NO</td>" in html
    d = json.loads((tmp_path / "runs" / "preset-soft_a1.4_s1" / "analysis.json").read_text())
    assert d["settled"] is False and d["finished"] is True


@pytest.mark.lammps
def test_a_study_whose_runs_all_fail_says_why_and_writes_no_empty_summary(tmp_path):
    from dimerviz.study import run_study
    from dimerviz.study_spec import StudySpec

    spec = StudySpec(alphas=(1.4,), seeds=2, n=60, box=6.0, presets=("soft",), pour={"dt": 0.06})  # blows up
    with pytest.raises(DimervizError) as e:
        run_study(spec, tmp_path / "s", jobs=1, progress=False, figures=False)
    msg = str(e.value)
    assert msg.startswith("all 2 runs failed, so there is no summary:") and "blew up" in msg
    assert ".." not in msg
    assert "These inputs fail the same way when rerun: fix them" in msg and "retry" not in msg
    assert not (tmp_path / "s" / "summary.json").exists() and not (tmp_path / "s" / "summary.csv").exists()


def _ignore_sigint():  # what `dimerviz study ... &` in a script inherits: SIGINT ignored
    signal.signal(signal.SIGINT, signal.SIG_IGN)


@pytest.mark.slow
@pytest.mark.parametrize(
    "sig, background",
    [(signal.SIGINT, False), (signal.SIGINT, True), (signal.SIGTERM, True)],
    ids=["sigint", "sigint-to-a-background-job", "sigterm"],
)
def test_sigint_to_the_study_alone_stops_its_pours_within_seconds_and_says_how_to_resume(tmp_path, sig, background):
    # Ctrl-C, `kill -INT` of a study started with `&` (which starts with SIGINT ignored), or a plain `kill`
    root = tmp_path / "s"
    proc = subprocess.Popen(_study_cmd(root, jobs=2), stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            start_new_session=True, preexec_fn=_ignore_sigint if background else None)  # fmt: skip
    try:
        deadline = time.time() + 120
        while not _processes_working_in(root):
            assert time.time() < deadline and proc.poll() is None
            time.sleep(0.05)
        workers = _children(proc.pid)
        t0 = time.time()
        os.kill(proc.pid, sig)  # the study's process only, not its group
        _, err = proc.communicate(timeout=30)
        stopped = time.time() - t0
    finally:
        try:
            os.killpg(proc.pid, signal.SIGKILL)
        except ProcessLookupError:
            pass
    assert proc.returncode == 130 and stopped < 15, (proc.returncode, stopped, err)
    assert "Interrupted:" in err and "rerun the same command to go on" in err and "Traceback" not in err
    deadline = time.time() + 10
    while (_processes_working_in(root) or any(map(_alive, workers))) and time.time() < deadline:
        time.sleep(0.1)
    assert not _processes_working_in(root) and not any(map(_alive, workers))
    r = subprocess.run(_study_cmd(root, jobs=2), capture_output=True, text=True)  # and it goes on
    assert r.returncode == 0, r.stderr


@pytest.mark.slow
def test_a_study_grows_in_place_pouring_only_its_new_runs(tmp_path):
    small = dict(alphas=(1.4,), n=100, box=5.0, presets=("soft",), floor_cut=1.5, top_cut=1.5)
    first = run_study(StudySpec(**small, seeds=1), tmp_path, jobs=1, progress=False, figures=False)
    old = tmp_path / "runs" / "preset-soft_a1.4_s1"
    kept = {f.name: (f.stat().st_mtime_ns, f.read_bytes()) for f in old.iterdir() if f.is_file()}
    grown = StudySpec(**small, seeds=2, grid={"rate": [0.2, 0.1]})  # a seed and an axis whose first value is the base
    summary = run_study(grown, tmp_path, jobs=2, progress=False, figures=False)
    assert {f.name: (f.stat().st_mtime_ns, f.read_bytes()) for f in old.iterdir() if f.is_file()} == kept
    assert sorted(p.name for p in (tmp_path / "runs").iterdir()) == [
        "preset-soft_a1.4_s1", "preset-soft_a1.4_s2", "rate-0.1_preset-soft_a1.4_s1", "rate-0.1_preset-soft_a1.4_s2"
    ]  # fmt: skip
    base = next(p for p in summary["points"] if p["rate"] == 0.2)
    assert base["n_seeds"] == 2 and len(summary["points"]) == 2
    runs = {r["name"]: r for p in summary["points"] for r in p["runs"]}
    assert set(runs) == {p.name for p in (tmp_path / "runs").iterdir()}
    s1 = json.loads((old / "analysis.json").read_text())
    assert s1["phi_j"] == first["points"][0]["phi_j"]  # the finished run is the same run, not poured again
    with pytest.raises(DimervizError, match=r"already poured .*preset-soft_a1.4_s1.*box: 5.0 there, 5.5 now"):
        run_study(StudySpec(**{**small, "box": 5.5}, seeds=2), tmp_path, jobs=1, progress=False)


@pytest.mark.slow
def test_a_study_adopts_the_finished_pours_of_another_instead_of_pouring_them_again(tmp_path, capfd):
    small = dict(alphas=(1.4,), n=100, box=5.0, presets=("soft",), seeds=1)
    run_study(StudySpec(**small, floor_cut=1.5, top_cut=1.5), tmp_path / "a", jobs=1, progress=False, figures=False)
    src = tmp_path / "a" / "runs" / "preset-soft_a1.4_s1"
    other = StudySpec(**small, floor_cut=1.5, top_cut=2.0, variants=[{"name": "flat", "floor": "flat"}])
    dry = plan(other, tmp_path / "b", adopt_from=(tmp_path / "a",))
    assert [r["status"] for r in dry["runs"]] == [f"adopt from {src}", "new"]
    capfd.readouterr()
    s = run_study(other, tmp_path / "b", jobs=1, progress=False, figures=False, adopt_from=(tmp_path / "a",))
    assert f"preset-soft_a1.4_s1: adopted from {src}" in capfd.readouterr().err
    dst = tmp_path / "b" / "runs" / "preset-soft_a1.4_s1"
    for f in ("final.dump", "bodies.dump", "run.json", "params.json"):
        assert (dst / f).read_bytes() == (src / f).read_bytes(), f  # the pour, bit for bit
    assert json.loads((dst / "analysis.json").read_text())["inputs"]["top_cut"] == 2.0  # analysed anew
    assert s["n_runs"] == 2 and (tmp_path / "b" / "runs" / "floor-flat_preset-soft_a1.4_s1" / "run.json").exists()
    kept = tmp_path / "kept" / "runs" / src.name  # a study folder committed without its dumps
    kept.mkdir(parents=True)
    for f in ("params.json", "run.json", "analysis.json"):
        (kept / f).write_bytes((src / f).read_bytes())
    run = other.runs()[0]
    assert adoptable(finished_pours([tmp_path / "kept"]), other, run) is None  # other cuts: needs the dump
    assert adoptable(finished_pours([tmp_path / "a"]), other, run) == src
    same_cuts = StudySpec(**small, floor_cut=1.5, top_cut=1.5)
    assert [r["status"] for r in plan(same_cuts, tmp_path / "c", adopt_from=(tmp_path / "kept",))["runs"]] == [
        f"adopt from {kept}"]  # fmt: skip
    adopted = tmp_path / "c" / "runs" / src.name
    s = run_study(same_cuts, tmp_path / "c", jobs=1, progress=False, figures=False, adopt_from=(tmp_path / "kept",))
    assert (adopted / "run.json").read_bytes() == (src / "run.json").read_bytes()
    old, new = json.loads((src / "analysis.json").read_text()), json.loads((adopted / "analysis.json").read_text())
    assert new.pop("run")["adopted_from"] == str(kept) and old.pop("run")
    assert new == old  # its analysis as it was, since it was made with the same cuts
    assert s["n_runs"] == 1 and not (adopted / "final.dump").exists()
