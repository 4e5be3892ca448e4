"""Every gallery script runs on small pours and makes images that are neither blank nor uniform
(each script checks its own images and exits non-zero otherwise)."""

import subprocess
import sys
from pathlib import Path

import matplotlib.image as mpimg
import pytest

GALLERY = Path(__file__).resolve().parent.parent / "gallery"
SCRIPTS = {
    "table2.py": ["table2_contact_types.png"],
    "table3.py": ["table3_double_cusp.png"],
    "shapes.py": ["dimer_shapes.png", "cusp_test.png", "bulk_region.png"],
    "plots.py": ["structure.png", "qbar_scatter.png", "bond_angles.png"],
    "study_figures.py": [
        "figures/phi_j.png",
        "figures/z_zc.png",
        "figures/type_fractions.png",
        "figures/S_S2.png",
        "figures/chi.png",
        "figures/bond_order.png",
        "figures/g_r.png",
        "figures/double_cusp.png",
        "figures/z_minus_zs.png",
    ],
}


@pytest.fixture(scope="module")
def out(tmp_path_factory):
    return tmp_path_factory.mktemp("gallery")  # shared: the scripts reuse each other's pours


def test_every_script_is_tested():
    assert {p.name for p in GALLERY.glob("*.py") if not p.name.startswith("_")} == set(SCRIPTS)


@pytest.mark.slow
@pytest.mark.lammps  # the gallery scripts pour their packings
@pytest.mark.xdist_group("gallery")  # one worker: the scripts reuse each other's pours
@pytest.mark.parametrize("script", list(SCRIPTS))
def test_gallery_script(script, out):
    r = subprocess.run(
        [sys.executable, str(GALLERY / script), "--out", str(out), "--quick"],
        capture_output=True,
        text=True,
        timeout=900,
    )
    assert r.returncode == 0, r.stderr[-3000:]
    for name in SCRIPTS[script]:
        img = mpimg.imread(out / name)[..., :3]
        assert img.shape[0] > 100 and img.shape[1] > 100
        assert img.std() > 0.05, f"{name} is nearly uniform"
        assert str(out / name) in r.stdout
