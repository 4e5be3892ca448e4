"""What the commands share: the parser's error and help forms, the source flags, outputs checked before the work."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import NoReturn

from dimerbase.errors import DimervizError
from dimerbase.rundir import RunDirectory


def output(args, path, flag: str) -> None:
    """Refuse, before any work, an output that cannot be written or that would replace an input: the file
    read (``args.source``, ``args.run``) or a run directory's own file (unless ``--force``)."""
    from dimerbase.atomic import check_writable

    check_writable(path, flag)
    if getattr(args, "force", False):
        return
    out = Path(path).resolve()
    for src in (getattr(args, "source", None), getattr(args, "run", None)):
        if src is not None and Path(src).is_file() and Path(src).resolve() == out:
            raise DimervizError(f"{flag} {path} is the file being read; writing it would replace the input. "
                                "Choose another name (or --force)")  # fmt: skip
    rd = RunDirectory.owner_of(out)
    if rd is not None:
        raise DimervizError(
            f"{flag} {path} is {Path(path).name} of the run directory {rd.path}, a file the run needs; writing it "
            "would change the run for good. Choose a file outside the run's own (or --force)"
        )


def as_flags(message: str) -> str:
    """``message`` (of sim, which names PourParams fields) with each field named as the user typed it:
    ``insert_lo`` -> ``--insert-lo``; one-word fields only where a value follows (``n = 0``)."""
    import re

    from sim.params import PourParams

    for dest, *_ in PourParams.flags():  # the pour flags are these fields (add_pour_flags)
        flag = "--" + dest.replace("_", "-")
        pattern = rf"(?<![-\w]){dest}(?![\w])" if "_" in dest else rf"(?<![-\w]){dest}(?= = )"
        message = re.sub(pattern, flag, message)
    return re.sub(r"(--[\w-]+) = ", r"\1 ", message)  # "--n 0", as typed


def read(args):
    """The packing of ``args.source``; doubts about it (unsettled, unfinished, resumed) go to stderr."""
    import warnings

    from ..readers import DoubtfulInputWarning, read_packing

    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", DoubtfulInputWarning)
        from ..readers.table import parse_box, parse_columns

        packing = read_packing(
            args.source,
            alpha=args.alpha,
            timestep=args.timestep,
            allow_low_precision=args.allow_low_precision,
            allow_overlaps=args.allow_overlaps,
            columns=parse_columns(args.columns) if args.columns else None,
            box=parse_box(args.box) if args.box else None,
            floor_z=args.floor_z,
        )
    for w in caught:
        print(f"Warning: {w.message}", file=sys.stderr)
    return packing


def read_and_analyze(args):
    from ..analysis import analyze

    packing = read(args)
    return packing, analyze(packing, floor_cut=args.floor_cut, top_cut=args.top_cut, contact_gap=args.contact_gap)


def size_arg(text: str) -> tuple[int, int]:
    """``--size WIDTHxHEIGHT`` in pixels (the range is Scene's to check)."""
    try:
        w, h = (int(v) for v in text.lower().split("x"))
    except ValueError:
        raise DimervizError(f"--size {text!r}: expected WIDTHxHEIGHT, e.g. 1920x1080") from None
    return w, h


def names(text: str | None) -> list[str] | None:
    return [t.strip() for t in text.split(",") if t.strip()] if text else None


def np_arg(text: str):
    return "auto" if text == "auto" else positive_int(text)


def positive_int(text: str) -> int:
    try:
        v = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a whole number") from None
    if v < 1:
        raise argparse.ArgumentTypeError(f"{v} must be >= 1")
    return v


def port(text: str) -> int:
    try:
        v = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a port number") from None
    if not 1 <= v <= 65535:
        raise argparse.ArgumentTypeError(f"{v} is outside 1..65535")
    return v


class Parser(argparse.ArgumentParser):
    """argparse, with usage errors in dimerviz's form: ``Error: ...`` on stderr, exit status 1."""

    def error(self, message: str) -> NoReturn:
        self.exit(1, f"Error: {message} (see `{self.prog} --help`)\n")


