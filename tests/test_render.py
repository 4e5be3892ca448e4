"""Off-screen rendering: real images, compared with each other; culling is conservative."""

import subprocess
import sys

import numpy as np
import pytest

from dimerbase.errors import DimervizError
from dimerviz.analysis import analyze
from dimerviz.images import psnr
from dimerviz.readers import read_packing
from dimerviz.render import mesh_resolution, render, visible_spheres
from dimerviz.scene import Scene

SIZE = (480, 320)


@pytest.fixture(scope="module")
def packed(poured):
    out, _, _ = poured
    p = read_packing(out)
    return p, analyze(p, 2.0, 2.0)


def _not_blank(img, min_fg=0.05):
    assert img.shape == (SIZE[1], SIZE[0], 3) and img.dtype == np.uint8
    fg = np.any(img != 255, axis=-1)
    assert min_fg < fg.mean() < 0.95, "image is blank or all foreground"
    assert len(np.unique(img.reshape(-1, 3), axis=0)) > 50, "image is nearly uniform"


def test_impostors_match_fine_glyphs_better_than_coarse_glyphs(packed):
    p, res = packed
    ref = render(p, res, size=SIZE, spheres="mesh", resolution=48, cull=False, anti_aliasing="ssaa")
    imp = render(p, res, size=SIZE)
    coarse = render(p, res, size=SIZE, spheres="mesh", resolution=16, cull=False)
    for img in (ref, imp, coarse):
        _not_blank(img)
    assert psnr(imp, ref) > psnr(coarse, ref) > 20


def test_culling_never_changes_the_picture(packed):
    p, res = packed
    for spheres in ("impostor", "mesh"):
        full = render(p, res, size=SIZE, spheres=spheres, cull=False, camera="iso")
        culled = render(p, res, size=SIZE, spheres=spheres, cull=True, camera="iso")
        assert psnr(culled, full) > 45, spheres


def test_visible_spheres_drops_exactly_the_hidden_one():
    # a big wall of spheres at depth 10 and one small sphere right behind it; one in front
    g = np.stack(np.meshgrid(np.arange(0, 100, 4.0), np.arange(0, 100, 4.0)), -1).reshape(-1, 2)
    px = np.vstack([g, [[50, 50], [50, 50]]])
    depth = np.concatenate([np.full(len(g), 10.0), [12.0, 5.0]])
    rpix = np.full(len(px), 4.0)
    vis = visible_spheres(px, depth, rpix, (100, 100), cell=1.0, radius=0.5)
    assert not vis[-2] and vis[-1]
    assert vis[:-2].mean() > 0.9  # the wall itself shows


def test_mesh_resolution_follows_pixel_size():
    assert mesh_resolution(0.3) == 6
    assert mesh_resolution(12) < mesh_resolution(50) <= 64
    n = mesh_resolution(20, 0.5)
    assert 20 * (1 - np.cos(np.pi / n)) <= 0.5


def test_scene_parts_colour_and_slab(packed, tmp_path):
    p, res = packed
    img = render(
        p,
        res,
        tmp_path / "a.png",
        size=SIZE,
        show=("dimers", "contacts", "cusps", "bulk"),
        color_by="local_phi",
        slab=("y", 1.0, 3.0),
        camera="front",
        parallel=True,
    )
    _not_blank(img)
    import imageio.v3 as iio

    assert np.array_equal(iio.imread(tmp_path / "a.png")[..., :3], img[..., :3])  # the file holds what was drawn
    v = render(p, res, size=SIZE, show=("voronoi",), voronoi_dimers=tuple(np.flatnonzero(res.bulk)[:3]))
    _not_blank(v, min_fg=0.01)
    # colour carries information: colouring by a field changes the picture
    assert psnr(render(p, res, size=SIZE, color_by="z_c"), render(p, res, size=SIZE)) < 30
    # each part draws what it says: contact lines in their Type's colour, which the dimers alone lack
    from dimerviz.scene import TYPE_COLOURS

    def near(img, hexcolour, tol=30):
        rgb = np.array([int(hexcolour[k : k + 2], 16) for k in (1, 3, 5)])
        return (np.abs(img[..., :3].astype(int) - rgb).max(axis=2) <= tol).sum()

    lines = render(p, res, size=SIZE, show=("contacts",))
    dimers = render(p, res, size=SIZE, show=("dimers",))
    type1 = TYPE_COLOURS[1]
    assert near(lines, type1) > 200 and near(lines, type1) > 20 * max(near(dimers, type1), 1)
    # a slab of y in [1, 3] seen from the front shows fewer dimers than the whole packing
    whole = render(p, res, size=SIZE, camera="front", parallel=True)
    cut = render(p, res, size=SIZE, camera="front", parallel=True, slab=("y", 1.0, 3.0))
    fg = lambda im: (im[..., :3].astype(int).sum(axis=2) < 3 * 240).sum()  # noqa: E731
    assert fg(cut) < fg(whole)


@pytest.mark.parametrize(
    "kw, match",
    [
        (dict(show=("dimerz",)), "choose from"),
        (dict(camera="fish"), "not a preset"),
        (dict(spheres="cubes"), "impostor"),
        (dict(size=(5, 5)), "image size"),
        (dict(slab=("w", 0, 1)), "axis in x/y/z"),
        (dict(anti_aliasing="best"), "ssaa"),
    ],
)
def test_bad_scene_is_a_clear_error(kw, match):
    with pytest.raises(DimervizError, match=match):
        Scene(**kw)


def test_render_needs_analysis_for_fields(packed):
    p, _ = packed
    with pytest.raises(DimervizError, match="needs the analysis"):
        render(p, size=SIZE, color_by="z_c")


def test_render_cli(poured, tmp_path):
    out, _, _ = poured
    png = tmp_path / "r.png"
    r = subprocess.run(
        [
            sys.executable,
            "-m",
            "dimerviz.cli",
            "render",
            str(out),
            "-o",
            str(png),
            "--floor-cut",
            "2",
            "--top-cut",
            "2",
            "--size",
            "320x240",
            "--color-by",
            "q6bar",
        ],
        capture_output=True,
        text=True,
    )
    assert r.returncode == 0, r.stderr
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert "bad X server" not in r.stderr
    r = subprocess.run(
        [sys.executable, "-m", "dimerviz.cli", "render", str(out), "-o", str(png), "--size", "big"],
        capture_output=True,
        text=True,
    )
    assert r.returncode == 1 and "Error: --size" in r.stderr
