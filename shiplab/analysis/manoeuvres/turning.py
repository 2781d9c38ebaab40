"""The turning-circle trial: advance, transfer, tactical and steady diameter, times and speeds.

Its figures are advance, transfer, tactical and steady turning diameter, the times to 90, 180 and
360 deg of heading change and the speed and rate of turn there.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np
import pandas as pd

from shiplab.analysis.manoeuvres.common import (
    ShipLike,
    figure_table,
    frozen,
    run_trial,
    side_sign,
    stop_run,
    track_frame,
    trial_spec,
)
from shiplab.analysis.manoeuvres.geometry import STEADY_DEG, crossing, fit_circle, steady_window
from shiplab.core.controls import Controls
from shiplab.core.units import KNOT

__all__ = ["TurningCircleResult", "turning_circle"]


@dataclass(frozen=True, eq=False)
class TurningCircleResult:
    """Figures [m, s, kn, deg/min] and track of a turning-circle trial.

    Attributes:
        advance: along the initial heading, execute point to 90 deg of heading change [m].
        transfer: across the initial heading (towards the turn) at 90 deg [m].
        tactical_diameter: across the initial heading at 180 deg [m].
        steady_turning_diameter: diameter of the circle fitted to the track from 360 to 540 deg
            of heading change (or to the end of the run, when shorter) [m].
        time_to_90_s, time_to_180_s, time_to_360_s: times of those heading changes [s].
        final_speed_kn: speed over ground of the midship point at 360 deg [kn].
        final_rate_of_turn_deg_min: rate of turn at 360 deg, towards the turn [deg/min].
        t, x, y, psi: time, midship point track and heading [s, m, m, rad].
        along, lateral, heading_change: the track from the execute point along and across
            (towards the turn) the initial heading [m] and the heading change [rad] (mirrored).
        length_m, width_m: the ship's length and width [m] (for ship lengths and hull outlines).
    """

    side: str
    rudder_deg: float
    approach_speed_kn: float
    dt: float
    advance: float
    transfer: float
    tactical_diameter: float
    steady_turning_diameter: float
    time_to_90_s: float
    time_to_180_s: float
    time_to_360_s: float
    final_speed_kn: float
    final_rate_of_turn_deg_min: float
    t: np.ndarray
    x: np.ndarray
    y: np.ndarray
    psi: np.ndarray
    along: np.ndarray
    lateral: np.ndarray
    heading_change: np.ndarray
    length_m: float = math.nan
    width_m: float = math.nan

    def figures(self) -> dict[str, float]:
        """The scalar figures by name."""
        return {
            "advance": self.advance,
            "transfer": self.transfer,
            "tactical_diameter": self.tactical_diameter,
            "steady_turning_diameter": self.steady_turning_diameter,
            "time_to_90_s": self.time_to_90_s,
            "time_to_180_s": self.time_to_180_s,
            "time_to_360_s": self.time_to_360_s,
            "final_speed_kn": self.final_speed_kn,
            "final_rate_of_turn_deg_min": self.final_rate_of_turn_deg_min,
        }

    def table(self) -> pd.DataFrame:
        """The figures as a DataFrame (index ``figure``; columns ``value``, ``unit``)."""
        return figure_table(self.figures())

    def styled(self) -> Any:
        """:meth:`table` as a pandas Styler: names in words, decimals by unit (notebooks)."""
        from shiplab.analysis.manoeuvres.tables import style_figures

        return style_figures(self.table())

    def plot(self, ax: Any = None) -> Any:
        """The standard turning-circle figure, drawn to teach (returns the matplotlib axes).

        The midship point's track with true-scale hull outlines along it, the 90 and 180 deg
        points, advance, transfer, tactical and steady turning diameter as dimension lines
        (values in metres and ship lengths), and IMO's limits (advance 4.5 L, tactical diameter
        5 L) dashed. Starboard turns are drawn to the right, port turns to the left.
        """
        from shiplab.core.registry import figure_of

        return figure_of(self)(self, ax)  # shiplab.plots.manoeuvres.draw_turning_circle


def _turning_figures(
    t: np.ndarray,
    along: np.ndarray,
    lateral: np.ndarray,
    change: np.ndarray,
    speed: np.ndarray | None = None,
    rate: np.ndarray | None = None,
) -> dict[str, float]:
    """The turning-circle figures of a track from the execute point (heading change mirrored).

    ``speed`` [m/s] and ``rate`` [rad/s] give the final speed and rate of turn (NaN without).
    """
    half = 0.5 * math.pi
    advance, transfer, t90 = crossing(half, change, along, lateral, t)
    tactical, t180 = crossing(math.pi, change, lateral, t)
    nan = np.full_like(t, np.nan)
    t360, u360, r360 = crossing(
        2.0 * math.pi, change, t, nan if speed is None else speed, nan if rate is None else rate
    )
    window = steady_window(change)
    return {
        "advance": advance,
        "transfer": transfer,
        "tactical_diameter": tactical,
        "steady_turning_diameter": fit_circle(along[window], lateral[window]),
        "time_to_90_s": t90,
        "time_to_180_s": t180,
        "time_to_360_s": t360,
        "final_speed_kn": u360 / KNOT,
        "final_rate_of_turn_deg_min": math.degrees(r360) * 60.0,
    }


def turning_circle(
    ship: ShipLike,
    rudder_deg: float = 35.0,
    side: str = "starboard",
    speed_kn: float | None = None,
    dt: float = 1.0,
    max_time_s: float | None = None,
    environment: Mapping[str, Any] | None = None,
) -> TurningCircleResult:
    """Turning-circle trial: rudder ``rudder_deg`` to ``side`` at t = 0 from a steady approach.

    Runs until the heading has changed by 540 deg (for the steady-turn fit) or ``max_time_s``
    (default: the time to sail 100 ship lengths at the approach speed).

    Args:
        ship: preset name, or ship fields (e.g. ``{"preset": "lifeboat", "rudder_coef": 500}``).
        rudder_deg: rudder angle [deg] (its magnitude; ``side`` gives the direction).
        side: ``"starboard"`` or ``"port"``.
        speed_kn: approach speed [kn]; default the ship's full-ahead speed.
        dt: step length [s].
        max_time_s: longest run [s].
        environment: current, wind, waves, depth, as a file's ``environment:`` root (e.g.
            ``{"current": {"speed_kn": 2, "direction_deg": 90}}``); None: calm deep water.  In a
            current the circle drifts with it (positions are over ground).

    Examples:
        >>> from shiplab.analysis.manoeuvres import turning_circle
        >>> tc = turning_circle("lifeboat")
        >>> bool(tc.tactical_diameter > tc.transfer > 0), bool(tc.advance > 0)
        (True, True)
        >>> abs(turning_circle("lifeboat", side="port").advance / tc.advance - 1) < 1e-6
        True
        >>> list(tc.table().columns)
        ['value', 'unit']
    """
    sign = side_sign(side)
    spec = trial_spec(ship, speed_kn)
    stop_at = math.radians(STEADY_DEG[1])

    def event(t: float, change: float, u: float) -> float:
        return sign * change - stop_at

    first = Controls(rudder=sign * math.radians(abs(rudder_deg)))
    tr = run_trial(spec, dt, max_time_s, first, event, stop_run, environment)
    along, lateral, change = track_frame(tr, sign)
    figs = _turning_figures(tr.t, along, lateral, change, np.hypot(tr.u, tr.v), sign * tr.r)
    t, x, y, psi, along, lateral, change = frozen(tr.t, tr.x, tr.y, tr.psi, along, lateral, change)
    return TurningCircleResult(
        side=side,
        rudder_deg=abs(float(rudder_deg)),
        approach_speed_kn=tr.speed_kn,
        dt=float(dt),
        **figs,
        t=t,
        x=x,
        y=y,
        psi=psi,
        along=along,
        lateral=lateral,
        heading_change=change,
        length_m=tr.length,
        width_m=float(spec.resolved["width_m"]),
    )