class Help(argparse.HelpFormatter):
    """Appends "(default: X)" to every option that has a value as default; options whose default
    is not a value (None: derived, or off) say what it is in their own help."""

    def _get_help_string(self, action):
        h = action.help or ""
        d = action.default
        if (
            d is None
            or d is argparse.SUPPRESS
            or isinstance(d, bool)
            or action.required
            or not action.option_strings
            or "default" in h
        ):
            return h
        shown = " ".join(map(str, d)) if isinstance(d, (list, tuple)) else d
        return f"{h} (default: {shown})"


FORCE_HELP = "write even where the output is an input or a run directory's own file"


FORCE_FLAG = (("--force",), {"action": "store_true", "help": FORCE_HELP})


def add_source_args(a) -> None:
    a.add_argument(
        "source",
        help="run directory, LAMMPS or LIGGGHTS dump (plain or .gz), LAMMPS data file, GSD file, or a CSV or "
        "whitespace table of sphere rows (README, 'Formats')",
    )
    a.add_argument(
        "--alpha",
        type=float,
        help="aspect ratio; default: the run's, or inferred from the intra-dimer distance and checked",
    )
    a.add_argument("--timestep", type=int, help="dump or GSD frame to read; default: the last")
    a.add_argument(
        "--columns",
        help="a table's columns in order, e.g. body,x,y,z,radius (- skips one; later columns are ignored); "
        "default: its header row",
    )
    a.add_argument("--box", help="a table's periodic x-y box LX[,LY] in d (a table has none)")
    a.add_argument(
        "--floor-cut", dest="floor_cut", type=float, default=5.0, help="bulk starts this far above the floor (d)"
    )
    a.add_argument("--top-cut", dest="top_cut", type=float, default=5.0, help="bulk ends this far below the top (d)")
    a.add_argument(
        "--floor-z",
        dest="floor_z",
        type=float,
        help="the floor's height (d); default: a run directory's wall (z = 0), any other file's lowest sphere's bottom",
    )
    a.add_argument(
        "--contact-gap",
        dest="contact_gap",
        type=float,
        default=0.0,
        help="spheres closer than d + GAP touch (d; for packings with gaps); 0: touching within the positions' "
        "rounding",
    )
    a.add_argument(*FORCE_FLAG[0], **FORCE_FLAG[1])
    a.add_argument(
        "--allow-low-precision",
        dest="allow_low_precision",
        action="store_true",
        help="accept coordinates that cannot resolve 1e-6 d overlaps",
    )
    a.add_argument(
        "--allow-overlaps",
        dest="allow_overlaps",
        action="store_true",
        help="read a file whose spheres of different particles overlap by more than 0.05 d (refused by default: "
        "a wrong --box, a missing body column or other units)",
    )


def add_pour_flags(p: argparse.ArgumentParser, only: tuple[str, ...] | None = None, **kw) -> None:
    """The flags of ``sim.PourParams``' fields, from their metadata (help, unit, choices, required): the
    pouring choices (``sim.params.PROTOCOL_FIELDS``) in a group of their own, each saying its value in
    every protocol. ``only``: these fields alone; ``kw``: passed to every add_argument (a study's
    ``default=SUPPRESS``)."""
    from sim.params import PROTOCOL_FIELDS, PROTOCOLS, PourParams

    g = p.add_argument_group("pouring choices (default: the protocol's; sim.params.Protocol documents each)")
    for name, kind, meta, default in PourParams.flags():
        if only is not None and name not in only:
            continue
        help = meta["help"] + (f" [{meta['unit']}]" if meta["unit"] else "")
        if name in PROTOCOL_FIELDS:
            by = ", ".join(f"{pn} {getattr(pr, name)!s}" for pn, pr in PROTOCOLS.items())
            help = f"{help} (default: the protocol's: {by})"
        args = dict(dest=name, type=kind, help=help, choices=meta["choices"], required=meta["required"])
        if default is not None:
            args["default"] = default
        args.update(kw)
        (g if name in PROTOCOL_FIELDS else p).add_argument("--" + name.replace("_", "-"), **args)
