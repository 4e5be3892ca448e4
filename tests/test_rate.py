"""The deposition rate (PourParams.rate): fix pour's batch derived from it, its limits, what run.json records."""

import json

import numpy as np
import pytest

import sim
from dimerbase.geometry import dimer_volume
from sim import PourInputError, PourParams


@pytest.mark.parametrize("alpha", [1.0, 1.4, 2.0])
@pytest.mark.parametrize("rate", [0.025, 0.1, 0.2])
def test_a_rate_is_a_batch_of_whole_particles_every_fall_time(alpha, rate):
    p = PourParams(alpha=alpha, n=2000, box=10.0, rate=rate)
    lo, hi = p.slab
    t = np.sqrt(2 * (hi - lo))  # the fall time through the region, g = 1
    assert p.batch_steps == int(t / p.resolved.dt + 0.5)  # fix pour's nfreq
    v = float(dimer_volume(alpha))
    k = p.batch_size
    assert k == round(rate * 100 * p.batch_steps * p.resolved.dt / v)
    # fix pour's own count from vol: int(vol V_region / V_bounding) is the batch
    assert int(p.pour_vol * 100 * (hi - lo) / (4 / 3 * np.pi * p.r_mol**3)) == k
    # rounding to whole particles moves the rate by at most half a particle per batch
    half = 0.5 * v / (100 * p.batch_steps * p.resolved.dt)
    assert abs(p.scheduled_rate - rate) <= half + 1e-12
    # the batch's share of the region's top layer is rate / sqrt(g R_mol) (the limit's measure),
    # exactly for the fall time sqrt(2 H / g), to its rounding to whole steps here
    assert p.top_fraction == pytest.approx(p.scheduled_rate / np.sqrt(p.r_mol), rel=1e-4)


def test_without_a_rate_the_fraction_sets_the_batch_as_before():
    p = PourParams(alpha=1.4, n=2000, box=10.0, rate=0.0, fraction="true", insert_fraction=0.3)
    lo, hi = p.slab
    bounding = 4 / 3 * np.pi * 0.7**3
    assert p.pour_vol == pytest.approx(0.3 * bounding / float(dimer_volume(1.4)), rel=1e-15)
    assert p.batch_size == int(p.pour_vol * 100 * (hi - lo) / bounding) == 365  # the 365 fix pour announced


def test_an_explicit_fraction_means_no_rate_and_params_json_round_trips():
    p = PourParams(alpha=1.4, n=2000, box=10.0, insert_fraction=0.1)
    assert p.rate == 0.0 and p.insert_fraction == 0.1
    q = PourParams(alpha=1.4, n=2000, box=10.0, rate=0.05)
    assert PourParams.from_dict(json.loads(json.dumps(q.to_dict()))) == q
    assert PourParams.from_dict(json.loads(json.dumps(p.to_dict()))) == p


@pytest.mark.parametrize(
    "kw,match",
    [
        (dict(rate=-0.1), r"rate = -0.1 must be a deposition rate >= 0"),
        (dict(rate=float("nan")), r"rate = nan must be"),
        (
            dict(alpha=1.0, rate=0.26),
            r"rate = 0.26 sqrt\(gd\) is more than fix pour can place at alpha = 1: at most 0.25",
        ),
        (dict(alpha=2.0, rate=0.3), r"at alpha = 2: at most 0.25 \(sim.params.RATE_MAX"),
        (dict(box=5.0, rate=0.001), r"less than one particle per batch in a 5 d box .* the least is 0.0\d+"),
        (dict(rate=0.1, insert_every=1000), r"rate = 0.1 needs fix pour's own schedule"),
    ],
)
def test_rates_fix_pour_cannot_deliver_are_refused(kw, match):
    with pytest.raises(PourInputError, match=match):
        PourParams(**{**dict(alpha=1.4, n=100, box=10.0), **kw})


def test_the_limit_is_below_where_fix_pour_falls_short():
    # bench/rate_limit.json: batches at each top fraction, seeds 1-5, three batches each
    from pathlib import Path

    from sim.params import RATE_MAX

    rows = json.loads((Path(__file__).parents[1] / "bench" / "rate_limit.json").read_text())["rows"]
    for alpha in (1.0, 1.4, 2.0):
        mine = [r for r in rows if r["alpha"] == alpha]
        ok = [r for r in mine if r["rate"] <= RATE_MAX + 0.003]  # the ladder's nearest rungs: 0.247-0.252
        assert len(ok) >= 4 and all(r["short_batches"] == 0 for r in ok), alpha
        assert all(r["short_batches"] > 0 for r in mine if r["rate"] > RATE_MAX + 0.02), alpha


