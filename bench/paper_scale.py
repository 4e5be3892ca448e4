"""Pours at the paper's scale with the paper protocol, kept in bench/paper/.

    python bench/paper_scale.py pour  --work runs/protocol [--which NAME,...] [--np 2]
    python bench/paper_scale.py keep  --work runs/protocol     # -> bench/paper/<name>/
    python bench/paper_scale.py watch --work runs/protocol [--every 300]   # while pours settle

``pour``: 12,000 dimers of alpha = 1.4 and 2 and 24,000 spheres, each in a 20 x 20 box (the
paper's "N = 12,000-15,000 ... box of side length ~20d"), default preset, the paper protocol
(and, kept from before the deposition rate, protocol dimerviz-2), ``--np 2``; resumable
(``dimerviz pour --resume``). ``keep`` analyses each
finished run as the paper does (bulk 5 d from floor and top) and keeps, under
``bench/paper/<name>/``, its ``run.json``, ``analysis.json`` and ``final.dump.gz`` (when the
latter is under 5 MB), and writes ``bench/paper/README.md``: the table against the numbers
the paper states.

``watch``: while the pours run, every ``--every`` seconds, the structure of each one's newest
checkpoint (``sim.snapshot``, analysed as ``keep`` does) with its kinetic energy per particle from
the log, appended to ``bench/paper/<name>/settling.json``: how phi_j, z, z_c, S and chi move while
a paper-scale pile settles (it ends when no pour is left running).
"""

from __future__ import annotations

import argparse
import gzip
import json
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(HERE))  # bench/stopping.py's thermo reader

POURS = {
    # the paper protocol before the deposition rate (now named dimerviz-2): fix pour's saturated batch
    "dimers-a2-n12000-s1": dict(alpha=2.0, n=12000, box=20.0, seed=1, preset="default", protocol="dimerviz-2"),
    "spheres-n24000-s1": dict(alpha=1.0, n=24000, box=20.0, seed=1, preset="default", protocol="dimerviz-2"),
    # the paper protocol with its deposition rate (sim.params.PROTOCOLS["paper"])
    "paper-a1.4-n12000-s1": dict(alpha=1.4, n=12000, box=20.0, seed=1, preset="default", protocol="paper"),
    "paper-a2-n12000-s1": dict(alpha=2.0, n=12000, box=20.0, seed=1, preset="default", protocol="paper"),
    "paper-spheres-n24000-s1": dict(alpha=1.0, n=24000, box=20.0, seed=1, preset="default", protocol="paper"),
}
# What the paper states in its text (section 3); None where it gives no number.
DIMERS_2 = {"phi_j": None, "z": 10.28, "z_c": None, "S": -0.16, "chi": None}
SPHERES = {"phi_j": 0.64, "z": 6.14, "z_c": 6.14, "S": None, "chi": None}
PAPER = {
    "dimers-a2-n12000-s1": DIMERS_2,
    "spheres-n24000-s1": SPHERES,
    "paper-a1.4-n12000-s1": {"phi_j": 0.707, "z": 10.28, "z_c": None, "S": -0.16, "chi": 0.32},
    "paper-a2-n12000-s1": DIMERS_2,
    "paper-spheres-n24000-s1": SPHERES,
}
MAX_DUMP_GZ = 5_000_000


def run_dir(work: Path, name: str) -> Path:
    """WORK/a<alpha>/<name>: beside bench/protocol.py's runs of the same alpha (its queue counts them)."""
    return work / f"a{POURS[name]['alpha']:g}" / name


def pour(work: Path, which: list[str], np_: int) -> None:
    for name in which:
        p = POURS[name]
        cmd = [
            str(ROOT / ".venv" / "bin" / "dimerviz"),
            "pour",
            "--resume",
            "--np",
            str(np_),
            "--out",
            str(run_dir(work, name)),
        ] + [a for k, v in p.items() for a in (f"--{k}", str(v))]
        print(" ".join(cmd), flush=True)
        subprocess.run(cmd, check=True)


def ke_trace(run: Path) -> list[list[float]]:
    """[step, KE per particle, bulk KE per particle] at every thermo step of the pour's log (mgd)."""
    from stopping import thermo

    th = thermo(run / "log.lammps", settling_only=False)
    rows = {int(s): [int(s), float(k), float(b)] for s, k, b in zip(th["Step"], th["v_keper"], th["v_kebulk"])}
    return [rows[k] for k in sorted(rows)]


