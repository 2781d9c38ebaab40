"""``shiplab evaluate AGENT ... [--scenario FILE ...|--encounters N] [--backend B] [--out FILE]``.

Runs :func:`shiplab.evaluate`: every agent on every scenario (default the thesis's four
encounters; ``--encounters N`` for ``N`` seeded random encounters instead), ``--episodes`` times
each, on the chosen backend. Prints the agents side by side (:func:`shiplab.evaluation.summarize`)
and writes the per-episode table as Parquet (default ``shiplab-out/evaluation.parquet``).

Exit codes: 0 done, 1 the evaluation failed (a worker or the cluster), 2 bad input.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Any

from shiplab.commands.args import count, seed
from shiplab.commands.sweep import add_backend_arguments

__all__ = ["add_parser", "run"]


def add_parser(subparsers: Any) -> None:
    """Add the ``evaluate`` sub-command."""
    p = subparsers.add_parser(
        "evaluate", help="compare agents over seeded episodes; print a summary, write Parquet"
    )
    p.add_argument("agents", nargs="+", help="registered agent names (shiplab.agents.names())")
    p.add_argument(
        "--scenario",
        action="append",
        type=Path,
        default=[],
        help="scenario file (repeatable; default the four thesis encounters)",
    )
    p.add_argument("--encounters", type=count(), default=None, help="N random encounters instead")
    p.add_argument("--preset", default="oil_tanker", help="ship preset of --encounters")
    p.add_argument("--episodes", type=count(), default=1, help="episodes per agent and scenario")
    p.add_argument("--seed", type=seed, default=0, help="seed of the variations and encounters")
    add_backend_arguments(p, default="serial")
    p.add_argument("--out", type=Path, default=Path("shiplab-out") / "evaluation.parquet")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Evaluate the agents of ``args``; print the summary; write the episodes as Parquet."""
    import pandas as pd

    from shiplab.agents import is_registered, names
    from shiplab.sweep import SweepError
    from shiplab.training.evaluation import evaluate, random_encounters, summarize

    unknown = [a for a in args.agents if not is_registered(a)]
    if unknown:
        raise ValueError(f"unknown agent(s) {unknown}; registered: {names()}")
    if args.episodes < 1:
        raise ValueError(f"--episodes must be at least 1, got {args.episodes}")
    if args.encounters is not None and args.scenario:
        raise ValueError("give --scenario or --encounters, not both")
    for path in args.scenario:
        if not Path(path).is_file():
            raise FileNotFoundError(f"no scenario file {str(path)!r}")
    from shiplab.commands.cli import check_out_file

    out = check_out_file(Path(args.out))  # before the episodes' work
    scenarios: Any = [str(p) for p in args.scenario] or None
    if args.encounters is not None:
        scenarios = random_encounters(args.encounters, seed=args.seed, preset=args.preset)
    try:
        df = evaluate(
            list(args.agents),
            scenarios,
            episodes=args.episodes,
            seed=args.seed,
            progress=not args.quiet,
            backend=args.backend,
            address=args.address,
            max_workers=args.max_workers,
        )
    except SweepError as exc:
        print(f"shiplab: evaluation failed: {exc}", file=sys.stderr)
        return 1
    df.to_parquet(out)
    from shiplab.commands.manoeuvre import number

    with pd.option_context("display.width", 140):
        print(summarize(df).to_string(float_format=number))
    print(f"episodes: {out} ({len(df)} rows, backend {args.backend})")
    return 0
