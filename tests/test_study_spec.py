"""The study engine without pouring: grids, variants, run names, refusals, the plan, table and plot."""

import json
import math

import numpy as np
import pytest
from conftest import cli

from dimerbase.errors import DimervizError
from dimerviz.study import plan
from dimerviz.study_spec import StudySpec, value_name
from dimerviz.study_summary import plot, plot_series, table

BASE = dict(alphas=(1.4, 2.0), seeds=2, n=200, box=6.0, presets=("soft",))


def test_a_grid_pours_its_product_with_alphas_and_seeds_and_names_runs_by_what_they_differ_by():
    spec = StudySpec(**BASE, grid={"rate": [0.2, 0.05], "floor": ["wall-hertz", "flat"]})
    runs = spec.runs()
    assert len(runs) == 2 * 2 * 2 * 2
    names = {r.name for r in runs}
    assert len(names) == len(runs)
    # the paper's rate and floor are the base: no tag; the preset (not the default) always says so
    assert "preset-soft_a1.4_s1" in names and "floor-flat_rate-0.05_preset-soft_a2_s2" in names
    r = next(r for r in runs if r.name == "floor-flat_rate-0.05_preset-soft_a2_s2")
    assert r.pour["rate"] == 0.05 and r.pour["floor"] == "flat" and r.pour["alpha"] == 2.0 and r.pour["seed"] == 2
    assert r.differs == {"floor": "flat", "rate": 0.05, "preset": "soft"}
    flipped = StudySpec(**BASE, grid={"floor": ["wall-hertz", "flat"], "rate": [0.2, 0.05]})
    assert {x.name for x in flipped.runs()} == names  # the file's order of the axes names nothing


def test_variants_apply_to_the_grids_baseline_and_seeds_may_be_a_list():
    spec = StudySpec(**{**BASE, "seeds": [3, 7]}, grid={"rate": [0.1, 0.05]},
                     variants=[{"name": "flat floor", "floor": "flat"}])  # fmt: skip
    v = [r for r in spec.runs() if r.variant == "flat floor"]
    assert {r.seed for r in v} == {3, 7} and len(v) == 4
    assert all(r.pour["rate"] == 0.1 and r.pour["floor"] == "flat" for r in v)  # rate: the axis' first value
    assert v[0].name == "floor-flat_rate-0.1_preset-soft_a1.4_s3"  # PourParams' field order, not the file's


def test_a_variant_may_stop_at_fewer_seeds_and_its_finished_runs_keep_their_names():
    spec = StudySpec(**{**BASE, "seeds": 4}, variants=[{"name": "few", "floor": "flat", "seeds": 2},
                                                       {"name": "two", "floor": "rough", "seeds": [4, 2]}])  # fmt: skip
    seeds = {v: sorted({r.seed for r in spec.runs() if r.variant == v}) for v in (None, "few", "two")}
    assert seeds == {None: [1, 2, 3, 4], "few": [1, 2], "two": [2, 4]}
    full = StudySpec(**{**BASE, "seeds": 4}, variants=[{"name": "few", "floor": "flat"}])
    assert {r.name for r in spec.runs() if r.variant == "few"} < {r.name for r in full.runs() if r.variant == "few"}
    assert spec.to_dict()["variants"][0]["seeds"] == [1, 2]  # study.json records it


def test_a_variant_may_pour_more_seeds_at_one_alpha_than_at_another():
    arms = [{"name": "few", "floor": "flat", "seeds": {"2": 2, "1.4": [1, 3, 4]}},
            {"name": "one alpha", "floor": "rough", "alphas": [2.0], "seeds": {"2.0": 1}}]  # fmt: skip
    spec = StudySpec(**{**BASE, "seeds": 4}, variants=arms)
    runs = spec.runs()
    got = {(v, a): sorted(r.seed for r in runs if (r.variant, r.alpha) == (v, a))
           for v in (None, "few", "one alpha") for a in (1.4, 2.0)}  # fmt: skip
    assert got == {(None, 1.4): [1, 2, 3, 4], (None, 2.0): [1, 2, 3, 4], ("few", 1.4): [1, 3, 4],
                   ("few", 2.0): [1, 2], ("one alpha", 1.4): [], ("one alpha", 2.0): [1]}  # fmt: skip
    d = spec.to_dict()
    assert d["variants"][0]["seeds"] == {"1.4": [1, 3, 4], "2": [1, 2]}
    again = StudySpec(**json.loads(json.dumps(d)))  # study.json read back names the same runs
    assert [r.name for r in again.runs()] == [r.name for r in runs]
    counts = [{"name": "few", "floor": "flat", "seeds": {"2": 1, "1.4": 3}}]
    assert [r.name for r in StudySpec(**{**BASE, "seeds": 2}, variants=counts).runs() if r.variant == "few"] == [
        "floor-flat_preset-soft_a1.4_s1",
        "floor-flat_preset-soft_a2_s1",
        "floor-flat_preset-soft_a1.4_s2",
    ]  # --seeds 2


