"""sim: the LAMMPS side of dimerviz (deck templates, input writers, driver).

The only package that runs or imports LAMMPS. It imports ``dimerbase`` (the shared leaf), never
``dimerviz``; ``dimerviz`` calls it (lazily) and reads what it writes. See ARCHITECTURE.md.

The parameters (``sim.params``) import in a few milliseconds; the driver (subprocesses, MPI's
environment, the deck writer) loads on first use of ``sim.pour`` and its kin, so that the
command line, which builds its flags from ``PourParams``, starts fast (issue 31: at most 0.2 s).
"""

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

_DRIVER = ("pour", "snapshot", "step_cost_record", "auto_np", "PourError", "PourBlowUp")


def __getattr__(name: str):
    if name in _DRIVER:
        from . import driver

        return getattr(driver, name)
    raise AttributeError(f"module 'sim' has no attribute {name!r}")
