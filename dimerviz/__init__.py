"""dimerviz: measure and show disordered packings of frictionless dimers.

Imports without LAMMPS or MPI; the pour engine lives in the separate package ``sim``.
"""
__version__ = "0.1.0"

from .errors import DimervizError

__all__ = ["DimervizError", "__version__"]
