"""The browser viewer in a real headless Chromium (Debian's), driven by Playwright."""

import io
import os
import shutil
import socket
import subprocess
import sys
import tempfile
import time

import numpy as np
import pytest

from dimerviz.analysis import analyze
from dimerviz.readers import read_packing

pytestmark = pytest.mark.xdist_group("viewer")  # one worker: one viewer server and browser

CHROMIUM = shutil.which("chromium") or "/usr/bin/chromium"
ARGS = [
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--disable-quic",
    "--no-first-run",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
]


def _free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


@pytest.fixture(scope="module")
def viewer(poured, tmp_path_factory):
    out, _, _ = poured
    port = _free_port()
    saves = tmp_path_factory.mktemp("views")
    proc = subprocess.Popen(
        [
            sys.executable,
            "-m",
            "dimerviz.cli",
            "view",
            str(out),
            "--floor-cut",
            "2",
            "--top-cut",
            "2",
            "--port",
            str(port),
            "--save-dir",
            str(saves),
        ],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    first = proc.stdout.readline()
    url = f"http://127.0.0.1:{port}/"
    assert url in first, first + proc.stderr.read()
    deadline = time.time() + 60
    while time.time() < deadline:
        try:
            socket.create_connection(("127.0.0.1", port), timeout=0.5).close()
            break
        except OSError:
            time.sleep(0.2)
    yield url, saves, proc
    proc.send_signal(2)  # Ctrl-C
    try:
        out_text, _ = proc.communicate(timeout=20)
    except subprocess.TimeoutExpired:
        proc.kill()
        pytest.fail("the viewer did not stop on Ctrl-C")
    assert "stopped" in out_text


@pytest.fixture(scope="module")
def page(viewer):
    if not os.path.exists(CHROMIUM):
        pytest.fail("Debian's chromium is missing: `make test` installs it (apt-get install chromium)")
    from playwright.sync_api import sync_playwright

    url, _, _ = viewer
    with sync_playwright() as pw:
        ctx = pw.chromium.launch_persistent_context(
            tempfile.mkdtemp(),
            executable_path=CHROMIUM,
            args=ARGS,
            headless=True,
            viewport={"width": 1200, "height": 800},
        )
        pg = ctx.new_page()
        pg.goto(url, wait_until="networkidle")
        yield pg
        ctx.close()


def _view(pg):
    import matplotlib.image as mpimg

    return mpimg.imread(io.BytesIO(pg.locator(".v-main").screenshot()), format="png")[..., :3]


def _until(fn, timeout=20.0):
    deadline = time.time() + timeout
    while time.time() < deadline:
        v = fn()
        if v is not None and (isinstance(v, np.ndarray) or bool(v)):
            return v
        time.sleep(0.25)
    return fn()


def test_page_loads_and_the_view_is_not_blank(page):
    img = _until(lambda: (lambda a: a if a.std() > 0.05 else None)(_view(page)))
    assert img is not None, "the 3D view stayed blank"
    assert len(np.unique((img * 255).astype(np.uint8).reshape(-1, 3), axis=0)) > 100


def test_contact_layer_changes_the_image(page):
    before = _view(page)
    page.locator("#show_contacts").check()
    changed = _until(lambda: np.abs(_view(page) - before).mean() > 1e-3)
    assert changed, "toggling the contact layer did not change the picture"
    page.locator("#show_contacts").uncheck()


def test_clicking_a_dimer_selects_it_and_shows_its_metrics(page):
    box = page.locator(".v-main").bounding_box()
    drawer = page.locator(".v-navigation-drawer").bounding_box()
    x = drawer["x"] + drawer["width"] + (box["width"] - drawer["width"]) / 2  # centre of the 3D view
    page.mouse.click(x, box["y"] + box["height"] / 2)
    text = _until(lambda: (lambda t: t if t.startswith("dimer ") else None)(page.locator("#info").inner_text()))
    assert text, page.locator("#info").inner_text()
    assert "z_c =" in text and "neighbours (" in text and "Type" in text


def test_save_button_writes_a_png(page, viewer):
    _, saves, _ = viewer
    page.locator("#save").click()
    path = _until(lambda: next(iter(saves.glob("*.png")), None))
    assert path is not None and path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert str(path) in _until(lambda: page.locator("#saved").inner_text())


def test_picking_and_description_without_a_browser(poured):
    """The same actions through the Python API: a ray through the view's centre hits a shown dimer."""
    from dimerviz.viewer import PackingViewer

    out, _, _ = poured
    p = read_packing(out)
    v = PackingViewer(p, analyze(p, 2.0, 2.0), server="test-picking")
    w, h = v.plotter.window_size
    k = v.pick(w / 2, h / 2)
    assert k >= 0 and v.server.state.selected == k and v.server.state.info.startswith(f"dimer {k}")
    assert v.pick(1, 1) == -1  # the corner is background
    v.server.state.height_range = [100.0, 101.0]
    v._rebuild()
    assert len(v._shown) == 0 and v.pick(w / 2, h / 2) == -1


def test_time_slider_steps_through_the_trajectory(poured, tmp_path):
    """A run with traj.dump: frames at their time (no analysis: coloured by height), the last
    position the analysed packing again; a frame of the floor alone is no position of the slider."""
    from dimerviz.viewer import PackingViewer

    out, _, _ = poured
    p = read_packing(out)
    pos, body = p.sphere_positions, np.repeat(p.body_id, 2)
    traj = tmp_path / "traj.dump"
    floor = p.floor_spheres
    with open(traj, "w") as f:  # as the pour writes it: id mol type x y z, %.17g, the frozen floor (type 2,
        # molecule 0) in every frame; the first frame before any insertion, the second half poured
        for step, k, dz in ((0, 0, 0.0), (1000, len(pos) // 2, 6.0), (2000, len(pos), 0.0)):
            f.write(f"ITEM: TIMESTEP\n{step}\nITEM: NUMBER OF ATOMS\n{len(floor) + k}\nITEM: BOX BOUNDS pp pp ff\n")
            f.write(f"0 {p.box[0]:.17g}\n0 {p.box[1]:.17g}\n-1 40\nITEM: ATOMS id mol type x y z\n")
            f.writelines(f"{10**6 + i} 0 2 {x:.17g} {y:.17g} {z:.17g}\n" for i, (x, y, z) in enumerate(floor))
            f.writelines(
                f"{i + 1} {body[i]} 1 {x:.17g} {y:.17g} {z + dz:.17g}\n" for i, (x, y, z) in enumerate(pos[:k])
            )
    v = PackingViewer(p, analyze(p, 2.0, 2.0), server="test-time", trajectory=traj, dt=0.003)
    st = v.server.state
    assert v.steps == [1000, 2000] and st.frame == 2 and st.n_frames == 2 and st.height_limits[1] >= 40
    st.field, st.show_contacts = "z_c", True
    v.show_frame(0)
    assert v.p.n == p.n // 2 and v.res is None and st.field == "height"
    assert st.frame_info.startswith("t = 3.0 sqrt(d/g), step 1000") and "contacts" not in v._actors
    np.testing.assert_allclose(v.fields["height"], v.p.centres[:, 2] - p.floor_z)
    ren = v.plotter.renderer  # the pixel of the highest shown sphere (nothing in front of it from above)
    top = v._shown[np.argmax(v.whole[v._shown, 0, 2])]
    ren.SetWorldPoint(*v.whole[top, 0], 1.0)
    ren.WorldToDisplay()
    x, y, _ = ren.GetDisplayPoint()
    k = v.pick(x, y)
    assert k >= 0 and st.info.startswith(f"dimer {k} (body id") and "trajectory frame" in st.info

    # a trajectory frame frames the whole box, floor to the trajectory's top (40 d), as the film does;
    # the settled packing, its own pile
    def aim():
        return v.plotter.camera.focal_point[2]

    assert aim() == pytest.approx((p.floor_z + 40.0) / 2, abs=0.5)
    assert st.frame_info.endswith(f"of {p.n} dimers (no analysis: colour by height)")
    v.show_frame(1)
    assert v.p.n == p.n and v.res is None
    v.show_frame(2)
    assert v.res is not None and v.p.n == p.n and st.frame_info.startswith("the settled packing")
    z = v.whole[..., 2]
    assert aim() == pytest.approx((z.min() + z.max()) / 2, abs=0.5)
    st.field = "z_c"
    v._rebuild()
    assert "contacts" in v._actors
    v.show_frame(0)
    assert aim() == pytest.approx((p.floor_z + 40.0) / 2, abs=0.5)  # scrubbing back frames the box again


def test_bad_source_is_a_clear_error(tmp_path):
    r = subprocess.run(
        [sys.executable, "-m", "dimerviz.cli", "view", str(tmp_path / "nope")],
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert r.returncode == 1 and r.stderr.startswith("Error:")


def test_show_gives_a_jupyter_widget(poured):
    import dimerviz

    out, _, _ = poured
    p = read_packing(out)
    w = dimerviz.show(p, analyze(p, 2.0, 2.0))
    assert type(w).__module__.startswith("trame_pyvista") and type(w).__name__ == "Widget"


def test_a_save_that_fails_after_the_start_says_so_in_the_page(poured, tmp_path):
    from dimerviz.viewer import PackingViewer

    out, _, _ = poured
    p = read_packing(out)
    (tmp_path / "gone").write_text("a file now, where the folder was")
    v = PackingViewer(p, analyze(p, 2.0, 2.0), save_dir=tmp_path / "gone", server="test-failed-save")
    assert v.save_png() is None
    assert v.server.state.saved.startswith(f"Error: not saved in {tmp_path / 'gone'}")
