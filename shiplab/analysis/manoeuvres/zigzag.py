"""The zig-zag trial: overshoots, initial turning time and distance, period."""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np
import pandas as pd

from shiplab.analysis.manoeuvres.common import (
    ShipLike,
    Track,
    figure_table,
    frozen,
    path_length,
    run_trial,
    side_sign,
    track_frame,
    trial_spec,
)
from shiplab.core.controls import Controls

__all__ = ["ZigzagResult", "zigzag"]


@dataclass(frozen=True, eq=False)
class ZigzagResult:
    """Figures and track of a zig-zag trial ``rudder_deg``/``check_deg``.

    Attributes:
        first_overshoot_deg: largest heading change after the second execute, less the check
            angle [deg].
        second_overshoot_deg: largest heading change to the other side after the third execute,
            less the check angle [deg].
        execute_times_s: times of the rudder orders [s] (the first is 0).
        initial_turning_time_s: time until the heading first reaches the check angle [s].
        initial_turning_distance: track length of the midship point until then [m] (IMO 5.3:
            the initial turning ability of the 10/10 test).
        period_s: one full oscillation, second to fourth execute [s] (NaN if not reached).
        t, psi, delta: time [s], heading [rad] and rudder angle [rad, mirrored].
        heading_change: heading change from the start [rad] (mirrored).
        length_m: the ship's length [m] (for the IMO limits at its L/V).
    """

    side: str
    rudder_deg: float
    check_deg: float
    approach_speed_kn: float
    dt: float
    first_overshoot_deg: float
    second_overshoot_deg: float
    execute_times_s: tuple[float, ...]
    initial_turning_time_s: float
    initial_turning_distance: float
    period_s: float
    t: np.ndarray
    psi: np.ndarray
    delta: np.ndarray
    heading_change: np.ndarray
    length_m: float = math.nan

    def table(self) -> pd.DataFrame:
        """The figures as a DataFrame (index ``figure``; columns ``value``, ``unit``)."""
        figures = {
            "first_overshoot_deg": self.first_overshoot_deg,
            "second_overshoot_deg": self.second_overshoot_deg,
            "initial_turning_time_s": self.initial_turning_time_s,
            "initial_turning_distance": self.initial_turning_distance,
            "period_s": self.period_s,
        }
        figures |= {f"execute_{k + 1}_s": v for k, v in enumerate(self.execute_times_s)}
        return figure_table(figures)

    def styled(self) -> Any:
        """:meth:`table` as a pandas Styler: names in words, decimals by unit (notebooks)."""
        from shiplab.analysis.manoeuvres.tables import style_figures

        return style_figures(self.table())

    def plot(self, ax: Any = None) -> Any:
        """Heading change and rudder angle on one time axis (returns the matplotlib axes).

        The executes, each overshoot marked and labelled, and the IMO limit of the overshoots
        for this ship's L/V (10/10 and 20/20 trials).
        """
        from shiplab.core.registry import figure_of

        return figure_of(self)(self, ax)  # shiplab.plots.manoeuvres.draw_zigzag


class _Helmsman:
    """The zig-zag orders: the rudder reversed each time the heading change reaches the check angle.

    The run ends at the ``n_executes``-th execute.

    Attributes:
        executes: times of the rudder orders so far [s] (the first is 0).
        direction: the rudder's current direction relative to the first side (+1 or -1).
    """

    def __init__(self, sign: float, rudder: float, check: float, n_executes: int) -> None:
        self.sign, self.rudder, self.check, self.n_executes = sign, rudder, check, n_executes
        self.executes = [0.0]
        self.direction = 1.0

    def first(self) -> Controls:
        """The first order, at t = 0."""
        return Controls(rudder=self.sign * self.rudder)

    def event(self, t: float, change: float, u: float) -> float:
        """Zero where the heading change reaches the check angle in the rudder's direction."""
        return self.direction * self.sign * change - self.check

    def on_event(self, t: float) -> Controls:
        """Reverse the rudder (or end the run at the last execute)."""
        self.executes.append(t)
        if len(self.executes) >= self.n_executes:
            raise StopIteration
        self.direction = -self.direction
        return Controls(rudder=self.sign * self.direction * self.rudder)


