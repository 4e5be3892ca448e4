"""A run directory: the one description of the folder ``sim`` writes and everything else reads.

``sim`` (the pour) writes it; dimerviz's readers, ``animate``, ``export``, the CLI and the viewer
read it. The file names, the pour's timestep, its state (finished, settled, resumed) and the
doubts about it live here once.

``params.json``    the inputs (written first; a folder holding other params is refused)
``in.pour``        the deck (``lmp -in in.pour`` runs it by hand in the folder); ``in.resume``
``log.lammps``     LAMMPS' log
``traj.dump``      (optional) the trajectory: every atom, full precision, velocities
``final.dump``     the final configuration, %.17g
``bodies.dump``    per dimer: body id, centre of mass, orientation quaternion
``run.json``       written last and atomically: a folder without it is unfinished
``checkpoint.restart``, ``layout.json``: what a resumed pour continues from and on
"""

from __future__ import annotations

import json
import re
from dataclasses import dataclass
from pathlib import Path

from .errors import DimervizError

__all__ = ["RunDirectory"]


@dataclass(frozen=True)
class RunDirectory:
    """The run directory at ``path`` (it need not exist yet: ``sim`` creates it)."""

    path: Path

    PARAMS = "params.json"
    RUN = "run.json"
    DECK = "in.pour"
    RESUME_DECK = "in.resume"
    LOG = "log.lammps"
    TRAJECTORY = "traj.dump"
    FINAL = "final.dump"
    BODIES = "bodies.dump"
    CHECKPOINT = "checkpoint.restart"
    LAYOUT = "layout.json"

    ANALYSIS = "analysis.json"  # a study's analysis of the run, written last

    def __post_init__(self) -> None:
        object.__setattr__(self, "path", Path(self.path))

    def own_files(self) -> tuple[str, ...]:
        """The names of the files a pour (or a study) writes here, decks and temporaries included."""
        return (
            *(self.PARAMS, self.RUN, self.DECK, self.RESUME_DECK, self.LOG, self.TRAJECTORY, self.FINAL),
            *(self.BODIES, self.CHECKPOINT, self.CHECKPOINT + ".rigid", self.LAYOUT, self.ANALYSIS, "replay.json"),
        )

    @classmethod
    def owner_of(cls, path: Path | str) -> RunDirectory | None:
        """The run directory of which ``path`` is one of its own files (its folder holds params.json and
        the name is a pour's: :meth:`own_files`, a deck ``*.in``, a molecule ``*.mol``), else None."""
        path = Path(path)
        rd = cls(path.parent)
        if not (rd.path / cls.PARAMS).exists():
            return None
        name = path.name
        if name in rd.own_files() or name.endswith((".in", ".mol")) or name.startswith(cls.CHECKPOINT):
            return rd
        return None

    def file(self, name: str) -> Path:
        return self.path / name

    @property
    def trajectory(self) -> Path:
        return self.path / self.TRAJECTORY

    @property
    def final(self) -> Path:
        return self.path / self.FINAL

    @property
    def bodies(self) -> Path:
        return self.path / self.BODIES

    def _json(self, name: str) -> dict | None:
        f = self.path / name
        if not f.exists():
            return None
        try:
            return json.loads(f.read_text())
        except json.JSONDecodeError as e:
            raise DimervizError(f"{f}: corrupt {name} ({e}); rerun the pour or remove the file") from None

    @property
    def params(self) -> dict | None:
        """params.json (the inputs, every choice resolved), or None when the folder has none."""
        return self._json(self.PARAMS)

    @property
    def run(self) -> dict | None:
        """run.json (the pour's result and cost), or None: the pour did not finish."""
        return self._json(self.RUN)

    @property
    def dt(self) -> float | None:
        """The pour's timestep (sqrt(d/g)): run.json's resolved value, else the deck's (``in.pour`` sets
        ``variable dt index ...``, the preset's or the override), else None (not known)."""
        run = self.run
        dt = (run or {}).get("resolved", {}).get("dt")
        if dt:
            return float(dt)
        try:
            m = re.search(r"^variable\s+dt\s+index\s+(\S+)", (self.path / self.DECK).read_text(), re.M)
            return float(m.group(1)) if m else None
        except (OSError, ValueError):
            return None

    def state(self) -> dict:
        """finished / settled / resumed / resume_exact (None where not known: an unfinished pour)."""
        run = self.run
        if run is None:
            return {"finished": False, "settled": None, "resumed": None, "resume_exact": None}
        return {
            "finished": True,
            "settled": bool(run.get("settled")),
            "resumed": bool(run.get("resumed")),
            "resume_exact": bool(run.get("resume_exact", True)),
        }

    def doubts(self) -> list[str]:
        """Why the packing's numbers may not be what they seem, one sentence each (empty: none)."""
        run = self.run
        if run is None:
            return [
                "no run.json: the pour did not finish (it was killed while writing its results, or the "
                "deck was run by hand), so it may not be settled"
            ]
        out = []
        if not run.get("settled"):
            why = (
                "not every particle was inserted"
                if run.get("all_inserted") is False
                else f"it stopped at step {run.get('steps')} with KE/particle "
                f"{run.get('final_ke_per_particle', 0):.2e} mgd, above the threshold "
                f"{run.get('resolved', {}).get('ke_threshold', float('nan')):.0e}"
            )
            out.append(f"the pour is NOT settled ({why}); its numbers are those of a moving pile")
        if run.get("resumed") and not run.get("resume_exact", True):
            out.append(
                "the pour was resumed on MPI or OpenMP, so it is not bitwise the uninterrupted pour of its "
                "seed (statistically equivalent, not identical)"
            )
        return out

    @staticmethod
    def doubts_of_state(state: dict) -> list[str]:
        """The same sentences for a state carried elsewhere (a GSD file's log keeps only the state)."""
        out = []
        if state.get("finished") is False:
            out.append("the pour did not finish, so it may not be settled")
        if state.get("settled") is False:
            out.append("the pour is NOT settled; its numbers are those of a moving pile")
        if state.get("resumed") and state.get("resume_exact") is False:
            out.append("the pour was resumed on MPI or OpenMP, so it is not bitwise the uninterrupted pour")
        return out