def test_a_preset_value_given_explicitly_is_the_same_run_as_the_preset():
    spec = StudySpec(**{**BASE, "presets": ["default"]}, grid={"gamma_n": [50.0, 25.0]})
    names = [r.name for r in spec.runs() if r.alpha == 1.4 and r.seed == 1]
    assert names == ["a1.4_s1", "gamma_n-25_a1.4_s1"]
    assert spec.runs()[0].pour["gamma_n"] is None  # params.json as a plain pour of the default preset


def test_alphas_that_print_alike_get_folders_of_their_own():
    spec = StudySpec(**{**BASE, "alphas": [1.2, 1.2000001]})
    names = [r.name for r in spec.runs()]
    assert len(set(names)) == len(names) and "preset-soft_a1.2000001_s1" in names
    assert value_name(2.0) == "2" and value_name(1e-10) == "1e-10" and value_name(0.1 + 0.2) == "0.30000000000000004"


@pytest.mark.parametrize(
    "kw, match",
    [
        (dict(grid={"speed": [1]}), "unknown pour field 'speed'.*valid fields: .*rate"),
        (dict(grid={"rate": "0.1"}), r"grid: rate = '0.1': expected a list"),
        (dict(grid={"rate": ["fast"]}), r"grid: rate = 'fast': expected a number"),
        (dict(grid={"floor": ["wet"]}), r"floor = 'wet'; valid: wall-hertz, flat, rough"),
        (dict(grid={"rate": [-0.1]}), r"rate = -0.1 must be a deposition rate >= 0"),
        (dict(grid={"alpha": [1.2]}), r"unknown pour field 'alpha' \(alpha, seed and preset are the study's own"),
        (dict(alphas=(2.5,)), r"outside \[1, 2\]"),
        (dict(variants=[{"floor": "flat"}]), "give it a name"),
        (dict(variants=[{"name": "x"}]), "changes no field"),
        (dict(variants=[{"name": "f", "floor": "flat"}, {"name": "g", "floor": "flat"}]), "pours the same runs as"),
        (dict(seeds=[1, 1]), "distinct whole numbers"),
        (
            dict(variants=[{"name": "f", "floor": "flat", "seeds": [5]}]),
            r"seeds = \[5\] must be .* among the study's \[1, 2\]",
        ),
        (dict(variants=[{"name": "f", "floor": "flat", "seeds": 0}]), r"variant 'f': seeds = 0 must be a count >= 1"),
        (
            dict(variants=[{"name": "f", "floor": "flat", "seeds": {"1.4": 1, "1.5": 2}}]),
            r"variant 'f': seeds: '1.5' is not one of its alphas \[1.4, 2.0\]",
        ),
        (dict(variants=[{"name": "f", "floor": "flat", "seeds": {"1.4": 1}}]), r"seeds gives no count for alpha \[2"),
        (dict(variants=[{"name": "f", "floor": "flat", "seeds": {"2": 1, "2.0": 2}}]), r"seeds: '2.0' is given twice"),
        (dict(variants=[{"name": "f", "floor": "flat", "seeds": {"2": [7]}}]), r"variant 'f': seeds.2 = \[7\] must be"),
    ],
)
def test_bad_study_fields_are_refused_with_the_field_and_the_valid_values(kw, match):
    with pytest.raises(DimervizError, match=match):
        StudySpec(**{**BASE, **kw}).runs()


