"""``shiplab view SCENARIO.yaml | RECORDS.parquet``: serve the viser viewer and print its URL.

A scenario file runs live (its autopilots and scheduled orders, steered further from the GUI); a
records file (``.parquet`` or ``.csv``) is replayed. ``--export FILE.html`` writes a standalone
replay instead of serving; ``--seconds N`` stops the server after N seconds (for scripts and tests).
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path
from typing import Any

from shiplab.commands.args import finite, port

__all__ = ["add_parser", "run"]


def add_parser(subparsers: Any) -> argparse.ArgumentParser:
    """Add the ``view`` sub-command to ``subparsers``."""
    p: argparse.ArgumentParser = subparsers.add_parser(
        "view", help="serve the 3D viewer of a scenario (live) or a records file (replay)"
    )
    p.add_argument("source", type=Path, help="scenario .yaml, or records .parquet/.csv")
    p.add_argument(
        "--scenario",
        default=None,
        help="scenario name in the .yaml (default: the first); for records, the scenario file "
        "the run came from (hull sizes, routes, land)",
    )
    p.add_argument("--host", default="127.0.0.1", help="interface to serve on")
    p.add_argument("--port", type=port, default=None, help="TCP port (default: a free one)")
    p.add_argument("--speed", default="10x", help="playback speed: 1x ... 1000x or max")
    p.add_argument("--play", action="store_true", help="start playing at once")
    p.add_argument(
        "--seconds",
        type=finite(0.0, lo_open=True),
        default=None,
        help="stop after this many seconds (default: Ctrl-C)",
    )
    p.add_argument("--export", type=Path, default=None, help="write a standalone HTML replay")
    p.set_defaults(func=run)
    return p


def run(args: argparse.Namespace) -> int:
    """Serve (or export) until ``--seconds`` pass or Ctrl-C; returns the exit code."""
    from shiplab.commands.cli import check_out_folder
    from shiplab.viewer import SPEEDS, export_html, serve

    if args.speed not in SPEEDS:
        raise ValueError(f"--speed must be one of {', '.join(SPEEDS)}, got {args.speed!r}")
    if not args.source.exists():
        raise FileNotFoundError(f"{args.source}: no such file")
    if args.export is not None:
        if args.export.is_dir():
            raise ValueError(f"--export {args.export}: is a folder, not an HTML file")
        check_out_folder(args.export.parent, f"--export {args.export}: folder")
        out = export_html(args.source, args.export, scenario=args.scenario)
        print(f"export: {out}")
        return 0
    viewer = serve(
        args.source, host=args.host, port=args.port, scenario=args.scenario, speed=args.speed
    )
    try:
        stop = "Ctrl-C to stop" if args.seconds is None else f"stops after {args.seconds:g} s"
        print(f"shiplab viewer: {viewer.url}  ({stop})", flush=True)
        if args.play:
            viewer.play()
        end = None if args.seconds is None else time.monotonic() + args.seconds
        while end is None or time.monotonic() < end:
            time.sleep(0.05 if end is None else max(0.0, min(0.2, end - time.monotonic())))
    except KeyboardInterrupt:
        pass
    finally:
        viewer.stop()
    return 0
