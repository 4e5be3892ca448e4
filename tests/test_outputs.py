"""No output overwrites an input or a run directory's own file without --force (issue 32.4)."""

import pytest
from conftest import cli


@pytest.mark.parametrize(
    "args, name",
    [
        (("snapshot", "{run}", "-o", "{run}/bodies.dump"), "bodies.dump"),
        (("snapshot", "{run}", "-o", "{run}/final.dump"), "final.dump"),
        (("export", "{run}", "--dump", "{run}/final.dump"), "final.dump"),
        (("analyze", "{run}", "--floor-cut", "1.5", "--top-cut", "2", "--json", "{run}/run.json"), "run.json"),
        (
            ("render", "{run}", "--floor-cut", "1.5", "--top-cut", "2", "--size", "320x240", "-o", "{run}/view.png"),
            None,
        ),  # not one of its files: allowed
    ],
)
def test_an_output_that_is_a_runs_own_file_is_refused_and_nothing_changes(poured, tmp_path, args, name):
    import shutil

    src, _, _ = poured
    run = tmp_path / "run"
    shutil.copytree(src, run)
    before = {f.name: f.read_bytes() for f in run.iterdir() if f.is_file()}
    r = cli(*[a.format(run=run) for a in args])
    if name is None:
        assert r.returncode == 0, r.stderr
        return
    assert r.returncode == 1 and f"is {name} of the run directory {run}" in r.stderr and "--force" in r.stderr
    after = {f.name: f.read_bytes() for f in run.iterdir() if f.is_file()}
    assert after == before


def test_an_export_onto_the_file_it_reads_is_refused_unless_forced(poured, tmp_path):
    src, _, _ = poured
    dump, cuts = tmp_path / "p.dump", ("--floor-cut", "1.5", "--top-cut", "2")
    assert cli("export", str(src), *cuts, "--dump", str(dump)).returncode == 0
    before = dump.read_bytes()
    r = cli("export", str(dump), *cuts, "--dump", str(dump))
    assert r.returncode == 1 and "is the file being read" in r.stderr and dump.read_bytes() == before
    assert cli("export", str(dump), *cuts, "--dump", str(dump), "--force").returncode == 0
