"""Flags that made no sense were accepted or crashed: each is refused now, in the user's own words."""

import subprocess
import sys

import pytest
from conftest import cli

from sim import PourInputError, PourParams


@pytest.mark.parametrize(
    "kw,match",
    [
        (
            dict(insertion="pile", insert_lo=5.0, insert_hi=9.0),
            r"insert_lo, insert_hi = 5.0, 9.0 are for insertion = 'floor'",
        ),
        (dict(insertion="pile", insert_hi=9.0), r"are for insertion = 'floor'"),
        (dict(orientation="xyz", template_axis="z"), r"template_axis = 'z' is for orientation = 'lammps'"),
        (dict(protocol="dimerviz-1", template_axis="z"), r"orientation = 'xyz' has templates of its own"),
        (dict(slab_lo=40.0, slab_hi=35.0), r"slab_hi = 35 d must be above slab_lo = 40 d"),
        (dict(insertion="rising", rate=0.0, insert_every=500), r"insertion = 'rising' pours one batch per region"),
        (
            dict(insertion="rising", insert_lo=0.5, insert_hi=9.0),
            r"insert_lo = 0.5 d must leave room above the surface",
        ),
    ],
)
def test_choices_that_would_be_ignored_are_refused(kw, match):
    with pytest.raises(PourInputError, match=match):
        PourParams(alpha=1.4, n=100, box=6.0, **kw)


def test_the_protocols_own_choices_still_resolve():
    p = PourParams(alpha=1.4, n=100, box=6.0, protocol="dimerviz-1")  # pile insertion, xyz templates
    assert p.insertion == "pile" and p.orientation == "xyz" and p.template_axis == "x"
    assert PourParams.from_dict(p.to_dict()) == p  # params.json of such a pour reads back


def test_pour_errors_name_the_flags_the_user_typed(tmp_path):
    r = cli(
        "pour",
        "--alpha",
        "1.4",
        "--n",
        "100",
        "--box",
        "6",
        "--insert-lo",
        "40",
        "--insert-hi",
        "30",
        "--out",
        str(tmp_path / "x"),
    )
    assert r.returncode == 1 and r.stderr.startswith("Error: --insert-lo, --insert-hi 40.0, 30.0")
    assert "insert_lo" not in r.stderr
    r = cli("pour", "--alpha", "1.4", "--n", "0", "--box", "6", "--out", str(tmp_path / "x"))
    assert r.stderr.startswith("Error: --n 0: the number of particles")


@pytest.mark.parametrize("zoom", ["0", "-1", "nan"])
def test_render_zoom_must_be_positive(tmp_path, zoom):
    r = cli("render", str(tmp_path / "none"), "-o", str(tmp_path / "r.png"), "--zoom", zoom)
    assert r.returncode == 1 and "zoom" in r.stderr and "must be a positive number" in r.stderr
    assert "Traceback" not in r.stderr


def test_render_writes_the_format_its_name_says(tmp_path):
    from conftest import lattice_dimers, write_dump

    write_dump(tmp_path / "p.dump", lattice_dimers(n_side=6))
    r = cli(
        "render",
        str(tmp_path / "p.dump"),
        "-o",
        str(tmp_path / "r.jpg"),
        "--size",
        "96x96",
        "--floor-cut",
        "3",
        "--top-cut",
        "3",
    )
    assert r.returncode == 0, r.stderr
    assert (tmp_path / "r.jpg").read_bytes()[:3] == b"\xff\xd8\xff"  # JPEG, not PNG bytes
    r = cli("render", str(tmp_path / "p.dump"), "-o", str(tmp_path / "r.bmp"))
    assert r.returncode == 1 and "suffix must be one of .png, .jpg, .jpeg" in r.stderr


def test_output_that_cannot_be_written_is_found_before_the_work(tmp_path):
    from conftest import lattice_dimers, write_dump

    write_dump(tmp_path / "p.dump", lattice_dimers(n_side=6))
    (tmp_path / "afile").write_text("x")
    r = cli("analyze", str(tmp_path / "p.dump"), "--json", str(tmp_path / "afile" / "a.json"))
    assert r.returncode == 1 and "afile is a file, not a folder" in r.stderr
    assert "alpha" not in r.stdout  # nothing was computed and printed first
    assert ".tmp" not in r.stderr


