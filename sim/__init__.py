"""sim: the LAMMPS side of dimerviz (deck templates, input writers, driver).

The only package that runs or imports LAMMPS. ``dimerviz`` reads what it writes.
"""

from .driver import PourBlowUp, PourError, auto_np, pour
from .params import PRESETS, PourInputError, PourParams, Preset, dimer_volume

__all__ = [
    "pour",
    "auto_np",
    "PourParams",
    "Preset",
    "PRESETS",
    "PourInputError",
    "PourError",
    "PourBlowUp",
    "dimer_volume",
]
