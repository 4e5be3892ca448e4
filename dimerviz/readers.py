"""Readers: sim run directories, LAMMPS text dumps (plain or gzip), LAMMPS data files.

Every malformed input ends in one DimervizError naming the file and line.

Precision: overlaps in a Kn = 2e5 packing are ~1e-5 d, so coordinates must
resolve 1e-6 d with a margin. A file whose coordinate columns resolve no better
than ``MAX_RESOLUTION`` = 1e-7 d (e.g. LAMMPS' default 6-digit ``%g``) is refused
unless ``allow_low_precision=True``. Resolution of a column = 10^(e - k + 1),
e = decimal exponent of its largest value, k = the most significant digits of
any of its entries (``%g`` drops trailing zeros, so single entries understate it).
"""

from __future__ import annotations

import gzip
import json
import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from dimerbase.errors import DimervizError

from .packing import Packing, distance_tolerance, intra_dimer_distances, minimum_image

__all__ = ["read_packing", "read_dump", "read_data", "DumpFrame", "MAX_RESOLUTION", "DoubtfulInputWarning"]


class DoubtfulInputWarning(UserWarning):
    """The input reads, but its numbers may not be what they seem (unsettled, unfinished or inexactly
    resumed pour). The CLI prints these as ``Warning: ...`` on stderr; the analysis JSON keeps the state."""


MAX_RESOLUTION = 1e-7
_POS_STYLES = (("x", "y", "z"), ("xu", "yu", "zu"), ("xs", "ys", "zs"), ("xsu", "ysu", "zsu"))
_POS_COLUMNS = frozenset(c for style in _POS_STYLES for c in style)


@dataclass(frozen=True)
class DumpFrame:
    """One frame of a LAMMPS text dump: columns as float arrays, raw position tokens kept."""

    path: str
    timestep: int
    bounds: np.ndarray  # (3, 2) lo, hi
    columns: dict
    tokens: dict  # column name -> raw strings, of the position columns and the last (the precision checks)
    line_of_first_atom: int


def _open_text(path: Path):
    with open(path, "rb") as f:
        magic = f.read(2)
    if magic == b"\x1f\x8b":
        return gzip.open(path, "rt", errors="replace")
    return open(path, errors="replace")


class _Lines(list):
    """A file's lines; ``cut_short``: its last line has no line break (every writer we know ends its last
    line, so a missing break means the file was cut short)."""

    cut_short = False


def _read_lines(path: Path) -> _Lines:
    try:
        with _open_text(path) as f:
            text = f.read()
    except (OSError, EOFError) as e:  # truncated gzip and the like
        raise DimervizError(f"{path}: cannot be read ({e}); the file is damaged or truncated") from None
    lines = _Lines(text.splitlines())
    lines.cut_short = bool(text) and not text.endswith(("\n", "\r"))
    return lines


def _err(path, lineno, msg) -> DimervizError:
    return DimervizError(f"{path}, line {lineno}: {msg}")


def _frames_index(path: Path, lines: list[str]):
    """Yield (timestep, index of its first line, number of atoms) of each frame, checking the header."""
    i, n = 0, len(lines)
    while i < n:
        if not lines[i].strip():
            i += 1
            continue
        if not lines[i].startswith("ITEM: TIMESTEP"):
            raise _err(path, i + 1, f"expected 'ITEM: TIMESTEP', found {lines[i][:60]!r}; not a LAMMPS dump?")
        try:
            ts = int(lines[i + 1].split()[0])
            assert lines[i + 2].startswith("ITEM: NUMBER OF ATOMS")
            natoms = int(lines[i + 3].split()[0])
            assert lines[i + 4].startswith("ITEM: BOX BOUNDS")
            assert lines[i + 8].startswith("ITEM: ATOMS")
        except (IndexError, ValueError, AssertionError):
            raise _err(
                path,
                i + 1,
                "frame header is incomplete or malformed (expected TIMESTEP, "
                "NUMBER OF ATOMS, BOX BOUNDS with 3 lines, ATOMS)",
            ) from None
        if natoms < 0:
            raise _err(path, i + 4, f"negative number of atoms {natoms}")
        yield ts, i, natoms
        i += 9 + natoms


