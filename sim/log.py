"""LAMMPS' log of a pour, read: its timing per phase, fix pour's announced schedule, the insertion
progress the deck prints, and the deposition rate that follows from them."""

from __future__ import annotations

import re
from pathlib import Path

from .params import PourParams

__all__ = ["parse_log", "insertion_counts", "deposition_rate"]

_LOOP = re.compile(r"Loop time of (\S+) on (\d+) procs for (\d+) steps with (\d+) atoms")
_SCHEDULE = re.compile(r"^Particle insertion: (\d+) every (\d+) steps, (\d+) by step (\d+)", re.M)
_INSERTED = re.compile(r"^DIMERVIZ inserted (\S+) of \d+ step (\d+)", re.M)


def _loops(text: str) -> dict:
    """Steps, LAMMPS loop seconds and atom-steps per second of the runs in ``text``."""
    steps = secs = atom_steps = 0
    for m in _LOOP.finditer(text):
        secs += float(m.group(1))
        steps += int(m.group(3))
        atom_steps += int(m.group(3)) * int(m.group(4))
    return {
        "steps": steps,
        "lammps_loop_seconds": secs,
        "atom_steps": atom_steps,
        "atom_steps_per_second": atom_steps / secs if secs else None,
    }


def parse_log(log: Path) -> dict:
    """LAMMPS' own timing, in total and per phase (insertion, settling), and fix pour's announced schedule."""
    schedule = None
    text = log.read_text(errors="replace") if log.exists() else ""
    head, _, tail = text.partition("\nDIMERVIZ phase settle")
    phases = {"insertion": _loops(head), "settling": _loops(tail)}
    total = _loops(text)
    m = _SCHEDULE.search(text)
    if m:
        schedule = dict(zip(("per_batch", "every_steps", "n", "by_step"), map(int, m.groups())))
    inserted = _insertions(text)
    q = re.search(r"^DIMERVIZ quench from step (\d+)", text, re.M)
    return {
        "lammps_loop_seconds": total["lammps_loop_seconds"],
        "atom_steps": total["atom_steps"],
        "quench_from_step": int(q.group(1)) if q else None,
        "phases": phases,
        "insertion": {"schedule": schedule, "end_step": inserted[-1][0] if inserted else None},
    }


def _insertions(text: str) -> list[tuple[int, int]]:
    return [(int(s), int(float(k))) for k, s in _INSERTED.findall(text)]


def deposition_rate(params: PourParams, log_text: str) -> dict:
    """The deposition rate asked for, scheduled and realised, from ``log.lammps``'s text (sqrt(gd)).

    ``requested``: ``params.rate`` (0: none asked; fix pour's fraction). ``scheduled``: what fix
    pour's announced batch and period deliver when every batch is full. ``realised``: particle
    volume in over floor area and insertion time, the time being the batches used times the
    period (each batch stands for one period of a steady stream; the last batch counts whole), so
    a batch that fix pour could not fill lowers it. ``realised_number``: the same in particles per
    d^2 per sqrt(d/g). ``short_batches``: batches fix pour placed fewer than asked in (its warning
    "Fewer insertions than requested"; LAMMPS prints at most 100 warnings).
    """
    m = _SCHEDULE.search(log_text)
    counts = _insertions(log_text)
    dt = params.resolved.dt
    out = {
        "requested": float(params.rate),
        "scheduled": params.scheduled_rate,
        "realised": None,
        "realised_number": None,
        "batches": None,
        "short_batches": log_text.count("Fewer insertions than requested"),
    }
    if m is None or not counts:
        return out
    every = int(m.group(2))
    n_in = counts[-1][1]
    # fix pour's batches fall on steps 1, 1 + every, ...; the last one used is the last at or before the
    # first progress line that shows the final count
    end = next(step for step, k in counts if k == n_in)
    if params.insert_every:  # a batch at every K-step run as well: the time to the end, not batches
        t = end * dt
    else:
        batches = (end - 1) // every + 1
        t = batches * every * dt
        out["batches"] = batches
    out["realised_number"] = n_in / (params.box**2 * t)
    out["realised"] = out["realised_number"] * params.particle_volume
    return out


def insertion_counts(log: Path | str) -> list[tuple[int, int]]:
    """(step, particles inserted) at each progress line of the insertion phase of ``log.lammps``."""
    return _insertions(Path(log).read_text(errors="replace"))
