"""Run a pour: write the deck into a run directory, run LAMMPS, record run.json.

The run directory (``dimerbase.rundir.RunDirectory``: its file names, dt, state and doubts, read
by everything downstream) holds:

``params.json``   the inputs (written first; a directory holding other params is refused)
``in.pour``       the deck (``lmp -in in.pour`` runs it by hand in this folder),
``in.resume``     the same model continued from ``checkpoint.restart``,
``model.in``, ``settle.in``, ``restore.in``, ``checkpoint.in``, ``molecules.in`` with its ``dimer_*.mol``
                  templates (``PourParams.orientation``), ``floor.in`` (rough floor only)
                  what the decks include,
``log.lammps``    LAMMPS' log
``traj.dump``     (optional) a trajectory of all atoms (frozen floor too): id mol type x y z vx vy vz,
                  %.17g, so any frame reads as a packing
``final.dump``    final configuration, %.17g, columns id mol type radius x y z ix iy iz vx vy vz
                  (type 2 = frozen rough-floor spheres, mol = body id; at alpha = 1 mol = atom id),
``bodies.dump``   per dimer: mol, centre of mass and orientation quaternion (rigid/local),
``run.json``      written last and atomically: a run directory without it is unfinished.

Every file LAMMPS writes is written under a ``.tmp`` name and renamed by the deck.

Insertion schedule
------------------
fix pour announces "Particle insertion: P every F steps, N by step S" and means
to insert a batch of P every F steps (F: the time to fall through the slab, so
a batch has left the slab before the next). In this LAMMPS version it also
inserts at the first step of every run that LAMMPS sets up (seen in the log: a
deck that inserted in a loop of ``run 1000`` for progress got 83, 156, 234 ...
dimers at steps 1000, 2000, 3000: a batch every 1,000 steps instead of every
2,828 at alpha = 1.4, N = 2000, almost three times the protocol's flux). The
copies of ``fix_pour.cpp`` searchable here are older than this behaviour, so its
hook (the fix re-arming ``next_reneighbor`` when a run is set up) is inferred; the
remedy is verified: ``in.pour`` runs its loop with ``run K pre no`` after the
first run, so no set-up happens between the runs and the schedule is fix pour's
own, as in one long run. ``run.json`` records the announced schedule; the tests
check the counts against it.

Exact resume
------------
A restart file does not carry everything a running LAMMPS holds: after
``read_restart`` the neighbour lists are rebuilt in another order (so force sums
round differently), fix rigid/small rebuilds its bodies, and atoms are sorted
anew. A pour resumed from a checkpoint therefore drifted away from the
uninterrupted pour of the same seed (by 1e-3 d after 40,000 steps). So the
uninterrupted pour takes the resumed path too: after every checkpoint it
``clear``\\ s LAMMPS and restores the checkpoint (``settle.in``, ``restore.in``),
exactly as ``in.resume`` does in a new process. Resuming then repeats the same
operations on the same file, and the final state is bitwise that of the
uninterrupted pour on one process (tested). Under MPI (``np > 1``) or with
OpenMP threads the same holds only if the resumed pour runs on the same layout;
``run.json`` says ``resume_exact`` accordingly. Restarting costs a restart read
and one set-up per chunk (``chunk`` = 10,000 steps by default): the demo pour
(600 dimers, 84,000 steps) spends 0.9% of its wall time outside LAMMPS' run loops,
restarts and all file writing included.
fix pour itself is not restartable, so there is no checkpoint before insertion
is complete: a pour killed during insertion starts over (and, being
deterministic, still ends in the same state).

Cost of a step
--------------
Three deck settings make a step cheaper without changing the physics
(``bench/step_cost.py``, bench row 8a): the contact model is ``gran/hooke``, not
``gran/hooke/history`` (with xmu = 0 the shear history never acts, so keeping it
was pure cost; the trajectory is bitwise the same, tested); the ghost cutoff is
the neighbour cutoff 1 + skin instead of 3 d (a dimer's far sphere is at most
l <= 1 d from its owner, well inside it; bitwise the same, tested); and MPI ranks
split the box in x and y only (``processors * * 1``): LAMMPS' default splits the
tall box along z, so one rank held the dense pile and the other the falling
particles. Without pair history, OpenMP pours restore from their checkpoints too.
``--np auto`` picks 2 ranks from ``NP_AUTO_MIN_DIMERS`` particles up.
"""