def _sig_digits(tokens: np.ndarray) -> int:
    """Most significant digits among decimal strings like '-1.2345e-05' (0 for zeros).

    Counted with numpy's string ufuncs: the mantissa's digits (before any e/E, without sign and
    point) less the zeros in front of its first non-zero digit. Only the tokens whose digit count
    before that correction could still beat the best so far are corrected.
    """
    t = np.asarray(tokens)
    if t.dtype.kind != "U":
        t = t.astype(str)
    t = t.ravel()
    if not t.size:
        return 0
    st = np.strings
    e, E = st.find(t, "e"), st.find(t, "E")
    end = np.where(e >= 0, e, np.where(E >= 0, E, st.str_len(t)))
    sign = (st.startswith(t, "-") | st.startswith(t, "+")).astype(np.int64)
    dot = st.find(t, ".", 0, end)
    digits = end - sign - (dot >= 0)  # an upper bound: leading zeros still counted
    best = 0
    for level in np.unique(digits)[::-1]:
        if level <= best:
            break
        k = np.flatnonzero(digits == level)
        tk, ek, sk, dk = t[k], end[k], sign[k], dot[k]
        first = np.full(len(k), np.iinfo(np.int64).max)
        for d in "123456789":
            f = st.find(tk, d, 0, ek)
            first = np.where((f >= 0) & (f < first), f, first)
        lead = first - sk - ((dk >= 0) & (dk < first))
        best = max(best, int(np.where(first < ek, level - lead, 0).max()))
    return best


def read_dump(path: Path | str, timestep: int | None = None) -> DumpFrame:
    """Read one frame (the last, or the one at ``timestep``) of a LAMMPS text dump."""
    path = Path(path)
    lines = _read_lines(path)
    if not any(l.strip() for l in lines):
        raise DimervizError(f"{path}: the file is empty")
    frames = list(_frames_index(path, lines))
    if timestep is None:
        return _parse_frame(path, lines, *frames[-1])
    hit = [f for f in frames if f[0] == timestep]
    if not hit:
        raise DimervizError(
            f"{path}: no frame at timestep {timestep}; it has "
            f"{', '.join(str(f[0]) for f in frames[:10])}{' ...' if len(frames) > 10 else ''}"
        )
    return _parse_frame(path, lines, *hit[-1])


def read_dump_frames(path: Path | str) -> list[DumpFrame]:
    """Every frame of a LAMMPS text dump (a trajectory), in file order."""
    path = Path(path)
    lines = _read_lines(path)
    if not any(l.strip() for l in lines):
        raise DimervizError(f"{path}: the file is empty")
    return [_parse_frame(path, lines, *f) for f in _frames_index(path, lines)]


def _parse_frame(path: Path, lines: list[str], ts: int, i: int, natoms: int) -> DumpFrame:
    try:
        bounds = np.array([[float(v) for v in lines[i + 5 + k].split()[:2]] for k in range(3)])
        assert bounds.shape == (3, 2)
    except (ValueError, AssertionError):
        raise _err(path, i + 6, "BOX BOUNDS needs three lines of 'lo hi'") from None
    for k in range(3):
        lo, hi = bounds[k]
        if not (np.isfinite(lo) and np.isfinite(hi) and hi > lo):
            raise _err(
                path, i + 6 + k, f"the box has {'xyz'[k]} bounds {lo:g} {hi:g}: its width must be positive and finite"
            )
    cols = lines[i + 8].split()[2:]
    if not cols:
        raise _err(path, i + 9, "ITEM: ATOMS names no columns")
    if len(set(cols)) != len(cols):
        raise _err(path, i + 9, f"repeated column names in {cols}")
    start = i + 9
    body = lines[start : start + natoms]
    if len(body) < natoms:
        raise _err(path, start + len(body), f"the file ends after {len(body)} of {natoms} atom rows: truncated")
    # numpy's C parser reads the numbers; the raw strings are kept only of the columns the precision
    # checks read (positions, and the last column for the cut-short check): 1.3x np.loadtxt alone.
    keep = sorted({j for j, c in enumerate(cols) if c in _POS_COLUMNS} | {len(cols) - 1})
    try:
        vals = np.loadtxt(body, dtype=float, ndmin=2, comments=None) if natoms else np.empty((0, len(cols)))
        if vals.shape[1] != len(cols):
            raise ValueError
        tok = (
            np.loadtxt(body, dtype=str, usecols=keep, ndmin=2, comments=None)
            if natoms
            else np.empty((0, len(keep)), str)
        )
    except ValueError:
        raise _row_error(path, body, start, cols) from None
    last = tok[:, -1]
    if natoms and lines.cut_short and start + natoms == len(lines) and _sig_digits(last[-1:]) < _sig_digits(last):
        raise _err(
            path,
            start + natoms,
            "the file ends in the middle of this row (no line break, and its last "
            "number is shorter than the rest of its column): it was cut short, so that number is "
            "incomplete. Rewrite the file, or remove its last row and particle",
        )
    columns = {c: vals[:, j] for j, c in enumerate(cols)}
    tokens = {cols[j]: tok[:, k] for k, j in enumerate(keep)}
    return DumpFrame(str(path), ts, bounds, columns, tokens, start + 1)


