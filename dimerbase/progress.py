"""Progress on stderr: a tqdm bar on a terminal, plain lines in a log.

When stderr is not a terminal (a batch job's log, CI, ``2> file``), a bar's
carriage-return frames would fill the log, so :func:`progress_bar` returns a
:class:`PlainProgress` instead: the same small interface (``update``, ``n``,
``set_postfix_str``, ``write``, ``close``, context manager) printing one
complete line at most every ``every`` seconds, and at the end.
"""

from __future__ import annotations

import sys
import time
from typing import TYPE_CHECKING, TextIO

if TYPE_CHECKING:
    from tqdm import tqdm

__all__ = ["progress_bar", "PlainProgress"]


class PlainProgress:
    """A progress report for logs: ``desc: n/total unit (postfix) [elapsed]`` lines, throttled.

    Parameters
    ----------
    total : number of units, or None when unknown.
    desc, unit : what is counted, for the line.
    every : seconds between lines (the first update and ``close`` always print).
    file : stream (default stderr).
    """

    def __init__(
        self,
        total: float | None = None,
        desc: str = "",
        unit: str = "it",
        every: float = 10.0,
        file: TextIO | None = None,
        **_tqdm_only,
    ) -> None:
        self.total, self.desc, self.unit, self.every = total, desc, unit, float(every)
        self.file = file if file is not None else sys.stderr
        self.n, self.postfix = 0, ""
        self.t0 = time.monotonic()
        self.last = None
        self.closed = False

    def _line(self) -> str:
        count = f"{self.n}/{self.total} {self.unit}" if self.total else (f"{self.n} {self.unit}" if self.n else "")
        text = ", ".join(t for t in (count, self.postfix) if t)
        return f"{self.desc}: {text} [{time.monotonic() - self.t0:.0f} s]"

    def _maybe_print(self, force: bool = False) -> None:
        now = time.monotonic()
        if force or self.last is None or now - self.last >= self.every:
            print(self._line(), file=self.file, flush=True)
            self.last = now

    def update(self, k: int = 1) -> None:
        self.n += k
        self._maybe_print()

    def set_postfix_str(self, s: str) -> None:
        self.postfix = s
        self._maybe_print()

    def write(self, line: str, file: TextIO | None = None) -> None:
        print(line, file=file or self.file, flush=True)

    def close(self) -> None:
        if not self.closed:
            self.closed = True
            self._maybe_print(force=True)

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()


def progress_bar(
    total: float | None = None, desc: str = "", unit: str = "it", file: TextIO | None = None, **kw
) -> tqdm | PlainProgress:
    """A tqdm bar when ``file`` (default stderr) is a terminal, else a :class:`PlainProgress`."""
    file = file if file is not None else sys.stderr
    if getattr(file, "isatty", lambda: False)():
        from tqdm import tqdm

        return tqdm(total=total, desc=desc, unit=unit, file=file, dynamic_ncols=True, **kw)
    return PlainProgress(total=total, desc=desc, unit=unit, file=file)
