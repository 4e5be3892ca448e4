"""The command line as a new user meets it: every bad input an `Error: ...` (exit 1), never a traceback."""

import json
import socket
import subprocess
import sys
import time

import pytest

from dimerbase.progress import PlainProgress
from dimerviz.cli import main


def _cli(*args, env=None, timeout=600):
    r = subprocess.run(
        [sys.executable, "-m", "dimerviz.cli", *map(str, args)],
        capture_output=True,
        text=True,
        env=env,
        timeout=timeout,
    )
    assert "Traceback" not in r.stderr, r.stderr
    return r


def _error(r, *fragments):
    assert r.returncode == 1, (r.returncode, r.stdout, r.stderr)
    assert r.stderr.startswith("Error: "), r.stderr
    for f in fragments:
        assert f in r.stderr, (f, r.stderr)


def test_version():
    from dimerviz import __version__

    r = _cli("--version")
    assert r.returncode == 0 and r.stdout.strip() == f"dimerviz {__version__}"


@pytest.mark.parametrize(
    "command,shown",
    [
        ("pour", ["--seed SEED", "(default: 1)", "(default: default)", "(default: 3000000)", "(default: 0)"]),
        ("render", ["--zoom ZOOM", "camera zoom factor", "(default: 1.0)", "(default: 1920x1080)"]),
        ("analyze", ["(default: 4 6)", "(default: 0.025)", "(default: 5.0)"]),
        ("study", ["(default: 3)", "(default: 2000)", "(default: 2)"]),
        ("view", ["(default: 127.0.0.1)", "(default: 8080)"]),
    ],
)
def test_help_shows_every_default(command, shown):
    r = _cli(command, "--help")
    assert r.returncode == 0
    text = " ".join(r.stdout.split())
    for s in shown:
        assert s in text, (s, text)
    assert "(default: None)" not in text and "(default: False)" not in text


def test_every_option_has_help():
    from dimerviz.cli import build_parser

    ap = build_parser()
    sub = next(a for a in ap._actions if a.dest == "command")
    for name, p in sub.choices.items():
        for a in p._actions:
            assert a.help, (name, a.option_strings or a.dest)


def test_export_onto_an_existing_file_is_refused(poured, tmp_path):
    f = tmp_path / "taken.vtu"
    f.write_text("mine")
    _error(_cli("export", poured[0], "-o", f), "is an existing file", "folder")
    assert f.read_text() == "mine"


def test_usage_errors_are_errors_not_tracebacks():
    _error(_cli("study", "--alphas", "1.4", "--jobs", "0", "--out", "x"), "--jobs", "must be >= 1")
    _error(_cli("view", "somewhere", "--port", "99999"), "--port", "outside 1..65535")


@pytest.mark.parametrize(
    "toml,fragments",
    [
        ('alphas = "1.2,2"\nn = 100\npresets = ["soft"]\n', ["alphas = '1.2,2'", "expected a list of numbers"]),
        ('alphas = [1.2, "x"]\nn = 100\npresets = ["soft"]\n', ["alphas[] = 'x'", "expected a number"]),
        ('alphas = [1.2]\nn = "big"\npresets = ["soft"]\n', ["n = 'big'", "whole number"]),
        ('alphas = [1.2]\nn = 100\npresets = ["soft"]\nseeds = 2.5\n', ["seeds = 2.5", "whole number"]),
        ('alphas = [1.2]\nn = 100\npresets = ["soft"]\npour = 3\n', ["pour = 3", "expected a table"]),
        (
            'alphas = [1.2]\nn = 100\npresets = ["soft"]\npour = {bogus = 1}\n',
            ["unknown pour field 'bogus'", "valid fields"],
        ),
        (
            'alphas = [1.2]\nn = 100\npresets = ["soft"]\npour = {floor = "sticky"}\n',
            ["floor = 'sticky'; valid: wall-hertz, flat, rough"],
        ),
        ('alphas = [1.2]\npresets = ["soft"]\n', ["does not say n", "n = 2000", "--n"]),
        ("alphas = [1.2]\nn = 100\n", ["does not say presets", "--preset"]),
        ("alphas = [1.2\n", ["cannot read the study file"]),
    ],
)
def test_bad_study_files_are_refused_before_any_pour(tmp_path, toml, fragments):
    f = tmp_path / "s.toml"
    f.write_text(toml)
    out = tmp_path / "study"
    _error(_cli("study", "--config", f, "--out", out), str(f), *fragments)
    assert not (out / "runs").exists()