from __future__ import annotations

import json
import math
import os
import re
import subprocess
import sys
import time
from pathlib import Path

from dimerbase.atomic import atomic_path, is_temporary, write_json
from dimerbase.errors import DimervizError
from dimerbase.processes import LOCK_NAME, DirectoryInUse, DirectoryLock, end_with_parent, usable_cores
from dimerbase.progress import progress_bar
from dimerbase.rundir import RunDirectory

from . import lammps_env
from .deck import write_run_directory
from .log import deposition_rate, parse_log
from .params import PourInputError, PourParams

__all__ = [
    "pour",
    "snapshot",
    "auto_np",
    "step_cost_record",
    "PourError",
    "PourBlowUp",
    "drop_height",
    "NP_AUTO_MIN_DIMERS",
]

R = RunDirectory  # the file names, shared with everything that reads a run directory
# what a pour that starts over removes (a killed pour's leftovers, and LAMMPS' temporary names)
PARTIAL = (
    R.LAYOUT,
    R.FINAL,
    R.BODIES,
    R.CHECKPOINT,
    R.CHECKPOINT + ".rigid",
    R.TRAJECTORY,
    R.LOG,
    R.RUN,
    R.FINAL + ".tmp",
    R.BODIES + ".tmp",
    R.CHECKPOINT + ".tmp",
    R.CHECKPOINT + ".tmp.rigid",
)

BLOWUP_MARKERS = {
    "Rigid body atoms": "LAMMPS lost track of rigid-body atoms",
    "Fix halt condition for fix-id blowup": "an overlap exceeded max_overlap",
    "Lost atoms": "atoms were lost",
    "Out of range atoms": "atoms moved out of range",
    "Non-numeric atom coords": "coordinates became NaN",
}


class PourError(DimervizError):
    """LAMMPS stopped with an error; the message carries LAMMPS' text and the deck line. A DimervizError
    (as PourInputError, PourBlowUp and lammps_env.LammpsNotFound are): one thing to catch, one kind of message."""


class PourBlowUp(PourError):
    """The integration blew up (timestep too large for the stiffness)."""


def drop_height(params: PourParams, pile_top: float) -> dict:
    """How far inserted particles fell (d): fix pour starts them at the free-fall speed from the region's top.

    ``onto_floor``: the region's top above the floor (the first particles' fall);
    ``onto_pile``: the region's top above ``pile_top``, the settled pile's highest sphere centre
    (the deck's ``v_ztop``, printed on its result line: the last step's, within 1e-14 d of the
    final dump's, whose rigid-body atoms the final ``run 0`` places anew), for the last ones.
    """
    onto_pile = params.slab_top_last - pile_top  # insertion = "rising": the last batch's raised region
    return {"onto_floor": params.drop_height, "onto_pile": onto_pile, "pile_top": pile_top}


def _check_directory(params: PourParams, out: Path) -> dict | None:
    """Refuse a directory (existing, locked) holding something else; return run.json if this run is done."""
    pj = out / R.PARAMS
    if not pj.exists():
        for f in out.iterdir():  # a pour killed while it wrote its first file, params.json, left its temporary
            if is_temporary(f.name, R.PARAMS):
                f.unlink(missing_ok=True)
        if any(f.name != LOCK_NAME for f in out.iterdir()):
            raise PourInputError(
                f"output directory {out} is not empty and holds no dimerviz run (no params.json); choose a new --out"
            )
        return None
    try:
        old = json.loads(pj.read_text())
    except json.JSONDecodeError as e:
        raise PourInputError(f"{pj} is corrupt ({e}); remove the directory or choose a new --out") from None
    diff = PourParams.changed_fields(old, params.to_dict())
    if diff:
        raise PourInputError(
            f"output directory {out} holds a different run (differs in "
            + ", ".join(f"{k}: {a!r} there, {b!r} asked" for k, (a, b) in diff.items())
            + "); choose a new --out"
        )
    rj = out / R.RUN
    if rj.exists():
        return json.loads(rj.read_text())
    return None