def _row_error(path: Path, body: list[str], start: int, cols: list[str]) -> DimervizError:
    """The first bad atom row, named (only on the error path: a Python loop over rows is fine here)."""
    for k, line in enumerate(body):
        r = line.split()
        if len(r) != len(cols):
            return _err(path, start + k + 1, f"row has {len(r)} values, the header names {len(cols)} columns {cols}")
        try:
            [float(v) for v in r]
        except ValueError:
            return _err(path, start + k + 1, f"non-numeric value in row {' '.join(r)[:80]!r}")
    return _err(path, start + 1, "the atom rows cannot be read as numbers")


def _positions(frame: DumpFrame, allow_low_precision: bool) -> np.ndarray:
    c, path = frame.columns, frame.path
    style = next((s for s in _POS_STYLES if all(k in c for k in s)), None)
    if style is None:
        raise DimervizError(
            f"{path}, line {frame.line_of_first_atom - 1}: no position columns; need x y z, "
            f"xu yu zu or xs ys zs (found {list(c)})"
        )
    pos = np.column_stack([c[k] for k in style])
    bad = ~np.isfinite(pos)
    if bad.any():
        row, col = np.argwhere(bad)[0]
        aid = f"atom {int(c['id'][row])}" if "id" in c and np.isfinite(c["id"][row]) else f"row {row + 1}"
        raise _err(
            path,
            frame.line_of_first_atom + row,
            f"{aid} has {style[col]} = {pos[row, col]}: "
            "coordinates must be finite numbers (the pour blew up, or the file is damaged)",
        )
    lo, hi = frame.bounds[:, 0], frame.bounds[:, 1]
    if style[0].startswith("xs"):
        pos = lo + pos * (hi - lo)
    if not allow_low_precision:
        for j, k in enumerate(style):
            vmax = np.abs(pos[:, j]).max() if len(pos) else 0.0
            scale = (hi - lo)[j] if style[0].startswith("xs") else 1.0
            digits = _sig_digits(frame.tokens[k])
            e = np.floor(np.log10(max(np.abs(frame.columns[k]).max(), 1e-300))) if len(pos) else 0
            res = 10.0 ** (e - digits + 1) * scale
            if len(pos) and vmax > 0 and res > MAX_RESOLUTION:
                raise DimervizError(
                    f"{path}, line {frame.line_of_first_atom}: column {k} has at most {digits} significant digits, "
                    f"resolving {res:.0e} d; contact overlaps (~1e-5 d) need better than {MAX_RESOLUTION:.0e} d. "
                    "Write the dump with 'dump_modify ID format float %.17g' (or write_dump ... modify format "
                    "float %.17g), or pass allow_low_precision=True (--allow-low-precision) knowingly"
                )
    return pos


