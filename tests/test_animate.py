"""dimerviz animate: a trajectory becomes a film whose frames show the pile growing."""

import json
import subprocess
import sys

import numpy as np
import pytest

from dimerbase.errors import DimervizError
from dimerviz.animate import animate, frame_particles


def _run_with_trajectory(d, n_side=4, frames=4, alpha=1.5):
    """A run directory whose traj.dump drops a lattice of dimers layer by layer (frame j: j layers),
    as ``dimerviz pour --traj-every`` writes it (id mol type x y z, %.17g); dimers cross the x edge."""
    rng = np.random.default_rng(0)
    g = np.stack(np.meshgrid(*[np.arange(n_side)] * 3, indexing="ij"), -1).reshape(-1, 3) * 2.0 + [0.1, 1, 1]
    u = rng.normal(size=g.shape)
    u /= np.linalg.norm(u, axis=1, keepdims=True)
    h = (alpha - 1) / 2
    sph = np.stack([g - h * u, g + h * u], 1)
    L = 2.0 * n_side
    d.mkdir()
    (d / "params.json").write_text(json.dumps({"alpha": alpha, "n": len(g)}))
    (d / "run.json").write_text(json.dumps({"resolved": {"dt": 0.002}, "slab": [10.0, 12.0]}))
    with open(d / "traj.dump", "w") as f:
        for j in range(1, frames + 1):
            keep = np.flatnonzero(g[:, 2] <= 1 + 2.0 * (j - 1))
            f.write(f"ITEM: TIMESTEP\n{500 * j}\nITEM: NUMBER OF ATOMS\n{2 * len(keep)}\nITEM: BOX BOUNDS pp pp ff\n")
            f.write(f"0 {L:.17g}\n0 {L:.17g}\n-1 12\nITEM: ATOMS id mol type x y z\n")
            for i in keep:
                for k in range(2):
                    x, y, z = sph[i, k]
                    f.write(f"{2 * i + k + 1} {i + 1} 1 {x % L:.17g} {y:.17g} {z:.17g}\n")
    return sph, u


def test_frames_regroup_whole_dimers_across_the_boundary(tmp_path):
    from dimerviz.readers import read_dump_frames

    sph, u = _run_with_trajectory(tmp_path / "run")
    fr = read_dump_frames(tmp_path / "run" / "traj.dump")[-1]
    got, axes = frame_particles(fr, 1.5)
    assert got.shape == sph.shape
    np.testing.assert_allclose(np.linalg.norm(got[:, 1] - got[:, 0], axis=1), 0.5, atol=1e-12)  # never split
    np.testing.assert_allclose(axes, u, atol=1e-12)


@pytest.mark.parametrize("suffix", [".gif", ".mp4"])
def test_the_film_has_a_frame_per_trajectory_frame_and_shows_the_pile_grow(tmp_path, suffix):
    import imageio.v3 as iio

    _run_with_trajectory(tmp_path / "run")
    out = tmp_path / f"pour{suffix}"
    r = animate(tmp_path / "run", out, size=(160, 160), fps=5, progress=False)
    assert r["frames"] == 4 and r["max_particles"] == 64 and out.stat().st_size == r["bytes"] > 0
    film = iio.imread(out, index=None)
    assert film.shape[:3] == (4, 160, 160)
    ink = [(np.asarray(f[..., :3], float).mean(axis=2) < 200).sum() for f in film]  # coloured pixels
    assert ink[0] < ink[1] < ink[2] < ink[3]  # each frame adds a layer
    assert not list(tmp_path.glob("*.tmp*"))  # written atomically