class _Progress:
    """Progress on stderr: inserted / N, then log10 of kinetic energy against the threshold."""

    def __init__(self, params: PourParams, enabled: bool) -> None:
        self.params, self.enabled, self.bar, self.phase = params, enabled, None, None
        self.ke0 = None

    def _open(self, **kw):
        if self.bar is not None:
            self.bar.close()
        if self.enabled:
            self.bar = progress_bar(**kw)

    def inserted(self, k: int, step: int) -> None:
        if self.phase != "insert":
            self.phase = "insert"
            self._open(total=self.params.n, desc="inserting", unit="particle")
        if self.bar is not None:
            self.bar.n = k
            self.bar.set_postfix_str(f"step {step}")

    def settle_phase(self) -> None:
        self.phase = "settle"
        self._open(total=None, desc="settling", bar_format="{desc}: {postfix} [{elapsed}]")

    def thermo(self, step: int, ke: float) -> None:
        if self.phase == "settle" and self.bar is not None:
            thr = self.params.resolved.ke_threshold
            self.bar.set_postfix_str(f"step {step}, KE/particle {ke:.2e} mgd -> {thr:.0e}")

    def close(self) -> None:
        if self.bar is not None:
            self.bar.close()
            self.bar = None


_THERMO = re.compile(r"^\s*(\d+)\s+(\S+)\s+(\S+)\s+(\S+)\s+(\S+)\s*$")  # step ndim keper maxov kebulk


def _run_lammps(cmd, cwd: Path, env, progress: _Progress, log_tail: list[str]) -> int:
    parent = os.getpid()
    proc = subprocess.Popen(
        cmd,
        cwd=cwd,
        env=env,
        stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT,
        text=True,
        bufsize=1,
        preexec_fn=lambda: end_with_parent(parent),
    )
    in_thermo = False
    try:
        for line in proc.stdout:
            log_tail.append(line.rstrip("\n"))
            del log_tail[:-60]
            if line.startswith("DIMERVIZ inserted"):
                f = line.split()
                progress.inserted(int(float(f[2])), int(f[6]))
            elif line.startswith("DIMERVIZ phase settle"):
                progress.settle_phase()
            elif "v_keper" in line:
                in_thermo = True
            elif in_thermo:
                m = _THERMO.match(line)
                if m:
                    try:
                        progress.thermo(int(m.group(1)), float(m.group(3)))
                    except ValueError:
                        pass
                else:
                    in_thermo = False
        return proc.wait()
    except BaseException:
        proc.kill()
        proc.wait()
        raise


def _lammps_error(log_tail: list[str], params: PourParams, deck: str) -> PourError:
    text = "\n".join(log_tail)
    err = next((l for l in reversed(log_tail) if "ERROR" in l), None)
    last = next((l for l in reversed(log_tail) if l.startswith("Last input line:")), "")
    for marker, what in BLOWUP_MARKERS.items():
        if marker in text:
            p = params.resolved
            return PourBlowUp(
                f"the pour blew up: {what} ({err or marker}). The timestep dt = {p.dt:g} is too large "
                f"for kn = {p.kn:g} mg/d: use a smaller dt (e.g. --dt {p.dt / 3:.2g}) or a harder preset "
                "with its own dt (--preset default or hard)."
            )
    msg = err or (log_tail[-1] if log_tail else "no output")
    return PourError(
        f"LAMMPS stopped running {deck}: {msg.strip()}"
        + (f"\n  {last.strip()}" if last else "")
        + "\n  (full output in log.lammps)"
    )


