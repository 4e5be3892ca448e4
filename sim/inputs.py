"""Input files a pour deck reads: molecule templates and the rough floor.

Written by Python because they depend on alpha and on the seed; the deck
(``templates/*.in``) reads them by name from the run directory.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from pathlib import Path

import numpy as np

from .params import PourParams

AXES = {"x": (1.0, 0.0, 0.0), "y": (0.0, 1.0, 0.0), "z": (0.0, 0.0, 1.0)}


def molecule_text(alpha: float, axis: str | tuple[float, float, float], inertia: str = "lammps") -> str:
    """LAMMPS molecule template of one dimer along ``axis`` ("x", "y", "z" or a unit vector).

    Two spheres of diameter 1 and mass pi/6 each at +-l/2 along the axis. The
    Masses section is required: without it LAMMPS crashes in fix rigid/small.
    fix pour rotates each inserted copy, not isotropically (``sim.params.Protocol``,
    orientation): which templates a pour uses is its ``orientation``.

    ``inertia`` (``PourParams.inertia``): "lammps" leaves the inertia tensor to LAMMPS'
    Molecule::compute_inertia, which adds each sphere's own 2/5 m (d/2)^2 to the point masses
    (the two spheres' full masses, overlap counted twice: I_perp = m l^2/2 + m/5, I_axis = m/5);
    "point" writes the point masses' tensor m l^2/2 (1 - u u^T) in the header (I_axis = 0), what
    LAMMPS computed before it counted finite spheres in molecule templates.
    """
    h = (alpha - 1.0) / 2
    v = np.asarray(AXES[axis] if isinstance(axis, str) else axis, float)
    name = axis if isinstance(axis, str) else "(" + ", ".join(f"{c:.6f}" for c in v) + ")"
    a, b = -h * v, h * v
    m = math.pi / 6

    def fmt(p):
        return " ".join(f"{c:.17g}" for c in p)

    head = ""
    if inertia == "point":  # m l^2 / 2 (1 - u u^T): Ixx Iyy Izz Ixy Ixz Iyz
        t = m * (alpha - 1.0) ** 2 / 2 * (np.eye(3) - np.outer(v, v))
        t[np.abs(t) < 1e-15 * max(m, np.abs(t).max())] = 0.0  # exact zeros where the axis lies
        head = fmt([t[0, 0], t[1, 1], t[2, 2], t[0, 1], t[0, 2], t[1, 2]]) + " inertia\n"
    return (
        f"dimer alpha={alpha!r} along {name}\n\n2 atoms\n{head}\n"
        f"Coords\n\n1 {fmt(a)}\n2 {fmt(b)}\n\n"
        f"Types\n\n1 1\n2 1\n\n"
        f"Diameters\n\n1 1\n2 1\n\n"
        f"Masses\n\n1 {m:.17g}\n2 {m:.17g}\n"
    )


def rough_floor(box: float, seed: int, rounds: int = 30) -> np.ndarray:
    """Lateral positions (k, 2) of a random non-overlapping layer of unit spheres.

    Repeated Matern-II thinning in a periodic L x L square: each round proposes
    uniform candidates, drops those touching an accepted sphere, and keeps a
    candidate only if no touching candidate has a smaller random mark. After
    ~30 rounds the coverage approaches random sequential adsorption's; gaps
    smaller than d remain, so the layer is rough but nothing falls through to
    the (frictionless) wall except into rare holes.
    """
    from scipy.spatial import cKDTree  # here, not at import: the CLI starts without scipy.spatial

    rng = np.random.default_rng(seed)
    accepted = np.empty((0, 2))
    n_cand = max(16, int(2 * box * box))
    for _ in range(rounds):
        cand = rng.uniform(0.0, box, size=(n_cand, 2))
        if len(accepted):
            tree = cKDTree(accepted, boxsize=box)
            d, _ = tree.query(cand, k=1)
            cand = cand[d >= 1.0]
        if not len(cand):
            continue
        mark = rng.random(len(cand))
        pairs = cKDTree(cand, boxsize=box).query_pairs(1.0, output_type="ndarray")
        loser = np.where(mark[pairs[:, 0]] > mark[pairs[:, 1]], pairs[:, 0], pairs[:, 1])
        keep = np.ones(len(cand), bool)
        keep[loser] = False
        accepted = np.vstack([accepted, cand[keep]])
    return accepted


def molecules_text(stems: list[str]) -> str:
    """The deck's ``molecule dimer ...`` command and fix pour's molfrac keyword (equal fractions)."""
    if len(stems) == 3:  # the fractions dimerviz always wrote for x, y, z (bitwise the same pours)
        fracs = ["0.33333333333333333", "0.33333333333333333", "0.33333333333333334"]
    else:
        fracs = [repr(1.0 / len(stems))] * len(stems)
    molfrac = (
        f'variable        molfrac string "molfrac {" ".join(fracs)}"'
        if len(stems) > 1
        else 'variable        molfrac string ""'
    )
    return (
        f"# molecule templates fix pour draws from (sim.params.Protocol, orientation)\n"
        f"molecule        dimer {' '.join(s + '.mol' for s in stems)}\n{molfrac}\n"
    )


def floor_text(xy: np.ndarray) -> str:
    lines = ["# rough floor: frozen unit spheres centred on the wall plane z = 0"]
    lines += [f"create_atoms 2 single {x:.17g} {y:.17g} 0.0 units box" for x, y in xy]
    return "\n".join(lines) + "\n"


def write_inputs(params: PourParams, rundir: Path, write: Callable[[Path, str], None]) -> None:
    """Write molecule templates and the floor into ``rundir`` with ``write(path, text)``."""
    if params.is_dimer:
        templates = params.templates
        for stem, axis in templates:
            write(rundir / f"{stem}.mol", molecule_text(params.alpha, axis, params.inertia))
        write(rundir / "molecules.in", molecules_text([stem for stem, _ in templates]))
    if params.floor == "rough":
        write(rundir / "floor.in", floor_text(rough_floor(params.box, params.seed)))
