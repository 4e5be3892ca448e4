"""dimerviz's two compiled kernels (``csrc/kernels.cc``, built by setup.py as ``dimerviz._kernels``).

Why compiled code: an analysis must cost little more than finding the contacts (issue 31's 12x one
``cKDTree.query_pairs``), and two steps could not get there from Python (docs/performance.md):

- :func:`voro_volumes`: voro++'s cell volumes, on threads. Through pyvoro2 the same voro++ takes
  1.5x as long (it builds a Python dict a cell and computes face neighbours) and holds the GIL, so
  it could only run beside the rest in a forked process. Here it is voro++ itself (vendored from
  pyvoro2's source, ``csrc/voro++``), the same volumes bit for bit.
- :func:`shell_sums`: g(r)'s and S2(r)'s shell sums over every pair within r_max by a cell list,
  without a list of the pairs (3.7 million at 18,000 dimers: 60 MB and most of the step's time).
- :func:`pairs_within`: the sphere pairs of the contact search and of a reader's overlap check.

ctypes calls the library and releases the GIL for each call, so both run beside Python threads.
The arrays are checked here (dtype, shape, contiguity); the kernels trust them.
"""

from __future__ import annotations

import ctypes

import numpy as np

from dimerbase.errors import DimervizError

from .packing import wrap_xy

__all__ = ["voro_volumes", "shell_sums", "pairs_within"]

_F64 = np.ctypeslib.ndpointer(np.float64, flags="C_CONTIGUOUS")
_U8 = np.ctypeslib.ndpointer(np.uint8, flags="C_CONTIGUOUS")
_lib = None


def _library() -> ctypes.CDLL:
    global _lib
    if _lib is None:
        try:
            from . import _kernels
        except ImportError as e:
            raise DimervizError(
                "dimerviz's compiled kernels (dimerviz._kernels) are not built; reinstall with "
                "`pip install -e .` (needs a C++11 compiler)"
            ) from e
        lib = ctypes.CDLL(_kernels.__file__)
        i, d = ctypes.c_int, ctypes.c_double
        lib.voro_volumes.argtypes = [_F64, i, d, d, d, d, i, i, i, i, ctypes.c_void_p, i, _F64, ctypes.c_char_p, i]
        lib.voro_volumes.restype = i
        lib.shell_sums.argtypes = [_F64, _F64, _F64, i, d, d, d, _U8, ctypes.c_void_p, d, d, i, _F64, _F64]
        lib.shell_sums.restype = i
        i32 = np.ctypeslib.ndpointer(np.int32, flags="C_CONTIGUOUS")
        lib.pairs_within.argtypes = [_F64, _F64, _F64, i, d, d, d, d, ctypes.c_long, i32, i32]
        lib.pairs_within.restype = ctypes.c_long
        _lib = lib
    return _lib


def _columns(points: np.ndarray, L: tuple[float, float]) -> tuple[np.ndarray, np.ndarray, np.ndarray, float]:
    """What the cell lists take: x, y wrapped into [0, Lx) x [0, Ly) (packing.wrap_xy), z less its
    lowest value, as contiguous float64 columns, and the z span."""
    pts = wrap_xy(points, L)
    if len(pts):
        pts[:, 2] -= pts[:, 2].min()
    x, y, z = (np.ascontiguousarray(pts[:, k]) for k in range(3))
    return x, y, z, float(z.max(initial=0.0))