def test_bad_input_is_named(tmp_path):
    _run_with_trajectory(tmp_path / "run")
    (tmp_path / "empty").mkdir()
    with pytest.raises(DimervizError, match="no traj.dump; pour with --traj-every"):
        animate(tmp_path / "empty", tmp_path / "x.mp4")
    with pytest.raises(DimervizError, match=r"suffix must be one of \.mp4, \.webm, \.gif"):
        animate(tmp_path / "run", tmp_path / "x.avi")
    with pytest.raises(DimervizError, match="multiples of 16"):
        animate(tmp_path / "run", tmp_path / "x.mp4", size=(100, 100))
    r = subprocess.run([sys.executable, "-m", "dimerviz.cli", "animate", str(tmp_path / "run"), "-o",
                        str(tmp_path / "p.gif"), "--size", "96x96", "--color-by", "angle_to_gravity"],
                       capture_output=True, text=True)  # fmt: skip
    assert r.returncode == 0 and "4 frames of up to 64 particles" in r.stdout, r.stderr
    assert "animate: 4/4 frame" in r.stderr and "\r" not in r.stderr  # plain progress lines in a pipe


def test_the_settled_packing_closes_the_film(tmp_path):
    _run_with_trajectory(tmp_path / "run")
    text = (tmp_path / "run" / "traj.dump").read_text()
    last = text[text.rindex("ITEM: TIMESTEP") :].replace("ITEM: TIMESTEP\n2000\n", "ITEM: TIMESTEP\n2400\n")
    (tmp_path / "run" / "final.dump").write_text(last)
    assert animate(tmp_path / "run", tmp_path / "a.gif", size=(96, 96), progress=False)["frames"] == 5
    (tmp_path / "run" / "final.dump").write_text(last.replace("TIMESTEP\n2400\n", "TIMESTEP\n2000\n"))
    assert animate(tmp_path / "run", tmp_path / "b.gif", size=(96, 96), progress=False)["frames"] == 4


def test_each_frame_carries_its_own_caption(tmp_path):
    # the caption strip (the image's top rows) changes with every frame's step: a caption set after
    # the frame was rendered showed the previous frame's step (the first two frames read alike)
    import imageio.v3 as iio

    _run_with_trajectory(tmp_path / "run")
    out = tmp_path / "pour.mp4"
    animate(tmp_path / "run", out, size=(320, 320), fps=5, progress=False, anti_aliasing="none")
    film = np.asarray(iio.imread(out, index=None), float)
    strips = film[:, :24, :, :3]
    for a, b in zip(strips[:-1], strips[1:]):
        assert np.abs(a - b).mean() > 0.5


def test_the_timestep_comes_from_the_run_or_its_deck(tmp_path):
    from dimerviz.readers.run import run_timestep

    _run_with_trajectory(tmp_path / "run")
    assert run_timestep(tmp_path / "run") == 0.002  # run.json
    (tmp_path / "run" / "run.json").unlink()
    assert run_timestep(tmp_path / "run") is None  # neither run.json nor a deck: not known
    (tmp_path / "run" / "in.pour").write_text("variable        alpha index 1.5\nvariable        dt index 0.003\n")
    assert run_timestep(tmp_path / "run") == 0.003  # an unfinished soft pour's deck


def test_a_sphere_pour_is_seen_while_it_falls(tmp_path):
    # a sphere pour numbers its spheres' molecules only at the end (final.dump): in traj.dump they are
    # molecule 0, and were taken for the floor (the film and the slider showed an empty box)
    from dimerviz.readers import read_dump_frames

    d = tmp_path / "traj.dump"
    g = np.stack(np.meshgrid(np.arange(4), np.arange(2), np.arange(5), indexing="ij"), -1).reshape(-1, 3)
    pts = g * [1.5, 3.0, 5.0] + [0.3, 0.7, 5.0] + np.random.default_rng(1).uniform(-0.1, 0.1, (40, 3))
    with open(d, "w") as f:
        f.write("ITEM: TIMESTEP\n3000\nITEM: NUMBER OF ATOMS\n40\nITEM: BOX BOUNDS pp pp fm\n0 6\n0 6\n-1 41\n")
        f.write("ITEM: ATOMS id mol type x y z\n")
        f.writelines(f"{i + 1} 0 1 {x:.17g} {y:.17g} {z:.17g}\n" for i, (x, y, z) in enumerate(pts))
    sph, axes = frame_particles(read_dump_frames(d)[0], 1.0)
    assert sph.shape == (40, 1, 3) and np.isnan(axes).all()
    np.testing.assert_allclose(np.sort(sph[:, 0, 2]), np.sort(pts[:, 2]))
