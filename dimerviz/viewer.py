"""Interactive inspection in a web browser (``dimerviz view``) and in Jupyter (``dimerviz.show``).

Built on trame (Kitware's web framework for VTK) with a pyvista plotter that
renders on the server, off-screen, so the viewer works wherever
``dimerviz render`` works (a headless node: forward the port with
``ssh -L 8080:127.0.0.1:8080 node``).

The scene is the renderer's (:mod:`dimerviz.render`): dimers as one impostor
actor coloured by a per-dimer field, contacts coloured by type, cusp circles,
the bulk box, the Voronoi cell of the selected dimer. A click casts a ray
through the pixel and selects the first dimer sphere it meets (a numpy
ray-sphere test over the spheres shown, independent of the mapper); its
metrics and its neighbours with their contact types appear in the side panel.

A run with a trajectory (``traj.dump``, from ``--traj-every``) gets a time slider: its last
position is the analysed packing; the others are the trajectory's frames, read on the server
(once, then kept), drawn at their time with the colours that need no analysis (``height``,
``angle_to_gravity``). Contacts, cusp circles, the bulk box and Voronoi cells belong to the
analysed packing and show only there.
"""

from __future__ import annotations

import itertools
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from dimerbase.errors import DimervizError

from . import render as R
from .analysis import PARTICLE_FIELDS, particle_fields
from .images import write_image
from .order import angle_to_gravity
from .scene import CAMERAS, Scene
from .voronoi import dimer_polyhedron

if TYPE_CHECKING:
    from .analysis import PackingAnalysis
    from .packing import Packing

__all__ = ["PackingViewer", "show", "FIELDS"]

FIELDS = [*PARTICLE_FIELDS, "height"]  # the analysis' per-particle fields (declared there), and the height
FRAME_FIELDS = ["height", "angle_to_gravity"]  # the colours of a trajectory frame (no analysis there)


