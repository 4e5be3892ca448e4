import os
import subprocess
import sys
import tempfile
import time

import numpy as np
import pytest

os.environ.setdefault("MPLBACKEND", "Agg")
os.environ.setdefault("PYVISTA_OFF_SCREEN", "true")


def pytest_collection_modifyitems(items):
    """Tests on the shared real pour need LAMMPS: mark them, so ``-m "not lammps"`` runs without it."""
    for item in items:
        if "poured" in getattr(item, "fixturenames", ()):
            item.add_marker(pytest.mark.lammps)


# The tests' pours (tiny, capped) must not enter the user's record of this machine's step cost
# (sim.driver.record_step_cost, read by `dimerviz study --dry-run`): every test, and every process a
# test starts, keeps its cache in a folder of its own.
os.environ["XDG_CACHE_HOME"] = tempfile.mkdtemp(prefix="dimerviz-test-cache-")


@pytest.fixture(scope="session")
def poured(tmp_path_factory):
    """A real small soft pour at alpha 1.4 (about 150 dimers), shared by the tests.

    The paper protocol with a rough floor, so that export, render and viewer tests see floor spheres.
    """
    import sim

    # Under pytest-xdist (`make test` runs two workers) the workers share one pour: the first to
    # take the run directory's lock pours, the other waits for it and reuses the finished run.
    root = tmp_path_factory.getbasetemp()
    out = (root.parent if os.environ.get("PYTEST_XDIST_WORKER") else root) / "shared-pour" / "a1.4-s1"
    params = sim.PourParams(alpha=1.4, n=150, box=6.0, seed=1, preset="soft", floor="rough")
    deadline = time.time() + 900
    while True:
        try:
            meta = sim.pour(params, out, progress=False)
            break
        except sim.PourInputError as e:
            if "in use" not in str(e) or time.time() > deadline:
                raise
            time.sleep(1)
    meta.pop("reused", None)
    return out, params, meta


# ---------------------------------------------------------------- helpers the test files share
def lattice_dimers(alpha=1.5, n_side=4, seed=0, excess=0.0, body_step=7):
    """Dimers of aspect ratio ``alpha`` (1: spheres) with random orientations on a cubic lattice of
    spacing 3 d (none touch), centres moved off the lattice so that coordinates carry many digits;
    sphere separations l (1 + excess), as a rigid-body integrator's rounding leaves them. Body ids
    are multiples of ``body_step`` (not 1..N, so that no reader may assume they are)."""
    from dimerviz.packing import Packing

    rng = np.random.default_rng(seed)
    g = np.stack(np.meshgrid(*[np.arange(n_side)] * 3, indexing="ij"), -1).reshape(-1, 3) * 3.0 + 1.7
    c = g + rng.uniform(-0.2, 0.2, g.shape)
    u = rng.normal(size=g.shape)
    u /= np.linalg.norm(u, axis=1, keepdims=True)
    h = (alpha - 1) / 2 * (1 + excess)
    s = np.stack([c - h * u, c + h * u], 1) if alpha > 1 else c[:, None, :]
    return Packing(spheres=s, alpha=alpha, box=[3.0 * n_side] * 2, body_id=np.arange(1, len(c) + 1) * body_step)


def write_dump(path, p, cols=("id", "mol", "type", "x", "y", "z"), fmt="%.17g", frames=((100, 0.0),), opener=open):
    pos = p.sphere_positions
    n = len(pos)
    body = np.repeat(p.body_id, p.spheres_per_particle)
    with opener(path, "wt") as f:
        for ts, dz in frames:
            f.write(f"ITEM: TIMESTEP\n{ts}\nITEM: NUMBER OF ATOMS\n{n}\nITEM: BOX BOUNDS pp pp ff\n")
            f.write(f"0 {float(p.box[0])!r}\n0 {float(p.box[1])!r}\n-1 40\nITEM: ATOMS {' '.join(cols)}\n")
            for k in range(n):
                x, y, z = pos[k] + [0, 0, dz]
                vals = {
                    "id": k + 1,
                    "mol": body[k],
                    "type": 1,
                    "x": x,
                    "y": y,
                    "z": z,
                    "xs": x / p.box[0],
                    "ys": y / p.box[1],
                    "zs": (z + 1) / 41,
                    "xu": x + 2 * p.box[0],
                    "yu": y - p.box[1],
                    "zu": z,
                    "ix": 0,
                    "iy": 0,
                    "iz": 0,
                    "radius": 0.5,
                }
                f.write(
                    " ".join(str(vals[c]) if isinstance(vals[c], (int, np.integer)) else fmt % vals[c] for c in cols)
                    + "\n"
                )


def cli(*args, timeout=120, **kw):
    """``python -m dimerviz.cli ARGS`` in a new process: (returncode, stdout, stderr) in a CompletedProcess."""
    return subprocess.run(
        [sys.executable, "-m", "dimerviz.cli", *map(str, args)], capture_output=True, text=True, timeout=timeout, **kw
    )


def hoomd_rigid_gsd(path, p, quats):
    """``p``'s dimers as HOOMD writes rigid bodies: central particles (body = own index, at the centre,
    with orientation ``quats`` (w, x, y, z)) then the constituents, float32 positions, centred box."""
    gsd_hoomd = pytest.importorskip("gsd.hoomd")
    n, L = p.n, p.box[0]
    f = gsd_hoomd.Frame()
    f.configuration.box = [L, L, 20.0, 0, 0, 0]
    f.particles.N = 3 * n
    f.particles.types = ["R", "A"]
    f.particles.typeid = np.r_[np.zeros(n), np.ones(2 * n)].astype(np.uint32)
    shift = np.array([L / 2, L / 2, 0.0])
    f.particles.position = np.vstack([p.centres, p.sphere_positions]).astype(np.float32) - shift.astype(np.float32)
    f.particles.orientation = np.vstack([quats, np.tile([1.0, 0, 0, 0], (2 * n, 1))])
    f.particles.body = np.r_[np.arange(n), np.repeat(np.arange(n), 2)].astype(np.int32)
    f.particles.diameter = np.r_[np.zeros(n), np.ones(2 * n)].astype(np.float32)
    with gsd_hoomd.open(path, "w") as t:
        t.append(f)
    return path
