"""``shiplab manoeuvre TRIAL --ship NAME [--model M] [--out DIR]``: run a standard trial.

Trials: ``turning`` (turning circle), ``zigzag``, ``stop`` (crash stop), ``spiral``, ``pullout``
and ``imo`` (the MSC.137(76) criteria).  Prints the result table and writes the trial's plot to
``DIR/<trial>_<ship>.png`` and its table to ``DIR/<trial>_<ship>.csv``.
"""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

__all__ = ["TRIALS", "add_parser", "run"]

TRIALS = ("turning", "zigzag", "stop", "spiral", "pullout", "imo")


def add_parser(subparsers: Any) -> None:
    """Add the ``manoeuvre`` sub-command."""
    p = subparsers.add_parser(
        "manoeuvre", help="run a standard manoeuvring trial; print its table, write its plot"
    )
    p.add_argument("trial", choices=TRIALS, help="which trial")
    p.add_argument("--ship", required=True, help="preset name (shiplab.presets.names())")
    p.add_argument("--model", default=None, help="dynamics model (default: the preset's)")
    p.add_argument("--out", type=Path, default=Path("shiplab-out"), help="output folder")
    p.add_argument("--rudder-deg", type=float, default=None, help="rudder angle [deg]")
    p.add_argument("--side", choices=("starboard", "port"), default="starboard")
    p.add_argument("--speed-kn", type=float, default=None, help="approach speed [kn]")
    p.add_argument("--dt", type=float, default=1.0, help="step length [s]")
    p.set_defaults(func=run)


def _imo_plot(df: Any) -> Any:
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(8, 4))
    ratio = df["measured"] / df["limit"]
    labels = [f"{c} ({s})" for c, s in zip(df["criterion"], df["side"], strict=True)]
    colors = ["C2" if ok else "C3" for ok in df["passed"]]
    ax.barh(labels, ratio, color=colors)
    ax.axvline(1.0, color="k", lw=1)
    ax.set_xlabel("measured / IMO limit")
    ax.set_title("IMO MSC.137(76) criteria (green: pass)")
    fig.tight_layout()
    return ax


def run(args: argparse.Namespace) -> int:
    """Run the trial of ``args``; print the table; write the plot and the table."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import pandas as pd

    from shiplab import presets
    from shiplab.analysis import manoeuvres as m
    from shiplab.commands.cli import check_out_folder

    if args.ship not in presets.names():
        raise ValueError(f"unknown preset {args.ship!r}; available: {presets.names()}")
    ship = m.ship_with_model(args.ship, args.model)
    kw: dict[str, Any] = {"speed_kn": args.speed_kn, "dt": args.dt}

    def rudder(default: float) -> float:
        return default if args.rudder_deg is None else float(args.rudder_deg)

    if args.trial == "turning":
        result: Any = m.turning_circle(ship, rudder_deg=rudder(35.0), side=args.side, **kw)
    elif args.trial == "zigzag":
        result = m.zigzag(ship, angle_deg=rudder(10.0), side=args.side, **kw)
    elif args.trial == "stop":
        result = m.crash_stop(ship, **kw)
    elif args.trial == "spiral":
        result = m.spiral(ship, **kw)
    elif args.trial == "pullout":
        result = m.pull_out(ship, rudder_deg=rudder(20.0), **kw)
    else:
        result = None
        table = m.check_imo(ship, **kw)
    if result is not None:
        table = result.table()
        ax = result.plot()
    else:
        ax = _imo_plot(table)
    out = check_out_folder(Path(args.out))
    stem = f"{args.trial}_{args.ship}"
    png, csv = out / f"{stem}.png", out / f"{stem}.csv"
    ax.figure.savefig(png, dpi=100)
    plt.close(ax.figure)
    table.to_csv(csv)
    with pd.option_context("display.width", 120, "display.max_columns", 20):
        print(f"{args.trial} trial of {args.ship!r}" + (f" ({args.model})" if args.model else ""))
        print(table.to_string())
    print(f"plot: {png}")
    print(f"table: {csv}")
    return 0
