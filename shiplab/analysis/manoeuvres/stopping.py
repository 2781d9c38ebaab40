"""The crash stop (stopping trial): head reach, track reach, lateral deviation, time to stop."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
import pandas as pd

from shiplab.analysis.manoeuvres.common import (
    ShipLike,
    axes,
    figure_table,
    finish_axes,
    frozen,
    path_length,
    run_trial,
    stop_run,
    track_frame,
    trial_spec,
)
from shiplab.core.controls import Controls

__all__ = ["CrashStopResult", "crash_stop"]


@dataclass(frozen=True, eq=False)
class CrashStopResult:
    """Figures and track of a crash stop (full astern from the approach, rudder midships).

    Attributes:
        head_reach: along the initial heading, order point to where the surge speed first
            reaches 0 [m].
        track_reach: length of the track to that point [m].
        lateral_deviation: across the initial heading at that point, positive to starboard [m].
        time_to_stop: time until the surge speed first reaches 0 [s].
        t, x, y, psi, u: time, midship point track, heading, surge [s, m, m, rad, m/s].
        along, lateral: the track from the order point along and across the initial heading [m].
    """

    approach_speed_kn: float
    dt: float
    head_reach: float
    track_reach: float
    lateral_deviation: float
    time_to_stop: float
    t: np.ndarray
    x: np.ndarray
    y: np.ndarray
    psi: np.ndarray
    u: np.ndarray
    along: np.ndarray
    lateral: np.ndarray

    def table(self) -> pd.DataFrame:
        """The figures as a DataFrame (index ``figure``; columns ``value``, ``unit``)."""
        figures = {
            "head_reach": self.head_reach,
            "track_reach": self.track_reach,
            "lateral_deviation": self.lateral_deviation,
            "time_to_stop": self.time_to_stop,
        }
        return figure_table(figures, units={"time_to_stop": "s"})

    def plot(self, ax: Any = None) -> Any:
        """The track from the order point, with the head reach marked."""
        ax = axes(ax)
        ax.plot(self.lateral, self.along, color="C0", label="track")
        ax.plot([0.0], [0.0], "o", color="k", label="full astern")
        if math.isfinite(self.head_reach):
            ax.plot([self.lateral_deviation], [self.head_reach], "x", color="C3", label="stopped")
            ax.axhline(self.head_reach, color="C3", lw=0.8, ls="--")
            ax.text(0.0, self.head_reach, f" head reach {self.head_reach:.0f} m\n", color="C3")
        half = max(float(np.max(np.abs(self.lateral))), 0.25 * float(np.max(self.along)), 1.0)
        ax.set_xlim(-half, half)
        title = f"Crash stop from {self.approach_speed_kn:g} kn: {self.time_to_stop:.0f} s"
        return finish_axes(ax, "lateral deviation [m]", "head reach [m]", title)


def _surge_stops(t: float, change: float, u: float) -> float:
    """Zero where the surge speed falls to 0."""
    return -u


def crash_stop(
    ship: ShipLike,
    speed_kn: float | None = None,
    dt: float = 1.0,
    max_time_s: float | None = None,
    engine: float = -1.0,
) -> CrashStopResult:
    """Crash stop: ``Controls(engine=engine)`` at t = 0 from a steady approach, rudder midships.

    ``engine`` defaults to -1, full astern.

    Runs until the surge speed first reaches 0 or ``max_time_s`` (default: 100 ship lengths at
    the approach speed).  ``engine`` in [-1, 0) is the astern telegraph order (fraction of the
    full-astern revolutions), e.g. -0.5 for a stop on half astern revolutions.

    Examples:
        >>> from shiplab.analysis.manoeuvres import crash_stop
        >>> stop = crash_stop("lifeboat")
        >>> bool(0 < stop.head_reach < 10 * 16.0)
        True
    """
    if not -1.0 <= engine < 0.0:
        raise ValueError(f"engine must be an astern order in [-1, 0), got {engine}")
    spec = trial_spec(ship, speed_kn)
    tr = run_trial(spec, dt, max_time_s, Controls(engine=engine), _surge_stops, stop_run)
    along, lateral, _ = track_frame(tr, 1.0)
    if tr.stopped:  # the last step ends where the surge speed reaches 0
        path = path_length(tr)
        t_stop, reach, lat, track = (float(v[-1]) for v in (tr.t, along, lateral, path))
    else:
        t_stop = reach = lat = track = math.nan
    t, x, y, psi, u, along, lateral = frozen(tr.t, tr.x, tr.y, tr.psi, tr.u, along, lateral)
    return CrashStopResult(
        approach_speed_kn=tr.speed_kn,
        dt=float(dt),
        head_reach=reach,
        track_reach=track,
        lateral_deviation=lat,
        time_to_stop=t_stop,
        t=t,
        x=x,
        y=y,
        psi=psi,
        u=u,
        along=along,
        lateral=lateral,
    )
