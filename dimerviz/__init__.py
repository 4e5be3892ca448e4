"""dimerviz: measure and show disordered packings of frictionless dimers.

Imports without LAMMPS or MPI; the pour engine lives in the separate package ``sim``.
"""
__version__ = "0.1.0"

from .errors import DimervizError

__all__ = ["DimervizError", "__version__"]


def show(packing, analysis=None, **scene):
    """In Jupyter: an interactive view of ``packing`` (see :func:`dimerviz.viewer.show`)."""
    from .viewer import show as _show
    return _show(packing, analysis, **scene)


__all__ += ["show"]
