"""One floor rule for every format (issue 32.2): a run directory's wall, any file's lowest sphere, --floor-z."""

import json

import numpy as np
import pytest
from conftest import cli, lattice_dimers

from dimerbase.errors import DimervizError
from dimerviz.analysis import analyze
from dimerviz.exchange import write_dump, write_gsd
from dimerviz.readers import read_packing


def _formats(tmp_path, p, zlo):
    """The packing ``p`` as a dump, a data file, a CSV table and a GSD file, the files' boxes from ``zlo``."""
    dump = write_dump(p, tmp_path / "p.dump")
    lines = dump.read_text().splitlines()
    lines[7] = f"{zlo!r} {lines[7].split()[1]}"  # the box's lower z bound, where another tool put it
    dump.write_text("\n".join(lines) + "\n")
    sp, body = p.sphere_positions.tolist(), np.repeat(p.body_id, 2).tolist()
    L = [float(v) for v in p.box]
    n = len(sp)
    data = tmp_path / "p.data"
    data.write_text(
        f"LAMMPS data file\n\n{n} atoms\n1 atom types\n\n0 {L[0]!r} xlo xhi\n0 {L[1]!r} ylo yhi\n"
        f"{zlo!r} {max(z for _, _, z in sp) + 2!r} zlo zhi\n\nAtoms # hybrid sphere molecular\n\n"
        + "".join(f"{i + 1} 1 {x!r} {y!r} {z!r} 1 1 {b}\n" for i, ((x, y, z), b) in enumerate(zip(sp, body)))
    )
    table = tmp_path / "p.csv"
    table.write_text("body,x,y,z\n" + "".join(f"{b},{x!r},{y!r},{z!r}\n" for (x, y, z), b in zip(sp, body)))
    q = read_packing(dump)
    gsd = write_gsd(q, analyze(q, floor_cut=2.0, top_cut=2.0), tmp_path / "p.gsd")
    return {"dump": (dump, {}), "data": (data, {}), "table": (table, {"box": tuple(L)}), "gsd": (gsd, {})}


@pytest.mark.parametrize("shift", [-3.0, 1e6])
def test_the_same_packing_in_every_format_has_the_same_floor_bulk_and_numbers(tmp_path, shift):
    p = lattice_dimers(alpha=1.4, n_side=5)
    p = p.replace(spheres=p.spheres + [0, 0, shift])  # the box's lower bound below, or far above, z = 0
    results = {}
    for kind, (f, kw) in _formats(tmp_path, p, zlo=shift - 3.0).items():
        q = read_packing(f, **kw)
        res = analyze(q, floor_cut=2.0, top_cut=2.0)
        results[kind] = (q.floor_z, int(res.n_bulk), res.phi_j, res.z, res.nematic.S)
    floor = p.sphere_positions[:, 2].min() - 0.5
    assert all(r[0] == pytest.approx(floor, abs=1e-9) for r in results.values()), results
    assert len({r[1:] for r in results.values()}) == 1, results  # one bulk, one set of numbers
    assert 0 < results["dump"][1] < p.n


def test_a_run_directory_stands_on_its_wall_and_floor_z_overrides_any_rule(poured, tmp_path):
    run, _, _ = poured
    p = read_packing(run)
    assert p.floor_z == 0.0 and p.floor_rule == "the pour's wall"
    r = cli("analyze", str(run), "--floor-cut", "1.5", "--top-cut", "2", "--json", str(tmp_path / "a.json"))
    assert r.returncode == 0 and "floor  z = 0 d (the pour's wall)" in r.stdout
    d = json.loads((tmp_path / "a.json").read_text())["inputs"]
    assert d["floor_z"] == 0.0 and d["floor_rule"] == "the pour's wall"
    q = read_packing(run, floor_z=-0.5)
    assert q.floor_z == -0.5 and q.floor_rule == "--floor-z"
    with pytest.raises(DimervizError, match="--floor-z 50: above the lowest sphere's centre"):
        read_packing(run, floor_z=50.0)


@pytest.mark.parametrize("flag, value", [("--floor-cut", "nan"), ("--top-cut", "inf"), ("--floor-cut", "-1")])
def test_cuts_that_are_no_distances_are_refused_clearly(tmp_path, flag, value):
    write_dump(lattice_dimers(n_side=6), tmp_path / "p.dump")
    r = cli("analyze", str(tmp_path / "p.dump"), flag, value)
    assert r.returncode == 1 and "must be finite distances >= 0 in d" in r.stderr and "Traceback" not in r.stderr


def test_a_run_directorys_timestep_is_a_frame_of_its_trajectory(tmp_path):
    import sim

    run = tmp_path / "run"
    sim.pour(sim.PourParams(alpha=1.4, n=150, box=6.0, preset="soft", traj_every=5000, max_steps=40000), run,
             progress=False)  # fmt: skip
    from dimerviz.readers import dump_headers

    steps = sorted({h[0] for h in dump_headers(run / "traj.dump")})  # the last step may be written twice
    steps = steps[:-1]
    cuts = ("--floor-cut", "1.5", "--top-cut", "2")
    r = cli("analyze", str(run), "--timestep", str(steps[-2]), *cuts)
    assert r.returncode == 0 and f"frame {steps[-2]} of the pour's trajectory" in r.stderr, r.stderr
    final = cli("analyze", str(run), *cuts)
    assert final.stdout != r.stdout  # another packing was read
    r = cli("analyze", str(run), "--timestep", "7")
    assert r.returncode == 1 and "no frame" in r.stderr.lower() or "timestep 7" in r.stderr


def test_a_pours_replay_analyses_every_frame_as_the_final_packing_is(tmp_path):
    import sim
    from dimerviz.replay import replay

    run = tmp_path / "run"
    sim.pour(sim.PourParams(alpha=1.4, n=150, box=6.0, preset="soft", traj_every=5000, max_steps=40000), run,
             progress=False)  # fmt: skip
    rep = replay(run, every=1, floor_cut=1.5, top_cut=2.0)
    frames = rep["frames"]
    frames = rep["frames"]
    steps = [f["step"] for f in frames]
    assert steps == sorted(steps) and steps[0] == 0 and rep["dt"] == 0.003
    last = frames[-1]
    ref = analyze(read_packing(run, timestep=last["step"]), floor_cut=1.5, top_cut=2.0)
    assert last["phi_j"] == ref.phi_j and last["z"] == ref.z and last["S"] == ref.nematic.S
    assert last["n_particles"] == 150 and 0 < last["ke_per_particle"] < frames[len(frames) // 2]["ke_per_particle"]
    assert np.isfinite(last["bulk_ke_per_particle"]) and len(last["contacts_digest"]) == 40
    assert frames[0]["n_particles"] == 0 or np.isnan(frames[0]["phi_j"])  # the first frames: no bulk yet
    assert json.dumps(replay(run, every=2, floor_cut=1.5, top_cut=2.0)["frames"]) == json.dumps(
        frames[::2]
    )  # every k-th frame (NaN as NaN)
