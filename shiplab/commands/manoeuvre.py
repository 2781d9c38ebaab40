"""``shiplab manoeuvre TRIAL --ship NAME [--model M] [--out DIR]``: run a standard trial.

Trials: ``turning`` (turning circle), ``zigzag``, ``stop`` (crash stop), ``spiral``, ``pullout``
and ``imo`` (the MSC.137(76) criteria).  Prints the result table and writes the trial's plot to
``DIR/<trial>_<ship>.png`` and its table to ``DIR/<trial>_<ship>.csv``.
"""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

from shiplab.commands.args import finite

__all__ = ["DPI", "TRIALS", "add_parser", "number", "printed", "run", "run_trial", "trial_figure"]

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
    p.add_argument(
        "--rudder-deg", type=finite(-90.0, 90.0), default=None, help="rudder angle [deg]"
    )
    p.add_argument("--side", choices=("starboard", "port"), default="starboard")
    p.add_argument(
        "--speed-kn",
        type=finite(0.0, 100.0, lo_open=True),
        default=None,
        help="approach speed [kn]",
    )
    p.add_argument(
        "--dt", type=finite(0.0, 60.0, lo_open=True), default=1.0, help="step length [s]"
    )
    p.set_defaults(func=run)


DPI = 150  # the PNGs' resolution [dots per inch]


def run_trial(args: argparse.Namespace) -> tuple[Any, Any]:
    """``(result, table)`` of the trial of ``args``.

    For ``imo`` the result is None and the table has the margins to the limits.
    """
    from shiplab import presets
    from shiplab.analysis import manoeuvres as m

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
        from shiplab.analysis.manoeuvres.tables import imo_margins

        return None, imo_margins(m.check_imo(ship, **kw))
    return result, result.table()


def trial_figure(result: Any, table: Any, ship: str) -> Any:
    """The figure the command writes: the result's plot, or the IMO bars (``result`` None)."""
    if result is not None:
        return result.plot().figure
    from shiplab.plots.manoeuvres import draw_imo

    return draw_imo(table, ship=ship).figure


def number(x: Any) -> str:
    """A table number as the commands print it: 1 decimal from 100 up, 2 below, no exponent."""
    if isinstance(x, bool | str) or not isinstance(x, int | float):
        return str(x)
    return f"{x:,.1f}" if abs(x) >= 100 else f"{x:,.2f}"


def printed(table: Any) -> str:
    """The table as the command prints it: 1 decimal for distances and times, 2 otherwise."""
    import pandas as pd

    with pd.option_context("display.width", 120, "display.max_columns", 20):
        return table.to_string(float_format=number)


def run(args: argparse.Namespace) -> int:
    """Run the trial of ``args``; print the table; write the plot and the table."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from shiplab.commands.cli import check_out_folder, file_stem

    out = check_out_folder(Path(args.out))  # before the trial's work
    result, table = run_trial(args)
    fig = trial_figure(result, table, args.ship)
    stem = file_stem(f"{args.trial}_{args.ship}")
    png, csv = out / f"{stem}.png", out / f"{stem}.csv"
    fig.savefig(png, dpi=DPI)
    plt.close(fig)
    table.to_csv(csv)
    print(f"{args.trial} trial of {args.ship!r}" + (f" ({args.model})" if args.model else ""))
    print(printed(table))
    print(f"plot: {png} ({DPI} dpi)")
    print(f"table: {csv}")
    return 0