def test_flags_given_with_a_config_override_it_and_are_recorded(tmp_path, monkeypatch):
    import dimerviz.study as study

    seen = {}

    def fake_run_study(spec, root, **kw):  # the resolved spec is what matters here; no pour needed
        seen["spec"], seen["provenance"] = spec, kw["provenance"]
        return {"points": [], "n_unsettled": 0, "n_resumed_inexact": 0}

    monkeypatch.setattr(study, "run_study", fake_run_study)
    f = tmp_path / "s.toml"
    f.write_text('alphas = [1.2, 1.4]\nn = 100\npresets = ["soft"]\nbox = 6.0\npour = {max_steps = 5000}\n')
    assert (
        main(
            [
                "study",
                "--config",
                str(f),
                "--n",
                "120",
                "--preset",
                "default",
                "--floor",
                "flat",
                "--out",
                str(tmp_path / "o"),
                "--quiet",
            ]
        )
        == 0
    )
    spec = seen["spec"]
    assert spec.n == 120 and spec.presets == ("default",) and spec.box == 6.0 and spec.alphas == (1.2, 1.4)
    assert spec.pour == {"max_steps": 5000, "floor": "flat"}
    assert seen["provenance"] == {
        "config": str(f),
        "command_line_overrides": {"n": 120, "presets": ["default"], "pour": {"floor": "flat"}},
    }


def test_lammps_missing_is_an_error(tmp_path):
    code = (
        "import sys; sys.modules['lammps'] = None; from dimerviz.cli import main; "
        f"sys.exit(main(['pour', '--alpha', '1.4', '--n', '10', '--box', '6', '--out', {str(tmp_path / 'r')!r}]))"
    )
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert "Traceback" not in r.stderr
    _error(r, "LAMMPS is not usable here", "lammps")


@pytest.mark.parametrize(
    "args,fragment",
    [
        (["--l", "101"], "integer from 0 to 100"),
        (["--dr", "0"], "0 < dr < r_max"),
        (["--r-max", "100"], "exceeds half the lateral box"),
    ],
)
def test_analysis_parameters_are_checked_before_the_costly_steps(poured, monkeypatch, capsys, args, fragment):
    import dimerviz.analysis as analysis

    def no_voronoi(*a, **k):
        raise AssertionError("the Voronoi step ran before the parameters were checked")

    monkeypatch.setattr(analysis, "VoronoiJob", no_voronoi)
    monkeypatch.setattr(analysis, "find_contacts", no_voronoi)
    assert main(["analyze", str(poured[0]), *args]) == 1
    err = capsys.readouterr().err
    assert err.startswith("Error: ") and fragment in err


def test_view_reports_bad_host_and_busy_port(poured):
    _error(_cli("view", poured[0], "--host", "no-such-host.invalid"), "--host 'no-such-host.invalid'")
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        s.listen()
        port = s.getsockname()[1]
        _error(_cli("view", poured[0], "--port", port), f"port {port}", "in use")


