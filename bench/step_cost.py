"""What one pour step costs, and what makes it cheaper without touching the physics (bench rows 8a
and 8e: ``python bench/run.py --only steps,ranks --work runs/bench [--settled RUN]``).

Each variant runs the pour's own deck (``in.pour`` or the settling chunk of
``restore.in``) with LAMMPS variables overridden on the command line (``-var``),
so the physics is the deck's and only the named setting changes. ``insertion_variant``
pours from scratch for ``max_steps`` steps (the insertion phase, when particles
fall through the box and neighbour lists are rebuilt often); ``settling_variant``
continues a pour from its ``checkpoint.restart`` for ``steps`` steps (a pile,
as in the settling phase). ``timing`` reads LAMMPS' loop time, steps and atom-steps per
second off the log, and its own breakdown (Pair, Neigh, Comm, Modify, Output, Other)
where a run prints it.
"""

from __future__ import annotations

import json
import re
import shutil
import subprocess
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent))

import sim  # noqa: E402
from dimerbase.rundir import RunDirectory  # noqa: E402
from sim import lammps_env  # noqa: E402
from sim.deck import write_run_directory  # noqa: E402

LOOP = re.compile(r"Loop time of (\S+) on (\d+) procs for (\d+) steps with (\d+) atoms")
SECTION = re.compile(
    r"^(Pair|Bond|Kspace|Neigh|Comm|Output|Modify|Other)\s*\|\s*(\S+)\s*\|\s*(\S+)\s*\|\s*(\S+)\s*\|"
    r"\s*(\S+)\s*\|\s*(\S+)",
    re.M,
)
BUILDS = re.compile(r"^Neighbor list builds = (\d+)", re.M)

# name -> (LAMMPS variables, np, omp threads); the first is the reference. "before" is the
# deck before 2026-12-14 (shear history kept, 3 d ghost cutoff, LAMMPS' default MPI layout).
BEFORE = {"contact_model": "hooke/history", "comm_cutoff": "3.0", "procs_z": "*"}
VARIANTS = {
    "before": (dict(BEFORE), 1, 1),
    "current": ({}, 1, 1),
    "shear history kept": ({"contact_model": "hooke/history"}, 1, 1),
    "ghost cutoff 3 d": ({"comm_cutoff": "3.0"}, 1, 1),
    "skin 0.2": ({"skin": "0.2", "comm_cutoff": "1.2"}, 1, 1),
    "skin 0.5": ({"skin": "0.5", "comm_cutoff": "1.5"}, 1, 1),
    "omp styles 1 thread": ({"__suffix": "omp"}, 1, 1),
}


def lmp(cwd: Path, deck: str, variables: dict, np_: int, omp: int) -> str:
    suffix = variables.pop("__suffix", None)
    cmd = lammps_env.lmp_command(np_, omp) + ["-in", deck, "-nocite", "-log", "log.lammps", "-screen", "none"]
    if suffix and omp == 1:
        cmd += ["-sf", suffix, "-pk", "omp", "1"]
    for k, v in variables.items():
        cmd += ["-var", k, v]
    r = subprocess.run(cmd, cwd=cwd, env=lammps_env.subprocess_env(omp), capture_output=True, text=True)
    log = (cwd / "log.lammps").read_text(errors="replace")
    if r.returncode != 0:
        err = [l for l in log.splitlines() if "ERROR" in l]
        raise RuntimeError(f"{cwd}: LAMMPS failed: {err[-1] if err else r.stdout[-500:]}")
    return log


def timing(log: str) -> dict:
    loops = LOOP.findall(log)
    secs = sum(float(t) for t, *_ in loops)
    steps = sum(int(s) for _, _, s, _ in loops)
    atom_steps = sum(int(s) * int(a) for _, _, s, a in loops)
    out = {"loop_seconds": secs, "steps": steps, "atom_steps_per_second": atom_steps / secs if secs else None}
    sections = {m.group(1): float(m.group(6)) for m in SECTION.finditer(log)}
    if sections:
        out["breakdown_percent"] = sections
    builds = BUILDS.findall(log)
    if builds:
        out["neighbor_builds"] = int(builds[-1])
    return out


def insertion_variant(params: sim.PourParams, work: Path, name: str, variables: dict, np_: int, omp: int) -> dict:
    d = work / re.sub(r"[^\w.-]+", "_", name)
    shutil.rmtree(d, ignore_errors=True)
    write_run_directory(params, d)
    return timing(lmp(d, "in.pour", dict(variables), np_, omp))


def settling_variant(src: Path, work: Path, name: str, variables: dict, np_: int, omp: int, steps: int) -> dict:
    d = work / re.sub(r"[^\w.-]+", "_", name)
    shutil.rmtree(d, ignore_errors=True)
    params = sim.PourParams.from_dict(json.loads(RunDirectory(src).file(RunDirectory.PARAMS).read_text()))
    write_run_directory(params, d)  # today's templates, the pour's own parameters
    for name in ("checkpoint.restart", "checkpoint.restart.rigid"):
        shutil.copy(src / name, d / name)
    head = [l for l in (d / "in.resume").read_text().splitlines() if l.startswith("variable")]
    cmds = [c.strip() for c in variables.pop("__cmds", "").split("/") if c.strip()]
    deck = "\n".join(head + ["include restore.in", *cmds, "thermo 1000", f"run {steps}", ""])
    (d / "in.bench").write_text(deck)
    return timing(lmp(d, "in.bench", dict(variables), np_, omp))