def _resume_exact(layout: dict) -> bool:
    """Bitwise the uninterrupted pour: never resumed, or only ever run on one process and one thread
    (the layout on which exactness is tested; module docs)."""
    serial = {"np": 1, "omp_threads": 1}
    first = {"np": layout["np"], "omp_threads": layout["omp_threads"]}
    return not layout["resumes"] or all(r == serial for r in [first, *layout["resumes"]])


def _layout(out: Path, np: int, omp_threads: int, resuming: bool) -> dict:
    """The process layout of the first run and of every resume (``layout.json``)."""
    f = out / R.LAYOUT
    now = {"np": int(np), "omp_threads": int(omp_threads)}
    lay = json.loads(f.read_text()) if resuming and f.exists() else {**now, "resumes": []}
    if resuming:
        lay["resumes"].append(now)
    write_json(f, lay)
    return lay


# --np 2 against serial on 2 cores (bench row 8a, settling): 0.82-1.0x at 2,000 dimers, 2.07x at 12,000;
# the crossover lies between, and 6,000 is their geometric mean, not a measurement.
NP_AUTO_MIN_DIMERS = 6000


def auto_np(params: PourParams, cores: int | None = None) -> int:
    """MPI ranks for ``--np auto``: 2 from ``NP_AUTO_MIN_DIMERS`` particles up where 2 cores are free, else 1.

    Below the crossover a second rank costs more in communication than it saves (bench row 8a);
    more than 2 ranks were not measured (this machine has 2 cores), so auto never picks them.
    """
    cores = usable_cores() if cores is None else cores
    return 2 if params.n >= NP_AUTO_MIN_DIMERS and cores >= 2 else 1


def pour(
    params: PourParams,
    out: Path | str,
    *,
    np: int = 1,
    omp_threads: int = 1,
    resume: bool = False,
    progress: bool = True,
    quiet: bool = False,
) -> dict:
    """Pour ``params`` into run directory ``out``; return the run's metadata (run.json).

    A finished run with equal params is returned as is (idempotent), with
    ``"reused": True`` added (run.json itself is not touched). With
    ``resume=True`` an unfinished run continues from its last checkpoint (taken
    after insertion is complete and after every ``chunk`` steps); without a
    checkpoint, or without ``resume``, it starts over. How it started is run.json's ``start``,
    and a ``Note:`` on stderr unless it poured fresh or ``quiet``. Every finished pour's
    atom-steps per second is added to this machine's record (:func:`step_cost_record`).

    Raises
    ------
    PourInputError  bad parameters, ``out`` holds another run, or another process is pouring into it.
    PourBlowUp      the integration blew up (dt too large).
    PourError       any other LAMMPS error, with LAMMPS' message and deck line.
    """
    if not isinstance(params, PourParams):
        raise TypeError("params must be a sim.PourParams")
    if int(np) < 1 or int(omp_threads) < 1:
        raise PourInputError(f"np = {np!r} and omp_threads = {omp_threads!r} must be >= 1")
    out = Path(out)
    if out.exists() and not out.is_dir():
        raise PourInputError(f"output {out} exists and is not a directory")
    try:
        with DirectoryLock(out, "run directory"):
            return _pour_locked(params, out, np, omp_threads, resume, progress, quiet)
    except DirectoryInUse as e:
        raise PourInputError(str(e)) from None