def voro_volumes(
    points: np.ndarray,
    L: tuple[float, float],
    z: tuple[float, float],
    blocks: tuple[int, int, int],
    *,
    periodic_z: bool = False,
    skip: np.ndarray | None = None,
    threads: int = 1,
) -> np.ndarray:
    """voro++'s Voronoi cell volume of each point; NaN where voro++ could not build a cell.

    Parameters
    ----------
    points : (n, 3) float64, x in [0, Lx), y in [0, Ly), z in [z_lo, z_hi] (wrapped: voronoi.voro_container).
    L : (Lx, Ly), the periodic lateral box. z : (z_lo, z_hi), the container's walls in z (or its period).
    blocks : voro++'s grid of blocks (nx, ny, nz). periodic_z : z periodic instead of walled.
    skip : (n,) bool, points whose cell is not computed (NaN); they still bound the others' cells.
    threads : threads computing cells at once, each a share of the blocks; the volumes do not depend on it.

    Low level: :func:`dimerviz.voronoi.voronoi_volumes` is the checked entry point.
    """
    p = np.ascontiguousarray(points, np.float64)
    vol = np.full(len(p), np.nan)
    err = ctypes.create_string_buffer(256)
    nx, ny, nz = (int(b) for b in blocks)
    sk = None if skip is None else np.ascontiguousarray(skip, np.uint8)
    if sk is not None and sk.shape != (len(p),):
        raise ValueError(f"skip has shape {sk.shape}, expected ({len(p)},)")
    rc = _library().voro_volumes(p, len(p), float(L[0]), float(L[1]), float(z[0]), float(z[1]), nx, ny, nz,
                                 int(bool(periodic_z)), None if sk is None else sk.ctypes.data, max(1, int(threads)),
                                 vol, err, len(err))  # fmt: skip
    if rc:
        raise DimervizError(f"Voronoi: {err.value.decode(errors='replace')}")
    return vol


def shell_sums(
    points: np.ndarray,
    L: tuple[float, float],
    ref: np.ndarray,
    axes: np.ndarray | None,
    dr: float,
    r_max: float,
    K: int,
) -> tuple[np.ndarray, np.ndarray | None]:
    """Per shell k < K, over every pair within r_max: the ordered pairs from ``ref`` points, and
    their sum of P2(u_a . u_b) (None without ``axes``).

    A pair (a, b) at distance r is in shell floor(r / dr) and counts ref[a] + ref[b] times. points:
    (n, 3), periodic in x and y with box ``L`` (wrapped here; each lateral difference wrapped once,
    r_max <= half the box), z open; r = sqrt(dx^2 + dy^2 + dz^2), summed in that order, as cKDTree
    computes it.
    Low level: :func:`dimerviz.order.radial_profiles` is the checked entry point.
    """
    x, y, z, zspan = _columns(points, L)
    r = np.ascontiguousarray(ref, np.uint8)
    u = None if axes is None else np.ascontiguousarray(axes, np.float64)
    counts, p2 = np.zeros(K), np.zeros(K)
    u_ptr = None if u is None else u.ctypes.data
    _library().shell_sums(x, y, z, len(x), float(L[0]), float(L[1]), zspan, r, u_ptr, float(dr), float(r_max), int(K),
                          counts, p2)  # fmt: skip
    return counts, (None if u is None else p2)


def pairs_within(points: np.ndarray, L: tuple[float, float], r: float) -> np.ndarray:
    """(P, 2) int64, every pair (i < j) of points closer than ``r`` (d^2 <= r^2), in the cell list's
    order (the same for the same points, not sorted).

    points: (n, 3), periodic in x and y with box ``L`` (wrapped here), z open; each pair once, at its
    minimum image (each lateral difference wrapped once). The pairs of a periodic ``cKDTree.query_pairs(r)``
    (tested), found by a cell list in compiled code without the GIL, in a quarter of its time (cKDTree
    holds the GIL, and builds a tree first).
    """
    x, y, z, zspan = _columns(points, L)
    n = len(x)
    cap = 8 * n + 64
    while True:
        i, j = np.empty(cap, np.int32), np.empty(cap, np.int32)
        count = _library().pairs_within(x, y, z, n, float(L[0]), float(L[1]), zspan, float(r), cap, i, j)
        if count <= cap:
            break
        cap = int(count)
    out = np.empty((count, 2), np.int64)
    out[:, 0], out[:, 1] = i[:count], j[:count]
    return out