def test_a_bad_study_file_names_the_file_and_leaves_no_folder(tmp_path):
    f = tmp_path / "s.toml"
    f.write_text('alphas = [1.4]\nn = 200\nbox = 6.0\npresets = ["soft"]\n[grid]\nrate = [0.1, 0]\nfloor = ["bumpy"]\n')
    out = tmp_path / "out"
    r = cli("study", "--config", str(f), "--out", str(out), "--dry-run")
    assert r.returncode == 1 and r.stderr.startswith(f"Error: {f}: grid: floor = 'bumpy'; valid: ")
    assert "Traceback" not in r.stderr and not out.exists()


def _fake_run(folder, run, analysis=None):
    folder.mkdir(parents=True)
    (folder / "params.json").write_text(json.dumps(run.pour))
    if analysis is not None:
        (folder / "analysis.json").write_text(json.dumps(analysis))


def test_the_plan_lists_status_and_cost_and_refuses_finished_runs_the_spec_changed(tmp_path):
    spec = StudySpec(**BASE)
    r0 = spec.runs()[0]
    _fake_run(tmp_path / "runs" / r0.name, r0, {"run": {"steps": 50_000, "floor_cut": 5.0, "top_cut": 5.0}})
    p = plan(spec, tmp_path)
    status = {r["name"]: r["status"] for r in p["runs"]}
    assert status[r0.name] == "done" and list(status.values()).count("new") == 3
    other = next(r for r in p["runs"] if r["name"] == "preset-soft_a1.4_s2")
    assert other["steps"] == 50_000 and other["seconds"] > 0  # the finished run's steps at the same alpha
    # growing: another seed and an axis whose first value is the base keep the finished run
    grown = StudySpec(**{**BASE, "seeds": 3}, grid={"rate": [0.2, 0.1]})
    assert {r["name"]: r["status"] for r in plan(grown, tmp_path)["runs"]}[r0.name] == "done"
    # changing what it was poured with is refused, naming the run and the field
    with pytest.raises(DimervizError, match=rf"1 run\(s\) already poured .*{r0.name}; box: 6.0 there, 7.0 now"):
        plan(StudySpec(**{**BASE, "box": 7.0}), tmp_path)
    # and so is analysing finished runs with other bulk cuts
    with pytest.raises(DimervizError, match=r"floor_cut, top_cut: \(5.0, 5.0\) there, \(4.0, 5.0\) now"):
        plan(StudySpec(**{**BASE, "floor_cut": 4.0}), tmp_path)


def _point(label, alpha, rate, phi, se, n=3):
    return {"point": label, "variant": None, "rate": rate, "preset": "default", "alpha": alpha, "n_seeds": n,
            "phi_j": phi, "phi_j_se": se, "S": -0.17, "S_se": 0.004, "steps": 1e5, "steps_se": 1e3}  # fmt: skip


def _summary():
    pts = [_point(f"rate={r:g}", a, r, 0.70 + 0.1 * r + (a - 1.4) * 0.1, 0.001) for a in (1.4, 2.0)
           for r in (0.2, 0.05, 0.0125)]  # fmt: skip
    v = {**_point("flat floor", 1.4, 0.2, 0.703, 0.002), "variant": "flat floor", "floor": "flat"}
    pts.append(v)
    for p in pts:
        p.setdefault("floor", "wall-hertz")
    return {"columns": ["point", "variant", "rate", "floor", "preset", "alpha"], "points": pts}


def test_the_table_shows_what_varies_and_pivots_by_a_column():
    s = _summary()
    t = table(s, metrics=["phi_j"]).splitlines()
    assert t[0] == "| variant | rate | floor | alpha | seeds | phi_j |" and len(t) == 2 + 7
    assert "| - | 0.05 | wall-hertz | 1.4 | 3 | 0.7050 ± 0.0010 |" in t
    by = table(s, by="alpha", metrics=["phi_j"]).splitlines()
    assert by[0] == "| variant | rate | floor | seeds | phi_j (alpha 1.4) | phi_j (alpha 2) |" and len(by) == 2 + 4
    assert by[2].startswith("| - | 0.2 | wall-hertz | 3 | ")
    s["points"][0]["n_seeds"] = 5  # rate 0.2 at alpha 1.4 poured on further: the seeds in the columns' order
    assert table(s, by="alpha", metrics=["phi_j"]).splitlines()[2].startswith("| - | 0.2 | wall-hertz | 5/3 | ")
    csv = table(s, by="alpha", metrics=["phi_j"], fmt="csv").splitlines()
    assert csv[0].endswith("phi_j (alpha 1.4),phi_j (alpha 1.4)_se,phi_j (alpha 2),phi_j (alpha 2)_se")
    with pytest.raises(DimervizError, match="metric qq not in this study; choose from phi_j, S, steps"):
        table(s, metrics=["qq"])


