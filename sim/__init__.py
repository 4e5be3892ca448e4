"""sim: the LAMMPS side of dimerviz (deck templates, input writers, driver).

The only package that runs or imports LAMMPS. It imports ``dimerbase`` (the shared leaf), never
``dimerviz``; ``dimerviz`` calls it (lazily) and reads what it writes. See ARCHITECTURE.md.
"""

from .driver import PourBlowUp, PourError, auto_np, pour, snapshot, step_cost_record
from .params import PRESETS, PourInputError, PourParams, Preset

__all__ = [
    "pour",
    "snapshot",
    "step_cost_record",
    "auto_np",
    "PourParams",
    "Preset",
    "PRESETS",
    "PourInputError",
    "PourError",
    "PourBlowUp",
]