def _pour_locked(
    params: PourParams, out: Path, np: int, omp_threads: int, resume: bool, progress: bool, quiet: bool
) -> dict:
    done = _check_directory(params, out)
    if done is not None:
        return {**done, "reused": True}

    had_run = (out / R.PARAMS).exists()  # of these params (_check_directory refused others)
    can_resume = resume and (out / R.CHECKPOINT).exists()
    if can_resume:
        start = "resumed from its last checkpoint"
    elif resume and had_run:
        start = (
            "started over from step 0: --resume, but the unfinished pour here has no checkpoint "
            "(killed during insertion)"
        )
    elif resume:
        start = "poured fresh"  # nothing here to resume: a fresh pour is what was asked
    elif had_run:
        start = "started over from step 0: an unfinished pour of these parameters was here (--resume continues one)"
    else:
        start = "poured fresh"
    if start != "poured fresh" and not quiet:
        print(f"Note: {out}: {start}", file=sys.stderr, flush=True)
    if not can_resume:
        for name in PARTIAL:
            (out / name).unlink(missing_ok=True)
    write_run_directory(params, out)

    layout = _layout(out, np, omp_threads, can_resume)
    deck = "in.resume" if can_resume else "in.pour"
    cmd = lammps_env.lmp_command(np, omp_threads) + ["-in", deck, "-nocite"]
    if not can_resume:
        cmd += ["-log", R.LOG]
    else:
        cmd += ["-log", "none"]  # in.resume appends to log.lammps itself
    env = lammps_env.subprocess_env(omp_threads)
    prog = _Progress(params, progress)
    tail: list[str] = []
    t0 = time.perf_counter()
    try:
        rc = _run_lammps(cmd, out, env, prog, tail)
    finally:
        prog.close()
    wall = time.perf_counter() - t0
    if rc != 0:
        raise _lammps_error(tail, params, str(out / deck))

    result = next((l for l in reversed(tail) if l.startswith("DIMERVIZ result")), None)
    if result is None or not (out / R.FINAL).exists():
        raise PourError(f"LAMMPS finished {out / deck} without writing {R.FINAL}; see {out / R.LOG}")
    f = result.split()
    res = dict(zip(f[2::2], f[3::2]))
    settled = res["settled"] == "1"
    n_in = int(float(res["ndim"]))
    stats = parse_log(out / R.LOG)
    meta = {
        "params": params.to_dict(),
        "resolved": {**params.resolved.__dict__, "kn_lammps": params.resolved.kn * math.pi / 6},
        "slab": list(params.slab),
        "pile_height_estimate": params.pile_height,
        "pile_top_estimate": params.pile_top,
        "drop_height": drop_height(params, float(res["ztop"])),
        "deposition_rate": deposition_rate(params, (out / R.LOG).read_text(errors="replace")),
        "lammps_version": lammps_env.lammps_version(),
        "np": int(np),
        "omp_threads": int(omp_threads),
        "resumed": bool(layout["resumes"]),
        "start": start,
        "resume_exact": _resume_exact(layout),
        "steps": int(res["step"]),
        "wall_seconds": wall,
        **stats,
        "atom_steps_per_second": stats["atom_steps"] / stats["lammps_loop_seconds"]
        if stats["lammps_loop_seconds"]
        else None,
        "final_ke_per_particle": float(res["ke"]),
        "final_bulk_ke_per_particle": float(res["kebulk"]),
        # no pair of different particles within a diameter: LAMMPS' min over none is 1e20 (overlap -1e20)
        "max_overlap": float(res["maxov"]) if float(res["maxov"]) > -1.0 else None,
        "n_inserted": n_in,
        "all_inserted": n_in == params.n,
        "settled": settled and n_in == params.n,
        "files": {
            "final": R.FINAL,
            "bodies": R.BODIES if params.is_dimer else None,
            "log": R.LOG,
            "trajectory": R.TRAJECTORY if params.traj_every else None,
        },
    }
    write_json(out / R.RUN, meta)
    record_step_cost(meta)
    return meta


def _cost_file() -> Path:
    base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    return Path(base) / "dimerviz" / "step_cost.json"


STEP_COST_KEEP = 200  # the newest pours kept in the record
STEP_COST_MIN_STEPS = 20_000


def record_step_cost(meta: dict) -> None:
    """Append this pour's cost to the machine's record (best effort: a cache, never an error). Pours of
    fewer than STEP_COST_MIN_STEPS steps are left out: their set-up, not their steps, is their cost."""
    if not meta.get("atom_steps_per_second") or meta.get("steps", 0) < STEP_COST_MIN_STEPS:
        return
    entry = {k: meta["params"][k] for k in ("alpha", "n", "preset")}
    entry.update(np=meta["np"], omp_threads=meta["omp_threads"], atom_steps_per_second=meta["atom_steps_per_second"])
    try:
        f = _cost_file()
        old = json.loads(f.read_text()) if f.exists() else []
        f.parent.mkdir(parents=True, exist_ok=True)
        write_json(f, (old + [entry])[-STEP_COST_KEEP:])
    except (OSError, ValueError):
        pass