def _assemble(path, atom_id, body, pos, box, alpha, floor_mask, tol=1e-6, first_line=None) -> Packing:
    """Group spheres into particles by body id, validating counts and distances per body.

    ``first_line`` is the file line of row 0 (rows follow line by line), so that
    messages name lines.
    An inferred alpha within the distance tolerance above 2 (rounding of the file's
    digits) is snapped to 2.
    """
    rows = np.arange(len(pos))
    line_of = (lambda r: f", line {first_line + int(r)}") if first_line is not None else (lambda r: "")
    uid, first, cnt = np.unique(atom_id, return_index=True, return_counts=True)
    if (cnt > 1).any():
        k = int(np.argmax(cnt > 1))
        again = int(np.flatnonzero(atom_id == uid[k])[1])
        raise DimervizError(
            f"{path}{line_of(again)}: atom id {uid[k]} appears again (first{line_of(first[k])[1:]}); "
            "atom ids must be unique: the file mixes two frames or was edited"
        )
    floor = pos[floor_mask]
    atom_id, body, pos, rows = atom_id[~floor_mask], body[~floor_mask], pos[~floor_mask], rows[~floor_mask]
    if len(pos) == 0:
        raise DimervizError(f"{path}: no particles (only floor or no atoms)")
    order = np.lexsort((atom_id, body))
    body, pos, rows, atom_id = body[order], pos[order], rows[order], atom_id[order]
    ub, start, count = np.unique(body, return_index=True, return_counts=True)
    if alpha is not None and not 1.0 <= alpha <= 2.0:
        raise DimervizError(f"{path}: alpha = {alpha!r} is outside [1, 2]")
    want = 1 if alpha == 1.0 else (2 if alpha is not None else (2 if count.max() >= 2 else 1))
    bad = count != want
    if bad.any():
        k = int(np.argmax(bad))
        what = {0: "no spheres", 1: "one sphere"}.get(int(count[k]), f"{count[k]} spheres")
        hint = (
            " (a dimer with one sphere: the file is incomplete, or pass --alpha 1 for spheres)" if count[k] == 1 else ""
        )
        raise DimervizError(
            f"{path}{line_of(rows[start[k]])}: body {ub[k]} has {what}, expected {want} per particle{hint}"
        )
    spheres = pos.reshape(len(ub), want, 3)
    if want == 1:
        return Packing(
            spheres=spheres,
            alpha=1.0,
            box=box,
            body_id=ub,
            floor_spheres=floor,
            source=str(path),
            distance_tolerance=tol,
        )
    sep = intra_dimer_distances(spheres, box)
    given = alpha is not None
    if not given:
        alpha = 1.0 + float(np.median(sep))
        if 2.0 < alpha <= 2.0 + distance_tolerance(1.0, tol):
            alpha = 2.0  # the file's rounding, not a longer dimer
    l = alpha - 1.0
    off = np.abs(sep - l) > distance_tolerance(l, tol)
    if off.any():
        k = int(np.argmax(off))
        pair = rows.reshape(-1, 2)[k]
        where = (
            f"{path}, lines {first_line + pair[0]} and {first_line + pair[1]}" if first_line is not None else str(path)
        )
        raise DimervizError(
            f"{where}: body {ub[k]} has intra-dimer distance {sep[k]:.9g} d, but alpha = {alpha:.9g} "
            f"{'(given)' if given else '(inferred from the median distance)'} means l = {l:.9g} d "
            f"(tolerance {distance_tolerance(l, tol):.1e}); give the right --alpha or fix the file"
        )
    return Packing(
        spheres=spheres, alpha=alpha, box=box, body_id=ub, floor_spheres=floor, source=str(path), distance_tolerance=tol
    )


def _body_rotations(path: Path) -> tuple:
    """(mol ids sorted, rotation matrices) from a rigid/local dump of quaternions."""
    fr = read_dump_local(path)
    mol = fr["mol"].astype(np.int64)
    q = np.column_stack([fr[k] for k in ("quatw", "quati", "quatj", "quatk")])
    q /= np.linalg.norm(q, axis=1, keepdims=True)
    w, x, y, z = q.T
    R = np.stack(
        [
            np.stack([1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)], -1),
            np.stack([2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)], -1),
            np.stack([2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)], -1),
        ],
        1,
    )  # (M, 3, 3), columns are body axes in the lab frame
    order = np.argsort(mol)
    return mol[order], R[order]


def read_dump_local(path: Path | str) -> dict:
    path = Path(path)
    lines = _read_lines(path)
    try:
        hdr = next(i for i, l in enumerate(lines) if l.startswith("ITEM: ENTRIES"))
        n = int(lines[lines.index("ITEM: NUMBER OF ENTRIES") + 1])
    except (StopIteration, ValueError, IndexError):
        raise DimervizError(f"{path}: not a LAMMPS local dump (no ITEM: ENTRIES header)") from None
    cols = lines[hdr].split()[2:]
    try:
        vals = np.array([l.split() for l in lines[hdr + 1 : hdr + 1 + n]], dtype=float).reshape(n, len(cols))
    except ValueError:
        raise _err(path, hdr + 2, "malformed or truncated entries") from None
    return {c: vals[:, j] for j, c in enumerate(cols)}


