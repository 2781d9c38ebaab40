"""``shiplab sweep TARGET --grid AXIS=V1,V2 ... [--backend B] [--address A] [--out FILE]``.

``TARGET`` is a manoeuvring trial (``turning_circle``, ``zigzag``, ``crash_stop``,
``pull_out``; then ``--ship`` names the preset) or any picklable function as
``package.module:function`` (called as ``fn(row)``, see :func:`shiplab.sweep.run`). The
parameters are a Cartesian grid (``--grid speed_kn=4,6,8 --grid rudder_deg=20,35``) or a table
file (``--params FILE.csv|.parquet``). The result table is printed and written as Parquet
(default ``shiplab-out/sweep_<target>.parquet``).

Exit codes: 0 done, 1 the sweep failed (a row, a worker or the cluster), 2 bad input.
"""

from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path
from typing import Any

from shiplab.commands.args import count, seed

__all__ = ["BACKEND_CHOICES", "add_parser", "parse_grid", "run"]

BACKEND_CHOICES = ("serial", "local", "ray", "dask")


def add_parser(subparsers: Any) -> None:
    """Add the ``sweep`` sub-command."""
    p = subparsers.add_parser(
        "sweep", help="run a trial or a function over a grid of parameters; write Parquet"
    )
    p.add_argument("target", help="a trial (turning_circle, zigzag, ...) or module:function")
    p.add_argument("--ship", default=None, help="preset name (for a trial)")
    p.add_argument("--model", default=None, help="dynamics model (default: the preset's)")
    p.add_argument(
        "--grid",
        action="append",
        default=[],
        metavar="AXIS=V1,V2",
        help="an axis of the grid (repeat for more axes)",
    )
    p.add_argument("--params", type=Path, default=None, help="params table (.csv or .parquet)")
    add_backend_arguments(p, default="local")
    p.add_argument("--seed", type=seed, default=0, help="root seed of the rows (functions)")
    p.add_argument("--out", type=Path, default=None, help="Parquet file to write")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.set_defaults(func=run)


def add_backend_arguments(p: argparse.ArgumentParser, default: str) -> None:
    """The ``--backend``, ``--address`` and ``--max-workers`` options (shared with evaluate)."""
    p.add_argument("--backend", choices=BACKEND_CHOICES, default=default, help="where to run")
    p.add_argument(
        "--address",
        default=None,
        help="Ray ('auto', host:port, ray://host:port) or Dask (host:port) cluster",
    )
    p.add_argument("--max-workers", type=count(), default=None, help="workers used at most")


def parse_grid(items: list[str]) -> dict[str, list[Any]]:
    """``["speed_kn=4,6", "side=port"]`` as ``{"speed_kn": [4, 6], "side": ["port"]}``.

    Examples:
        >>> parse_grid(["speed_kn=4,6.5", "side=port"])
        {'speed_kn': [4, 6.5], 'side': ['port']}
    """
    axes: dict[str, list[Any]] = {}
    for item in items:
        name, sep, values = item.partition("=")
        if not sep or not name or not values:
            raise ValueError(f"a grid axis is AXIS=V1,V2,..., got {item!r}")
        axes[name.strip()] = [_value(v.strip()) for v in values.split(",")]
    return axes


def _value(text: str) -> Any:
    try:
        return int(text)
    except ValueError:
        pass
    try:
        value = float(text)
    except ValueError:
        return text  # a word (side=port)
    if not math.isfinite(value):
        raise ValueError(f"a grid value is a finite number or a word, got {text!r}")
    return value


def _params(args: argparse.Namespace) -> Any:
    import pandas as pd

    from shiplab.sweep import grid

    if args.params is not None:
        if args.grid:
            raise ValueError("give --grid or --params, not both")
        path = Path(args.params)
        if not path.is_file():
            raise FileNotFoundError(f"no params file {str(path)!r}")
        return pd.read_parquet(path) if path.suffix == ".parquet" else pd.read_csv(path)
    if not args.grid:
        raise ValueError("give the parameters: --grid AXIS=V1,V2 (repeatable) or --params FILE")
    return grid(**parse_grid(args.grid))


def _function(target: str) -> Any:
    import importlib

    module, _, name = target.partition(":")
    try:
        fn = getattr(importlib.import_module(module), name)
    except (ImportError, AttributeError) as exc:
        raise ValueError(f"cannot import the sweep function {target!r}: {exc}") from None
    if not callable(fn):
        raise ValueError(f"{target!r} is not a function")
    return fn


def run(args: argparse.Namespace) -> int:
    """Run the sweep of ``args``; print the table; write it as Parquet."""
    import pandas as pd

    from shiplab.analysis.manoeuvres import ship_with_model
    from shiplab.analysis.manoeuvres import sweep as trial_sweep
    from shiplab.analysis.manoeuvres.sweep import TRIALS
    from shiplab.commands.cli import check_out_file, file_stem
    from shiplab.sweep import SweepError
    from shiplab.sweep import run as sweep_run

    params = _params(args)
    where = {"backend": args.backend, "address": args.address, "max_workers": args.max_workers}
    if ":" in args.target:
        stem = args.target.replace(":", "_").replace(".", "_")
    else:
        stem = f"{args.target}_{args.ship}"
    default = Path("shiplab-out") / f"sweep_{file_stem(stem)}.parquet"
    out = check_out_file(Path(args.out) if args.out is not None else default)  # before the work
    progress = not args.quiet
    try:
        if ":" in args.target:
            table = sweep_run(
                _function(args.target), params, seed=args.seed, progress=progress, **where
            )
        elif args.target in TRIALS:
            if args.ship is None:
                raise ValueError(f"the {args.target} trial needs --ship")
            ship = ship_with_model(args.ship, args.model)
            table = trial_sweep(ship, args.target, params, progress=progress, **where).table
        else:
            raise ValueError(
                f"unknown sweep target {args.target!r}: a trial of {sorted(TRIALS)} or "
                "module:function"
            )
    except SweepError as exc:
        print(f"shiplab: sweep failed: {exc}", file=sys.stderr)
        return 1
    table.to_parquet(out)
    from shiplab.commands.manoeuvre import number

    with pd.option_context("display.width", 140, "display.max_columns", 12):
        print(table.to_string(max_rows=40, float_format=number))
    print(f"table: {out} ({len(table)} rows, backend {args.backend})")
    return 0
