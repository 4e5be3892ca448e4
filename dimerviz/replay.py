"""Replay a pour: the structure of every saved frame of its trajectory (settling, creep, growth).

``replay(run)`` reads a run directory's ``traj.dump`` (``dimerviz pour --traj-every K``) frame by
frame and analyses each one as :func:`dimerviz.analysis.analyze` does the final packing, over the
same bulk cuts: phi_j, z, z_c, S and chi against the step, the time and the pile's height, with
the kinetic energy per particle of the frame. A study runs it on every run with ``replay = k``
(every k-th frame) and writes each run's ``replay.json``.

A frame is a moving pile: its numbers are what the analysis reads off it, not those of a packing.
Frames whose bulk is empty (the first ones, a pile lower than the cuts) carry NaN and ``why``.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from dimerbase.errors import DimervizError
from dimerbase.rundir import RunDirectory

__all__ = ["replay", "FRAME_KEYS"]

FRAME_KEYS = ("phi_j", "z", "z_c", "S", "chi", "n_bulk", "bulk_ke_per_particle", "contacts_digest")


def replay(run: Path | str, every: int = 1, floor_cut: float = 5.0, top_cut: float = 5.0) -> dict:
    """Analyse every ``every``-th frame of run directory ``run``'s trajectory.

    Returns
    -------
    dict with ``frames``: one dict per frame, ``step``, ``time`` (sqrt(d/g); NaN when the
    timestep is not known), ``n_particles``, ``top`` (highest sphere centre above the floor, d),
    ``ke_per_particle`` (mgd, translational, from the frame's velocities: 1/2 m v^2 of the spheres,
    as the pour's threshold counts it), and ``FRAME_KEYS`` (NaN where the bulk is empty, with
    ``why``): the analysis' phi_j, z, z_c, S, chi and bulk size, the same kinetic energy per bulk
    particle, and ``contacts_digest``, a hash of the bulk's contact network (the pairs of touching
    bulk bodies): equal digests in two frames mean the same network (a stopping rule's "frozen");
    and ``every``, ``floor_cut``, ``top_cut``, ``dt``.
    """
    import hashlib

    from .analysis import analyze
    from .readers import iter_dump_frames
    from .readers.frame import trajectory_packing

    rd = RunDirectory(run)
    if not isinstance(every, int) or every < 1:
        raise DimervizError(f"every = {every!r}: expected a whole number >= 1 (every k-th frame)")
    if not rd.trajectory.exists():
        raise DimervizError(f"{rd.path}: no {rd.TRAJECTORY}; pour with traj_every = K (--traj-every K) to replay it")
    params = rd.params
    if params is None:
        raise DimervizError(f"{rd.path}: no {rd.PARAMS}; replay reads a run directory of dimerviz pour")
    alpha, dt = float(params["alpha"]), rd.dt
    frames = []
    for k, fr in enumerate(iter_dump_frames(rd.trajectory)):
        if k % every:
            continue
        p = trajectory_packing(fr, alpha)
        row = {"step": int(fr.timestep), "time": fr.timestep * dt if dt else float("nan")}
        if p is None:
            frames.append({**row, "n_particles": 0, "top": float("nan"), "ke_per_particle": float("nan"),
                           **dict.fromkeys(FRAME_KEYS, float("nan")), "why": "no particle yet"})  # fmt: skip
            continue
        c = fr.columns
        body = (c["id"] if alpha == 1.0 else c["mol"]).astype(np.int64)  # as trajectory_packing groups them
        own = (body >= 1) & ((c["type"] != 2) if "type" in c else True)
        if "vx" in c:
            ke = 0.5 * (np.pi / 6) * (c["vx"] ** 2 + c["vy"] ** 2 + c["vz"] ** 2)
            ids, inv = np.unique(body[own], return_inverse=True)
            ke_body = np.bincount(inv, weights=ke[own])[np.searchsorted(ids, p.body_id)]  # in the packing's order
        else:
            ke_body = np.full(p.n, np.nan)
        row.update(n_particles=int(p.n), top=float(p.centres[:, 2].max() - p.floor_z),
                   ke_per_particle=float(ke_body.mean()))  # fmt: skip
        try:
            res = analyze(p, floor_cut=floor_cut, top_cut=top_cut, degrees=(6,))
        except DimervizError as e:  # an empty bulk: the pile is lower than the two cuts
            frames.append({**row, **dict.fromkeys(FRAME_KEYS, float("nan")), "why": str(e)})
            continue
        cc = res.contacts
        both = res.bulk[cc.pair_a] & res.bulk[cc.pair_b]
        pairs = np.sort(np.column_stack([p.body_id[cc.pair_a[both]], p.body_id[cc.pair_b[both]]]), axis=1)
        pairs = pairs[np.lexsort(pairs.T[::-1])] if len(pairs) else pairs
        digest = hashlib.sha1(np.ascontiguousarray(pairs, np.int64).tobytes()).hexdigest()
        row.update(phi_j=res.phi_j, z=res.z, z_c=res.z_c, S=res.nematic.S, chi=res.nematic.chi,
                   n_bulk=int(res.n_bulk), bulk_ke_per_particle=float(ke_body[res.bulk].mean()),
                   contacts_digest=digest)  # fmt: skip
        frames.append(row)
    return {"every": every, "floor_cut": floor_cut, "top_cut": top_cut, "dt": dt, "frames": frames}