def _axes_from_rotations(packing: Packing, mols, R) -> np.ndarray | None:
    """Long axes: the body axis most parallel to the sphere pair, signed like it (None if ids differ)."""
    idx = np.searchsorted(mols, packing.body_id)
    if not (np.all(idx < len(mols)) and np.array_equal(mols[np.minimum(idx, len(mols) - 1)], packing.body_id)):
        return None
    R = R[idx]
    d = minimum_image(packing.spheres[:, 1] - packing.spheres[:, 0], packing.box)
    proj = np.einsum("nij,ni->nj", R, d)  # component of d along each body axis
    k = np.abs(proj).argmax(axis=1)
    u = R[np.arange(len(k)), :, k]
    return u * np.sign(proj[np.arange(len(k)), k])[:, None]


def _from_frame(frame: DumpFrame, alpha, body_column, allow_low_precision, floor_types=()) -> Packing:
    c, path = frame.columns, frame.path
    if "id" not in c:
        raise DimervizError(f"{path}, line {frame.line_of_first_atom - 1}: no 'id' column (found {list(c)})")
    pos = _positions(frame, allow_low_precision)
    atom_id = c["id"].astype(np.int64)
    if "x" in c:  # wrapped coordinates: image flags unwrap them (z is not periodic: iz = 0)
        for ax, k in enumerate(("ix", "iy", "iz")):
            if k in c:
                pos[:, ax] += c[k] * (frame.bounds[ax, 1] - frame.bounds[ax, 0])
    box = frame.bounds[:2, 1] - frame.bounds[:2, 0]
    pos[:, :2] -= frame.bounds[:2, 0]
    if body_column in c:
        body = c[body_column].astype(np.int64)
    elif body_column == "mol" and (alpha == 1.0):
        body = atom_id
    else:
        raise DimervizError(
            f"{path}, line {frame.line_of_first_atom - 1}: no body-id column {body_column!r} "
            f"(found {list(c)}); name the column holding the body id, or pass alpha = 1 for spheres"
        )
    floor_mask = np.zeros(len(atom_id), bool)
    if "type" in c and floor_types:
        floor_mask |= np.isin(c["type"].astype(int), floor_types)
    if body_column in c and alpha != 1.0:
        floor_mask |= body == 0  # LAMMPS: molecule id 0 = not part of a molecule
    if "radius" in c or "diameter" in c:
        d = c["radius"] * 2 if "radius" in c else c["diameter"]
        bad = ~floor_mask & (np.abs(d - 1.0) > 1e-9)
        if bad.any():
            k = int(bad.argmax())
            raise _err(
                path,
                frame.line_of_first_atom + k,
                f"atom {atom_id[k]} has diameter {d[k]:g}; dimerviz works in units of the sphere diameter d = 1",
            )
    # low-precision input (accepted knowingly) gets a tolerance that its digits can meet
    return _assemble(
        path,
        atom_id,
        body,
        pos,
        box,
        alpha,
        floor_mask,
        tol=1e-3 if allow_low_precision else 1e-6,
        first_line=frame.line_of_first_atom,
    )


