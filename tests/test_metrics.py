"""Each metric is declared once, on the PackingAnalysis field that holds it; every output takes it
from there (analysis.json, the study's columns, the CLI's rows, the report's table, the meshes' arrays
and the viewer's menu). Built on a lattice packing: no LAMMPS."""

import dataclasses
import json

import numpy as np
import pytest

from dimerviz import analysis, study_spec
from dimerviz.analysis import KINDS, Metric, PackingAnalysis, analyze, metrics, particle_fields
from dimerviz.packing import Packing


@pytest.fixture(scope="module")
def touching():
    """Dimers of alpha 1.5 along x on a simple cubic grid whose spheres touch along x and z:
    every particle has neighbours, so no metric is NaN for want of contacts."""
    nx, ny, nz = 4, 4, 12
    g = np.stack(np.meshgrid(np.arange(nx), np.arange(ny), np.arange(nz), indexing="ij"), -1).reshape(-1, 3)
    c = g * [1.5, 1.0, 1.0] + [0.75, 0.5, 0.5]
    c = c + np.random.default_rng(3).uniform(-1e-3, 1e-3, c.shape)  # off the lattice, still touching
    u = np.array([1.0, 0, 0])
    s = np.stack([c - 0.25 * u, c + 0.25 * u], 1)
    p = Packing(spheres=s, alpha=1.5, box=[1.5 * nx, 1.0 * ny], body_id=np.arange(len(c)))
    return p, analyze(p, 2.0, 2.0, degrees=(4, 6, 8))


def test_every_metric_has_a_kind_a_label_a_definition_and_one_key_per_kind():
    docs = open("docs/metrics.md").read()
    for kind in KINDS:
        ms = metrics((4, 6, 8), kind)
        keys = [m.key for m in ms]
        assert len(keys) == len(set(keys)), f"a {kind} key declared twice: {keys}"
        for m in ms:
            assert m.label and m.kind == kind
            assert f"## {m.docs} (" in docs, f"{m.key}: no section {m.docs!r} in docs/metrics.md"
    with pytest.raises(ValueError, match="scalar, particle, curve"):
        Metric("x", "tensor", "x", "", lambda r: 0, "Contacts")
    with pytest.raises(ValueError, match="not one of"):
        metrics((4, 6), "tensor")


def test_declarations_live_on_the_fields_that_hold_them():
    declared = {f.name: f.metadata for f in dataclasses.fields(PackingAnalysis) if f.metadata}
    # every result field but the bookkeeping (alpha, counts, cuts, timings, source) declares something
    assert {"phi_j", "z", "z_c", "nematic", "bond_order", "radial", "bond_angles", "bulk"} <= set(declared)
    assert [m.key for m in declared["nematic"]["metrics"]] == ["S", "chi"]
    # per-degree metrics follow the degrees asked for
    assert [m.key for m in metrics((6, 4), "scalar") if m.key.startswith("Q")] == ["Q4", "Q6"]
    assert "q8bar" in [m.key for m in metrics((4, 8), "particle")]


def test_every_output_is_derived_from_the_declarations(touching):
    p, res = touching
    d = res.to_dict()
    for m in metrics((4, 6, 8), "scalar") + metrics((4, 6, 8), "curve"):
        assert m.key in d, m.key
    json.dumps(d, allow_nan=False)  # strict JSON: NaN written as null
    assert d["phi_j"] == pytest.approx(res.phi_j) and d["z"] == res.z and d["Q8"] == res.bond_order[8].order
    assert d["g_r"]["value"][:3] == [None if not np.isfinite(x) else x for x in res.radial.g[:3]]
    # the fields of the meshes and dumps: the body id, then every declared per-particle array, (N,)
    f = particle_fields(p, res)
    assert list(f) == ["body_id"] + [m.key for m in metrics((4, 6, 8), "particle")]
    assert all(np.shape(v) == (p.n,) for v in f.values())
    assert np.array_equal(f["z"], res.contacts.particle_z) and np.array_equal(
        f["q8bar"], res.bond_order[8].particle_qbar_tilde
    )
    # the study's columns are the scalars, the viewer's menu the per-particle fields marked for it
    assert study_spec.SCALARS == [m.key for m in metrics((4, 6))]
    assert set(analysis.PARTICLE_FIELDS) <= set(f) and "body_id" not in analysis.PARTICLE_FIELDS
    assert analysis.PARTICLE_FIELDS["angle_to_gravity"] == "angle to gravity / deg"


def test_the_cli_rows_and_the_report_table_take_labels_and_formats_from_the_declarations(touching):
    from dimerviz.report import summary_table

    p, res = touching
    row = {m.key: m.value(res) for m in metrics((4, 6))}
    html = summary_table({"points": [{"preset": "x", "alpha": 1.5, "n_seeds": 1, **row}]})
    shown = [m for m in metrics((4, 6)) if m.table]
    for m in shown:
        assert f"<th>{m.label}</th>" in html
    assert html.count("<th>") == 4 + len(shown)  # point, preset, alpha, seeds
    assert f"{res.phi_j:.4f}" in html and "<th>Q4</th>" not in html  # table=False metrics stay out
