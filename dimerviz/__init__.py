"""dimerviz: measure and show disordered packings of frictionless dimers.

Imports without LAMMPS or MPI; the pour engine lives in the separate package ``sim``.
"""

__version__ = "0.1.0"

from typing import TYPE_CHECKING

from dimerbase.errors import DimervizError

if TYPE_CHECKING:  # for the annotations only: importing dimerviz stays light
    from .analysis import PackingAnalysis
    from .packing import Packing

__all__ = ["DimervizError", "__version__"]


def show(packing: "Packing", analysis: "PackingAnalysis | None" = None, **scene) -> object:
    """In Jupyter: an interactive view of ``packing`` (see :func:`dimerviz.viewer.show`)."""
    from .viewer import show as _show

    return _show(packing, analysis, **scene)


__all__ += ["show"]
