"""Where LAMMPS and MPI live: the one place that locates or imports them.

PyPI's ``lammps`` wheel ships ``liblammps.so`` and an ``lmp`` binary linked
against ``libmpi.so.12``, which PyPI's ``mpich`` puts in ``<venv>/lib``, off
the loader path. Subprocesses get that directory on ``LD_LIBRARY_PATH``;
the in-process module gets the library preloaded with RTLD_GLOBAL.
"""

from __future__ import annotations

import ctypes
import os
import re
import shutil
import subprocess
import sys
from functools import lru_cache
from importlib import metadata
from pathlib import Path

from dimerbase.errors import DimervizError


class LammpsNotFound(DimervizError):
    """LAMMPS or MPI is not usable here; the message says what is missing and how to install it."""

    def __init__(self, message: str) -> None:
        super().__init__(f"LAMMPS is not usable here: {message}")


@lru_cache(None)
def mpi_lib_dir() -> Path:
    try:
        files = [p for p in metadata.files("mpich") or [] if p.name == "libmpi.so.12"]
        return Path(files[0].locate()).resolve().parent
    except (metadata.PackageNotFoundError, IndexError):
        raise LammpsNotFound(
            "mpich's libmpi.so.12 not found: install dimerviz with "
            "`pip install -e .` (it depends on the PyPI packages lammps and mpich)"
        ) from None


@lru_cache(None)
def lmp_binary() -> Path:
    try:
        import importlib.util

        spec = importlib.util.find_spec("lammps")
    except ImportError:
        spec = None
    if spec is None or not spec.submodule_search_locations:
        raise LammpsNotFound("the PyPI package 'lammps' is not installed: run `make demo` or `pip install -e .`")
    exe = Path(list(spec.submodule_search_locations)[0]) / "lmp"
    if not exe.exists():
        raise LammpsNotFound(f"LAMMPS executable not found at {exe}")
    return exe


def mpirun_binary() -> Path:
    exe = Path(sys.executable).parent / "mpirun"
    if exe.exists():
        return exe
    found = shutil.which("mpirun")
    if not found:
        raise LammpsNotFound("mpirun not found; it comes with the PyPI package mpich")
    return Path(found)


def subprocess_env(omp_threads: int = 1) -> dict:
    env = dict(os.environ)
    lib = str(mpi_lib_dir())
    env["LD_LIBRARY_PATH"] = lib + (":" + env["LD_LIBRARY_PATH"] if env.get("LD_LIBRARY_PATH") else "")
    env["OMP_NUM_THREADS"] = str(omp_threads)
    return env


def lmp_command(np_: int = 1, omp_threads: int = 1) -> list[str]:
    """argv that runs the LAMMPS executable serially or under ``mpirun -np``."""
    cmd = [str(lmp_binary())]
    if omp_threads > 1:
        cmd += ["-sf", "omp", "-pk", "omp", str(omp_threads)]
    if np_ > 1:
        cmd = [str(mpirun_binary()), "-np", str(np_)] + cmd
    return cmd


@lru_cache(None)
def lammps_version() -> str:
    out = subprocess.run(
        [str(lmp_binary()), "-h"], env=subprocess_env(), capture_output=True, text=True, timeout=60
    ).stdout
    m = re.search(r"Large-scale Atomic/Molecular Massively Parallel Simulator - (.+)", out)
    return m.group(1).strip() if m else "unknown"


def import_lammps() -> type:
    """The ``lammps.lammps`` class, with libmpi preloaded (in-process use)."""
    ctypes.CDLL(str(mpi_lib_dir() / "libmpi.so.12"), mode=ctypes.RTLD_GLOBAL)
    from lammps import lammps

    return lammps
