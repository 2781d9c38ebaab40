"""Analysis plots: tracks with time marks, distances, time series and encounter CPA.

Each function takes a :class:`~shiplab.Trajectory` or a records DataFrame and an optional ``ax``
(a new figure when omitted), draws, and returns the ``ax``.  Tracks are drawn north up, east to
the right (the screen convention of :mod:`shiplab.plots.trajectory`).

Examples:
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> import shiplab
    >>> sc = (shiplab.ScenarioBuilder("go").ship("boat", preset="lifeboat", position=(0, 0),
    ...       speed_kn=10, destination=(300, 300), autopilot=True).build())
    >>> ax = plot_series(shiplab.simulate(sc, steps=60), "rudder")
    >>> ax.get_ylabel()
    'rudder [deg]'
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

import numpy as np
import pandas as pd

from shiplab.plots.cpa import as_records, cpa

if TYPE_CHECKING:
    from matplotlib.axes import Axes

__all__ = ["SERIES", "plot_cpa", "plot_distances", "plot_series", "plot_tracks"]

SERIES: dict[str, tuple[str, str]] = {
    "heading": ("heading_deg", "heading [deg]"),
    "rudder": ("rudder_deg", "rudder [deg]"),
    "rpm": ("rpm", "revolutions [rpm]"),
    "speed": ("sog_kn", "speed over ground [kn]"),
    "yaw_rate": ("yaw_rate_deg_min", "yaw rate [deg/min]"),
}
"""Short names of :func:`plot_series` quantities: ``(records column, axis label)``."""


def _axes(ax: Axes | None) -> Axes:
    if ax is not None:
        return ax
    import matplotlib.pyplot as plt

    _, new = plt.subplots(figsize=(8, 4))
    return new


def _groups(df: pd.DataFrame, ships: Sequence[str] | None) -> list[tuple[str, pd.DataFrame]]:
    multi = df["scenario"].nunique() > 1
    out = []
    for (scen, ship), g in df.groupby(["scenario", "ship"], sort=False):
        if ships is not None and ship not in ships:
            continue
        out.append((f"{scen}/{ship}" if multi else str(ship), g))
    return out


def plot_tracks(
    data: Any,
    ax: Axes | None = None,
    *,
    mark_every_s: float | None = None,
    ships: Sequence[str] | None = None,
) -> Axes:
    """Ship tracks, with a dot and its time every ``mark_every_s`` [s] (default: ~8 per run).

    The start of each track is a square; the time labels read ``t`` in seconds.
    """
    df = as_records(data)
    ax = _axes(ax)
    t0, t1 = float(df["t"].min()), float(df["t"].max())
    every = mark_every_s or max((t1 - t0) / 8.0, 1e-9)
    marks = np.arange(t0, t1 + 1e-9, every)
    for label, g in _groups(df, ships):
        (line,) = ax.plot(g["y"], g["x"], "-", lw=1.2, label=label)
        colour = line.get_color()
        ax.plot(g["y"].iloc[0], g["x"].iloc[0], "s", color=colour, ms=5)
        times = g["t"].to_numpy()
        idx = np.unique(np.clip(np.searchsorted(times, marks - 1e-9), 0, len(times) - 1))
        ax.plot(g["y"].to_numpy()[idx], g["x"].to_numpy()[idx], "o", color=colour, ms=3)
        for k in idx:
            ax.annotate(
                f"{times[k]:.0f}",
                (g["y"].iloc[k], g["x"].iloc[k]),
                textcoords="offset points",
                xytext=(3, 3),
                fontsize=7,
                color=colour,
            )
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel("y east [m]")
    ax.set_ylabel("x north [m]")
    ax.set_title(f"tracks, marks every {every:g} s")
    ax.legend(loc="best", fontsize=8)
    ax.grid(True, lw=0.3)
    return ax


def plot_distances(
    data: Any,
    ax: Axes | None = None,
    *,
    ships: Sequence[str] | None = None,
    to: Sequence[str] = ("closest_ship", "destination"),
) -> Axes:
    """Distance to the closest ship (solid) and to the destination (dashed) over time [m]."""
    df = as_records(data)
    ax = _axes(ax)
    styles = {"closest_ship": ("dist_closest_ship", "-"), "destination": ("dist_destination", "--")}
    for label, g in _groups(df, ships):
        colour = None
        for what in to:
            col, style = styles[what]
            (line,) = ax.plot(
                g["t"], g[col], style, color=colour, label=f"{label}: to {what.replace('_', ' ')}"
            )
            colour = line.get_color()
    ax.set_xlabel("t [s]")
    ax.set_ylabel("distance [m]")
    ax.legend(loc="best", fontsize=8)
    ax.grid(True, lw=0.3)
    return ax


def plot_series(
    data: Any,
    quantity: str = "heading",
    ax: Axes | None = None,
    *,
    ships: Sequence[str] | None = None,
) -> Axes:
    """A quantity over time.

    The quantity is ``heading``, ``rudder``, ``rpm``, ``speed``, ``yaw_rate`` (see
    :data:`SERIES`) or any numeric records column.
    """
    df = as_records(data)
    ax = _axes(ax)
    col, ylabel = SERIES.get(quantity, (quantity, quantity))
    if col not in df:
        raise KeyError(f"no records column {col!r}; short names: {sorted(SERIES)}")
    for label, g in _groups(df, ships):
        ax.plot(g["t"], g[col], label=label)
    ax.set_xlabel("t [s]")
    ax.set_ylabel(ylabel)
    ax.legend(loc="best", fontsize=8)
    ax.grid(True, lw=0.3)
    return ax


def plot_cpa(
    data: Any, ship_a: str, ship_b: str, ax: Axes | None = None, *, scenario: str | None = None
) -> Axes:
    """Encounter of ships a and b: distance, DCPA and TCPA over time.

    Present distance and DCPA [m] over time, TCPA [s] on a right axis, and a star at the closest
    approach that happened.
    """
    r = cpa(data, ship_a, ship_b, scenario)
    ax = _axes(ax)
    ax.plot(r["t"], r["distance_m"], "-", label="distance")
    ax.plot(r["t"], r["dcpa_m"], "--", label="DCPA")
    k = int(np.argmin(r["distance_m"].to_numpy()))
    ax.plot(r["t"].iloc[k], r["distance_m"].iloc[k], "*", ms=12, color="red", label="closest")
    ax.set_xlabel("t [s]")
    ax.set_ylabel("distance [m]")
    tw = ax.twinx()
    tw.plot(r["t"], r["tcpa_s"], ":", color="grey", label="TCPA")
    tw.set_ylabel("TCPA [s]")
    ax.set_title(
        f"{ship_a} / {ship_b}: closest {r['distance_m'].iloc[k]:.0f} m at {r['t'].iloc[k]:.0f} s"
    )
    lines = ax.get_lines() + tw.get_lines()
    ax.legend(lines, [str(ln.get_label()) for ln in lines], loc="best", fontsize=8)
    ax.grid(True, lw=0.3)
    return ax