def step_cost_record(min_n: int = 1000) -> dict | None:
    """The step cost of the pours finished on this machine: median atom-steps per second of the
    one-rank, one-thread pours of at least ``min_n`` particles (``n``: how many), or None."""
    try:
        rec = json.loads(_cost_file().read_text())
    except (OSError, ValueError):
        return None
    rates = sorted(
        e["atom_steps_per_second"] for e in rec if e.get("np") == 1 and e.get("omp_threads") == 1 and e["n"] >= min_n
    )
    if not rates:
        return None
    return {"atom_steps_per_second": rates[len(rates) // 2], "n": len(rates)}


SNAPSHOT_DECK = """# the last checkpoint's state, written as final.dump's columns (sim.snapshot)
include         restore.in
run             0 post no
print           "DIMERVIZ snapshot step $(step)"
if "${{is_dimer}} == 0" then "variable aid atom id" "set group dimers mol v_aid"
write_dump      all custom {dump} id mol type radius x y z ix iy iz vx vy vz modify format float %.17g sort id
"""


def snapshot(out: Path | str, dump: Path | str) -> int:
    """Write the state of run directory ``out``'s last checkpoint to ``dump`` and return its step.

    The dump has ``final.dump``'s columns and precision, so every reader takes it: a pour that is
    still settling (or was stopped) can be analysed, rendered or exported as it stands. The pour
    may be running meanwhile: the checkpoint files are copied first, and nothing in ``out`` is
    written. A checkpoint exists once insertion is complete (fix pour is not restartable).

    Raises
    ------
    PourInputError  ``out`` holds no pour, or no checkpoint yet.
    PourError       LAMMPS could not restore the checkpoint.
    """
    import shutil
    import tempfile

    out, dump = Path(out), Path(dump)
    rd = RunDirectory(out)
    if rd.params is None or not (out / rd.RESUME_DECK).exists():
        raise PourInputError(f"{out}: no pour here (no params.json and in.resume)")
    if not (out / rd.CHECKPOINT).exists():
        raise PourInputError(
            f"{out}: no checkpoint yet: the first is written when insertion is complete "
            "(fix pour cannot be restarted); try again later"
        )
    params = PourParams.from_dict(rd.params)
    variables = [line for line in (out / rd.RESUME_DECK).read_text().splitlines() if line.startswith("variable")]
    for _ in range(2):  # a checkpoint being renamed as we copy: the second copy is whole
        with tempfile.TemporaryDirectory(prefix="dimerviz-snapshot-") as tmp:
            tmp = Path(tmp)
            for f in out.iterdir():
                if f.is_file() and (f.suffix in (".in", ".mol") or f.name.startswith(rd.CHECKPOINT)):
                    if f.name not in (rd.RESUME_DECK, "in.pour") and not f.name.endswith(".tmp"):
                        shutil.copy2(f, tmp / f.name)
            (tmp / "snapshot.in").write_text("\n".join(variables) + "\n" + SNAPSHOT_DECK.format(dump="snapshot.dump"))
            cmd = [str(lammps_env.lmp_binary()), "-in", "snapshot.in", "-var", "traj_every", "0", "-log", "none"]
            r = subprocess.run(cmd, cwd=tmp, env=lammps_env.subprocess_env(), capture_output=True, text=True)
            m = re.search(r"^DIMERVIZ snapshot step (\d+)", r.stdout, re.M)
            if r.returncode == 0 and m and (tmp / "snapshot.dump").exists():
                with atomic_path(dump) as part:
                    shutil.copyfile(tmp / "snapshot.dump", part)
                return int(m.group(1))
    tail = "\n".join((r.stdout + r.stderr).strip().splitlines()[-5:])
    raise PourError(f"{out}: LAMMPS could not restore the checkpoint of this {params.alpha:g} pour:\n{tail}")
