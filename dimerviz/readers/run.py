"""Run directories written by ``sim``: final.dump, the orientations in bodies.dump, and the
pour's state (finished, settled, resumed) from run.json, warned about when doubtful."""

from __future__ import annotations

import json
import re
from pathlib import Path

import numpy as np

from dimerbase.errors import DimervizError

from ..packing import Packing
from .frame import axes_from_quaternions, packing_from_frame
from .lammps_dump import read_dump_frame, read_dump_local

__all__ = ["read_run", "run_state", "run_timestep", "DoubtfulInputWarning"]


class DoubtfulInputWarning(UserWarning):
    """The input reads, but its numbers may not be what they seem (unsettled, unfinished or inexactly
    resumed pour). The CLI prints these as ``Warning: ...`` on stderr; the analysis JSON keeps the state."""


def run_state(path: Path | str) -> dict:
    """finished / settled / resumed / resume_exact of a run directory, warning (DoubtfulInputWarning)
    about each doubt: a pour without run.json did not finish, one not settled stopped at its step
    limit, one resumed on MPI or OpenMP is not bitwise the uninterrupted pour."""
    import warnings

    path = Path(path)
    rj = path / "run.json"
    if not rj.exists():
        warnings.warn(
            f"{path} has final.dump but no run.json: the pour did not finish (it was killed while "
            "writing its results, or the deck was run by hand), so it may not be settled",
            DoubtfulInputWarning,
            stacklevel=3,
        )
        return {"finished": False, "settled": None, "resumed": None, "resume_exact": None}
    try:
        meta = json.loads(rj.read_text())
    except json.JSONDecodeError as e:
        raise DimervizError(f"{rj}: corrupt run.json ({e}); rerun the pour or remove the file") from None
    state = {
        "finished": True,
        "settled": bool(meta.get("settled")),
        "resumed": bool(meta.get("resumed")),
        "resume_exact": bool(meta.get("resume_exact", True)),
    }
    if not state["settled"]:
        why = (
            "not every particle was inserted"
            if meta.get("all_inserted") is False
            else f"it stopped at step {meta.get('steps')} with KE/particle {meta.get('final_ke_per_particle', 0):.2e} "
            f"mgd, above the threshold {meta.get('resolved', {}).get('ke_threshold', float('nan')):.0e}"
        )
        warnings.warn(
            f"{path}: the pour is NOT settled ({why}); its numbers are those of a moving pile",
            DoubtfulInputWarning,
            stacklevel=3,
        )
    if state["resumed"] and not state["resume_exact"]:
        warnings.warn(
            f"{path}: the pour was resumed on MPI or OpenMP, so it is not bitwise the uninterrupted "
            "pour of its seed (statistically equivalent, not identical)",
            DoubtfulInputWarning,
            stacklevel=3,
        )
    return state


def run_timestep(path: Path | str) -> float | None:
    """The pour's timestep dt (sqrt(d/g)) of run directory ``path``: run.json's resolved value, else
    the deck's (``in.pour`` sets ``variable dt index ...``, the preset's or the override), else None
    (not known: a folder without either)."""
    path = Path(path)
    try:
        dt = json.loads((path / "run.json").read_text()).get("resolved", {}).get("dt")
        if dt:
            return float(dt)
    except (OSError, ValueError):
        pass
    try:
        m = re.search(r"^variable\s+dt\s+index\s+(\S+)", (path / "in.pour").read_text(), re.M)
        return float(m.group(1)) if m else None
    except (OSError, ValueError):
        return None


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
    path = Path(path)
    pj = path / "params.json"
    if not (path / "final.dump").exists():
        state = (
            "unfinished (no final.dump; resume it with dimerviz pour ... --resume)"
            if pj.exists()
            else "not a dimerviz run directory (no final.dump)"
        )
        raise DimervizError(f"{path}: {state}")
    run_alpha = None
    if pj.exists():
        try:
            run_alpha = float(json.loads(pj.read_text())["alpha"])
        except (ValueError, KeyError, json.JSONDecodeError):
            raise DimervizError(f"{pj}: corrupt params.json") from None
    if alpha is not None and run_alpha is not None and abs(alpha - run_alpha) > 1e-12:
        raise DimervizError(f"{path}: alpha = {alpha:g} given, but the run was poured at alpha = {run_alpha:g}")
    frame = read_dump_frame(path / "final.dump")
    p = packing_from_frame(
        frame,
        alpha if alpha is not None else run_alpha,
        "mol",
        allow_low_precision,
        floor_types=(2,),
        allow_overlaps=allow_overlaps,
    )
    p = p.replace(source_state=run_state(path))
    if p.spheres_per_particle == 2 and (path / "bodies.dump").exists():
        bodies = path / "bodies.dump"
        step = _local_timestep(bodies)
        if step is not None and step != frame.timestep:
            raise DimervizError(
                f"{path}: bodies.dump is of step {step} and final.dump of step {frame.timestep}; the orientations "
                "must be of the packing's own step (remove bodies.dump to use the sphere axes)"
            )
        fr = read_dump_local(bodies)  # compute rigid/local: mol and the quaternion per body
        quats = np.column_stack([fr[k] for k in ("quatw", "quati", "quatj", "quatk")])
        qa = axes_from_quaternions(p, fr["mol"], quats, where=f"{path / 'final.dump'} and {bodies}")
        if qa is not None:
            p = p.replace(quaternion_axes=qa)
    return p