def settling_figure(path: Path) -> Path | None:
    """KE per particle against step (the log) and z, phi_j at each checkpoint looked at (settling.json),
    for the paper-protocol pours at the paper's scale."""
    from dimerviz.panels import pyplot, save_png_figure

    names = [n for n in POURS if POURS[n]["protocol"] == "paper" and (HERE / "paper" / n / "ke.json").exists()]
    if not names:
        return None
    plt = pyplot()
    fig, ax = plt.subplots(1, 3, figsize=(14, 4.2))
    for name, c in zip(names, ["#cc3311", "#4477aa", "#228833"]):
        ke = np.array(json.loads((HERE / "paper" / name / "ke.json").read_text()), float)
        ax[0].semilogy(ke[:, 0], ke[:, 1], color=c, lw=0.8, label=name)
        sf = HERE / "paper" / name / "settling.json"
        # a checkpoint at insertion's end (no KE line yet) is a loose heap, not a settling pile: not drawn
        pts = [p for p in json.loads(sf.read_text()) if p["ke"] is not None] if sf.exists() else []
        if pts:
            st = np.array([p["step"] for p in pts])
            ax[1].plot(st, [p["z"] - pts[-1]["z"] for p in pts], "o-", color=c, label=name)
            ax[2].plot(st, [1e3 * (p["phi_j"] - pts[-1]["phi_j"]) for p in pts], "o-", color=c, label=name)
    ax[0].axhline(1e-8, color="k", lw=0.6, ls="--")
    ax[0].set(xlabel="step", ylabel="KE per particle (mgd)", title="kinetic energy (dashed: the threshold)")
    ax[1].set(xlabel="step", ylabel="z - z(settled)", title="contacts at each checkpoint")
    ax[2].set(xlabel="step", ylabel="1000 (phi_j - phi_j(settled))", title="packing fraction at each checkpoint")
    for a in ax:
        a.legend(fontsize=7, frameon=False)
    fig.tight_layout()
    save_png_figure(fig, path)
    plt.close(fig)
    return path