def test_view_prints_its_address_only_once_it_listens(poured):
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    proc = subprocess.Popen(
        [
            sys.executable,
            "-m",
            "dimerviz.cli",
            "view",
            str(poured[0]),
            "--port",
            str(port),
            "--floor-cut",
            "2",
            "--top-cut",
            "2",
        ],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    try:
        deadline = time.time() + 120
        line = ""
        while "open http://" not in line:
            assert time.time() < deadline and proc.poll() is None, proc.stderr.read()
            line = proc.stdout.readline()
        assert f"http://127.0.0.1:{port}/" in line
        with socket.create_connection(("127.0.0.1", port), timeout=2):  # listening already
            pass
    finally:
        proc.terminate()
        proc.wait(timeout=30)


def test_pour_into_a_finished_run_says_it_reused_it(poured):
    out, params, meta = poured
    r = _cli(
        "pour",
        "--alpha",
        params.alpha,
        "--n",
        params.n,
        "--box",
        params.box,
        "--seed",
        params.seed,
        "--preset",
        params.preset,
        "--floor",
        params.floor,
        "--out",
        out,
    )
    assert r.returncode == 0, r.stderr
    assert "reused the finished run" in r.stdout and "nothing was poured" in r.stdout
    assert f"{meta['wall_seconds']:.1f} s" not in r.stdout


@pytest.mark.lammps
def test_progress_off_a_terminal_is_plain_lines(tmp_path):
    r = _cli("pour", "--alpha", "1.3", "--n", "40", "--box", "5", "--preset", "soft", "--out", tmp_path / "p")
    assert r.returncode == 0, r.stderr
    assert "\r" not in r.stderr and "\x1b" not in r.stderr
    lines = r.stderr.splitlines()
    assert any(l.startswith("inserting: ") and "particle" in l for l in lines)
    assert any(l.startswith("settling: ") and "KE/particle" in l for l in lines)


def test_plain_progress_prints_at_most_every_few_seconds(capsys):
    import io

    buf = io.StringIO()
    bar = PlainProgress(total=1000, desc="work", unit="item", every=3600, file=buf)
    for _ in range(1000):
        bar.update()
    bar.close()
    lines = buf.getvalue().splitlines()
    assert lines[0].startswith("work: 1/1000 item") and lines[-1].startswith("work: 1000/1000 item")
    assert len(lines) == 2


def test_analysis_json_says_whether_the_run_settled(poured, tmp_path):
    import shutil

    run = tmp_path / "run"
    shutil.copytree(poured[0], run)
    meta = json.loads((run / "run.json").read_text())
    (run / "run.json").write_text(json.dumps({**meta, "settled": False}))
    r = _cli("analyze", run, "--json", tmp_path / "a.json", "--floor-cut", "2", "--top-cut", "2")
    assert r.returncode == 0
    assert "Warning: " in r.stderr and "NOT settled" in r.stderr
    d = json.loads((tmp_path / "a.json").read_text())
    assert d["settled"] is False and d["finished"] is True
    (run / "run.json").unlink()
    r = _cli("analyze", run, "--json", tmp_path / "b.json", "--floor-cut", "2", "--top-cut", "2")
    assert r.returncode == 0 and "did not finish" in r.stderr
    d = json.loads((tmp_path / "b.json").read_text())
    assert d["finished"] is False and d["settled"] is None


def test_study_files_read_without_tomllib_as_on_python_3_10(tmp_path):
    f = tmp_path / "s.toml"
    f.write_text('alphas = [1.4]\nn = 100\npresets = ["soft"]\n[grid]\nrate = [0.1, 0.2]\n')
    code = (
        "import sys; sys.modules['tomllib'] = None\n"  # Python 3.10 has no tomllib: tomli reads it
        "from dimerviz.study_spec import StudySpec\n"
        f"print(StudySpec.from_toml({str(f)!r}).grid)"
    )
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert r.returncode == 0 and r.stdout.strip() == "{'rate': (0.1, 0.2)}", r.stderr


def test_a_missing_package_is_an_error_that_names_it(tmp_path):
    code = (
        "import sys; sys.modules['matplotlib'] = None\n"
        "from dimerviz.cli import main\n"
        f"sys.exit(main(['study', 'plot', {str(tmp_path)!r}, '--x', 'rate', '--y', 'phi_j', '-o', "
        f"{str(tmp_path / 'f.png')!r}]))"
    )
    (tmp_path / "summary.json").write_text(
        '{"columns": ["rate"], "points": [{"rate": 0.1, "phi_j": 0.7, "phi_j_se": 0.001, "n_seeds": 2}]}'
    )
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert r.returncode == 1 and "Traceback" not in r.stderr
    assert r.stderr.startswith("Error: `dimerviz study` needs the Python package 'matplotlib'")


def test_a_box_at_its_bound_is_not_refused_for_rounding():
    import sim

    assert sim.PourParams(alpha=1.2, n=10, box=3.4).box == 3.4  # 2 * 1.2 + 1 = 3.4000000000000004
    with pytest.raises(sim.PourInputError, match=r"at least 2\*alpha \+ 1 = 3.4 d"):
        sim.PourParams(alpha=1.2, n=10, box=3.39)


def test_the_viewers_save_dir_is_checked_before_it_serves(tmp_path):
    (tmp_path / "f").write_text("a file, not a folder")
    r = _cli("view", tmp_path / "nothing.dump", "--save-dir", tmp_path / "f" / "shots", "--port", "18777")
    assert r.returncode == 1 and "--save-dir" in r.stderr and "is a file, not a folder" in r.stderr
