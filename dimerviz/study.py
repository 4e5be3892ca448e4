"""Studies: pour and analyse every point of a sweep of pour choices, then aggregate over seeds.

A study is a product: ``presets`` x ``alphas`` x ``seeds`` x the *points*, where the points are
the full product of the ``grid`` axes (any ``sim.PourParams`` field, a list of values each) and
any number of named ``variants`` (one-off combinations of fields, each applied to the grid's
baseline: the first value of every axis). Every run is a ``sim`` run directory named by the
fields it differs by from the study's base, in PourParams' field order (``floor-flat_rate-0.05_a1.4_s2``; the base is
``sim.PourParams(alpha, seed, n, box, **pour)``), so a study grows in place: adding a value, a
seed, a variant or an axis whose first value is the base's leaves every finished run where it is.

Layout of a study directory (signac's workspace of state points is the model)::

    study.json                 the spec (the latest that ran) and where it came from
    runs/<name>/               a sim run directory (params.json: every field) + analysis.json
    summary.json, summary.csv  per point: mean and standard error over seeds of every scalar
    figures/*.png, report.html written by :mod:`dimerviz.report`

Resumable and idempotent: a finished run (its ``analysis.json`` exists, written atomically and
last) is skipped; an unfinished pour resumes from its checkpoint (``sim.pour(resume=True)``); a run
directory whose params.json differs from what the spec now asks is refused before anything runs,
naming the runs and the fields. One code path runs everywhere: runs are tasks submitted to a
``concurrent.futures.Executor``, a local process pool (``--jobs``) or a Dask cluster's
(``Client.get_executor()``, ``--scheduler``). Ctrl-C stops the workers and their pours at once:
finished runs are kept, running ones resume from their last checkpoint on the next run.

Standard error: s / sqrt(k) over the k seeds (sample standard deviation s, ddof = 1; NaN for one).
"""

from __future__ import annotations

import json
import sys
import time
from concurrent.futures import ProcessPoolExecutor, as_completed
from pathlib import Path

import numpy as np

from dimerbase.atomic import write_json
from dimerbase.errors import DimervizError
from dimerbase.processes import DirectoryLock, end_with_parent
from dimerbase.progress import progress_bar
from dimerbase.rundir import RunDirectory

from .study_spec import Run, StudySpec
from .study_summary import aggregate, run_row

__all__ = ["run_study", "run_one", "plan", "adopt", "adoptable", "finished_pours", "runs_left_out"]


def run_one(spec: StudySpec, run: Run, root: str) -> dict:
    """Pour (or resume, or reuse) and analyse one run of ``spec``; return its row.

    A task for a process pool or a dask cluster: its arguments pickle (a frozen StudySpec and Run do).
    """
    import warnings

    import sim

    from .analysis import analyze
    from .readers import DoubtfulInputWarning, read_packing

    folder = Path(root) / "runs" / run.name
    done = folder / RunDirectory.ANALYSIS
    if done.exists():
        return run_row(json.loads(done.read_text()), run, reused=True)
    t0 = time.perf_counter()
    meta = sim.pour(sim.PourParams(**run.pour), folder, resume=True, progress=False, quiet=True)
    t_pour = time.perf_counter() - t0
    t0 = time.perf_counter()
    with warnings.catch_warnings():  # the run's doubts are recorded in its row (settled, resumed), said once
        warnings.simplefilter("ignore", DoubtfulInputWarning)
        res = analyze(read_packing(folder), floor_cut=spec.floor_cut, top_cut=spec.top_cut)
    d = res.to_dict()
    d["run"] = {
        "name": run.name,
        "point": run.point,
        "variant": run.variant,
        "fields": run.fields,
        "preset": run.preset,
        "alpha": run.alpha,
        "seed": run.seed,
        "steps": meta["steps"],
        "settled": meta["settled"],
        "resumed": meta["resumed"],
        "resume_exact": meta.get("resume_exact", True),
        "pour_wall_seconds": meta["wall_seconds"],
        "study_pour_seconds": t_pour,
        "analysis_seconds": time.perf_counter() - t0,
        "lammps_version": meta.get("lammps_version"),
        "deposition_rate": meta.get("deposition_rate"),
        "drop_height": meta.get("drop_height"),  # the study's fall_height (study_summary.fall_height)
        "floor_cut": spec.floor_cut,
        "top_cut": spec.top_cut,
    }
    if spec.replay and run.pour["traj_every"]:
        from .replay import replay

        write_json(folder / "replay.json", replay(folder, every=spec.replay, floor_cut=spec.floor_cut,
                                                   top_cut=spec.top_cut))  # fmt: skip
    write_json(done, d)  # last: its presence means the run is finished
    return run_row(d, run, reused=False)


