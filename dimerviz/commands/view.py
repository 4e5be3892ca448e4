"""``dimerviz view``: the browser viewer (its server is imported when it starts)."""

from __future__ import annotations

import sys
from pathlib import Path

from dimerbase.errors import DimervizError
from dimerbase.rundir import RunDirectory

from .args import (
    add_source_args,
    port,
    read_and_analyze,
)


def check_bind(host: str, port: int) -> None:
    """Fail now, with a message, if the viewer could not listen on host:port."""
    import socket

    try:
        socket.getaddrinfo(host, port)
    except socket.gaierror as e:
        raise DimervizError(
            f"--host {host!r} is not a known address ({e.strerror}); "
            "use 127.0.0.1 (this machine only) or 0.0.0.0 (every interface)"
        ) from None
    try:
        with socket.create_server((host, port)):
            pass
    except OSError as e:
        if e.errno in (98, 48):  # EADDRINUSE (Linux, macOS)
            raise DimervizError(f"port {port} on {host} is in use by another program; choose another --port") from None
        raise DimervizError(f"cannot listen on {host}:{port} ({e.strerror}); choose another --host or --port") from None


def _view(args) -> int:
    check_bind(args.host, args.port)
    from dimerbase.atomic import check_writable

    check_writable(Path(args.save_dir) / "dimerviz-view-000.png", "--save-dir")  # before serving
    packing, res = read_and_analyze(args)
    from ..viewer import PackingViewer

    src = Path(args.source)
    rd = RunDirectory(src)
    traj = rd.trajectory if src.is_dir() and rd.trajectory.exists() else None
    dt = None
    if traj is not None:
        dt = rd.dt
        if dt is None:
            print(
                f"Warning: {src}: the pour's timestep is not known (no run.json or in.pour); time = step",
                file=sys.stderr,
            )
    viewer = PackingViewer(packing, res, save_dir=args.save_dir, trajectory=traj, dt=dt if dt is not None else 1.0)
    viewer.server.controller.on_server_ready.add(
        lambda **_: print(
            f"dimerviz view: open http://{args.host}:{args.port}/ in a browser (Ctrl-C stops)", flush=True
        )
    )
    try:
        viewer.start(host=args.host, port=args.port)
    except KeyboardInterrupt:
        pass
    print("dimerviz view: stopped", flush=True)
    return 0


def add(cmd) -> None:
    """The view command: its flags, beside the code they drive."""
    vw = cmd("view", "interactive 3D view in a web browser (rendered on this machine)")
    add_source_args(vw)
    vw.add_argument("--host", default="127.0.0.1", help="address to listen on (127.0.0.1: this machine only)")
    vw.add_argument("--port", type=port, default=8080, help="port to listen on, 1..65535")
    vw.add_argument("--save-dir", dest="save_dir", default=".", help="where the Save PNG button writes")
    vw.set_defaults(func=_view)
