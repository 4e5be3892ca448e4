"""Run directories written by ``sim``: final.dump, the orientations in bodies.dump, and the
pour's state (finished, settled, resumed) from run.json, warned about when doubtful."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from dimerbase.errors import DimervizError, DoubtfulInputWarning
from dimerbase.rundir import RunDirectory

from ..packing import Packing
from .frame import WALL, axes_from_quaternions, packing_from_frame
from .lammps_dump import read_dump_frame, read_dump_local

__all__ = ["read_run", "run_state", "run_timestep"]


def run_state(path: Path | str) -> dict:
    """finished / settled / resumed / resume_exact of a run directory (``RunDirectory.state``),
    warning (DoubtfulInputWarning) about each of its doubts (``RunDirectory.doubts``)."""
    import warnings

    rd = RunDirectory(path)
    for why in rd.doubts():
        warnings.warn(f"{rd.path}: {why}", DoubtfulInputWarning, stacklevel=3)
    return rd.state()


def run_timestep(path: Path | str) -> float | None:
    """The pour's timestep dt (sqrt(d/g)) of run directory ``path`` (``RunDirectory.dt``; None: not known)."""
    return RunDirectory(path).dt


def _local_timestep(path: Path) -> int | None:
    """The TIMESTEP of a LAMMPS local dump's first frame (None when its header does not say)."""
    with open(path) as f:
        head = [f.readline().strip() for _ in range(2)]
    if head[0] == "ITEM: TIMESTEP":
        try:
            return int(head[1])
        except ValueError:
            return None
    return None


def read_run(
    path: Path | str, alpha: float | None = None, allow_low_precision: bool = False, allow_overlaps: bool = False
) -> Packing:
    """Read a run directory written by ``sim``: final.dump (+ bodies.dump orientations)."""
    rd = RunDirectory(path)
    path = rd.path
    if not rd.final.exists():
        snap = (
            f", or analyse its last checkpoint: dimerviz snapshot {path} -o now.dump"
            if rd.file(rd.CHECKPOINT).exists()
            else ""
        )
        state = (
            f"unfinished (no {rd.FINAL}; resume it with dimerviz pour ... --resume{snap})"
            if rd.file(rd.PARAMS).exists()
            else f"not a dimerviz run directory (no {rd.FINAL})"
        )
        packed = path / f"{rd.FINAL}.gz"  # a committed run keeps its dump gzipped (the readers' one compression)
        if packed.exists():
            state += (
                f"; it holds {packed.name}, which is read as a file: give {packed} (the sphere "
                f"positions alone, without the run's bodies.dump and run.json)"
            )
        raise DimervizError(f"{path}: {state}")
    run_alpha = None
    params = rd.params
    if params is not None:
        try:
            run_alpha = float(params["alpha"])
        except (ValueError, KeyError, TypeError):
            raise DimervizError(f"{rd.file(rd.PARAMS)}: corrupt params.json (no alpha)") from None
    if alpha is not None and run_alpha is not None and abs(alpha - run_alpha) > 1e-12:
        raise DimervizError(f"{path}: alpha = {alpha:g} given, but the run was poured at alpha = {run_alpha:g}")
    frame = read_dump_frame(rd.final)
    p = packing_from_frame(
        frame,
        alpha if alpha is not None else run_alpha,
        "mol",
        allow_low_precision,
        floor_types=(2,),
        allow_overlaps=allow_overlaps,
    )
    p = p.replace(source_state=run_state(path), floor_z=0.0, floor_rule=WALL)
    if p.spheres_per_particle == 2 and rd.bodies.exists():
        bodies = rd.bodies
        step = _local_timestep(bodies)
        if step is not None and step != frame.timestep:
            raise DimervizError(
                f"{path}: bodies.dump is of step {step} and final.dump of step {frame.timestep}; the orientations "
                "must be of the packing's own step (remove bodies.dump to use the sphere axes)"
            )
        fr = read_dump_local(bodies)  # compute rigid/local: mol and the quaternion per body
        quats = np.column_stack([fr[k] for k in ("quatw", "quati", "quatj", "quatk")])
        qa = axes_from_quaternions(p, fr["mol"], quats, where=f"{rd.final} and {bodies}")
        if qa is not None:
            p = p.replace(quaternion_axes=qa)
    return p