# -- the plan: what a run of the study would do (--dry-run) --------------------------
# Atom-steps per second of one core with the paper's deck, the fallback when no pour of this
# machine is on record (docs/performance.md: 1.6e6 for 2,000 alpha 1.4 dimers, default preset).
FALLBACK_ATOM_STEPS_PER_SECOND = 1.6e6


def _status(folder: Path) -> str:
    if (folder / RunDirectory.ANALYSIS).exists():
        return "done"
    from dimerbase.processes import LOCK_NAME, DirectoryInUse

    if (folder / LOCK_NAME).exists():  # a pour holds it, or held it and died (then the lock is stale)
        try:
            DirectoryLock(folder).acquire().release()
        except DirectoryInUse as e:
            return f"running (pid {e.pid})"
    rd = RunDirectory(folder)
    if rd.run is not None:
        return "poured (to analyse)"
    if (folder / rd.CHECKPOINT).exists():
        return "unfinished (resumes)"
    if (folder / rd.PARAMS).exists():
        return "unfinished (restarts)"
    return "new"


def finished_pours(sources) -> list[tuple[Path, dict]]:
    """(folder, params.json) of every finished run directory among ``sources`` (study folders, run
    directories, or folders of them) that holds its packing (final.dump) or, as a study folder
    committed without its dumps does, its analysis (analysis.json); read once for all the runs that
    look for one."""
    out = []
    for src in map(Path, sources):
        dirs = (
            [src] if (src / RunDirectory.PARAMS).exists() else sorted((src / "runs").glob("*")) or sorted(src.glob("*"))
        )
        for d in dirs:
            rd = RunDirectory(d)
            try:
                old = rd.params
            except DimervizError:
                continue
            if old is not None and rd.file(rd.RUN).exists() and (rd.final.exists() or rd.file(rd.ANALYSIS).exists()):
                out.append((d, old))
    return out


def _analysed_as(folder: Path, spec: StudySpec, run: Run) -> bool:
    """Whether ``folder``'s analysis.json serves ``run`` of ``spec`` as it is: analysed with the same
    bulk cuts, and no per-frame replay asked of it (that needs the frames)."""
    try:
        d = json.loads((folder / RunDirectory.ANALYSIS).read_text())["run"]
    except (OSError, ValueError, KeyError):
        return False
    same_cuts = (d.get("floor_cut"), d.get("top_cut")) == (spec.floor_cut, spec.top_cut)
    return same_cuts and not (spec.replay and run.pour["traj_every"])


def adoptable(pours: list[tuple[Path, dict]], spec: StudySpec, run: Run) -> Path | None:
    """The folder of the finished pour among ``pours`` (``finished_pours``) with exactly the parameters
    of ``run`` (``sim.PourParams.same_run``) that can serve it, or None: one with its packing
    (final.dump), or one whose analysis it already is (:func:`_analysed_as`)."""
    import sim

    for d, old in pours:
        if sim.PourParams.same_run(old, run.pour) and (RunDirectory(d).final.exists() or _analysed_as(d, spec, run)):
            return d
    return None


