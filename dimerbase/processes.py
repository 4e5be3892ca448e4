"""Process lifetime: directory locks, and child processes that end with their parent.

Locks
-----
A run directory or a study folder in use holds ``.dimerviz.lock``, locked with
``fcntl.flock`` and holding the owner's PID and command. The kernel drops a
flock when its process dies, however it dies, so a lock file left by a killed
process is stale by construction and the next process simply takes it over;
a live holder makes the second process stop with an error naming its PID.
(flock is local to one machine; on network file systems that do not support
it, run one study per folder by hand.)

Cores
-----
:func:`usable_cores` is the number of cores this process may run on, for the pour's ``--np auto``
and the analysis' threads.

Background calls
----------------
:class:`BackgroundCall` runs a function in a daemonic thread and hands back its value, or raises
its error, when asked: for compiled steps that release the GIL (the analysis' Voronoi cells and
shell sums), so that they run beside the caller's own work.

Ending with the parent
----------------------
:func:`end_with_parent` makes the calling process receive SIGKILL when its
parent dies (Linux ``prctl(PR_SET_PDEATHSIG)``; elsewhere a watchdog thread
notices the new parent PID and exits). Study workers call it at start-up, and
the pour driver calls it in each LAMMPS child before ``exec``, so killing a
study's parent ends its workers and their LAMMPS runs.
"""

from __future__ import annotations

import ctypes
import os
import signal
import sys
import threading
import time
from pathlib import Path

from .errors import DimervizError


class BackgroundCall:
    """``fn(*args, **kwargs)``, started at once in a daemonic thread.

    ``result()`` waits and returns (its value, the seconds it took), or raises what it raised, in
    the caller's thread; it may be called again. A caller that fails before asking simply drops it:
    the thread cannot be stopped, and ends with the process.
    """

    def __init__(self, fn, *args, name: str | None = None, **kwargs) -> None:
        self._out: list = []
        self._thread = threading.Thread(target=self._run, args=(fn, args, kwargs), daemon=True, name=name)
        self._thread.start()

    def _run(self, fn, args, kwargs) -> None:
        t0 = time.perf_counter()
        try:
            self._out.append((True, (fn(*args, **kwargs), time.perf_counter() - t0)))
        except BaseException as e:  # raised again by result(), in the caller's thread
            self._out.append((False, e))

    def result(self):
        self._thread.join()
        ok, value = self._out[0]
        if not ok:
            raise value
        return value


def usable_cores() -> int:
    """The cores this process may run on (its CPU affinity where the OS has one, else all)."""
    return len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else os.cpu_count() or 1


__all__ = ["LOCK_NAME", "DirectoryLock", "DirectoryInUse", "end_with_parent"]

LOCK_NAME = ".dimerviz.lock"


class DirectoryInUse(DimervizError):
    """Another live process holds the directory's lock; ``pid`` names it."""

    def __init__(self, message: str, pid: int | None) -> None:
        super().__init__(message)
        self.pid = pid


class DirectoryLock:
    """Exclusive lock on ``directory`` for the life of a ``with`` block (or until :meth:`release`).

    Parameters
    ----------
    directory : the folder to lock (created if missing).
    what : what the folder is, for the message ("run directory", "study folder").
    """

    def __init__(self, directory: Path | str, what: str = "directory") -> None:
        self.directory, self.what = Path(directory), what
        self.fd = None

    def acquire(self) -> DirectoryLock:
        import fcntl

        self.directory.mkdir(parents=True, exist_ok=True)
        path = self.directory / LOCK_NAME
        while True:
            fd = os.open(path, os.O_RDWR | os.O_CREAT, 0o644)
            try:
                fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
            except BlockingIOError:
                break
            # the holder removes the file when it releases: a lock on a removed file locks nothing,
            # so take it only if the file is still the one at ``path``
            try:
                same = os.fstat(fd).st_ino == os.stat(path).st_ino
            except FileNotFoundError:
                same = False
            if same:
                os.ftruncate(fd, 0)
                os.pwrite(fd, f"{os.getpid()}\n{' '.join(sys.argv)[:300]}\n".encode(), 0)
                self.fd, self.path = fd, path
                return self
            os.close(fd)
        holder = os.pread(fd, 4096, 0).decode(errors="replace").split("\n")
        os.close(fd)
        pid = int(holder[0]) if holder and holder[0].strip().isdigit() else None
        cmd = holder[1].strip() if len(holder) > 1 else ""
        raise DirectoryInUse(
            f"{self.what} {self.directory} is in use by process {pid}"
            + (f" ({cmd})" if cmd else "")
            + f"; wait for it to finish or stop it (kill {pid}), "
            "or choose another folder",
            pid,
        )

    def release(self) -> None:
        """Remove the lock file (while still holding it) and drop the lock: a finished folder keeps none."""
        if self.fd is not None:
            try:
                os.unlink(self.path)
            except FileNotFoundError:
                pass
            os.close(self.fd)
            self.fd = None

    def __enter__(self):
        return self.acquire()

    def __exit__(self, *exc):
        self.release()


def end_with_parent(parent: int | None = None) -> None:
    """Have this process killed (SIGKILL) when its parent process dies.

    parent : the PID the parent had when it started this process (for a
        ``preexec_fn``: the caller's ``os.getpid()``); if the parent is already
        gone, the process exits at once.
    """
    parent = os.getppid() if parent is None else parent
    if sys.platform.startswith("linux"):
        libc = ctypes.CDLL(None, use_errno=True)
        PR_SET_PDEATHSIG = 1
        libc.prctl(PR_SET_PDEATHSIG, signal.SIGKILL, 0, 0, 0)
        if os.getppid() != parent:  # the parent died before prctl took effect
            os._exit(1)
        return

    def watch():
        while os.getppid() == parent:
            time.sleep(1.0)
        os.kill(os.getpid(), signal.SIGKILL)

    threading.Thread(target=watch, daemon=True, name="end-with-parent").start()