def test_the_plot_draws_a_line_per_group_with_the_points_and_error_bars_it_was_given(tmp_path):
    s = _summary()
    series = plot_series(s, "rate", "phi_j", by="alpha")
    assert [x["label"] for x in series] == ["alpha 1.4", "alpha 2"]  # the variant is not on the rate axis
    assert series[0]["x"] == [0.0125, 0.05, 0.2] and series[0]["yerr"] == [0.001] * 3
    assert series[1]["y"] == pytest.approx([0.70125 + 0.06, 0.705 + 0.06, 0.72 + 0.06])
    path, drawn = plot(s, "rate", "phi_j", tmp_path / "f.png", by="alpha")
    assert drawn == series
    import matplotlib.image

    img = matplotlib.image.imread(path)
    assert img.shape[0] > 300 and np.std(img[..., :3]) > 0.05  # a drawn figure, not a blank canvas
    cat = plot_series(s, "point", "phi_j", by="alpha")
    assert sum(len(x["x"]) for x in cat) == 7 and "flat floor" in cat[0]["x"]
    for p in s["points"]:  # a metric undefined for a whole group (S of spheres) draws no line for it
        p["phi_j"] = None if p["alpha"] == 2 else p["phi_j"]
    assert [x["label"] for x in plot_series(s, "rate", "phi_j", by="alpha")] == ["alpha 1.4"]
    for p in s["points"]:
        p["phi_j"] = None
    with pytest.raises(DimervizError, match="phi_j is undefined at every finished point"):
        plot_series(s, "rate", "phi_j", by="alpha")


def test_the_fall_height_is_read_from_each_runs_record_and_paired_like_a_metric(tmp_path):
    from conftest import lattice_dimers

    from dimerviz.analysis import analyze
    from dimerviz.study_summary import differences, fall_height, load_summary

    assert fall_height({"onto_floor": 40.0, "onto_pile": 16.0, "pile_top": 24.0}) == 28.0
    assert fall_height({"onto_floor": 40.0, "onto_pile": 40.0, "pile_top": 24.0}) == 40.0  # a rising region
    assert fall_height(None) is None
    spec = StudySpec(alphas=(2.0,), seeds=2, n=200, box=6.0, presets=("soft",),
                     variants=[{"name": "drop 2x", "insert_lo": 60.0, "insert_hi": 80.0}])  # fmt: skip
    (tmp_path / "study.json").write_text(json.dumps({**spec.to_dict(), "provenance": {}}))
    template = analyze(lattice_dimers(alpha=2.0, n_side=5), floor_cut=3.0, top_cut=3.0).to_dict()
    pile = {1: 20.0, 2: 22.0}  # the pile's top above the floor, by seed
    for r in spec.runs():
        top = 80.0 if r.variant else 40.0
        drop = {"onto_floor": top, "onto_pile": top - pile[r.seed], "pile_top": pile[r.seed]}
        run = {"steps": 1000, "settled": True, "pour_wall_seconds": 1.0, "analysis_seconds": 0.1}
        if r.seed == 1:  # an older run: the drop height only in its run.json, not in analysis.json
            _fake_run(tmp_path / "runs" / r.name, r, {**template, "run": run})
            (tmp_path / "runs" / r.name / "run.json").write_text(json.dumps({"drop_height": drop}))
        else:
            _fake_run(tmp_path / "runs" / r.name, r, {**template, "run": {**run, "drop_height": drop}})
    base, arm = load_summary(tmp_path)["points"]
    assert base["fall_height"] == pytest.approx(29.5)  # seeds 1 and 2: (40 + 20) / 2 and (40 + 18) / 2
    assert arm["fall_height"] == pytest.approx(69.5) and arm["fall_height_se"] == pytest.approx(0.5)
    (p,) = differences(tmp_path, ["fall_height"])["points"]
    assert p["d_fall_height"] == pytest.approx(40.0) and p["d_fall_height_se"] == pytest.approx(0.0)