def adopt(spec: StudySpec, root: Path | str, sources) -> list[tuple[str, Path]]:
    """Copy into ``root/runs`` every finished pour of ``sources`` that a run of ``spec`` lacks and that has
    exactly its parameters, so that no pour is repeated across studies (its files bit for bit).

    With its packing (final.dump) the run is analysed anew with this study's cuts; without it (a
    study folder committed without its dumps) its analysis.json is taken when it was made with the
    same cuts, its ``run`` block renamed to this study's run and marked ``adopted_from``. Returns
    (run name, source) of each copied run.
    """
    import shutil

    from dimerbase.processes import LOCK_NAME

    root, done, pours = Path(root), [], finished_pours(sources)
    for run in spec.runs():
        dest = root / "runs" / run.name
        if dest.exists():
            continue
        src = adoptable(pours, spec, run)
        if src is None:
            continue
        tmp = root / "runs" / f".{run.name}.adopting"
        shutil.rmtree(tmp, ignore_errors=True)
        keep = {RunDirectory.ANALYSIS, "replay.json", LOCK_NAME}
        shutil.copytree(src, tmp, ignore=lambda d, names: [n for n in names if n in keep])
        if not RunDirectory(src).final.exists():
            d = json.loads((src / RunDirectory.ANALYSIS).read_text())
            d["run"].update(name=run.name, point=run.point, variant=run.variant, fields=run.fields,
                            adopted_from=str(src))  # fmt: skip
            write_json(tmp / RunDirectory.ANALYSIS, d)
        tmp.rename(dest)  # whole or not at all
        done.append((run.name, src))
    return done


