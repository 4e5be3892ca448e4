"""RunDirectory: the one description of a run directory (names, dt, state, doubts)."""

import json

import pytest

from dimerbase.errors import DimervizError
from dimerbase.rundir import RunDirectory


def test_an_unfinished_folder_knows_its_deck_s_timestep_and_says_it_did_not_finish(tmp_path):
    rd = RunDirectory(tmp_path)
    assert rd.dt is None and rd.params is None and rd.run is None  # nothing there yet
    (tmp_path / rd.DECK).write_text("variable        alpha index 1.4\nvariable        dt index 0.003\n")
    assert rd.dt == 0.003
    assert rd.state() == {"finished": False, "settled": None, "resumed": None, "resume_exact": None}
    assert rd.doubts() == [
        "no run.json: the pour did not finish (it was killed while writing its results, or the deck was run "
        "by hand), so it may not be settled"
    ]


def test_a_finished_run_s_state_and_doubts_come_from_run_json(tmp_path):
    rd = RunDirectory(tmp_path)
    run = {"resolved": {"dt": 0.001, "ke_threshold": 1e-8}, "settled": False, "steps": 3000000,
           "final_ke_per_particle": 2e-6, "resumed": True, "resume_exact": False}  # fmt: skip
    (tmp_path / rd.RUN).write_text(json.dumps(run))
    assert rd.dt == 0.001 and rd.state() == {"finished": True, "settled": False, "resumed": True, "resume_exact": False}
    d = rd.doubts()
    assert len(d) == 2 and "NOT settled (it stopped at step 3000000 with KE/particle 2.00e-06 mgd" in d[0]
    assert "resumed on MPI or OpenMP" in d[1]
    # a GSD file keeps only the state: the same doubts, in the same words where it can
    assert [x.split(";")[0] for x in RunDirectory.doubts_of_state(rd.state())] == [
        "the pour is NOT settled",
        "the pour was resumed on MPI or OpenMP, so it is not bitwise the uninterrupted pour",
    ]
    (tmp_path / rd.RUN).write_text("{not json")
    with pytest.raises(DimervizError, match=r"run.json: corrupt run.json"):
        rd.state()


def test_sim_writes_the_files_it_names():
    from sim import driver

    assert {RunDirectory.FINAL, RunDirectory.RUN, RunDirectory.LOG, RunDirectory.TRAJECTORY} <= set(driver.PARTIAL)
    assert driver.R is RunDirectory
