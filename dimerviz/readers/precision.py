"""Do a file's digits resolve the overlaps? The precision check of every reader.

Overlaps in a Kn = 2e5 packing are ~1e-5 d, so coordinates must resolve 1e-6 d with a
margin. A file whose coordinate columns resolve no better than ``MAX_RESOLUTION`` = 1e-7 d
(e.g. LAMMPS' default 6-digit ``%g``) is refused unless ``allow_low_precision=True``.
Resolution of a column = 10^(e - k + 1), e = decimal exponent of its largest value, k = the
most significant digits of any of its entries (``%g`` drops trailing zeros, so single entries
understate it).

Few digits are not always lost digits: integers and short decimals that are exactly a binary
fraction (0.25 + 1.5 i, a lattice at exact spacing) carry their value whole, and a rounded
column almost never consists of them alone (``%g`` rounding 12.345678 gives 12.3457, no such
fraction). So a column whose every value is a multiple of 2^-EXACT_BITS is exact, whatever it
prints: its digits hold any overlap there is.
"""

from __future__ import annotations

import numpy as np

from dimerbase.errors import DimervizError

from .columns import DumpFrame
from .text import line_error

__all__ = [
    "MAX_RESOLUTION",
    "exact_binary_fractions",
    "POSITION_STYLES",
    "POSITION_COLUMNS",
    "significant_digits",
    "checked_positions",
]

MAX_RESOLUTION = 1e-7
EXACT_BITS = 20  # a value that is a multiple of 2^-20 (and below 2^30) is exactly what its short decimal says


def exact_binary_fractions(values: np.ndarray) -> bool:
    """Whether every value is a whole multiple of 2^-EXACT_BITS of magnitude below 2^30 (then its
    decimal token, however short, is exact: nothing was rounded away)."""
    v = np.asarray(values, float) * 2.0**EXACT_BITS
    return bool(len(v)) and bool(np.all((np.abs(v) < 2.0**50) & (v == np.round(v))))


POSITION_STYLES = (("x", "y", "z"), ("xu", "yu", "zu"), ("xs", "ys", "zs"), ("xsu", "ysu", "zsu"))


POSITION_COLUMNS = frozenset(c for style in POSITION_STYLES for c in style)


def significant_digits(tokens: np.ndarray) -> int:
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


def checked_positions(frame: DumpFrame, allow_low_precision: bool) -> np.ndarray:
    c, path = frame.columns, frame.path
    style = next((s for s in POSITION_STYLES if all(k in c for k in s)), None)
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
        raise line_error(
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
            e = np.floor(np.log10(max(np.abs(frame.columns[k]).max(), 1e-300))) if len(pos) else 0
            digits = significant_digits(frame.tokens[k])
            res = 10.0 ** (e - digits + 1) * scale
            if res > MAX_RESOLUTION and frame.all_tokens is not None:  # the first rows fall short: every row
                digits = significant_digits(frame.all_tokens()[k])  # (the most digits of all >= of the first)
                res = 10.0 ** (e - digits + 1) * scale
            if len(pos) and vmax > 0 and res > MAX_RESOLUTION and not exact_binary_fractions(frame.columns[k]):
                raise DimervizError(
                    f"{path}, line {frame.line_of_first_atom}: column {k} has at most {digits} significant digits, "
                    f"resolving {res:.0e} d; contact overlaps (~1e-5 d) need better than {MAX_RESOLUTION:.0e} d. "
                    "Write the dump with 'dump_modify ID format float %.17g' (or write_dump ... modify format "
                    "float %.17g), or pass allow_low_precision=True (--allow-low-precision) knowingly"
                )
    return pos
