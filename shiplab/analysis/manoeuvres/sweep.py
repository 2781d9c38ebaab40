"""A manoeuvring trial over a grid of conditions: one row of figures per grid point.

``sweep(ship, "turning_circle", {"speed_kn": [...], "rudder_deg": [...]})`` runs the trial at
every point of the grid through :func:`shiplab.sweep.run` (one core, a machine's cores or a
cluster: ``backend=``, ``address=``) and returns a :class:`ManoeuvreSweep`: the figures as a
table and a plot of one figure over the first axis, one line per value of the second. Every grid
column is a keyword of the trial (e.g. ``speed_kn``, ``rudder_deg``, ``side``, ``dt``); axes a
trial does not take (depth, current) are refused before anything runs.
"""

from __future__ import annotations

import dataclasses
import inspect
from collections.abc import Callable, Mapping
from typing import Any

import pandas as pd

from shiplab.analysis.manoeuvres.pullout import pull_out
from shiplab.analysis.manoeuvres.stopping import crash_stop
from shiplab.analysis.manoeuvres.turning import turning_circle
from shiplab.analysis.manoeuvres.zigzag import zigzag
from shiplab.sweep import grid as make_grid
from shiplab.sweep import run as sweep_run
from shiplab.sweep.table import RESERVED

TRIALS: dict[str, Callable[..., Any]] = {
    "turning_circle": turning_circle,
    "zigzag": zigzag,
    "crash_stop": crash_stop,
    "pull_out": pull_out,
}
"""The trials a sweep runs by name (each returns a result with scalar figures)."""


@dataclasses.dataclass(frozen=True, eq=False, kw_only=True)
class ManoeuvreSweep:
    """The figures of one trial over a grid.

    Attributes:
        trial: the trial's name.
        axes: the grid's columns, in order.
        table: one row per grid point: the axes, then the trial's figures.
    """

    trial: str
    axes: tuple[str, ...]
    table: pd.DataFrame

    def plot(self, figure: str | None = None, ax: Any = None) -> Any:
        """One figure (default the first) over the first axis, one line per second-axis value.

        Args:
            figure: the figure's column name in :attr:`table`.
            ax: the axes to draw on (default a new figure).

        Returns:
            The matplotlib axes.
        """
        from shiplab.core.registry import figure_of

        return figure_of(self)(self, figure, ax)  # shiplab.plots.manoeuvres.draw_sweep


def sweep(
    ship: Any,
    trial: str | Callable[..., Any],
    grid: Any,
    backend: str = "serial",
    address: Any = None,
    max_workers: int | None = None,
    progress: bool = False,
    **fixed: Any,
) -> ManoeuvreSweep:
    """Run ``trial`` for ``ship`` at every grid point and tabulate its figures.

    Args:
        ship: preset name, or ship fields (as the trials take them).
        trial: a name of :data:`TRIALS`, or a picklable top-level trial function
            ``trial(ship, **point)`` whose result has a ``table()`` of ``value`` per figure.
        grid: ``{axis: values}`` (made a Cartesian grid), a DataFrame or a list of mappings; every
            column is a keyword of the trial.
        backend: ``"serial"``, ``"local"``, ``"ray"`` or ``"dask"`` (see :func:`shiplab.sweep.run`).
        address: the Ray or Dask cluster (None: an embedded one on this machine).
        max_workers: workers used at most.
        progress: show a progress bar over the grid points.
        **fixed: further keywords of the trial, the same at every point.

    Returns:
        The figures per grid point (:attr:`ManoeuvreSweep.table`) and their plot.

    Examples:
        >>> from shiplab.analysis.manoeuvres import sweep
        >>> s = sweep("lifeboat", "turning_circle", {"rudder_deg": [20, 35]})
        >>> list(s.table.columns[:3]), bool(s.table["advance"].is_monotonic_decreasing)
        (['rudder_deg', 'advance', 'transfer'], True)
    """
    fn = TRIALS.get(trial) if isinstance(trial, str) else trial
    if fn is None:
        raise ValueError(f"unknown trial {trial!r}; choose one of {sorted(TRIALS)}")
    name = trial if isinstance(trial, str) else getattr(trial, "__name__", "trial")
    params = make_grid(**grid) if isinstance(grid, Mapping) else grid
    params = params if isinstance(params, pd.DataFrame) else pd.DataFrame(list(params))
    _check_axes(fn, [*params.columns, *fixed])
    out = sweep_run(
        trial_point,
        params,
        backend=backend,
        address=address,
        max_workers=max_workers,
        shared={"ship": ship, "trial": fn, "fixed": fixed},
        progress=progress,
    )
    axes = tuple(str(c) for c in params.columns)
    return ManoeuvreSweep(trial=name, axes=axes, table=out.drop(columns=list(RESERVED)))


def trial_point(
    row: Mapping[str, Any], ship: Any, trial: Callable[..., Any], fixed: Mapping[str, Any]
) -> dict[str, float]:
    """The trial's figures at one grid point (a sweep row; its ``seed`` is not used).

    Args:
        row: the grid point's values, by the trial's keyword names.
        ship: the trial ship.
        trial: the trial function.
        fixed: further keywords of the trial.
    """
    point = {k: _plain(v) for k, v in row.items() if k != "seed"}
    return figures(trial(ship, **point, **fixed))


def figures(result: Any) -> dict[str, float]:
    """A trial result's scalar figures by name (a per-side table flattened as ``<col>_<side>``).

    Examples:
        >>> from shiplab.analysis.manoeuvres import crash_stop
        >>> sorted(figures(crash_stop("lifeboat")))[:2]
        ['head_reach', 'lateral_deviation']
    """
    table = result.table()
    if "value" in table.columns:
        return {str(k): float(v) for k, v in table["value"].items()}
    return {f"{c}_{i}": float(table.at[i, c]) for c in table.columns for i in table.index}


def _plain(value: Any) -> Any:
    """A NumPy scalar of the grid as the plain Python number the trials expect."""
    return value.item() if hasattr(value, "item") else value


def _check_axes(fn: Callable[..., Any], names: list[Any]) -> None:
    params = inspect.signature(fn).parameters
    if any(p.kind is inspect.Parameter.VAR_KEYWORD for p in params.values()):
        return
    unknown = [n for n in names if n not in params or n == "ship"]
    if unknown:
        takes = [p for p in params if p != "ship"]
        raise ValueError(f"{getattr(fn, '__name__', fn)} takes no {unknown}; its keywords: {takes}")
