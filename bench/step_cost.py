"""What one pour step costs, and what makes it cheaper without touching the physics.

    python bench/step_cost.py insertion --alpha 2 --n 2000 --box 10 --steps 60000 --work runs/steps
    python bench/step_cost.py settling --from RUN_DIR --steps 5000 --work runs/steps

Each variant runs the pour's own deck (``in.pour`` or the settling chunk of
``restore.in``) with LAMMPS variables overridden on the command line (``-var``),
so the physics is the deck's and only the named setting changes. ``insertion``
pours from scratch for ``--steps`` steps (the insertion phase, when particles
fall through the box and neighbour lists are rebuilt often); ``settling``
continues a pour from its ``checkpoint.restart`` for ``--steps`` steps (a pile,
as in the settling phase). Variants run one after the other, each ``--repeats``
times, and the table gives the median LAMMPS loop time and its ratio to the
first variant (today's settings) of the same invocation, plus LAMMPS' own
breakdown (Pair, Neigh, Comm, Modify, Output, Other) where a run prints it.
"""

from __future__ import annotations

import argparse
import json
import re
import shutil
import statistics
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


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("phase", choices=["insertion", "settling"])
    ap.add_argument("--alpha", type=float, default=2.0)
    ap.add_argument("--n", type=int, default=2000)
    ap.add_argument("--box", type=float, default=10.0)
    ap.add_argument("--floor", default="flat")
    ap.add_argument("--steps", type=int, default=60000)
    ap.add_argument("--from", dest="src", type=Path, help="run directory with checkpoint.restart (settling)")
    ap.add_argument("--variants", default=",".join(VARIANTS), help="comma-separated names of VARIANTS")
    ap.add_argument(
        "--extra",
        action="append",
        default=[],
        help="extra variant NAME=var:value;var:value[@np][#omp], e.g. 'procs 2 1 1=procs:2 1 1@2'",
    )
    ap.add_argument("--repeats", type=int, default=1)
    ap.add_argument("--work", type=Path, default=Path("runs/steps"))
    ap.add_argument("--json", type=Path, help="write the rows here as well")
    a = ap.parse_args(argv)
    variants = {k: VARIANTS[k] for k in a.variants.split(",") if k}
    for e in a.extra:
        name, spec = e.split("=", 1)
        omp = int(spec.rsplit("#", 1)[1]) if "#" in spec else 1
        spec = spec.rsplit("#", 1)[0]
        np_ = int(spec.rsplit("@", 1)[1]) if "@" in spec else 1
        spec = spec.rsplit("@", 1)[0]
        vs = dict(kv.split(":", 1) for kv in spec.split(";") if kv)
        variants[name] = (vs, np_, omp)
    a.work.mkdir(parents=True, exist_ok=True)
    params = sim.PourParams(alpha=a.alpha, n=a.n, box=a.box, protocol="dimerviz-1", floor=a.floor, max_steps=a.steps)
    rows = {}
    for name, (vs, np_, omp) in variants.items():
        runs = []
        for _ in range(a.repeats):
            if a.phase == "insertion":
                runs.append(insertion_variant(params, a.work / a.phase, name, vs, np_, omp))
            else:
                runs.append(settling_variant(a.src, a.work / a.phase, name, vs, np_, omp, a.steps))
        row = dict(runs[-1])
        row["loop_seconds"] = statistics.median(r["loop_seconds"] for r in runs)
        row["repeats"] = [r["loop_seconds"] for r in runs]
        row.update(np=np_, omp=omp, variables=vs)
        rows[name] = row
        base = next(iter(rows.values()))["loop_seconds"]
        bd = row.get("breakdown_percent", {})
        print(
            f"{name:28s} {row['loop_seconds']:8.2f} s  x{base / row['loop_seconds']:5.2f}  "
            f"{row['steps']} steps  builds {row.get('neighbor_builds', '-')}  "
            + " ".join(f"{k} {v:.0f}%" for k, v in bd.items()),
            flush=True,
        )
    if a.json:
        a.json.write_text(json.dumps(rows, indent=1))
    return rows


if __name__ == "__main__":
    main()