def plan(spec: StudySpec, root: Path | str, adopt_from: tuple = ()) -> dict:
    """Every run with its status and an estimate of its cost; refuses finished runs that the spec changed.

    The estimate: the steps of finished runs of the same point, alpha and preset (median), else fix
    pour's insertion steps plus 1e5 settling steps x (0.001 / dt); times the atoms (2 n
    for dimers); over the median atom-steps per second of this study's finished pours, else of the
    pours recorded on this machine (``sim.step_cost_record``), else FALLBACK_ATOM_STEPS_PER_SECOND.
    """
    import sim

    root = Path(root)
    runs = spec.check_pours()
    pours = finished_pours(adopt_from) if adopt_from else []
    changed, rows, done_steps, rates = [], [], {}, []
    for run in runs:
        folder = root / "runs" / run.name
        rd = RunDirectory(folder)
        old = rd.params if folder.exists() else None
        diff = sim.PourParams.changed_fields(old, run.pour) if old is not None else {}
        if diff:
            changed.append((run, diff))
        done = folder / RunDirectory.ANALYSIS
        if done.exists():
            d = json.loads(done.read_text())["run"]
            if (d.get("floor_cut", spec.floor_cut), d.get("top_cut", spec.top_cut)) != (spec.floor_cut, spec.top_cut):
                changed.append((run, {"floor_cut, top_cut": ((d.get("floor_cut"), d.get("top_cut")),
                                                             (spec.floor_cut, spec.top_cut))}))  # fmt: skip
            done_steps.setdefault((run.point, run.alpha, run.preset), []).append(d["steps"])
        meta = rd.run if folder.exists() else None
        if meta and meta.get("atom_steps_per_second"):
            rates.append(meta["atom_steps_per_second"])
        status = _status(folder)
        if status == "new" and pours:
            src = adoptable(pours, spec, run)
            status = f"adopt from {src}" if src is not None else status
        rows.append((run, status))
    if changed:
        names = ", ".join(r.name for r, _ in changed[:6])
        names += f" and {len(changed) - 6} more" if len(changed) > 6 else ""
        what = "; ".join(sorted({f"{k}: {a!r} there, {b!r} now" for _, diff in changed for k, (a, b) in diff.items()}))
        raise DimervizError(
            f"{root}: {len(changed)} run(s) already poured or analysed with other values than the study now "
            f"asks ({names}; {what}). Put the old values back, or give the new ones a new --out "
            "(or delete those run folders to pour them again)"
        )
    if rates:
        rate, rate_from = float(np.median(rates)), "this study's finished pours"
    else:
        rec = sim.step_cost_record()
        rate, rate_from = (
            (rec["atom_steps_per_second"], f"{rec['n']} pours on this machine")
            if rec
            else (FALLBACK_ATOM_STEPS_PER_SECOND, "no pour measured on this machine yet: docs/performance.md's")
        )
    out = []
    for run, status in rows:
        p = sim.PourParams(**run.pour)
        if (run.point, run.alpha, run.preset) in done_steps:  # this point's own finished runs
            steps = float(np.median(done_steps[(run.point, run.alpha, run.preset)]))
        else:
            batches = -(-p.n // max(1, p.batch_size))
            steps = batches * p.batch_steps + 1e5 * 0.001 / p.resolved.dt
        atoms = p.n * (2 if p.is_dimer else 1)
        seconds = 0.0 if status == "done" or status.startswith("adopt") else steps * atoms / rate
        out.append({"name": run.name, "differs": run.differs, "status": status, "steps": int(steps),
                    "seconds": seconds})  # fmt: skip
    return {"runs": out, "atom_steps_per_second": rate, "rate_from": rate_from}


def _executor(jobs: int, scheduler):
    """A concurrent.futures executor: local processes, or a Dask cluster's."""
    if scheduler is None:  # workers (and through the pour driver their LAMMPS runs) die with this process
        return ProcessPoolExecutor(max_workers=jobs, initializer=end_with_parent), None
    try:
        from dask.distributed import Client
    except ImportError as e:
        raise DimervizError(f"--scheduler needs dask.distributed ({e})") from None
    client = scheduler if isinstance(scheduler, Client) else Client(scheduler, timeout="30s")
    return client.get_executor(pure=False), (None if client is scheduler else client)


def _stop_workers() -> int:
    """Kill this process's worker processes at once (their LAMMPS runs die with them, see
    ``dimerbase.processes.end_with_parent``); return how many were running."""
    import multiprocessing
    import os
    import signal

    kids = multiprocessing.active_children()
    for p in kids:
        try:
            os.kill(p.pid, signal.SIGKILL)
        except ProcessLookupError:
            pass
    return len(kids)


def run_study(
    spec: StudySpec,
    root: Path | str,
    *,
    jobs: int = 2,
    scheduler: object = None,
    progress: bool = True,
    figures: bool = True,
    provenance: dict | None = None,
    adopt_from: tuple = (),
) -> dict:
    """Run every run of ``spec`` under ``root`` (resuming), then aggregate; returns the summary.

    jobs : concurrent pours on this machine (>= 1).
    scheduler : None (local processes, ``jobs`` at a time), a Dask scheduler address
        "tcp://host:port", or a ``dask.distributed.Client``.
    provenance : where the spec came from (config file, command-line overrides), kept
        in ``study.json`` and the report; not part of what a rerun must match.
    adopt_from : other study folders or run directories whose finished pours of equal parameters are
        copied in instead of poured again (:func:`adopt`).

    The study folder is locked while the study runs (:class:`dimerbase.processes.DirectoryLock`):
    a second study on it stops with an error naming this one's PID. Local workers end
    with this process (:func:`dimerbase.processes.end_with_parent`), and so do their pours;
    KeyboardInterrupt (Ctrl-C, SIGINT) kills them at once, says on stderr what was kept and how to go on,
    and is raised again.
    """
    if isinstance(jobs, bool) or not isinstance(jobs, int) or jobs < 1:
        raise DimervizError(f"jobs = {jobs!r}: expected a whole number >= 1 (concurrent pours, --jobs)")
    root = Path(root)
    if root.exists() and not root.is_dir():
        raise DimervizError(f"study folder {root} exists and is not a directory; choose another --out")
    plan(spec, root)  # refuses a changed spec before anything is created
    with DirectoryLock(root, "study folder"):
        for name, src in adopt(spec, root, adopt_from):
            print(f"{name}: adopted from {src} (the same parameters; its pour is not repeated)", file=sys.stderr)
        return _run_study_locked(spec, root, jobs, scheduler, progress, figures, provenance or {})


def runs_left_out(spec: StudySpec, root: Path | str) -> list[str]:
    """Names of the finished runs in study folder ``root`` (runs/NAME/analysis.json) that ``spec`` does not
    name: a study run with fewer seeds or alphas than the folder holds (``--seeds 8`` on a folder of 16)
    writes its own spec to ``study.json``, and the folder's tables, read from that spec, leave these out."""
    named = {run.name for run in spec.runs()}
    runs = Path(root) / "runs"
    found = sorted(p.parent.name for p in runs.glob(f"*/{RunDirectory.ANALYSIS}")) if runs.is_dir() else []
    return [name for name in found if name not in named]


def _run_study_locked(spec, root: Path, jobs, scheduler, progress, figures, provenance) -> dict:
    left = runs_left_out(spec, root)
    if left:
        print(
            f"study: {len(left)} finished run(s) in {root / 'runs'} are not in this study (e.g. {left[0]}); "
            "study.json now names this study's runs, so the folder's tables leave them out until a study "
            "naming them (without the narrower --seeds or --alphas) runs again",
            file=sys.stderr,
        )
    write_json(root / "study.json", {**spec.to_dict(), "provenance": provenance})
    todo = spec.runs()
    ex, own_client = _executor(jobs, scheduler)
    bar = progress_bar(total=len(todo), desc="study", unit="run") if progress else None
    failures, finished = [], 0
    try:
        futures = {ex.submit(run_one, spec, run, str(root)): run for run in todo}
        for f in as_completed(futures):
            run = futures[f]
            try:
                row = f.result()
                finished += 1
                notes = [w for w, bad in (("NOT settled", not row["settled"]), ("resumed", row.get("resumed"))) if bad]
                line = (
                    f"{run.name}: {'reused' if row['reused'] else 'done'} phi_j={row['phi_j']:.4f} "
                    f"z={row['z']:.3f} S={_fmt(row.get('S'))} ({row['wall_seconds']:.0f} s"
                    + "".join(f", {n}" for n in notes)
                    + ")"
                )
            except Exception as e:  # one failed run does not lose the others
                failures.append((run.name, e))
                line = f"{run.name}: FAILED: {e}"
            if bar is not None:
                bar.write(line, file=sys.stderr)
                bar.update()
    except KeyboardInterrupt:  # Ctrl-C, or SIGINT to this process alone: stop now, keep what is done
        ex.shutdown(wait=False, cancel_futures=True)
        killed = _stop_workers() if scheduler is None else 0
        print(
            f"Interrupted: {finished} run(s) finished this time; every finished run is kept in {root / 'runs'}. "
            f"{killed} worker(s) stopped with their pours, which resume from their last checkpoint: rerun the "
            "same command to go on.",
            file=sys.stderr,
        )
        raise
    finally:
        if bar is not None:
            bar.close()
        ex.shutdown(wait=True)
        if own_client is not None:
            own_client.close()
    if failures and len(failures) == len(todo):  # nothing to aggregate: no empty summary
        raise DimervizError(f"all {len(todo)} runs failed, so there is no summary: {_failure_advice(failures)}")
    summary = aggregate(root, spec)
    if figures and summary["points"]:
        from .report import write_report

        write_report(root, summary)
    if failures:
        raise DimervizError(
            f"{len(failures)} of {len(todo)} runs failed (the summary holds the others): {_failure_advice(failures)}"
        )
    return summary


def _fmt(v) -> str:
    return "nan" if v is None or not np.isfinite(v) else f"{v:.4f}"


def _failure_advice(failures: list[tuple[str, BaseException]]) -> str:
    """Why the runs failed (each distinct reason once, with its first run) and whether a rerun can help:
    bad parameters and blow-ups fail the same way again; anything else (a killed worker) may not."""
    reasons: dict[str, str] = {}
    for name, e in failures:
        reasons.setdefault(str(e), name)
    said = "; ".join(f"{name}{' and others' * (n > 1)}: {msg}" for msg, name in list(reasons.items())[:3]
                     for n in [sum(str(e) == msg for _, e in failures)])  # fmt: skip
    if len(reasons) > 3:
        said += f"; and {len(reasons) - 3} other reasons"
    same = all(isinstance(e, DimervizError) for _, e in failures)  # sim's errors are DimervizErrors
    advice = (
        "These inputs fail the same way when rerun: fix them (the pour flags or the study file) first"
        if same
        else "Rerun the same command to retry them (finished runs are kept)"
    )
    return f"{said.rstrip('.')}. {advice}"
