"""The dimer's closed forms that both sides need: the pour sizes its pile and insertion with
them, the analysis divides by them.

A dimer is two overlapping spheres of diameter d = 1 whose centres are l = alpha - 1 apart
(docs/metrics.md, "Geometry"; paper, appendix A).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

__all__ = ["dimer_volume"]


def dimer_volume(alpha: ArrayLike) -> np.ndarray | float:
    """Dimer volume V(alpha) in d^3, closed form without cancellation as l -> 0.

    V = pi/6 + pi/4 l - pi/12 l^3, l = alpha - 1 (docs/metrics.md, "Geometry"; paper, appendix A).
    """
    l = np.asarray(alpha, dtype=float) - 1.0
    return np.pi / 6 + np.pi / 4 * l - np.pi / 12 * l**3