@pytest.mark.lammps
def test_a_pour_at_a_rate_gets_the_batches_it_asked_for(tmp_path):
    p = PourParams(alpha=1.4, n=150, box=6.0, seed=1, preset="soft", rate=0.1)
    meta = sim.pour(p, tmp_path / "r", progress=False)
    sched = meta["insertion"]["schedule"]
    assert (sched["per_batch"], sched["every_steps"]) == (p.batch_size, p.batch_steps)
    r = meta["deposition_rate"]
    assert r["requested"] == 0.1 and r["scheduled"] == pytest.approx(p.scheduled_rate)
    assert r["short_batches"] == 0 and r["batches"] == -(-150 // p.batch_size)
    # realised: 150 particles over the batches used (the last one partly filled)
    assert r["realised"] == pytest.approx(150 * p.particle_volume / (36 * r["batches"] * p.batch_steps * p.resolved.dt))
    assert r["realised_number"] == pytest.approx(r["realised"] / p.particle_volume)


@pytest.mark.lammps
def test_a_pour_whose_batches_fall_short_of_the_rate_says_so(tmp_path, capsys):
    # Near the limit fix pour's random insertion can run out of attempts: in a 5 d box (43 spheres a
    # batch) seed 7 places its fourth batch (step 13,417) short at the default 0.2; seed 2 places all
    from dimerviz.cli import main

    args = ["pour", "--quiet", "--alpha", "1", "--n", "300", "--box", "5", "--rate", "0.2", "--max-steps", "14000"]
    assert main([*args, "--seed", "7", "--out", str(tmp_path / "short")]) == 0
    err = capsys.readouterr().err
    rate = json.loads((tmp_path / "short" / "run.json").read_text())["deposition_rate"]
    assert rate["short_batches"] == 1 and rate["realised"] < rate["scheduled"]  # 42 of its 43 placed
    assert f"Warning: {tmp_path / 'short'}: fix pour placed 1 batch short of --rate 0.2: realised" in err
    assert main([*args, "--seed", "2", "--out", str(tmp_path / "full")]) == 0
    assert "Warning" not in capsys.readouterr().err
    assert json.loads((tmp_path / "full" / "run.json").read_text())["deposition_rate"]["short_batches"] == 0


@pytest.mark.lammps
def test_a_sphere_launched_above_the_box_comes_back(tmp_path):
    # A sparse sphere pour: spheres bounce off the bare Hertzian wall almost elastically (e ~ 0.94)
    # and trade energy with the falling ones; seed 5's sphere 59 leaves through the box top at
    # step ~10,330 at 6 sqrt(gd) (three batches: steps 1, 4473, 8945; 13,416 steps as the deck of that
    # day ran them). With a fixed top it was lost ("Lost atoms: original 180 current
    # 179"); the shrink-wrapped top (boundary p p fm) lets it fly and fall back.
    from dimerviz.readers import iter_dump_frames, read_dump_frame

    p = PourParams(alpha=1.0, n=180, box=10.0, seed=5, rate=0.07, max_steps=13416, thermo_every=4472, traj_every=20)
    assert p.batch_size == 60
    sim.pour(p, tmp_path / "s", progress=False)
    top = p.slab[1] + 1.0  # the box top the deck sets
    zmax = max(float(np.max(f.columns["z"], initial=0.0)) for f in iter_dump_frames(tmp_path / "s" / "traj.dump"))
    assert zmax > top + 1.0  # a sphere went above the box's top ...
    assert len(read_dump_frame(tmp_path / "s" / "final.dump").columns["id"]) == 180  # ... and none is lost


def test_a_study_file_takes_the_rate_and_checks_it_before_pouring(tmp_path):
    from dimerbase.errors import DimervizError
    from dimerviz.study_spec import StudySpec

    f = tmp_path / "s.toml"
    f.write_text('alphas = [1.0, 2.0]\nn = 2000\npresets = ["default"]\npour = {rate = 0.1}\n')
    spec = StudySpec.from_toml(f)
    spec.check_pours()
    assert spec.pour == {"rate": 0.1}
    f.write_text('alphas = [1.4]\nn = 2000\npresets = ["default"]\npour = {rate = 0.5}\n')
    with pytest.raises(DimervizError, match=r"alpha 1.4, seed 1, preset default: rate = 0.5 sqrt\(gd\) is more than"):
        StudySpec.from_toml(f).check_pours()