def _extreme(t: np.ndarray, h: np.ndarray, t0: float, t1: float) -> float:
    """Largest ``h`` in ``[t0, t1]``, refined by a parabola through the top sample and neighbours.

    NaN where the window's maximum lies on its end (not yet reached).
    """
    idx = np.flatnonzero((t >= t0) & (t <= t1))
    if idx.size < 3:
        return math.nan
    k = int(idx[np.argmax(h[idx])])
    if k in (idx[0], idx[-1]) or k + 1 >= h.size:
        return math.nan
    a, b, c = h[k - 1], h[k], h[k + 1]
    den = a - 2.0 * b + c
    return float(b - 0.125 * (a - c) ** 2 / den) if den < 0 else float(b)


def _zigzag_figures(
    tr: Track, change: np.ndarray, executes: list[float], check: float
) -> dict[str, float]:
    """Overshoots [deg], initial turning time [s] and distance [m] and period [s] of a run."""
    t = tr.t
    ex = executes + [math.inf] * 4
    first = _extreme(t, change, ex[1], ex[2]) - check
    second = _extreme(t, -change, ex[2], ex[3]) - check
    t_a = executes[1] if len(executes) > 1 else math.nan
    d_a = float(np.interp(t_a, t, path_length(tr))) if math.isfinite(t_a) else math.nan
    period = ex[3] - ex[1] if len(executes) >= 4 else math.nan
    return {
        "first_overshoot_deg": math.degrees(first),
        "second_overshoot_deg": math.degrees(second),
        "initial_turning_time_s": t_a,
        "initial_turning_distance": d_a,
        "period_s": float(period),
    }


def zigzag(
    ship: ShipLike,
    angle_deg: float = 10.0,
    check_deg: float | None = None,
    speed_kn: float | None = None,
    dt: float = 1.0,
    max_time_s: float | None = None,
    side: str = "starboard",
    n_executes: int = 5,
    environment: Mapping[str, Any] | None = None,
) -> ZigzagResult:
    """Zig-zag trial ``angle_deg``/``check_deg`` (default 10/10), first rudder to ``side``.

    ``environment``: current, wind, waves, depth as a file's ``environment:`` root; None: calm.

    The rudder is reversed when the heading change reaches the check angle (the step that
    crosses it is redone with the fraction of ``dt`` that ends on it, so the executes do not
    depend on the step length); the run ends at the ``n_executes``-th execute or at
    ``max_time_s`` (default: 100 ship lengths at the approach speed).

    Examples:
        >>> from shiplab.analysis.manoeuvres import zigzag
        >>> z = zigzag("lifeboat")
        >>> bool(z.first_overshoot_deg > 0), len(z.execute_times_s)
        (True, 5)
    """
    if n_executes < 4:
        raise ValueError("n_executes must be at least 4 (for the second overshoot)")
    sign = side_sign(side)
    check = math.radians(abs(angle_deg if check_deg is None else check_deg))
    rudder = math.radians(abs(angle_deg))
    spec = trial_spec(ship, speed_kn)
    helm = _Helmsman(sign, rudder, check, n_executes)
    tr = run_trial(spec, dt, max_time_s, helm.first(), helm.event, helm.on_event, environment)
    _, _, change = track_frame(tr, sign)
    figs = _zigzag_figures(tr, change, helm.executes, check)
    t, psi, delta, change = frozen(tr.t, tr.psi, sign * tr.delta, change)
    return ZigzagResult(
        side=side,
        rudder_deg=math.degrees(rudder),
        check_deg=math.degrees(check),
        approach_speed_kn=tr.speed_kn,
        dt=float(dt),
        **figs,
        execute_times_s=tuple(float(e) for e in helm.executes),
        t=t,
        psi=psi,
        delta=delta,
        heading_change=change,
        length_m=tr.length,
    )
