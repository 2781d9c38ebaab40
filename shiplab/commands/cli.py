"""Command line: ``shiplab run SCENARIO.yaml``, ``shiplab demo`` and the other sub-commands.

The other sub-commands come from :mod:`shiplab.commands`: each module there adds its own.

Exit codes: 0 done, 2 bad input (unreadable or invalid scenario, bad arguments).
"""

from __future__ import annotations

import argparse
import sys
import warnings
from collections.abc import Sequence
from importlib import resources
from pathlib import Path
from typing import Any

__all__ = ["main", "run_scenario_file"]


def _parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(prog="shiplab", description="Ship simulation, headless.")
    sub = ap.add_subparsers(dest="command", required=True)
    run = sub.add_parser("run", help="run a scenario file headless; write records and a plot")
    run.add_argument("scenario_file", type=Path, help="scenario YAML file")
    run.add_argument(
        "--scenario", default=None, help="scenario name (default: the first in the file)"
    )
    run.add_argument(
        "--steps", type=int, default=None, help="step limit (default: the file's max_steps)"
    )
    run.add_argument("--out", type=Path, default=Path("shiplab-out"), help="output folder")
    run.add_argument(
        "--format", choices=("parquet", "csv"), default="parquet", help="records format"
    )
    run.add_argument("--no-plot", action="store_true", help="do not draw the trajectory plot")
    run.add_argument("--quiet", action="store_true", help="no progress bar")
    demo = sub.add_parser("demo", help="run the embedded demo scenario (records + plot)")
    demo.add_argument("--out", type=Path, default=Path("shiplab-out"), help="output folder")
    demo.add_argument("--steps", type=int, default=None, help="step limit")
    demo.add_argument("--quiet", action="store_true", help="no progress bar")
    for module in _command_modules():
        module.add_parser(sub)
    return ap


def _command_modules() -> list[Any]:
    """The modules of :mod:`shiplab.commands`, each with an ``add_parser(subparsers)``.

    ``add_parser`` sets ``func`` on its parser: ``func(args) -> int``. The modules import heavy
    packages only when run.
    """
    import importlib
    import pkgutil

    import shiplab.commands as pkg

    return [
        importlib.import_module(f"{pkg.__name__}.{m.name}")
        for m in sorted(pkgutil.iter_modules(pkg.__path__), key=lambda m: m.name)
        if m.name != "cli"
    ]


def run_scenario_file(
    path: Path,
    name: str | None,
    steps: int | None,
    out: Path,
    fmt: str = "parquet",
    plot: bool = True,
    progress: bool = True,
) -> dict[str, Path]:
    """Run one scenario of ``path`` and write its outputs; returns the written paths.

    The outputs are ``records.<fmt>``, ``summary.csv``, ``events.csv`` and ``trajectory.png``, in
    ``out/<scenario name>/``.
    """
    import pandas as pd

    from shiplab.run import simulate
    from shiplab.scenario.io import load_scenario

    scenario = load_scenario(path, name)
    if steps is not None and steps <= 0:
        raise ValueError(f"--steps must be positive, got {steps}")
    traj = simulate(scenario, steps=steps, progress=progress)
    folder = out / scenario.name
    folder.mkdir(parents=True, exist_ok=True)
    written = {"records": traj.save(folder / f"records.{fmt}")}
    summary = traj.summary()
    summary.to_csv(folder / "summary.csv", index=False)
    traj.events.to_csv(folder / "events.csv", index=False)
    written["summary"] = folder / "summary.csv"
    written["events"] = folder / "events.csv"
    if plot:
        from shiplab.plots.trajectory import save_trajectory_plot

        written["plot"] = save_trajectory_plot(traj, folder / "trajectory.png")
    with pd.option_context("display.width", 120, "display.max_columns", 20):
        print(f"scenario {scenario.name!r}: {len(traj) - 1} steps, {traj.final.t:g} s simulated")
        print(summary.to_string(index=False, float_format=lambda v: f"{v:.1f}"))
    for kind, p in written.items():
        print(f"{kind}: {p}")
    return written


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the ``shiplab`` command."""
    args = _parser().parse_args(argv)
    from shiplab.scenario.errors import ScenarioError, ScenarioWarning

    def show_warning(message, category, filename, lineno, file=None, line=None):  # type: ignore[no-untyped-def]
        print(f"warning: {message}", file=sys.stderr)

    warnings.showwarning = show_warning
    warnings.simplefilter("always", ScenarioWarning)
    try:
        if getattr(args, "func", None) is not None:
            return int(args.func(args))
        if args.command == "demo":
            with resources.as_file(resources.files("shiplab") / "data" / "demo.yaml") as demo:
                run_scenario_file(demo, None, args.steps, args.out, progress=not args.quiet)
        else:
            run_scenario_file(
                args.scenario_file,
                args.scenario,
                args.steps,
                args.out,
                fmt=args.format,
                plot=not args.no_plot,
                progress=not args.quiet,
            )
    except (ScenarioError, ValueError, FileNotFoundError) as exc:
        print(f"shiplab: error: {exc}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
