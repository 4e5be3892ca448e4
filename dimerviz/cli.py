"""``dimerviz`` command line: pour, snapshot, analyze, export, animate, render, study, view.

Errors in input print ``Error: ...`` and exit 1; ``--debug`` shows the traceback.
"""

from __future__ import annotations

import sys

from dimerbase.errors import DimervizError

from .commands import analyze, draw, pour, study, view
from .commands.args import Help, Parser


def build_parser():
    from . import __version__

    ap = Parser(prog="dimerviz", description=__doc__.splitlines()[0], formatter_class=Help)
    ap.add_argument("--version", action="version", version=f"dimerviz {__version__}")
    ap.add_argument("--debug", action="store_true", help="show the full traceback on errors")
    sub = ap.add_subparsers(dest="command", required=True)

    def cmd(name, help):
        return sub.add_parser(name, help=help, description=help, formatter_class=Help)

    for module in (pour, analyze, draw, study, view):  # the order of `dimerviz --help`
        module.add(cmd)
    return ap


def _interrupt_on_signals() -> None:
    """SIGTERM (a plain ``kill``) stops a command as Ctrl-C does, and so does SIGINT when this process
    was started with it ignored (``dimerviz study ... &`` from a script): either way a study or a pour
    kills its workers and LAMMPS, says what was kept and exits 130, instead of leaving them running."""
    import signal

    def interrupt(signum, frame):
        raise KeyboardInterrupt

    signal.signal(signal.SIGTERM, interrupt)
    if signal.getsignal(signal.SIGINT) is signal.SIG_IGN:
        signal.signal(signal.SIGINT, signal.default_int_handler)


def main(argv: list[str] | None = None) -> int:
    ap = build_parser()
    args = ap.parse_args(argv)
    _interrupt_on_signals()
    try:
        return args.func(args)
    except BrokenPipeError:  # `dimerviz analyze ... | head`: the reader left, not an error (an OSError too)
        import os

        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 0
    except ModuleNotFoundError as e:  # an optional part is missing: say which, not a traceback
        if args.debug:
            raise
        print(f"Error: `dimerviz {args.command}` needs the Python package {e.name!r}, which is not installed "
              f"({e}); reinstall dimerviz (make venv) or pip install {e.name}", file=sys.stderr)  # fmt: skip
        return 1
    except (DimervizError, OSError) as e:  # bad input, or the file system said no
        if args.debug:
            raise
        print(f"Error: {e}", file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        print("Error: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
