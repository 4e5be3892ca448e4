"""The pour engine: real LAMMPS runs, small and soft (marked lammps), and its parameters (no LAMMPS)."""

import json
import os
import signal
import subprocess
import sys
import time

import numpy as np
import pytest
from conftest import cli

import sim
from dimerviz.packing import minimum_image
from dimerviz.readers import DoubtfulInputWarning, read_dump_frame, read_packing
from sim import PourInputError, PourParams


def test_real_pour_is_complete_and_settled(poured):
    out, params, meta = poured
    assert meta["settled"] and meta["all_inserted"]
    assert (out / "run.json").exists() and json.loads((out / "run.json").read_text())["settled"]
    frame = read_dump_frame(out / "final.dump")
    types = frame.columns["type"].astype(int)
    assert (types == 1).sum() == 2 * params.n  # no atom lost
    p = read_packing(out)
    assert p.n == params.n and sorted(p.body_id) == list(range(1, params.n + 1))
    sep = np.linalg.norm(minimum_image(p.spheres[:, 1] - p.spheres[:, 0], p.box), axis=1)
    assert np.abs(sep - params.l).max() < 1e-9  # rigid to 1e-9 d
    # no inter-sphere overlap above the elastic scale: no contact can carry more than
    # the whole pile's weight 2 N mg, so overlap <= 2 N / Kn (d)
    from scipy.spatial import cKDTree

    pos = p.sphere_positions.copy()
    tree = cKDTree(np.column_stack([pos[:, :2], pos[:, 2]]), boxsize=[6.0, 6.0, 1e9])
    pairs = tree.query_pairs(1.0, output_type="ndarray")
    pairs = pairs[pairs[:, 0] // 2 != pairs[:, 1] // 2]
    r = np.linalg.norm(minimum_image(pos[pairs[:, 0]] - pos[pairs[:, 1]], p.box), axis=1)
    assert len(r) > params.n  # it is a packing, with contacts
    assert (1 - r).max() < 2 * params.n / 2e4
    assert meta["final_ke_per_particle"] < 1e-8
    assert meta["atom_steps_per_second"] > 0 and meta["lammps_version"] != "unknown"
    assert (out / "log.lammps").exists() and (out / "bodies.dump").exists()


def test_final_dump_has_full_precision(poured):
    out, _, _ = poured
    frame = read_dump_frame(out / "final.dump")
    tok = frame.tokens["x"]
    assert max(len(t.replace("-", "").replace(".", "").lstrip("0").split("e")[0]) for t in tok) >= 15


@pytest.mark.lammps
@pytest.mark.parametrize("orientation", ["uniform", "lammps", "xyz"])
def test_insertion_orientations(tmp_path, orientation):
    # 10,000 dimers inserted in one dilute batch (4% real volume fraction, so fix pour's overlap
    # retries stay rare), stopped at step 1: the axes fix pour gave them. A mean P2 over 10,000
    # uniform axes has s.e. sqrt(1/5 / N) = 0.0045, so 0.01 is 2.2 s.e.
    from scipy import stats

    params = PourParams(
        alpha=1.4,
        n=10_000,
        box=60.0,
        seed=3,
        orientation=orientation,
        template_axis="x",
        insert_lo=10.0,
        insert_hi=70.0,
        insert_fraction=0.07,
        max_steps=1,
        thermo_every=1,
        chunk=1,
    )
    meta = sim.pour(params, tmp_path / orientation, progress=False)
    assert meta["n_inserted"] == params.n and meta["insertion"]["schedule"]["per_batch"] >= params.n
    u = read_packing(tmp_path / orientation).axes
    p2 = (1.5 * u**2 - 0.5).mean(axis=0)  # <P2(u . e)> about x, y, z
    ks = [stats.kstest(np.abs(u[:, k]), "uniform").pvalue for k in range(3)]
    if orientation == "uniform":
        assert np.abs(p2).max() < 0.01, p2
        assert min(ks) > 1e-3, ks  # |cos theta| uniform on [0, 1]
    elif orientation == "lammps":
        # fix pour's rotation (axis uniform in a cube, angle uniform) keeps <P2(u . b)> = +0.156
        # about the template axis b = x and -0.078 about the others (numpy, 2e6 samples); 3.3 s.e.
        assert p2 == pytest.approx([0.156, -0.078, -0.078], abs=0.015)
        assert max(ks) < 1e-6
    else:
        # three templates cancel <P2> about every axis (to 3.3 s.e. here: fix pour draws the
        # template at random), but cos theta is not uniform (KS distance 0.04)
        assert np.abs(p2).max() < 0.015, p2
        assert max(ks) < 1e-6


def test_protocols_resolve_into_explicit_choices():
    from sim.params import PROTOCOLS

    paper = PourParams(alpha=1.4, n=2000, box=10.0)
    assert paper.protocol == "paper" and paper.floor == "wall-hertz" and paper.orientation == "lammps"
    assert paper.slab == (30.0, 40.0) and paper.drop_height == 40.0  # the paper's 30-40 d
    tall = PourParams(alpha=2.0, n=2000, box=10.0)  # a pile reaching 30 d
    lo, hi = tall.slab
    assert lo == pytest.approx(tall.pile_top + tall.r_mol) and lo > 30.0 and hi - lo == 10.0
    old = PourParams(alpha=1.4, n=2000, box=10.0, protocol="dimerviz-1")
    assert (old.floor, old.insertion, old.orientation) == ("rough", "pile", "xyz")
    assert old.slab[0] == pytest.approx(old.pile_height + old.r_mol + 2.0)
    mixed = PourParams(alpha=1.4, n=2000, box=10.0, protocol="dimerviz-1", floor="wall-hertz")
    assert mixed.floor == "wall-hertz" and mixed.orientation == "xyz"
    assert PourParams.from_dict(mixed.to_dict()) == mixed  # params.json holds every choice
    assert set(PROTOCOLS) == {"paper", "dimerviz-2", "dimerviz-1"}
    # dimerviz-2 is the paper protocol before the deposition rate: fix pour's own batch of 0.3
    old_paper = PourParams(alpha=1.4, n=2000, box=10.0, protocol="dimerviz-2")
    assert old_paper.rate == 0.0 and old_paper.batch_size == 365 and paper.rate == 0.2
    assert {f: getattr(old_paper, f) for f in ("floor", "insertion", "fraction", "orientation")} == {
        f: getattr(paper, f) for f in ("floor", "insertion", "fraction", "orientation")
    }


@pytest.mark.parametrize("alpha", [1.05, 1.4, 2.0])
def test_fraction_true_counts_the_dimer_not_its_bounding_sphere(alpha):
    from dimerbase.geometry import dimer_volume

    as_lammps = PourParams(alpha=alpha, n=100, box=6.0, fraction="lammps")
    true = PourParams(alpha=alpha, n=100, box=6.0, fraction="true")
    bounding = 4 / 3 * np.pi * (alpha / 2) ** 3
    assert as_lammps.pour_vol == 0.3
    assert true.pour_vol * dimer_volume(alpha) / bounding == pytest.approx(0.3, rel=1e-12)
    if alpha == 2.0:
        assert true.pour_vol == pytest.approx(1.2)  # the 0.25 of the issue


def _resting_overlaps(out, alpha, floor):
    """One soft particle poured onto ``floor`` and left to rest: its spheres' overlaps with the wall (d)
    and its weight (mg: each sphere weighs mg)."""
    params = PourParams(
        alpha=alpha, n=1, box=6.0, seed=2, preset="soft", floor=floor, ke_threshold=1e-16, max_steps=400_000
    )
    assert sim.pour(params, out, progress=False)["settled"]
    delta = np.clip(0.5 - read_packing(out).spheres[0, :, 2], 0.0, None)
    return delta, 2.0 if params.is_dimer else 1.0


@pytest.mark.parametrize("alpha,contacts", [(1.0, 1), (1.4, 2)])
def test_unit_conversion_resting_overlap_is_weight_over_kn(tmp_path, alpha, contacts):
    # one particle on a flat frictionless wall: the overlaps carry its weight, sum(delta) = W / Kn
    delta, weight = _resting_overlaps(tmp_path / "one", alpha, "flat")
    assert np.sum(delta) == pytest.approx(weight / 2e4, rel=1e-4)
    assert (delta > 0).sum() == contacts


@pytest.mark.parametrize("alpha,contacts", [(1.0, 1), (1.4, 2)])
def test_hertz_wall_carries_the_weight_as_hertz_says(tmp_path, alpha, contacts):
    # floor wall-hertz (fix wall/gran hertz/history): F = Kn delta sqrt(delta R), R = d/2, per sphere
    delta, weight = _resting_overlaps(tmp_path / "one", alpha, "wall-hertz")
    assert "variable        wall_model index hertz/history" in (tmp_path / "one" / "in.pour").read_text()
    assert np.sum(2e4 * delta**1.5 * np.sqrt(0.5)) == pytest.approx(weight, rel=1e-4)
    assert (delta > 0).sum() == contacts


@pytest.mark.lammps
def test_blowup_is_detected_and_names_the_fix(tmp_path):
    params = PourParams(alpha=1.4, n=60, box=6.0, seed=1, preset="soft", dt=0.06)
    with pytest.raises(sim.PourBlowUp, match="smaller dt"):
        sim.pour(params, tmp_path / "blow", progress=False)
    assert not (tmp_path / "blow" / "run.json").exists()


@pytest.mark.lammps
def test_same_seed_same_final_file(tmp_path):
    params = PourParams(alpha=1.3, n=40, box=5.0, seed=7, preset="soft")
    sim.pour(params, tmp_path / "a", progress=False)
    sim.pour(params, tmp_path / "b", progress=False)
    assert (tmp_path / "a" / "final.dump").read_bytes() == (tmp_path / "b" / "final.dump").read_bytes()


def _kill_after_checkpoints(code: str, out, k: int) -> None:
    """Run ``code`` in a new process group and SIGKILL it once ``k`` checkpoints have been written."""
    proc = subprocess.Popen([sys.executable, "-c", code], start_new_session=True)
    t0, seen, last = time.time(), 0, None
    while seen < k:
        assert proc.poll() is None, f"pour ended before checkpoint {k}"
        assert time.time() - t0 < 300
        ck = out / "checkpoint.restart"
        stamp = ck.stat().st_mtime_ns if ck.exists() else None
        if stamp is not None and stamp != last:
            seen, last = seen + 1, stamp
        time.sleep(0.02)
    time.sleep(0.3)
    os.killpg(proc.pid, signal.SIGKILL)
    proc.wait()


def test_a_snapshot_of_a_finished_pour_is_its_final_dump(poured, tmp_path):
    out, params, meta = poured
    assert sim.snapshot(out, tmp_path / "s.dump") == meta["steps"]
    a, b = read_dump_frame(out / "final.dump"), read_dump_frame(tmp_path / "s.dump")
    assert list(a.columns) == list(b.columns) and a.timestep == b.timestep
    for k in ("id", "mol", "type", "ix", "iy", "iz"):
        assert np.array_equal(a.columns[k], b.columns[k]), k
    assert max(np.abs(a.columns[k] - b.columns[k]).max() for k in ("x", "y", "z", "vx", "vy", "vz")) < 1e-12
    with pytest.raises(PourInputError, match="no checkpoint yet"):
        (tmp_path / "early").mkdir()
        for f in ("params.json", "in.resume"):
            (tmp_path / "early" / f).write_bytes((out / f).read_bytes())
        sim.snapshot(tmp_path / "early", tmp_path / "e.dump")
    assert not (tmp_path / "e.dump").exists()


@pytest.mark.lammps
def test_resume_after_kill_is_bitwise_the_uninterrupted_pour(tmp_path):
    kw = dict(alpha=1.4, n=150, box=6.0, seed=5, preset="soft", chunk=1000)
    params = PourParams(**kw)
    whole = sim.pour(params, tmp_path / "whole", progress=False)
    assert not whole["resumed"] and whole["resume_exact"]
    out = tmp_path / "killed"
    _kill_after_checkpoints(f"import sim; sim.pour(sim.PourParams(**{kw!r}), {str(out)!r}, progress=False)", out, 3)
    assert not (out / "run.json").exists()  # a killed pour does not look finished
    # the stopped pour's last checkpoint reads as a packing, and says it is not settled
    r = cli("analyze", out)
    assert r.returncode == 1 and f"dimerviz snapshot {out} -o now.dump" in r.stderr, r.stderr
    r = cli("snapshot", out, "-o", tmp_path / "mid.dump")
    assert r.returncode == 0 and "NOT settled" in r.stdout, r.stderr
    step = int(r.stdout.split("step ")[1].split()[0])
    assert 0 < step < whole["steps"]
    assert read_packing(tmp_path / "mid.dump", alpha=1.4).n == 150
    meta = sim.pour(params, out, resume=True, progress=False)
    assert meta["resumed"] and meta["resume_exact"] and meta["settled"]
    assert meta["steps"] == whole["steps"]
    # the same packing to the last bit: positions, velocities and body orientations
    assert (out / "final.dump").read_bytes() == (tmp_path / "whole" / "final.dump").read_bytes()
    assert (out / "bodies.dump").read_bytes() == (tmp_path / "whole" / "bodies.dump").read_bytes()
    # running again is idempotent: the finished run is returned untouched, and says it was reused
    again = sim.pour(params, out, resume=True, progress=False)
    assert again.pop("reused") is True and again == meta
    assert json.loads((out / "run.json").read_text()) == meta


@pytest.mark.lammps
def test_an_openmp_pour_runs_and_resumes_and_says_it_is_not_exact(tmp_path):
    # the deck keeps no pair history, so an OpenMP pour restores from its checkpoints and resumes
    # with its threads (fix neigh/history/omp, which aborted on restored histories, is gone)
    # small: two threads share 2 cores; dt 0.002 rather than the soft preset's 0.003, at whose edge a
    # threads' trajectory (not repeatable) blew up once in a 4 d box (rigid-body atoms lost at step 7009)
    kw = dict(alpha=1.4, n=60, box=4.0, seed=2, preset="soft", dt=0.002, chunk=1500)
    out = tmp_path / "omp"
    _kill_after_checkpoints(
        f"import sim; sim.pour(sim.PourParams(**{kw!r}), {str(out)!r}, omp_threads=2, progress=False)", out, 2
    )
    meta = sim.pour(PourParams(**kw), out, omp_threads=2, resume=True, progress=False)
    assert meta["settled"] and meta["resumed"] and not meta["resume_exact"]
    assert json.loads((out / "layout.json").read_text()) == {
        "np": 1,
        "omp_threads": 2,
        "resumes": [{"np": 1, "omp_threads": 2}],
    }
    whole = sim.pour(PourParams(**kw), tmp_path / "whole", omp_threads=2, progress=False)
    assert whole["settled"] and not whole["resumed"] and whole["resume_exact"]


def test_insertion_follows_fix_pours_announced_schedule(poured):
    from sim.log import insertion_counts

    out, params, meta = poured
    sched = meta["insertion"]["schedule"]
    assert sched["n"] == params.n and sched["per_batch"] < params.n
    counts = insertion_counts(out / "log.lammps")
    assert len(counts) >= 3
    F, P = sched["every_steps"], sched["per_batch"]

    def batches(step):
        return (step - 1) // F + 1  # batches due by a step: at 1, 1 + F, 1 + 2F, ...

    prev_step, prev_k = 0, 0
    for step, k in counts:
        # never more than P per batch due; new dimers only where a batch was due since the last line.
        # Fewer is allowed: fix pour gives up on a dimer after 100 tries and warns (the region's top,
        # where it places most, fills up), and the shortfall is not made up.
        assert k <= min(params.n, P * batches(step)), (step, k)
        if k > prev_k:
            assert batches(step) > batches(prev_step), (prev_step, step)
        prev_step, prev_k = step, k
    short = min(params.n, P * batches(counts[-1][0])) - counts[-1][1]  # the last batch holds what is left
    assert short <= 0 or "Fewer insertions than requested" in (out / "log.lammps").read_text()
    assert counts[-1][1] == params.n
    assert meta["insertion"]["end_step"] >= sched["by_step"]
    # run.json splits LAMMPS' own timing by phase
    ph = meta["phases"]
    assert ph["insertion"]["steps"] == meta["insertion"]["end_step"]
    assert ph["insertion"]["steps"] + ph["settling"]["steps"] == meta["steps"]
    assert all(ph[k]["atom_steps_per_second"] > 0 for k in ("insertion", "settling"))


@pytest.mark.lammps
def test_insert_every_k_adds_a_batch_at_every_k_step_run(tmp_path):
    # the schedule dimerviz's first decks ran: fix pour inserts at the start of every K-step run as well
    from sim.log import insertion_counts

    params = PourParams(alpha=1.4, n=150, box=6.0, seed=1, preset="soft", rate=0.0, insert_every=500, max_steps=3000)
    meta = sim.pour(params, tmp_path / "k", progress=False)
    F = meta["insertion"]["schedule"]["every_steps"]
    assert F > 2 * 500  # fix pour alone would wait F steps between batches
    counts = dict(insertion_counts(tmp_path / "k" / "log.lammps"))
    grew = [s for s in sorted(counts) if s < F and counts[s] > counts.get(s - 500, 0)]
    assert len(grew) >= 2, counts  # batches at steps 1 and 501 (and 1001) before F


@pytest.mark.lammps
def test_a_rising_region_stays_its_height_above_the_pile_with_one_batch_each(tmp_path):
    # insertion = "rising" (issue 33): a fix pour per batch, its region raised by the volume already in
    import re

    from sim.log import insertion_counts

    params = PourParams(alpha=1.4, n=150, box=6.0, seed=3, preset="soft", insertion="rising", max_steps=12_000)
    meta = sim.pour(params, tmp_path / "r", progress=False)
    text = (tmp_path / "r" / "log.lammps").read_text()
    regions = [
        tuple(map(float, m))
        for m in re.findall(r"^region +slab block 0 6.0 0 6.0 ([-+.\deE]+) ([-+.\deE]+) units box$", text, re.M)
    ]
    counts = insertion_counts(tmp_path / "r" / "log.lammps")
    F = params.batch_steps
    assert [s for s, _ in counts] == [F * (k + 1) for k in range(len(counts))]  # one stage = fix pour's period
    assert counts[-1][1] == params.n and len(regions) == len(counts) >= 3
    before = [0] + [k for _, k in counts[:-1]]
    for (lo, hi), k in zip(regions, before):  # the region rises with what is in, its thickness kept
        assert lo == pytest.approx(30.0 + k * params.rise_per_particle, abs=1e-12)
        assert hi - lo == pytest.approx(10.0, abs=1e-12)
    assert all(b > a for a, b in zip(before, before[1:]))  # every stage placed some
    assert len(set(re.findall(r"^fix ins dimers pour \d+ 0 (\d+) ", text, re.M))) == len(counts)  # a seed each
    assert meta["drop_height"]["onto_floor"] == 40.0 and meta["drop_height"]["onto_pile"] > 35.0


def test_run_json_records_the_drop_height(poured):
    out, params, meta = poured
    dh = meta["drop_height"]
    top = read_packing(out).spheres[..., 2].max()
    assert dh["onto_floor"] == params.slab[1] == 40.0  # the paper's region top, the pile being low
    assert dh["onto_pile"] == pytest.approx(params.slab[1] - top, abs=1e-12)
    assert dh["pile_top"] < meta["pile_top_estimate"]


def _run_deck(params, out, variables=()):
    """Run ``in.pour`` of ``params`` in ``out`` with LAMMPS variables overridden (-var)."""
    from sim import lammps_env
    from sim.deck import write_run_directory

    write_run_directory(params, out)
    cmd = lammps_env.lmp_command() + ["-in", "in.pour", "-log", "log.lammps", "-screen", "none"]
    for k, v in variables:
        cmd += ["-var", k, v]
    r = subprocess.run(cmd, cwd=out, env=lammps_env.subprocess_env(), capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, (out / "log.lammps").read_text()[-2000:]
    return out / "final.dump"


@pytest.mark.lammps
def test_cheaper_deck_settings_leave_the_trajectory_bitwise_unchanged(tmp_path):
    # gran/hooke instead of gran/hooke/history (xmu = 0: the history never acts) and a ghost
    # cutoff of the neighbour cutoff instead of 3 d; through insertion and a settling chunk with restores
    params = PourParams(alpha=1.4, n=150, box=5.0, seed=3, preset="soft", max_steps=14000, chunk=3000)
    new = _run_deck(params, tmp_path / "new")
    old = _run_deck(params, tmp_path / "old", [("contact_model", "hooke/history"), ("comm_cutoff", "3.0")])
    assert new.read_bytes() == old.read_bytes()
    # a real difference would show: a different stiffness moves the atoms
    other = _run_deck(params, tmp_path / "kn", [("kn", repr(1.01 * 2e4 * np.pi / 6))])
    assert other.read_bytes() != new.read_bytes()


@pytest.mark.lammps
def test_bulk_settling_rule_stops_on_the_bulk_kinetic_energy(tmp_path):
    # settle_on = "bulk": fix halt watches the KE per dimer of atoms 5 d above the floor and 5 d below
    # the highest atom; run.json's value is checked against the final velocities
    params = PourParams(alpha=1.4, n=500, box=5.0, seed=2, preset="soft", settle_on="bulk", ke_threshold=1e-6)
    meta = sim.pour(params, tmp_path / "bulk", progress=False)
    assert meta["settled"] and meta["final_bulk_ke_per_particle"] < 1e-6
    c = read_dump_frame(tmp_path / "bulk" / "final.dump").columns
    mine = c["type"] == 1
    z = c["z"][mine]
    inb = (z >= 5.0) & (z <= z.max() - 5.0)
    assert 0 < inb.sum() < mine.sum()
    v2 = c["vx"][mine] ** 2 + c["vy"][mine] ** 2 + c["vz"][mine] ** 2
    ke_bulk = 0.5 * v2[inb].sum() / (inb.sum() / 2)  # per dimer, in mgd (m = pi/6 cancels)
    assert ke_bulk == pytest.approx(meta["final_bulk_ke_per_particle"], rel=1e-9)
    ke_all = 0.5 * v2.sum() / (mine.sum() / 2)
    assert ke_all == pytest.approx(meta["final_ke_per_particle"], rel=1e-9)
    log = (tmp_path / "bulk" / "log.lammps").read_text()
    assert "v_kebulk < 1e-06" in log


@pytest.mark.lammps
def test_quench_is_opt_in_shortens_settling_and_is_recorded(tmp_path):
    kw = dict(alpha=1.4, n=150, box=5.0, seed=5, preset="soft", chunk=2000)
    plain = sim.pour(PourParams(**kw), tmp_path / "plain", progress=False)
    quench = sim.pour(PourParams(**kw, quench_below=1e-5), tmp_path / "quench", progress=False)
    assert plain["quench_from_step"] is None and "fix quench" not in (tmp_path / "plain" / "log.lammps").read_text()
    assert quench["settled"] and quench["quench_from_step"] > quench["insertion"]["end_step"]
    assert quench["steps"] < plain["steps"]


def test_np_auto_follows_the_measured_crossover_and_the_free_cores():
    from sim.driver import NP_AUTO_MIN_DIMERS

    small = PourParams(alpha=2.0, n=NP_AUTO_MIN_DIMERS - 1, box=20.0)
    big = PourParams(alpha=2.0, n=NP_AUTO_MIN_DIMERS, box=20.0)
    assert sim.auto_np(small, cores=2) == 1
    assert sim.auto_np(big, cores=2) == 2
    assert sim.auto_np(big, cores=1) == 1
    r = cli("pour", "--alpha", "1.4", "--n", "10", "--box", "8", "--np", "many", "--out", "x")
    assert r.returncode == 1 and "--np" in r.stderr and "'many' is not a whole number" in r.stderr


@pytest.mark.parametrize(
    "kw,match",
    [
        (dict(alpha=2.5), r"alpha = 2.5 is outside \[1, 2\]"),
        (dict(alpha=0.9), r"outside \[1, 2\]"),
        (dict(n=0), r"n = 0"),
        (dict(box=3.0), r"box = 3.0 d is too narrow"),
        (dict(preset="medium"), r"valid presets: soft, default, hard"),
        (dict(floor="sticky"), r"floor = 'sticky'; valid: wall-hertz, flat, rough"),
        (dict(protocol="gentle"), r"protocol = 'gentle'; valid protocols: paper, dimerviz-2, dimerviz-1"),
        (dict(orientation="random"), r"orientation = 'random'; valid: lammps, xyz, uniform"),
        (dict(fraction="real"), r"fraction = 'real'; valid: lammps, true"),
        (dict(template_axis="w"), r"template_axis = 'w'; valid: x, y, z"),
        (dict(insertion="top"), r"insertion = 'top'; valid: floor, pile"),
        (dict(floor="flat", wall_friction=0.5), r"wall_friction = 0.5 needs floor = 'wall-hertz'"),
        (dict(wall_friction=-1.0), r"wall_friction = -1.0 must be a friction coefficient"),
        (dict(insert_every=-5), r"insert_every = -5"),
        (dict(insert_lo=40.0, insert_hi=30.0), r"need 0 <= insert_lo < insert_hi"),
        (dict(insert_fraction=1.5), r"insert_fraction = 1.5 must lie in"),
        (dict(slab_lo=2.0), r"pile .* reaches about"),
        (dict(slab_lo=20.0, slab_hi=20.5), r"thinner than one particle"),
        (dict(seed=0), r"seed = 0"),
        (dict(settle_on="top"), r"settle_on = 'top'; valid: all, bulk"),
        (dict(quench_below=-1.0), r"quench_below = -1.0 must be a positive"),
        (dict(quench_below=1e-6, quench_time=0.0), r"quench_time = 0.0 must be a positive"),
    ],
)
def test_bad_inputs_fail_before_lammps(kw, match):
    base = dict(alpha=1.4, n=100, box=6.0)
    with pytest.raises(PourInputError, match=match):
        PourParams(**{**base, **kw})


def test_directory_holding_another_run_is_refused(poured, tmp_path):
    out, params, _ = poured
    other = PourParams(**{**params.to_dict(), "seed": 99})
    with pytest.raises(PourInputError, match="holds a different run"):
        sim.pour(other, out, progress=False)
    (tmp_path / "junk").mkdir()
    (tmp_path / "junk" / "notes.txt").write_text("mine")
    with pytest.raises(PourInputError, match="not empty and holds no dimerviz run"):
        sim.pour(params, tmp_path / "junk", progress=False)


@pytest.mark.lammps
def test_a_pour_killed_while_writing_its_first_file_is_poured_again(tmp_path):
    # SIGKILL between atomic_path's temporary and its rename: the folder holds the lock and the temporary
    from dimerbase.processes import LOCK_NAME

    out = tmp_path / "r"
    out.mkdir()
    (out / LOCK_NAME).write_text("")
    (out / ".params.json.k3j2x.tmp").write_text('{"alpha": 1.3')
    (tmp_path / "mine").mkdir()
    (tmp_path / "mine" / ".notes.txt.tmp").write_text("a user's")
    params = PourParams(alpha=1.3, n=20, box=5.0, seed=4, preset="soft")
    meta = sim.pour(params, out, progress=False)
    assert meta["settled"] and not list(out.glob(".params.json.*"))
    with pytest.raises(PourInputError, match="not empty and holds no dimerviz run"):  # not a temporary of ours
        sim.pour(params, tmp_path / "mine", progress=False)
    assert (tmp_path / "mine" / ".notes.txt.tmp").read_text() == "a user's"


@pytest.mark.lammps
def test_a_run_directory_in_use_is_refused_naming_the_holder(tmp_path):
    from dimerbase.processes import DirectoryLock

    params = PourParams(alpha=1.3, n=20, box=5.0, seed=4, preset="soft")
    with DirectoryLock(tmp_path / "busy", "run directory"):
        with pytest.raises(PourInputError, match=rf"run directory .*busy is in use by process {os.getpid()}"):
            sim.pour(params, tmp_path / "busy", progress=False)
    assert not (tmp_path / "busy" / "params.json").exists()
    meta = sim.pour(params, tmp_path / "busy", progress=False)  # the lock left behind is stale: taken over
    assert meta["settled"]


@pytest.mark.lammps
def test_deck_runs_by_hand_with_plain_lmp(tmp_path):
    from sim import lammps_env
    from sim.deck import write_run_directory

    params = PourParams(alpha=1.2, n=20, box=5.0, seed=4, preset="soft", max_steps=20000)  # the deck, not settling
    write_run_directory(params, tmp_path)
    r = subprocess.run(
        lammps_env.lmp_command() + ["-in", "in.pour", "-log", "none"],
        cwd=tmp_path,
        env=lammps_env.subprocess_env(),
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert r.returncode == 0, r.stdout[-2000:]
    assert "DIMERVIZ done" in r.stdout
    with pytest.warns(DoubtfulInputWarning, match="no run.json"):  # by hand: nobody wrote run.json
        assert read_packing(tmp_path).n == 20


def test_cli_pour_errors_are_clear(tmp_path):
    r = cli("pour", "--alpha", "3", "--n", "10", "--box", "8", "--out", tmp_path / "x")
    assert r.returncode == 1
    assert r.stderr.startswith("Error: --alpha 3.0 is outside [1, 2]; alpha is 1 + l/d")  # the flag, as typed
    assert "Traceback" not in r.stderr


@pytest.mark.lammps
def test_a_pour_says_whether_it_resumed_started_over_or_poured_fresh(tmp_path, capfd):
    from sim.deck import write_run_directory

    params = PourParams(alpha=1.3, n=20, box=5.0, seed=4, preset="soft", max_steps=3000)  # how it starts is all
    fresh = sim.pour(params, tmp_path / "fresh", progress=False)
    assert fresh["start"] == "poured fresh" and "Note:" not in capfd.readouterr().err
    # a folder an unfinished pour left (killed before its first checkpoint: the decks, no restart)
    write_run_directory(params, tmp_path / "killed")
    again = sim.pour(params, tmp_path / "killed", progress=False)
    assert again["start"].startswith("started over from step 0: an unfinished pour")
    assert "Note:" in capfd.readouterr().err
    write_run_directory(params, tmp_path / "killed2")
    assert sim.pour(params, tmp_path / "killed2", resume=True, progress=False)["start"].endswith(
        "has no checkpoint (killed during insertion)"
    )
    capfd.readouterr()
    nothing = sim.pour(params, tmp_path / "none", resume=True, progress=False)
    assert nothing["start"] == "poured fresh"  # nothing to resume: a fresh pour is no news
    assert "Note:" not in capfd.readouterr().err
    write_run_directory(params, tmp_path / "killed3")
    quiet = sim.pour(params, tmp_path / "killed3", progress=False, quiet=True)  # a study's pour
    assert quiet["start"].startswith("started over") and "Note:" not in capfd.readouterr().err
    assert (tmp_path / "none" / "final.dump").read_bytes() == (tmp_path / "fresh" / "final.dump").read_bytes()


def test_a_params_json_without_a_later_field_is_the_same_run_when_the_field_is_at_its_default():
    new = PourParams(alpha=1.4, n=20, box=5.0).to_dict()
    old = {k: v for k, v in new.items() if k != "quench_time"}  # written before quench_time existed
    assert PourParams.same_run(old, new) and PourParams.same_run(new, new)
    assert not PourParams.same_run(old, {**new, "quench_time": 2.0})
    assert not PourParams.same_run({**new, "seed": 2}, new)
    assert not PourParams.same_run({**new, "retired_field": 1}, new)


def test_the_machines_step_cost_record_is_the_median_of_its_one_rank_pours(tmp_path, monkeypatch):
    from sim.driver import record_step_cost

    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path))
    assert sim.step_cost_record() is None
    for rate, np_, n in ((1e6, 1, 2000), (2e6, 1, 2000), (3e6, 1, 4000), (9e9, 2, 2000), (9e9, 1, 100)):
        meta = {"params": {"alpha": 1.4, "n": n, "preset": "default"}, "np": np_, "omp_threads": 1,
                "atom_steps_per_second": rate, "steps": 150_000}  # fmt: skip
        record_step_cost(meta)
    assert sim.step_cost_record() == {"atom_steps_per_second": 2e6, "n": 3}
    record_step_cost({**meta, "n": 5000, "atom_steps_per_second": 1.0, "steps": 10})  # a capped test pour
    assert sim.step_cost_record() == {"atom_steps_per_second": 2e6, "n": 3}


@pytest.mark.lammps
def test_the_step_limit_is_a_limit_and_no_contacts_is_no_overlap(tmp_path):
    few = sim.pour(PourParams(alpha=1.4, n=100, box=6.0, preset="soft", max_steps=10), tmp_path / "a", progress=False)
    assert few["steps"] == 10 and not few["settled"] and few["max_overlap"] is None  # nothing touches yet
    more = sim.pour(
        PourParams(alpha=1.4, n=100, box=6.0, preset="soft", max_steps=20_000), tmp_path / "b", progress=False
    )
    assert more["steps"] == 20_000 and more["max_overlap"] > 0  # not 21,000: the settling chunk is cut to it


def test_one_error_hierarchy_a_user_catches_once():
    from dimerbase.errors import DimervizError
    from sim.lammps_env import LammpsNotFound

    assert all(
        issubclass(e, DimervizError) for e in (sim.PourError, sim.PourBlowUp, sim.PourInputError, LammpsNotFound)
    )


def test_analysing_and_exporting_a_packing_needs_no_lammps(tmp_path):
    from conftest import lattice_dimers

    from dimerviz.exchange import write_dump

    write_dump(lattice_dimers(n_side=6), tmp_path / "p.dump")
    code = (
        "import sys; sys.modules['lammps'] = None; sys.modules['mpich'] = None\n"  # LAMMPS is not installed
        "from dimerviz.cli import main\n"
        f"sys.exit(main(['analyze', {str(tmp_path / 'p.dump')!r}, '--floor-cut', '4', '--top-cut', '4', "
        f"'--json', {str(tmp_path / 'a.json')!r}]))"
    )
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert r.returncode == 0 and json.loads((tmp_path / "a.json").read_text())["n_particles"] == 216, r.stderr


@pytest.mark.lammps
def test_point_mass_inertia_is_what_lammps_integrates(tmp_path):
    base = dict(alpha=2.0, n=30, box=5.0, preset="soft", max_steps=6000)
    a = sim.pour(PourParams(**base), tmp_path / "lammps", progress=False)
    b = sim.pour(PourParams(**base, inertia="point"), tmp_path / "point", progress=False)
    assert a["n_inserted"] == b["n_inserted"] == 30
    head = (tmp_path / "point" / "dimer_x.mol").read_text().splitlines()[3]
    assert head.endswith(" inertia") and float(head.split()[0]) == 0.0  # no moment about the axis
    assert "inertia" not in (tmp_path / "lammps" / "dimer_x.mol").read_text()
    # the same insertions, other rotations: the bodies' orientations part once they collide
    qa, qb = (np.loadtxt(tmp_path / k / "bodies.dump", skiprows=9)[:, -4:] for k in ("lammps", "point"))
    assert qa.shape == qb.shape and not np.allclose(qa, qb, atol=1e-3)


@pytest.mark.parametrize("kw", [{}, {"gamma_n": 25.0}, {"gamma_n": 100.0}, {"preset": "soft"}, {"alpha": 1.0}])
def test_the_restitution_is_that_of_lammps_spring_dashpot(kw):
    from scipy.integrate import solve_ivp

    p = PourParams(**{"alpha": 2.0, "n": 100, "box": 10.0, **kw})
    r = p.resolved
    w2 = r.kn * (1.0 if p.is_dimer else 2.0)  # K_n / m_eff in LAMMPS units: m_eff = m (dimers), m/2 (spheres)
    out = solve_ivp(lambda t, y: [y[1], -r.gamma_n * y[1] - w2 * y[0]], (0, 1.0), [0.0, -1.0],
                    events=lambda t, y: y[0] if t > 1e-9 else -1.0, rtol=1e-11, atol=1e-13)  # fmt: skip
    assert out.y_events[0][0][1] == pytest.approx(p.restitution, rel=1e-6)  # speed out over speed in