def test_the_json_is_written_even_when_stdout_closes(tmp_path):
    # `dimerviz analyze ... --json a.json | head -2`: the pipe closes after two lines
    from conftest import lattice_dimers, write_dump

    write_dump(tmp_path / "p.dump", lattice_dimers(n_side=6))
    out = tmp_path / "a.json"
    cuts = "--floor-cut 3 --top-cut 3"
    cmd = f"{sys.executable} -m dimerviz.cli analyze {tmp_path / 'p.dump'} {cuts} --json {out} | head -1"
    r = subprocess.run(cmd, shell=True, capture_output=True, text=True, timeout=120)
    assert r.returncode == 0 and out.exists() and '"phi_j"' in out.read_text()


def test_a_finished_lock_leaves_no_file_and_a_held_one_still_refuses(tmp_path):
    from dimerbase.processes import LOCK_NAME, DirectoryInUse, DirectoryLock

    d = tmp_path / "run"
    with DirectoryLock(d, "run directory"):
        assert (d / LOCK_NAME).exists()
        with pytest.raises(DirectoryInUse, match="is in use by process"):
            DirectoryLock(d, "run directory").acquire()
    assert not (d / LOCK_NAME).exists()  # a finished folder keeps no lock file
    with DirectoryLock(d):  # and takes a new one
        pass


@pytest.mark.parametrize(
    "toml,ok",
    [
        ('alphas = 1.4\nn = 100\npresets = "soft"\n', True),  # one value of each kind
        ('alphas = [1.2, 1.4]\nn = 100\npresets = ["soft", "default"]\n', True),
        ('alphas = "1.2,2"\nn = 100\npresets = ["soft"]\n', False),  # the command line's spelling
        ('alphas = [1.2]\nn = 100\npresets = "soft,default"\n', False),
    ],
)
def test_a_study_file_takes_lists_or_one_value_never_comma_strings(tmp_path, toml, ok):
    from dimerbase.errors import DimervizError
    from dimerviz.study_spec import StudySpec

    f = tmp_path / "s.toml"
    f.write_text(toml)
    if ok:
        spec = StudySpec.from_toml(f)
        assert spec.presets and spec.alphas
    else:
        with pytest.raises(DimervizError, match="list of .* or one"):
            StudySpec.from_toml(f)


def test_help_says_each_choice_s_default_per_protocol():
    r = cli("pour", "--help")
    flat = " ".join(r.stdout.split())
    assert "(default: the protocol's: paper wall-hertz, dimerviz-2 wall-hertz, dimerviz-1 rough)" in flat
    assert "--slab-lo SLAB_LO bottom of the insertion region; default: where --insertion puts it" in flat
    assert "issue" not in flat


def test_gsd_frames_are_named_as_plain_numbers(tmp_path):
    gsd_hoomd = pytest.importorskip("gsd.hoomd")
    from dimerbase.errors import DimervizError
    from dimerviz.readers import read_packing

    f = gsd_hoomd.Frame()
    f.configuration.box = [12.0, 12.0, 20.0, 0, 0, 0]
    f.configuration.step = 100
    f.particles.N = 1
    f.particles.position = [[0.0, 0.0, 1.0]]
    with gsd_hoomd.open(tmp_path / "s.gsd", "w") as t:
        t.append(f)
    with pytest.raises(DimervizError, match=r"no frame at timestep 5; it has \[100\]"):
        read_packing(tmp_path / "s.gsd", timestep=5)


def test_pour_and_study_flags_are_the_fields_of_pour_params():
    # one declaration: a field with flag metadata is a --flag of pour; the pouring choices of study too
    from sim.params import PROTOCOL_FIELDS

    pour = " ".join(cli("pour", "--help").stdout.split())
    study = " ".join(cli("study", "--help").stdout.split())
    for name, _kind, meta, _ in PourParams.flags():
        flag = "--" + name.replace("_", "-")
        assert flag in pour, flag
        for c in meta["choices"] or ():
            assert c in pour
        if meta["unit"]:  # its unit after its help (compared without spaces: argparse wraps at hyphens)
            assert "".join(f"{meta['help']} [{meta['unit']}]".split()) in "".join(pour.split()), flag
        assert (flag in study) == (
            name in PROTOCOL_FIELDS or name in ("alpha", "n", "box", "seed", "preset", "protocol")
        ), flag
    assert {n for n, *_ in PourParams.flags()} >= set(PROTOCOL_FIELDS) | {"alpha", "n", "box", "kn", "max_steps"}
    units = {n: m["unit"] for n, _, m, _ in PourParams.flags()}
    assert (units["box"], units["kn"], units["dt"], units["ke_threshold"], units["rate"]) == (
        "d",
        "mg/d",
        "sqrt(d/g)",
        "mgd",
        "sqrt(gd)",
    )
