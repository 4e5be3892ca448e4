"""Orientational and translational order (paper, section 3.3 and appendix D).

Definitions are those of ``docs/metrics.md`` ("Orientational order",
"Translational order", "Bond angles"). Every function is a plain kernel on
arrays; :func:`dimerviz.analysis.analyze` wires them to a packing.

Conventions
-----------
- Axes ``u`` are unit vectors (N, 3); every orientational quantity is even in u
  except the bond angles, which use u as stored (sphere 0 -> sphere 1, spec).
- Neighbour bonds are *directed*: arrays ``i``, ``j`` and ``bond`` = r_j - r_i
  (minimum image), each unordered neighbour pair given in both directions.
- Undefined values are NaN, never 0: rattlers (no neighbours) in the bond
  order, empty shells in S2(r), all orientational order at alpha = 1.

chi
---
The paper prints chi = 3/2 (<cos^2(beta - pi/2)> - 1/3), which gives 1/2 for
random orientations, but states chi = 0 (random), 1 (all horizontal), -2 (all
vertical) and reports chi ~ 0.32 beside S ~ -0.16. All those statements hold for
chi = 1 - 3 <cos^2 beta> = -2 S_z (beta: angle of u to gravity), which is what
dimerviz computes (docs/metrics.md, "Orientational order").
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp
from numpy.typing import ArrayLike

from dimerbase.errors import DimervizError

from . import native
from .packing import perpendicular_frame

__all__ = [
    "NematicOrder",
    "nematic_order",
    "angle_to_gravity",
    "spherical_harmonics",
    "spherical_harmonics_of_degrees",
    "m_weights",
    "L_MAX",
    "check_degree",
    "BondOrder",
    "bond_order",
    "RadialProfiles",
    "check_shells",
    "radial_profiles",
    "pair_correlation",
    "bond_frame_angles",
    "bond_angle_pdfs",
    "pdf",
]


# --------------------------------------------------------------------------- nematic order
@dataclass(frozen=True)
class NematicOrder:
    """Q tensor (3, 3), S (eigenvalue of largest magnitude, signed), director (3,), chi = -2 S_z."""

    Q: np.ndarray
    S: float
    director: np.ndarray
    chi: float


def nematic_order(axes: np.ndarray) -> NematicOrder:
    """Nematic order of unit axes (N, 3) (docs/metrics.md, "Orientational order").

    Omega = mean(3/2 u u^T - 1/2 I); S is the eigenvalue of largest absolute value,
    so oblate (planar) order gives S < 0; the director is its eigenvector with a
    non-negative z component (the sign of an axis means nothing). An exact tie
    |lambda_max| = |lambda_min| is broken towards the positive eigenvalue.
    chi = 1 - 3 <u_z^2> = -2 S_z (module docs). All NaN for no axes or NaN axes.
    """
    u = np.asarray(axes, float)
    if len(u) == 0 or not np.isfinite(u).all():
        return NematicOrder(np.full((3, 3), np.nan), float("nan"), np.full(3, np.nan), float("nan"))
    Q = 1.5 * np.einsum("ia,ib->ab", u, u) / len(u) - 0.5 * np.eye(3)
    lam, vec = np.linalg.eigh(Q)  # ascending
    k = 2 if lam[2] >= -lam[0] else 0
    d = vec[:, k] * (1.0 if vec[2, k] >= 0 else -1.0)
    return NematicOrder(Q=Q, S=float(lam[k]), director=d, chi=float(1.0 - 3.0 * np.mean(u[:, 2] ** 2)))


AXIS_BINS = 20  # bins of |cos theta| in [0, 1]: 0.05 wide, each ~60 bulk dimers of a 2,000-dimer pour


def axis_angle_distribution(axes: np.ndarray, director: np.ndarray | None = None, bins: int = AXIS_BINS) -> dict:
    """P(|cos theta|) of unit axes (N, 3): theta the angle of each axis to gravity (z), and, when
    ``director`` is given, to it (docs/metrics.md, "Orientational order").

    A dimer's axis has no sign, so |cos theta| lies in [0, 1]; for axes uniform on the sphere it is
    uniform, density 1. Returns {"edges": bins + 1 edges, "counts": per bin, "density": counts /
    (N width), "n": N, and "director_counts", "director_density" when a director is given};
    densities NaN for no axes or NaN axes.
    """
    u = np.asarray(axes, float)
    edges = np.linspace(0.0, 1.0, bins + 1)
    ok = len(u) > 0 and np.isfinite(u).all()

    def hist(c):
        k = np.histogram(np.clip(np.abs(c), 0.0, 1.0), bins=edges)[0] if ok else np.zeros(bins, int)
        return k, (k / (len(u) / bins) if ok else np.full(bins, np.nan))

    counts, dens = hist(u[:, 2] if ok else np.zeros(0))
    out = {"edges": edges.tolist(), "counts": counts.tolist(), "density": dens.tolist(), "n": int(len(u) if ok else 0)}
    if director is not None:
        d = np.asarray(director, float)
        dk, dd = hist(u @ d if ok and np.isfinite(d).all() else np.zeros(0))
        out.update(director_counts=dk.tolist(), director_density=dd.tolist())
    return out


def angle_to_gravity(axes: np.ndarray) -> np.ndarray:
    """(N,) angle beta between the long axis and the vertical, degrees in [0, 90] (NaN at alpha = 1)."""
    return np.degrees(np.arccos(np.clip(np.abs(np.asarray(axes, float)[:, 2]), 0.0, 1.0)))


# --------------------------------------------------------------------------- Steinhardt / Eslami
def spherical_harmonics(l: int, bonds: np.ndarray) -> np.ndarray:
    """Orthonormal Y_lm (Condon-Shortley phase) of bond directions, m = 0..l: (M, l + 1) complex.

    Trigonometry-free and stable for every l: Y_lm = Pbar_l^m(z) w^m with
    z = cos(theta) = b_z / r and w = sin(theta) e^(i phi) = (b_x + i b_y) / r, where
    Pbar_l^m is the orthonormal associated Legendre function without its
    sin^m(theta) factor. It follows the standard three-term recurrence in l
    (Numerical Recipes, section 6.7):
    Pbar_m^m = (-1)^m sqrt((2m + 1) / (4 pi) prod_{k<=m} (2k - 1) / (2k)),
    Pbar_(m+1)^m = sqrt(2m + 3) z Pbar_m^m,
    Pbar_k^m = a_km (z Pbar_(k-1)^m - Pbar_(k-2)^m / a_(k-1)m), a_km = sqrt((4k^2 - 1) / (k^2 - m^2)),
    whose terms stay of order one, so no digits are lost as l grows (the tests check
    every l in 0..L_MAX against scipy.special.sph_harm_y to 1e-10). The m < 0 terms
    follow from Y_l,-m = (-1)^m conj(Y_lm).
    """
    return spherical_harmonics_of_degrees([l], bonds)[l]


def spherical_harmonics_of_degrees(degrees, bonds: np.ndarray) -> dict[int, np.ndarray]:
    """{l: :func:`spherical_harmonics` (l, bonds)} for each l of ``degrees``, from one recurrence up to
    the largest: Pbar_l^m is met on the way to Pbar_lmax^m, the same numbers bit for bit."""
    b = np.asarray(bonds, float)
    r = np.linalg.norm(b, axis=1)
    if (r == 0).any():
        raise DimervizError(f"bond {int(np.flatnonzero(r == 0)[0])} has zero length: two centres coincide")
    z = b[:, 2] / r
    w = (b[:, 0] + 1j * b[:, 1]) / r
    ls = sorted({int(l) for l in degrees})
    top = ls[-1]
    Y = {l: np.empty((len(b), l + 1), complex) for l in ls}
    wm = np.ones(len(b), complex)
    pmm = 1.0 / np.sqrt(4 * np.pi)  # Pbar_0^0
    for m in range(top + 1):
        if m > 0:
            pmm *= -np.sqrt((2 * m + 1) / (2 * m))
        p_prev, p = np.zeros_like(z), np.full_like(z, pmm)
        if m in Y:
            Y[m][:, m] = p * wm
        a_prev = 1.0
        for k in range(m + 1, top + 1):
            a = np.sqrt((4 * k * k - 1) / (k * k - m * m))
            p_prev, p = p, a * (z * p - p_prev / a_prev)
            a_prev = a
            if k in Y:
                Y[k][:, m] = p * wm
        wm = wm * w
    return Y


L_MAX = 100  # largest Steinhardt degree accepted: every l up to it is tested against scipy


def check_degree(l: object) -> int:
    """``l`` as an int if it is a Steinhardt degree dimerviz computes exactly (0..L_MAX), else DimervizError."""
    if (
        isinstance(l, bool)
        or not isinstance(l, (int, np.integer, float))
        or not float(l).is_integer()
        or not 0 <= l <= L_MAX
    ):
        raise DimervizError(
            f"Steinhardt degree l = {l!r}: expected an integer from 0 to {L_MAX} (e.g. 4 or 6); "
            f"the harmonics are verified to 1e-10 over that range"
        )
    return int(l)


def m_weights(l: int) -> np.ndarray:
    """Weights turning sums over m = 0..l into sums over m = -l..l: 1 for m = 0, 2 otherwise."""
    w = np.full(l + 1, 2.0)
    w[0] = 1.0
    return w


@dataclass(frozen=True)
class BondOrder:
    """Steinhardt and Eslami bond order for one l.

    Attributes
    ----------
    l : degree.
    particle_qlm : (N, l + 1) complex q_lm(i), m = 0..l (NaN for rattlers).
    particle_order : (N,) q_l(i) (NaN for rattlers).
    particle_qbar_tilde : (N,) Eslami's qbar-tilde_l(i) (NaN for rattlers).
    order : global Q_l from the mean q_lm over the selected, non-rattler particles.
    order_mean : mean q_l(i) over the same particles.
    qbar_tilde_mean : mean qbar-tilde_l(i) over the same particles.
    n_rattlers : selected particles without neighbours (skipped in every mean).
    """

    l: int
    particle_qlm: np.ndarray
    particle_order: np.ndarray
    particle_qbar_tilde: np.ndarray
    order: float
    order_mean: float
    qbar_tilde_mean: float
    n_rattlers: int


def bond_order(
    l: int,
    i: np.ndarray,
    j: np.ndarray,
    bonds: np.ndarray,
    n: int,
    select: np.ndarray | None = None,
    harmonics: np.ndarray | None = None,
) -> BondOrder:
    """Steinhardt q_l(i), Q_l and Eslami's qbar-tilde_l(i) on a neighbour network (spec).

    Parameters
    ----------
    l : degree, an integer >= 0.
    i, j : (M,) directed neighbour bonds i -> j (each pair in both directions).
    bonds : (M, 3) bond vectors r_j - r_i (d, minimum image).
    n : number of particles.
    select : (n,) bool, the particles averaged over (the bulk); None: all.
    harmonics : :func:`spherical_harmonics` (l, bonds) when the caller has them
        (:func:`spherical_harmonics_of_degrees` computes several degrees at once); None: computed here.
    """
    l = check_degree(l)
    i = np.asarray(i, np.int64)
    j = np.asarray(j, np.int64)
    select = np.ones(n, bool) if select is None else np.asarray(select, bool)
    deg = np.bincount(i, minlength=n).astype(float)
    rattler = deg == 0
    with np.errstate(divide="ignore"):
        inv = np.where(rattler, np.nan, 1.0 / deg)
    mean_over_nn = sp.csr_matrix((inv[i], (i, np.arange(len(i)))), shape=(n, len(i)))
    qlm = mean_over_nn @ (spherical_harmonics(l, bonds) if harmonics is None else harmonics)  # (n, l+1)
    qlm[rattler] = np.nan
    wm = m_weights(l)
    norm2 = (np.abs(qlm) ** 2) @ wm  # sum over m = -l..l
    ql = np.sqrt(4 * np.pi / (2 * l + 1) * norm2)
    with np.errstate(invalid="ignore", divide="ignore"):  # rattlers: NaN / NaN
        qhat = qlm / np.sqrt(norm2)[:, None]
    dots = np.real(qhat[i] * np.conj(qhat[j])) @ wm  # per bond
    qtilde = mean_over_nn @ dots
    adjacency = sp.csr_matrix((np.ones(len(i)), (i, j)), shape=(n, n))
    qbar = (qtilde + adjacency @ np.nan_to_num(qtilde)) / (1.0 + deg)
    qbar[rattler] = np.nan
    use = select & ~rattler
    if use.any():
        Qlm = qlm[use].mean(axis=0)
        Q = float(np.sqrt(4 * np.pi / (2 * l + 1) * (np.abs(Qlm) ** 2) @ wm))
        qmean, qbar_mean = float(ql[use].mean()), float(qbar[use].mean())
    else:
        Q = qmean = qbar_mean = float("nan")
    return BondOrder(
        l=l,
        particle_qlm=qlm,
        particle_order=ql,
        particle_qbar_tilde=qbar,
        order=Q,
        order_mean=qmean,
        qbar_tilde_mean=qbar_mean,
        n_rattlers=int((select & rattler).sum()),
    )


# --------------------------------------------------------------------------- g(r), S2(r)
@dataclass(frozen=True)
class RadialProfiles:
    """g(r) and S2(r) on shells [r_k, r_k + dr) (docs/metrics.md, "Translational order", "Orientational order").

    Attributes
    ----------
    edges : (K + 1,) shell edges (d).
    r : (K,) shell centres (d).
    counts : (K,) directed pairs (selected centre, other centre) per shell.
    g : (K,) counts / (N_sel rho V_shell).
    S2 : (K,) mean P2(u_i . u_j) per shell; NaN where a shell is empty or axes are undefined.
    """

    edges: np.ndarray
    r: np.ndarray
    counts: np.ndarray
    g: np.ndarray
    S2: np.ndarray


def check_shells(dr: float, r_max: float, box: ArrayLike | None = None) -> None:
    """Raise DimervizError unless 0 < dr < r_max (d) and, given ``box``, r_max <= half its smaller side."""
    if not (dr > 0 and r_max > dr and np.isfinite(r_max)):
        raise DimervizError(f"shells need 0 < dr < r_max (in d), got dr = {dr}, r_max = {r_max} (--dr, --r-max)")
    if box is not None and r_max > 0.5 * np.min(box):
        raise DimervizError(
            f"r_max = {r_max} d exceeds half the lateral box ({0.5 * np.min(box):.4g} d): "
            "minimum image is ambiguous there; lower r_max or use a wider packing"
        )


def pair_correlation(counts: np.ndarray, edges: np.ndarray, n_ref: int, density: float) -> np.ndarray:
    """g(r) of each shell from its pair counts: counts / (n_ref rho 4/3 pi (r_hi^3 - r_lo^3)), the
    ideal gas's count of the shell (docs/metrics.md, "Translational order"); NaN without reference particles.

    counts : (K,) ordered pairs per shell from the references; edges : (K + 1,) shell edges (d);
    n_ref : reference particles; density : number density rho (d^-3)."""
    shell = 4.0 / 3.0 * np.pi * (edges[1:] ** 3 - edges[:-1] ** 3)
    return counts / (n_ref * density * shell) if n_ref else np.full(len(shell), np.nan)


def radial_profiles(
    centres: np.ndarray,
    box: ArrayLike,
    select: np.ndarray,
    density: float | None,
    axes: np.ndarray | None = None,
    dr: float = 0.025,
    r_max: float = 5.0,
) -> RadialProfiles:
    """g(r) of centres and S2(r) of axes, from the selected centres to all others.

    Parameters
    ----------
    centres : (N, 3) particle centres (d); x, y periodic with ``box``, z open.
    box : (Lx, Ly) lateral box (d); r_max must not exceed half of it.
    select : (N,) bool, the reference particles (the bulk).
    density : number density rho (d^-3) normalising g; dimerviz uses N_b / sum W_i. None: g all NaN,
        for a caller that normalises the counts later (:func:`pair_correlation`).
    axes : (N, 3) unit axes for S2, or None (S2 all NaN).
    dr, r_max : shell width and range (d); a pair at distance r is in shell floor(r / dr).

    Every pair within r_max is visited once (:func:`dimerviz.native.shell_sums`, a cell list in
    compiled code: no list of the pairs is kept) and counts once for each of its ends that is a
    reference: the ordered pairs from the references, as the definition has them. Its distance is
    computed as cKDTree computes it (the lateral difference wrapped once, the squares summed in x,
    y, z order), so the shells are those of a cKDTree search from each reference (tested).
    """
    c = np.asarray(centres, float)
    L = np.asarray(box, float)
    check_shells(dr, r_max, L)
    if density is not None and not density > 0:
        raise DimervizError(f"number density must be > 0, got {density}")
    K = int(np.ceil(r_max / dr - 1e-9))
    edges = dr * np.arange(K + 1)
    ref = np.asarray(select, bool)
    have_axes = axes is not None and np.isfinite(axes).all()
    counts, p2sum = native.shell_sums(c, L, ref, np.asarray(axes, float) if have_axes else None, dr, r_max, K)
    nref = int(ref.sum())
    g = pair_correlation(counts, edges, nref, density) if density is not None else np.full(K, np.nan)
    with np.errstate(invalid="ignore", divide="ignore"):
        S2 = np.where(counts > 0, p2sum / counts, np.nan) if have_axes else np.full(K, np.nan)
    return RadialProfiles(edges=edges, r=0.5 * (edges[1:] + edges[:-1]), counts=counts.astype(np.int64), g=g, S2=S2)


# --------------------------------------------------------------------------- bond angles
def bond_frame_angles(bonds: np.ndarray, axes: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """theta, phi (degrees) of bonds (M, 3) in the frames of their reference axes (M, 3).

    Definitions: docs/metrics.md, "Bond angles".

    Frame: e3 = u; e1 = unit projection of the global z axis on the plane normal to u,
    or the x axis when u is parallel to z; e2 = e3 x e1. theta in [0, 180] from e3,
    phi in [0, 360) from e1 towards e2; a bond along e3 has phi = 0 (finite).
    """
    b = np.asarray(bonds, float)
    e3 = np.asarray(axes, float)
    e1, e2 = perpendicular_frame(e3)
    r = np.linalg.norm(b, axis=1)
    theta = np.degrees(np.arccos(np.clip(np.einsum("ij,ij->i", b, e3) / r, -1.0, 1.0)))
    phi = np.degrees(np.arctan2(np.einsum("ij,ij->i", b, e2), np.einsum("ij,ij->i", b, e1))) % 360.0
    phi = np.where(phi >= 360.0, 0.0, phi)  # -tiny % 360 rounds to 360
    return theta, phi


def pdf(values: np.ndarray, lo: float, hi: float, bins: int) -> dict:
    """Normalised histogram {"edges": (bins + 1), "pdf": (bins)} with sum(pdf * width) = 1 (empty: NaN)."""
    counts, edges = np.histogram(values, bins=bins, range=(lo, hi))
    width = (hi - lo) / bins
    dens = counts / (counts.sum() * width) if counts.sum() else np.full(bins, np.nan)
    return {"edges": edges.tolist(), "pdf": dens.tolist()}


def bond_angle_pdfs(
    axes: np.ndarray,
    bulk: np.ndarray,
    i: np.ndarray,
    bonds: np.ndarray,
    types: np.ndarray,
    theta_bins: int = 36,
    phi_bins: int = 72,
) -> dict:
    """theta and phi PDFs of the directed bonds ``i -> j`` (``bonds`` = r_j - r_i, pair ``types`` 1-5)
    of bulk particles, in the frames of their axes (N, 3): overall and per contact type.

    Definitions: docs/metrics.md, "Bond angles". Returns {"theta", "phi": :func:`pdf`, "by_type":
    {"1".."5": {"theta", "phi", "n_bonds"}}, "n_bonds"}.
    """
    keep = bulk[i]
    theta, phi = bond_frame_angles(bonds[keep], axes[i[keep]])
    t = types[keep]
    out = {"theta": pdf(theta, 0.0, 180.0, theta_bins), "phi": pdf(phi, 0.0, 360.0, phi_bins), "by_type": {}}
    for k in range(1, 6):
        out["by_type"][str(k)] = {
            "theta": pdf(theta[t == k], 0.0, 180.0, theta_bins),
            "phi": pdf(phi[t == k], 0.0, 360.0, phi_bins),
            "n_bonds": int((t == k).sum()),
        }
    out["n_bonds"] = int(keep.sum())
    return out