def test_named_points_plot_against_the_field_their_candidate_varies():
    def pt(name, variant, gamma_n, insert_lo, S):
        return {"point": name, "variant": variant, "gamma_n": gamma_n, "insert_lo": insert_lo, "preset": "default",
                "alpha": 2.0, "n_seeds": 8, "S": S, "S_se": 0.003}  # fmt: skip

    s = {"columns": ["point", "variant", "gamma_n", "insert_lo", "preset", "alpha"],
         "points": [pt("", None, 50.0, 30.0, -0.173), pt("gamma_n x0.5", "gamma_n x0.5", 25.0, 30.0, -0.164),
                    pt("drop 2x", "drop 2x", 50.0, 60.0, -0.161)]}  # fmt: skip
    (line,) = plot_series(s, "gamma_n", "S", points=["base", "gamma_n x0.5"])  # the drop arm is left out
    assert line["x"] == [25.0, 50.0] and line["y"] == [-0.164, -0.173] and line["yerr"] == [0.003, 0.003]
    (line,) = plot_series(s, "insert_lo", "S", points=["drop 2x", "base"])  # one line, not one per gamma_n
    assert line["x"] == [30.0, 60.0] and line["y"] == [-0.173, -0.161]
    assert len(plot_series(s, "gamma_n", "S")[0]["x"]) == 1  # without names: the base alone is on no grid axis
    with pytest.raises(DimervizError, match="point drop 3x not in this study; choose from base, gamma_n x0.5, drop 2x"):
        plot_series(s, "insert_lo", "S", points=["base", "drop 3x"])
    # paired changes along the field: the base is drawn at 0 +- 0 where it is named
    zero = {**s["points"][0], "d_S": 0.0, "d_S_se": 0.0}
    d = {"columns": s["columns"], "baseline": "(the base)", "base_points": [zero],
         "points": [{**p, "d_S": p["S"] + 0.173, "d_S_se": 0.004} for p in s["points"][1:]]}  # fmt: skip
    (line,) = plot_series(d, "gamma_n", "d_S", points=["gamma_n x0.5", "base"])
    assert line["x"] == [25.0, 50.0] and line["y"] == pytest.approx([0.009, 0.0]) and line["yerr"] == [0.004, 0.0]
    assert len(plot_series(d, "point", "d_S")[0]["x"]) == 2  # unnamed, the base is the zero line only


def test_a_candidate_studys_report_draws_each_scalar_against_the_point_and_a_cos_panel_per_alpha(tmp_path):
    import warnings

    import matplotlib.image
    from conftest import lattice_dimers

    from dimerviz.analysis import analyze
    from dimerviz.report import study_figures
    from dimerviz.study_summary import load_summary

    arms = [{"name": f"arm {k}", "gamma_n": 10.0 * k} for k in range(1, 12)]  # 12 points at 2 alphas
    spec = StudySpec(alphas=(1.4, 2.0), seeds=1, n=200, box=6.0, presets=("soft",), variants=arms)
    (tmp_path / "study.json").write_text(json.dumps({**spec.to_dict(), "provenance": {}}))
    made = {a: analyze(lattice_dimers(alpha=a, n_side=5), floor_cut=3.0, top_cut=3.0).to_dict() for a in (1.4, 2.0)}
    run = {"steps": 1000, "settled": True, "pour_wall_seconds": 1.0, "analysis_seconds": 0.1}
    for r in spec.runs():
        _fake_run(tmp_path / "runs" / r.name, r, {**made[r.alpha], "run": run})
    summary = load_summary(tmp_path)
    assert len(summary["points"]) == 24
    with warnings.catch_warnings():  # 24 groups' legends once overflowed the figure ("tight layout not applied")
        warnings.simplefilter("error")
        paths = {p.name: p for p in study_figures(summary, tmp_path / "figures")}
    one = matplotlib.image.imread(paths["chi.png"])  # one panel: chi against the 12 points
    cos = matplotlib.image.imread(paths["P_cos_theta.png"])
    assert cos.shape[1] > 1.5 * one.shape[1]  # a panel per alpha, side by side
    assert np.std(cos[..., :3]) > 0.05


