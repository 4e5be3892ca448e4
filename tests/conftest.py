import os

import pytest

os.environ.setdefault("MPLBACKEND", "Agg")
os.environ.setdefault("PYVISTA_OFF_SCREEN", "true")


def pytest_collection_modifyitems(items):
    """Tests on the shared real pour need LAMMPS: mark them, so ``-m "not lammps"`` runs without it."""
    for item in items:
        if "poured" in getattr(item, "fixturenames", ()):
            item.add_marker(pytest.mark.lammps)


@pytest.fixture(scope="session")
def poured(tmp_path_factory):
    """A real small soft pour at alpha 1.4 (about 150 dimers), shared by the tests.

    The paper protocol with a rough floor, so that export, render and viewer tests see floor spheres.
    """
    import sim

    out = tmp_path_factory.mktemp("runs") / "a1.4-s1"
    params = sim.PourParams(alpha=1.4, n=150, box=6.0, seed=1, preset="soft", floor="rough")
    meta = sim.pour(params, out, progress=False)
    return out, params, meta