class PackingViewer:
    """A trame app showing one analysed packing. ``start()`` serves it; the methods are its actions."""

    def __init__(
        self,
        packing: Packing,
        analysis: PackingAnalysis,
        server: object = None,
        size: tuple[int, int] = (1000, 760),
        save_dir: Path | str = ".",
        trajectory: Path | str | None = None,
        dt: float = 1.0,
    ) -> None:
        from trame.app import get_server

        self.final = (packing, analysis)
        self.save_dir = Path(save_dir)
        self.trajectory, self.dt, self._frames = (Path(trajectory) if trajectory else None), dt, None
        self._show_packing(packing, analysis)
        self.server = get_server(server, client_type="vue3")
        self.plotter = R.plotter(size)
        self.plotter.set_background("white")
        self._actors = {}
        self._counter = itertools.count(1)
        st = self.server.state
        st.field = "z_c"
        st.show_contacts = False
        st.show_cusps = False
        st.show_bulk = True
        st.show_voronoi = True
        lo, hi = float(np.floor(self.height.min())), float(np.ceil(self.height.max()))
        self.steps = self._trajectory_steps()
        if self.steps:  # the slider spans the trajectory's heights too (its first frames fall from above)
            hi = max(hi, float(np.ceil(self._frame_top)))
        st.height_limits = [lo, hi]
        st.height_range = [lo, hi]
        st.frame = len(self.steps)  # the last position: the analysed packing
        st.n_frames = len(self.steps)
        st.frame_info = self._frame_info(len(self.steps))
        st.selected = -1
        st.info = "Click a dimer to select it."
        st.saved = ""
        self._build_static()
        self._rebuild()
        self._framing = None
        self._frame_camera(trajectory_frame=False)
        for name in ("field", "show_contacts", "show_cusps", "show_bulk", "show_voronoi", "height_range"):
            st.change(name)(lambda **_: self._rebuild())
        st.change("frame")(lambda frame, **_: self.show_frame(int(frame)))
        self._ui()

    # ---------------------------------------------------------------- time
    def _show_packing(self, packing: Packing, analysis: PackingAnalysis | None) -> None:
        self.p, self.res = packing, analysis
        self.whole = packing.whole_spheres
        self.height = packing.centres[:, 2] - packing.floor_z
        if analysis is not None:
            self.fields = {k: np.asarray(v, float) for k, v in particle_fields(packing, analysis).items()}
        else:
            self.fields = {"angle_to_gravity": angle_to_gravity(packing.axes)}
        self.fields["height"] = self.height

    def _frame_camera(self, trajectory_frame: bool) -> None:
        """Aim the camera at the settled packing, or (trajectory frames) at the whole box from the floor
        to the trajectory's top, as the film does: falling particles stay in view. Only when the
        kind of view changes, so a camera the user moved stays while they scrub."""
        want = "box" if trajectory_frame else "packing"
        if want == self._framing:
            return
        if trajectory_frame:
            L = self.final[0].box
            bounds = [0.0, L[0], 0.0, L[1], self.final[0].floor_z, self._frame_top]
        else:
            flat = self.final[0].whole_spheres.reshape(-1, 3)
            lo, hi = flat.min(axis=0) - 0.5, flat.max(axis=0) + 0.5
            bounds = [lo[0], hi[0], lo[1], hi[1], lo[2], hi[2]]
        R.set_camera(self.plotter, *CAMERAS["iso"], bounds, tuple(self.plotter.window_size))
        self._framing = want

    def _trajectory_steps(self) -> list[int]:
        """The timesteps of the trajectory's frames that hold particles, from the frame headers (the
        frames are parsed when first shown); the frozen floor spheres are in every frame."""
        if self.trajectory is None or not self.trajectory.exists():
            return []
        from .readers import dump_headers

        heads = dump_headers(self.trajectory)
        self._frame_top = max((float(b[2, 1]) for _, _, b in heads), default=0.0)
        floor = len(self.final[0].floor_spheres)
        return [ts for ts, natoms, _ in heads if natoms > floor]

    def _frame_info(self, k: int) -> str:
        what = "spheres" if self.p.spheres_per_particle == 1 else "dimers"
        if k >= len(self.steps):
            return f"the settled packing (analysed), {self.p.n} {what}"
        step = self.steps[k]
        return (
            f"t = {step * self.dt:.1f} sqrt(d/g), step {step}, {self.p.n} of {self.final[0].n} {what} "
            "(no analysis: colour by height)"
        )

    def show_frame(self, k: int) -> None:
        """Show trajectory frame ``k`` (0-based), or the analysed packing when ``k`` is past the last frame."""
        from .readers import read_dump_frames
        from .readers.frame import trajectory_packing

        st = self.server.state
        p = None
        if k < len(self.steps):
            if self._frames is None:
                self._frames = {fr.timestep: fr for fr in read_dump_frames(self.trajectory)}
            p = trajectory_packing(self._frames[self.steps[k]], self.final[0].alpha, self.final[0].floor_z)
        if p is None:  # past the last frame: the analysed packing
            self._show_packing(*self.final)
        else:
            self._show_packing(p, None)
            if st.field not in self.fields:
                st.field = "height"
        st.selected = -1
        st.info = "Click a dimer to select it."
        st.frame_info = self._frame_info(k)
        self._frame_camera(trajectory_frame=p is not None)
        self._rebuild()

    # ---------------------------------------------------------------- scene
    def _keep(self) -> np.ndarray:
        lo, hi = self.server.state.height_range
        return (self.height >= lo) & (self.height <= hi)

    def _replace(self, name, actor):
        old = self._actors.pop(name, None)
        if old is not None:
            self.plotter.remove_actor(old, render=False)
        if actor is not None:
            self._actors[name] = actor

    def _build_static(self):
        import pyvista as pv

        zb = self.p.spheres[self.res.bulk][..., 2]
        box = pv.Box([0, self.p.box[0], 0, self.p.box[1], zb.min(), zb.max()])
        self._bulk_actor = self.plotter.add_mesh(box, style="wireframe", color="black", line_width=2)

    def _rebuild(self):
        st = self.server.state
        keep = self._keep()
        s = self.p.spheres_per_particle
        sel = np.flatnonzero(keep)
        centres = self.whole[sel].reshape(-1, 3)
        self._shown = sel
        field = st.field if st.field in self.fields else "height"
        values = np.repeat(self.fields[field][sel], s)
        finite = values[np.isfinite(values)]
        clim = [float(finite.min()), float(finite.max())] if len(finite) else [0.0, 1.0]
        if clim[0] == clim[1]:
            clim[1] = clim[0] + 1.0
        scene = Scene(size=tuple(self.plotter.window_size), color_by=field)
        self._replace("dimers", None)
        if len(centres):
            self._replace(
                "dimers",
                R.add_spheres(self.plotter, centres, np.nan_to_num(values, nan=clim[0]), scene, "tan", clim, 12),
            )
        self._replace("bar", None)
        self._replace("bar", R.add_scalar_bar(self.plotter, scene, clim))
        self._replace("contacts", None)
        self.plotter.remove_legend(render=False)
        if st.show_contacts and len(sel) and self.res is not None:
            self._replace("contacts", R.add_contacts(self.plotter, self.p, self.res, keep, self.whole))
        self._replace("cusps", None)
        if st.show_cusps and s == 2 and len(sel):
            self._replace("cusps", R.add_cusp_rings(self.plotter, self.p, sel, self.whole))
        self._bulk_actor.SetVisibility(bool(st.show_bulk) and self.res is not None)
        self._selection_layers()
        self._push()

    def _selection_layers(self):
        st = self.server.state
        self._replace("selected", None)
        self._replace("voronoi", None)
        k = st.selected
        if k < 0:
            return
        scene = Scene(size=tuple(self.plotter.window_size))
        actor = R.add_spheres(self.plotter, self.whole[k] + 0.0, None, scene, "crimson", None, 12)
        actor.GetMapper().SetRadius(0.52)  # just over the dimer, so it shows
        self._replace("selected", actor)
        if (
            st.show_voronoi
            and self.res is not None
            and self.res.bulk[k]
            and np.isfinite(self.res.particle_voronoi_volume[k])
        ):
            surf = self._voronoi_cell(k)
            if surf is not None:
                self._replace(
                    "voronoi",
                    self.plotter.add_mesh(
                        surf, color="steelblue", opacity=0.35, show_edges=True, edge_color="navy", render=False
                    ),
                )

    def _voronoi_cell(self, k):
        import pyvista as pv

        from .voronoi import voronoi_cell_geometry

        if not hasattr(self, "_geo"):
            pos = self.p.sphere_positions
            gens = np.vstack([pos, self.p.floor_spheres]) if len(self.p.floor_spheres) else pos
            self._geo = voronoi_cell_geometry(gens, self.p.box)
        s = self.p.spheres_per_particle
        sph = [s * k + i for i in range(s)]
        v, faces = dimer_polyhedron([self._geo[i] for i in sph], sph, self.p.box)
        v = v + (self.whole[k, 0] - self.p.spheres[k, 0])  # to where the dimer is drawn
        return pv.PolyData(v, faces=np.concatenate([[len(f), *f] for f in faces]))

    def _push(self):
        if hasattr(self, "view"):
            self.view.update()

    # ---------------------------------------------------------------- actions
    def pick(self, x: float, y: float) -> int:
        """Select the dimer under display pixel (x, y) (origin bottom left); -1 if none. Returns it."""
        ren = self.plotter.renderer
        ren.SetDisplayPoint(x, y, 0.0)
        ren.DisplayToWorld()
        near = np.array(ren.GetWorldPoint()[:3]) / ren.GetWorldPoint()[3]
        ren.SetDisplayPoint(x, y, 1.0)
        ren.DisplayToWorld()
        far = np.array(ren.GetWorldPoint()[:3]) / ren.GetWorldPoint()[3]
        d = (far - near) / np.linalg.norm(far - near)
        s = self.p.spheres_per_particle
        c = self.whole[self._shown].reshape(-1, 3)
        t = (c - near) @ d
        miss2 = np.einsum("ij,ij->i", c - near, c - near) - t * t
        hit = miss2 <= 0.25
        if not hit.any():
            k = -1
        else:
            entry = np.where(hit, t - np.sqrt(np.maximum(0.25 - miss2, 0.0)), np.inf)
            k = int(self._shown[np.argmin(entry) // s])
        self.select(k)
        return k

    def select(self, k: int) -> None:
        st = self.server.state
        st.selected = int(k)
        st.info = self.describe(k) if k >= 0 else "Nothing there. Click a dimer to select it."
        self._selection_layers()
        self._push()

    def describe(self, k: int) -> str:
        """The selected dimer's metrics and its neighbours with their contact types."""
        f = self.fields
        if self.res is None:  # a trajectory frame
            return "\n".join(
                [f"dimer {k} (body id {int(self.p.body_id[k])}), trajectory frame"]
                + [
                    f"{name:>16} = {f[name][k]:.4g}"
                    for name in ("height", "angle_to_gravity")
                    if np.isfinite(f[name][k])
                ]
            )
        c = self.res.contacts
        lines = [f"dimer {k} (body id {int(self.p.body_id[k])}){'  [bulk]' if self.res.bulk[k] else ''}"]
        for name in [k for k in PARTICLE_FIELDS if k != "bulk"]:  # the declared colours (analysis.metrics)
            v = f[name][k]
            lines.append(f"{name:>16} = {'n/a' if not np.isfinite(v) else f'{v:.4g}'}")
        pairs = np.flatnonzero((c.pair_a == k) | (c.pair_b == k))
        lines.append(f"neighbours ({len(pairs)}):")
        for q in pairs:
            other = int(c.pair_b[q] if c.pair_a[q] == k else c.pair_a[q])
            extra = " double" if c.double[q] else (" cusp" if c.cusp[q] else "")
            lines.append(f"  dimer {other}: Type {int(c.type[q])}{extra}")
        return "\n".join(lines)

    def save_png(self) -> Path | None:
        """The current view as a PNG in ``save_dir`` (atomically); its path goes to the page, and so does
        the reason when the write fails (the folder was removed or made read-only after the start)."""
        try:
            img = self.plotter.screenshot(return_img=True)
            self.save_dir.mkdir(parents=True, exist_ok=True)
            path = self.save_dir / f"dimerviz-view-{next(self._counter):03d}.png"
            while path.exists():
                path = self.save_dir / f"dimerviz-view-{next(self._counter):03d}.png"
            write_image(path, img)
        except (OSError, DimervizError) as e:
            self.server.state.saved = f"Error: not saved in {self.save_dir}: {getattr(e, 'strerror', None) or e}"
            return None
        self.server.state.saved = f"saved {path}"
        return path

    def _on_click(self, event):
        pos = (event or {}).get("position", {})
        if "x" in pos and "y" in pos:
            self.pick(float(pos["x"]), float(pos["y"]))

    # ---------------------------------------------------------------- page
    def _ui(self):
        from trame.ui.vuetify3 import SinglePageWithDrawerLayout
        from trame.widgets import html
        from trame.widgets import vuetify3 as v
        from trame_pyvista import PyVistaRemoteView

        with SinglePageWithDrawerLayout(self.server) as layout:
            layout.title.set_text(f"dimerviz: {Path(self.p.source).name} (alpha {self.p.alpha:g}, {self.p.n} dimers)")
            with layout.drawer as drawer:
                drawer.width = 330
                with v.VContainer(classes="pa-2"):
                    v.VSelect(
                        v_model=("field",), items=("fields", FIELDS), label="colour by", density="compact", id="field"
                    )
                    for key, label in (
                        ("show_contacts", "contacts by type"),
                        ("show_cusps", "cusp circles"),
                        ("show_bulk", "bulk region"),
                        ("show_voronoi", "Voronoi cell of the selection"),
                    ):
                        v.VCheckbox(v_model=(key,), label=label, density="compact", hide_details=True, id=key)
                    v.VRangeSlider(
                        v_model=("height_range",),
                        min=("height_limits[0]",),
                        max=("height_limits[1]",),
                        step=0.5,
                        label="height slab (d)",
                        thumb_label=True,
                        density="compact",
                        id="height_range",
                    )
                    if self.steps:
                        v.VSlider(
                            v_model=("frame",),
                            min=0,
                            max=("n_frames",),
                            step=1,
                            label="time",
                            density="compact",
                            hide_details=True,
                            id="frame",
                        )
                        html.Div("{{ frame_info }}", id="frame_info", style="font-size: 0.85em")
                    v.VBtn("Save PNG", click=self.save_png, id="save", block=True, classes="my-2")
                    html.Div("{{ saved }}", id="saved", style="font-size: 12px")
                    html.Pre("{{ info }}", id="info", style="font-size: 12px; white-space: pre-wrap")
            with layout.content:
                with v.VContainer(fluid=True, classes="pa-0 fill-height"):
                    self.view = PyVistaRemoteView(
                        self.plotter,
                        interactive_ratio=1,
                        still_ratio=1,
                        interactor_events=("events", ["LeftButtonPress"]),
                        LeftButtonPress=(self._on_click, "[utils.vtk.event($event)]"),
                    )

    def start(self, host: str = "127.0.0.1", port: int = 8080, **kw) -> None:
        """Serve the app on ``host``:``port`` until interrupted (no browser is opened here)."""
        self.server.start(host=host, port=port, open_browser=False, show_connection_info=False, **kw)


def show(packing: Packing, analysis: PackingAnalysis | None = None, **scene) -> object:
    """In Jupyter: the same scene through pyvista's trame backend (``jupyter_backend="trame"``)."""
    import pyvista as pv

    if analysis is None:
        from .analysis import analyze

        analysis = analyze(packing)
    sc = Scene(**{"size": (900, 650), "color_by": "z_c", **scene})
    pl = pv.Plotter(notebook=True, window_size=list(sc.size))
    whole = packing.whole_spheres
    vals = np.repeat(np.asarray(particle_fields(packing, analysis)[sc.color_by], float), packing.spheres_per_particle)
    R.add_spheres(pl, whole.reshape(-1, 3), vals, sc, "tan", [float(np.nanmin(vals)), float(np.nanmax(vals))], 12)
    if "contacts" in sc.show:
        R.add_contacts(pl, packing, analysis, np.ones(packing.n, bool), whole)
    return pl.show(jupyter_backend="trame", return_viewer=True)