def test_the_axis_is_logarithmic_where_it_spans_a_decade(tmp_path, monkeypatch):
    from dimerviz import panels

    seen = {}
    real = panels.save_png_figure

    def spy(fig, path):
        seen["xscale"] = fig.axes[0].get_xscale()
        seen["lines"] = len(fig.axes[0].containers)
        return real(fig, path)

    monkeypatch.setattr(panels, "save_png_figure", spy)
    plot(_summary(), "rate", "phi_j", tmp_path / "f.png", by="alpha")
    assert seen == {"xscale": "log", "lines": 2}
    plot(_summary(), "alpha", "phi_j", tmp_path / "g.png")
    assert seen["xscale"] == "linear" and not math.isnan(seen["lines"])


def test_named_points_are_drawn_in_the_study_order_whichever_line_holds_them(tmp_path, monkeypatch):
    from dimerviz import panels

    seen = {}
    real = panels.save_png_figure

    def spy(fig, path):
        seen["ticks"] = [t.get_text() for t in fig.axes[0].get_xticklabels()]
        return real(fig, path)

    monkeypatch.setattr(panels, "save_png_figure", spy)
    pts = [_point(name, a, 0.2, 0.7, 0.001) for a in (1.4, 1.0) for name in ("", "flat", "batch")
           if not (a == 1.0 and name == "flat")]  # fmt: skip  # spheres lack the middle point
    summary = {"columns": ["point", "variant", "rate", "preset", "alpha"], "points": pts[3:] + pts[:3]}
    plot(summary, "point", "phi_j", tmp_path / "f.png", by="alpha")  # the line of alpha 1 is drawn first
    assert seen["ticks"] == ["base", "batch", "flat"]  # the summary's order (its first point holds alpha 1)
    summary["points"] = pts
    plot(summary, "point", "phi_j", tmp_path / "f.png", by="alpha")
    assert seen["ticks"] == ["base", "flat", "batch"]


def test_seed_order_pours_every_point_at_a_seed_before_the_next_seed_and_changes_no_run():
    kw = dict(**BASE, variants=[{"name": "flat", "floor": "flat"}])
    by_point, by_seed = StudySpec(**kw).runs(), StudySpec(**kw, order="seed").runs()
    assert sorted(r.name for r in by_point) == sorted(r.name for r in by_seed)
    assert [(r.seed, r.variant) for r in by_seed[:4]] == [(1, None), (1, None), (1, "flat"), (1, "flat")]
    assert [(r.seed, r.variant) for r in by_point[:4]] == [(1, None), (1, None), (2, None), (2, None)]
    with pytest.raises(DimervizError, match="order = 'random'; valid: point"):
        StudySpec(**kw, order="random")


def test_the_plan_says_which_runs_a_live_pour_holds(tmp_path):
    import os

    from dimerbase.processes import DirectoryLock

    spec = StudySpec(**BASE)
    r0 = spec.runs()[0]
    _fake_run(tmp_path / "runs" / r0.name, r0)
    with DirectoryLock(tmp_path / "runs" / r0.name, "run directory"):
        status = {r["name"]: r["status"] for r in plan(spec, tmp_path)["runs"]}
    assert status[r0.name] == f"running (pid {os.getpid()})"
    assert {r["name"]: r["status"] for r in plan(spec, tmp_path)["runs"]}[r0.name] == "unfinished (restarts)"