def keep(work: Path) -> None:
    from dimerbase.atomic import write_json, write_text
    from dimerviz.analysis import analyze
    from dimerviz.readers import read_packing

    rows = []
    for name in POURS:
        run, dest = run_dir(work, name), HERE / "paper" / name
        if (run / "run.json").exists():  # (re)kept from its run directory
            dest.mkdir(parents=True, exist_ok=True)
            res = analyze(read_packing(run), floor_cut=5.0, top_cut=5.0)
            write_json(dest / "analysis.json", res.to_dict())
            shutil.copyfile(run / "run.json", dest / "run.json")
            gz = dest / "final.dump.gz"
            with open(run / "final.dump", "rb") as f, gzip.open(gz.with_suffix(".tmp"), "wb", compresslevel=9) as g:
                shutil.copyfileobj(f, g)
            write_json(dest / "ke.json", ke_trace(run))
            if gz.with_suffix(".tmp").stat().st_size < MAX_DUMP_GZ:
                gz.with_suffix(".tmp").replace(gz)
            else:
                gz.with_suffix(".tmp").unlink()
        if not (dest / "analysis.json").exists():
            continue  # not poured yet
        meta = json.loads((dest / "run.json").read_text())
        got = json.loads((dest / "analysis.json").read_text())
        rows.append((name, meta, got))
    lines = [
        "# Pours at the paper's scale (paper protocol)",
        "",
        "Written by `python bench/paper_scale.py keep`; each folder holds the pour's `run.json`, the "
        "analysis (bulk 5 d from floor and top) as `analysis.json` and, when under 5 MB, "
        "`final.dump.gz` (`dimerviz analyze final.dump.gz` reads it as it is).",
        "",
        "| pour | protocol | rate | N (bulk) | steps | LAMMPS loop s (np) | settled | phi_j | z | z_c | S | chi "
        "| paper states |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for name, meta, got in rows:
        paper = ", ".join(f"{k} {v:g}" for k, v in PAPER[name].items() if v is not None)
        cost = f"{meta['lammps_loop_seconds']:.0f} ({meta['np']})"  # summed over the phases, resumed or not
        if meta.get("resumed"):
            cost += ", resumed" + ("" if meta.get("resume_exact") else " (not bitwise)")
        vals = [got[k] for k in ("phi_j", "z", "z_c", "S", "chi")]
        cells = " | ".join("—" if v is None or v != v else f"{v:.4f}" for v in vals)  # NaN: spheres have no axis
        proto = POURS[name]["protocol"]
        rate = meta.get("deposition_rate") or {}
        realised = f"{rate['realised']:.3f}" if rate.get("realised") else "—"
        lines.append(
            f"| {name} | {proto} | {realised} | {got['n_particles']} ({got['n_bulk']}) | {meta['steps']} | {cost} "
            f"| {meta['settled']} | {cells} | {paper} |"
        )
    lines += [
        "",
        "LAMMPS loop seconds are summed over the pour's phases and sessions (a resumed pour's own "
        "`wall_seconds` counts only its last session). A pour resumed on one rank without OpenMP "
        "is bitwise the uninterrupted one (`resume_exact`). Protocol dimerviz-2 is the paper protocol "
        "before its deposition rate was measured (fix pour's saturated batch); rate: the realised "
        "deposition rate, particle volume per d^2 per sqrt(d/g) (run.json; — where the pour predates it).",
    ]
    if settling_figure(HERE / "paper" / "settling.png"):
        lines += [
            "",
            "How a paper-scale pile settles (`settling.json`: the structure at checkpoints `bench/paper_scale.py "
            "watch` looked at, with `sim.snapshot`; `ke.json`: the log's kinetic energy):",
            "",
            "![KE, z and phi_j against step](settling.png)",
        ]
    write_text(HERE / "paper" / "README.md", "\n".join(lines) + "\n")
    print("\n".join(lines))


def settling_point(run: Path) -> dict | None:
    """The newest checkpoint's step, KE per particle (log) and bulk structure; None before the first."""
    import re
    import tempfile

    import sim
    from dimerviz.analysis import analyze
    from dimerviz.readers import read_packing

    if not (run / "checkpoint.restart").exists():
        return None
    with tempfile.TemporaryDirectory() as tmp:
        dump = Path(tmp) / "snapshot.dump"
        step = sim.snapshot(run, dump)
        res = analyze(read_packing(dump, alpha=json.loads((run / "params.json").read_text())["alpha"]), 5.0, 5.0)
    ke = re.findall(rf"^DIMERVIZ settle step {step} ke (\S+) kebulk (\S+)", (run / "log.lammps").read_text(), re.M)
    row = {"step": step, "ke": float(ke[-1][0]) if ke else None, "kebulk": float(ke[-1][1]) if ke else None}
    keep = ("phi_j", "z", "z_c", "S", "chi", "Q6", "q6bar_mean")
    row.update({k: (None if v != v else v) for k, v in res.scalars().items() if k in keep})  # NaN: spheres' S
    return row


def watch(work: Path, every: float) -> None:
    """Append each running pour's newest checkpoint to bench/paper/<name>/settling.json until none runs."""
    import time

    from dimerbase.atomic import write_json

    while True:
        running = 0
        for name in POURS:
            run = run_dir(work, name)
            if not run.is_dir() or (run / "run.json").exists():
                continue
            running += 1
            dest = HERE / "paper" / name / "settling.json"
            have = json.loads(dest.read_text()) if dest.exists() else []
            row = settling_point(run)
            if row is not None and row["step"] not in {r["step"] for r in have}:
                write_json(dest, sorted(have + [row], key=lambda r: r["step"]))
                ke = "-" if row["ke"] is None else f"{row['ke']:.2e}"  # none at insertion's end: no chunk yet
                print(f"{name}: step {row['step']} KE {ke} phi_j {row['phi_j']:.4f} z {row['z']:.3f}", flush=True)
        if not running:
            return
        time.sleep(every)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("what", choices=["pour", "keep", "watch"])
    ap.add_argument("--work", type=Path, default=ROOT / "runs" / "protocol")
    ap.add_argument("--which", default=",".join(POURS))
    ap.add_argument("--np", type=int, default=2)
    ap.add_argument("--every", type=float, default=300.0, help="watch: seconds between looks")
    a = ap.parse_args(argv)
    if a.what == "pour":
        pour(a.work, a.which.split(","), a.np)
    elif a.what == "watch":
        watch(a.work, a.every)
    else:
        keep(a.work)
    return 0


if __name__ == "__main__":
    sys.exit(main())
