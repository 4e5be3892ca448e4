"""The dimer's closed forms that both sides need: the pour sizes its pile and insertion with
them, the analysis divides by them.

A dimer is two overlapping spheres of diameter d = 1 whose centres are l = alpha - 1 apart
(docs/metrics.md, "Geometry"; paper, appendix A). Plain arithmetic, so that importing it (the
pour's parameters do, and through them the command line's flags) costs no numpy import.
"""

from __future__ import annotations

import math

__all__ = ["dimer_volume"]


def dimer_volume(alpha):
    """Dimer volume V(alpha) in d^3, closed form without cancellation as l -> 0; a float for a number,
    an array for an array (or a list, taken as one).

    V = pi/6 + pi/4 l - pi/12 l^3, l = alpha - 1 (docs/metrics.md, "Geometry"; paper, appendix A).
    """
    if isinstance(alpha, (list, tuple)):
        import numpy as np

        alpha = np.asarray(alpha, dtype=float)
    l = alpha - 1.0
    return math.pi / 6 + math.pi / 4 * l - math.pi / 12 * l**3