def test_the_study_commands_print_what_they_say(tmp_path):
    (tmp_path / "s").mkdir()
    (tmp_path / "s" / "summary.json").write_text(json.dumps(_summary()))
    r = cli("study", "table", tmp_path / "s", "--metric", "phi_j", "--by", "alpha")
    assert r.returncode == 0 and r.stdout.splitlines()[0].startswith("| variant | rate | floor | seeds | phi_j (alpha")
    r = cli("study", "table", tmp_path / "s", "--metric", "phi_j", "--format", "csv")
    assert r.returncode == 0 and r.stdout.splitlines()[1].startswith("-,0.2,wall-hertz,1.4,3,")
    r = cli("study", "plot", tmp_path / "s", "--x", "rate", "--y", "phi_j", "--by", "alpha", "-o", tmp_path / "f.png")
    assert r.returncode == 0 and "2 line(s), 6 points" in r.stdout and (tmp_path / "f.png").exists()
    r = cli("study", "plot", tmp_path / "s", "--x", "speed", "--y", "phi_j", "-o", tmp_path / "g.png")
    assert r.returncode == 1 and r.stderr.startswith("Error: column speed not in this study; choose from point")
    f = tmp_path / "grid.toml"
    f.write_text('alphas = [1.4]\nseeds = [2]\nn = 200\nbox = 6.0\npresets = ["soft"]\n[grid]\nrate = [0.2, 0.1]\n')
    r = cli("study", "--config", f, "--out", tmp_path / "out", "--dry-run")
    assert r.returncode == 0 and not (tmp_path / "out").exists()
    assert r.stderr.startswith("study: 2 runs, 0 done, 2 to run (about")
    assert [ln.split()[:2] for ln in r.stdout.splitlines()] == [["preset-soft_a1.4_s2", "new"],
                                                             ["rate-0.1_preset-soft_a1.4_s2", "new"]]  # fmt: skip


def test_summary_csv_writes_names_bare_and_numbers_to_the_last_digit():
    from dimerviz.study_summary import summary_csv

    s = _summary()
    lines = summary_csv(s).splitlines()
    assert lines[0].startswith("point,variant,rate,floor,preset,alpha,n_seeds,")
    row = dict(zip(lines[0].split(","), lines[1].split(",")))
    assert row["point"] == "rate=0.2" and row["floor"] == "wall-hertz" and row["preset"] == "default"
    assert float(row["phi_j"]) == s["points"][0]["phi_j"] and row["variant"] == ""


def test_differences_pair_each_point_with_the_base_seed_by_seed_and_plot_as_changes(tmp_path):
    from conftest import lattice_dimers

    from dimerviz.analysis import analyze
    from dimerviz.study_summary import differences

    spec = StudySpec(alphas=(2.0,), seeds=3, n=200, box=6.0, presets=("soft",),
                     variants=[{"name": "drop 2x", "insert_lo": 60.0, "insert_hi": 80.0}])  # fmt: skip
    (tmp_path / "study.json").write_text(json.dumps({**spec.to_dict(), "provenance": {}}))
    template = analyze(lattice_dimers(alpha=2.0, n_side=5), floor_cut=3.0, top_cut=3.0).to_dict()
    S = {(None, 1): -0.18, (None, 2): -0.17, (None, 3): -0.19, ("drop 2x", 1): -0.16, ("drop 2x", 2): -0.16}
    for r in spec.runs():  # the arm's seed 3 has not finished: it pairs with nothing
        run = {"steps": 1000, "settled": True, "pour_wall_seconds": 1.0, "analysis_seconds": 0.1}
        key = (r.variant, r.seed)
        _fake_run(tmp_path / "runs" / r.name, r, {**template, "S": S[key], "run": run} if key in S else None)
    d = differences(tmp_path, ["S"])
    assert d["baseline"] == "(the base)" and [p["point"] for p in d["points"]] == ["drop 2x"]
    (p,) = d["points"]
    # seeds 1 and 2: differences 0.02 and 0.01, mean 0.015, s.d. 0.01 / sqrt(2), s.e. that / sqrt(2)
    assert p["n_seeds"] == 2 and math.isclose(p["d_S"], 0.015) and math.isclose(p["d_S_se"], 0.005)
    assert table(d, metrics=["d_S"]).splitlines()[2] == "| drop 2x | 2 | 0.0150 ± 0.0050 |"
    r = cli("study", "plot", tmp_path, "--x", "point", "--y", "S", "--diff", "-o", tmp_path / "d.png")
    assert r.returncode == 0 and "d_S against point: 1 line(s), 1 points" in r.stdout and (tmp_path / "d.png").exists()
    series = plot_series(d, "point", "d_S")
    assert series[0]["x"] == ["drop 2x"] and np.allclose(series[0]["y"], [0.015])
    assert np.allclose(series[0]["yerr"], [0.005])