def read_data(path: Path | str, alpha: float | None = None, allow_low_precision: bool = False) -> Packing:
    """Read a LAMMPS data file (``write_data``) of atom_style sphere with molecule ids.

    Molecule ids come from a ``Molecules`` section (fix property/atom mol) or from
    the Atoms section of atom_style hybrid sphere molecular / bond / full.
    """
    path = Path(path)
    lines = _read_lines(path)
    if not lines:
        raise DimervizError(f"{path}: the file is empty")
    bounds = np.zeros((3, 2))
    got = set()
    natoms = None
    for l in lines[1:200]:
        m = re.match(r"\s*(\S+)\s+(\S+)\s+([xyz])lo\s+[xyz]hi", l)
        if m:
            bounds["xyz".index(m.group(3))] = float(m.group(1)), float(m.group(2))
            got.add(m.group(3))
        m2 = re.match(r"\s*(\d+)\s+atoms\s*$", l)
        if m2:
            natoms = int(m2.group(1))
    if natoms is None or got != {"x", "y", "z"}:
        raise DimervizError(f"{path}: not a LAMMPS data file (header needs 'N atoms' and xlo xhi / ylo yhi / zlo zhi)")
    sections = {}
    for k, l in enumerate(lines):
        s = l.split("#")[0].strip()
        if s in ("Atoms", "Molecules", "Velocities"):
            sections[s] = (k, l)
    if "Atoms" not in sections:
        raise DimervizError(f"{path}: no Atoms section")

    def block(name):
        k0 = sections[name][0] + 2
        rows = [l.split("#")[0].split() for l in lines[k0 : k0 + natoms]]
        if len(rows) < natoms or any(not r for r in rows):
            raise _err(
                path, k0 + len([r for r in rows if r]) + 1, f"{name} section ends before {natoms} rows: truncated"
            )
        lens = {len(r) for r in rows}
        if len(lens) != 1:
            raise _err(path, k0 + 1, f"{name} rows have different lengths {sorted(lens)}")
        try:
            return np.array(rows, dtype=object).astype(str), k0
        except ValueError:
            raise _err(path, k0 + 1, f"malformed {name} section") from None

    style = sections["Atoms"][1].split("#")[1].split() if "#" in sections["Atoms"][1] else ["sphere"]
    tok, k0 = block("Atoms")
    try:
        vals = tok.astype(float)
    except ValueError:
        raise _err(path, k0 + 1, "non-numeric value in the Atoms section") from None
    if style[0] == "sphere":
        cols = ["id", "type", "diameter", "density", "x", "y", "z"]
    elif style[:3] == ["hybrid", "sphere", "molecular"]:
        cols = ["id", "type", "x", "y", "z", "diameter", "density", "mol"]
    else:
        raise DimervizError(
            f"{path}: Atoms section style {' '.join(style)!r} not supported; use atom_style sphere "
            "with fix property/atom mol (a Molecules section), or hybrid sphere molecular"
        )
    if vals.shape[1] < len(cols):
        raise _err(path, k0 + 1, f"Atoms rows have {vals.shape[1]} values; style {' '.join(style)} needs {len(cols)}")
    c = {n: vals[:, j] for j, n in enumerate(cols)}
    if vals.shape[1] >= len(cols) + 3:
        for j, n in enumerate(("ix", "iy", "iz")):
            c[n] = vals[:, len(cols) + j]
    tokens = {n: tok[:, j] for j, n in enumerate(cols)}
    if "mol" not in c and "Molecules" in sections:
        mt, mk = block("Molecules")
        mv = mt.astype(float)
        order = np.argsort(mv[:, 0])
        mol_by_id = dict(zip(mv[order, 0].astype(int), mv[order, 1].astype(int)))
        c["mol"] = np.array([mol_by_id.get(int(i), 0) for i in c["id"]], float)
    frame = DumpFrame(str(path), 0, bounds, c, tokens, k0 + 1)
    return _from_frame(frame, alpha, "mol", allow_low_precision)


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


def read_run(path: Path | str, alpha: float | None = None, allow_low_precision: bool = False) -> Packing:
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
    frame = read_dump(path / "final.dump")
    p = _from_frame(frame, alpha if alpha is not None else run_alpha, "mol", allow_low_precision, floor_types=(2,))
    p = p.replace(source_state=run_state(path))
    if p.spheres_per_particle == 2 and (path / "bodies.dump").exists():
        mols, R = _body_rotations(path / "bodies.dump")
        qa = _axes_from_rotations(p, mols, R)
        if qa is not None:
            p = p.replace(quaternion_axes=qa)
    return p


def read_packing(
    source: Path | str,
    alpha: float | None = None,
    timestep: int | None = None,
    body_column: str = "mol",
    allow_low_precision: bool = False,
) -> Packing:
    """Read a packing from a run directory, a LAMMPS dump (plain/gzip) or a data file.

    Parameters
    ----------
    source : path
    alpha : aspect ratio; inferred from the intra-dimer distance when None, checked when given.
    timestep : dump frame to read (default: the last).
    body_column : dump column holding the body id (default ``mol``; mol 0 = not a particle).
    allow_low_precision : accept coordinates coarser than MAX_RESOLUTION.
    """
    path = Path(source)
    if not path.exists():
        raise DimervizError(f"{path}: no such file or directory")
    if path.is_dir():
        return read_run(path, alpha, allow_low_precision)
    with _open_text(path) as f:
        try:
            head = f.read(4096)
        except (OSError, EOFError) as e:
            raise DimervizError(f"{path}: cannot be read ({e}); damaged or truncated") from None
    if head.lstrip().startswith("ITEM: TIMESTEP"):
        return _from_frame(read_dump(path, timestep), alpha, body_column, allow_low_precision)
    if re.search(r"^\s*\d+\s+atoms\s*$", head, re.M):
        return read_data(path, alpha, allow_low_precision)
    if not head.strip():
        raise DimervizError(f"{path}: the file is empty")
    raise DimervizError(f"{path}, line 1: neither a LAMMPS dump (ITEM: TIMESTEP) nor a data file ('N atoms')")
