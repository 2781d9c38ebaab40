"""Standard manoeuvring trials: turning circle, zig-zag and crash stop (IMO MSC.137(76)).

Each trial starts one ship on a steady straight approach (heading as given, default north, at
the revolutions that hold the approach speed; default the ship's full-ahead speed), gives the
trial's orders through :func:`shiplab.step` only, and measures the standard figures from the
track.  It therefore works for any registered dynamics model.

Conventions:

* positions are those of the state (the ship's position reference point), measured from the
  point where the first order is given, along (``advance``) and across (``transfer``) the initial
  heading;
* port trials are mirrored: lateral distances and heading changes are reported positive towards
  the side of the turn, so the figures of a symmetric ship are the same to both sides;
* crossings (heading change reaching 90 deg, surge speed reaching 0, ...) are interpolated
  linearly between steps;
* a figure the run does not reach within ``max_time_s`` is NaN.

Examples:
    >>> from shiplab.manoeuvres import crash_stop
    >>> stop = crash_stop("lifeboat")
    >>> bool(0 < stop.head_reach < 10 * 16.0)
    True
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np
import pandas as pd

from shiplab.controls import Controls
from shiplab.engine import make_state, step
from shiplab.scenario.resolve import resolve_ship
from shiplab.scenario.schema import Scenario, ShipSpec
from shiplab.units import KNOT

__all__ = [
    "CrashStopResult",
    "TurningCircleResult",
    "ZigzagResult",
    "crash_stop",
    "turning_circle",
    "zigzag",
]

_SIDES = ("starboard", "port")
_STEADY_DEG = (360.0, 540.0)  # heading-change window of the steady-turn circle fit
_TIME_LENGTHS = 100.0  # default max_time_s: this many ship lengths at the approach speed


# ---------------------------------------------------------------------------------------------
# running a trial


@dataclass(frozen=True)
class _Track:
    t: np.ndarray
    x: np.ndarray
    y: np.ndarray
    psi: np.ndarray
    u: np.ndarray
    v: np.ndarray
    r: np.ndarray
    delta: np.ndarray
    speed_kn: float
    length: float
    stopped: bool  # ended by ``on_event`` (not by the time limit)


def _spec(ship: str | Mapping[str, Any] | ShipSpec, speed_kn: float | None) -> ShipSpec:
    """The trial ship: ``ship``'s fields at ``speed_kn`` (default its full-ahead speed)."""
    if isinstance(ship, str):
        fields: dict[str, Any] = {"preset": ship}
    elif isinstance(ship, ShipSpec):
        fields = ship.model_dump(exclude_unset=True)
    else:
        fields = dict(ship)
    fields.pop("id", None)
    fields.setdefault("position", (0.0, 0.0))
    for key in ("orders", "destination", "waypoints", "autopilot", "target_speed_kn", "agent"):
        fields.pop(key, None)
    fields["rudder_deg"] = 0.0
    fields.pop("rpm", None)
    if speed_kn is None:
        probe = ShipSpec(id="trial", **fields)
        speed_kn = float(resolve_ship(probe)["speed_max_kn"])
    fields["speed_kn"] = float(speed_kn)
    return ShipSpec(id="trial", **fields)


def _run(
    spec: ShipSpec,
    dt: float,
    max_time_s: float | None,
    first: Controls,
    event: Callable[[float, float, float], float],
    on_event: Callable[[float], Controls],
) -> _Track:
    """Step one ship from the approach: ``first`` at t = 0, then the standing orders.

    ``event(t, heading_change, u)`` is evaluated after every step (``heading_change``: unwrapped,
    not mirrored [rad]; ``u``: surge speed [m/s]).  Where it passes from negative to zero or
    above, the step is redone from the previous state with the fraction of ``dt`` that lands on
    the zero (regula falsi, a few iterations), and ``on_event(t)`` gives the next step's
    controls, or raises :class:`StopIteration` to end the run.
    """
    resolved = resolve_ship(spec)
    length = float(resolved["length_m"])
    speed_kn = float(spec.speed_kn)
    if max_time_s is None:
        max_time_s = _TIME_LENGTHS * length / max(abs(speed_kn) * KNOT, 0.1)
    state = make_state(Scenario(name="trial", ships=[spec], simulation={"dt_s": dt}))
    rows = [(state.t, *_row(state))]
    change = 0.0
    g_prev = event(state.t, change, float(state.u[0]))
    controls: Controls | None = first
    stopped = False
    while state.t < max_time_s - 1e-9:
        new = step(state, controls)
        row = _row(new)
        new_change = change + _wrap_pi(row[2] - rows[-1][3])
        g = event(new.t, new_change, row[3])
        fired = g_prev < 0.0 <= g
        if fired:
            lo, hi, g_lo, g_hi = 0.0, dt, g_prev, g
            for _ in range(4):
                h = lo + (hi - lo) * (-g_lo) / (g_hi - g_lo)
                if not (0.0 < h < dt) or min(h - lo, hi - h) < 1e-9 * dt:
                    break
                trial = step(state, controls, dt=h)
                trial_row = _row(trial)
                trial_change = change + _wrap_pi(trial_row[2] - rows[-1][3])
                g_trial = event(trial.t, trial_change, trial_row[3])
                new, row, new_change = trial, trial_row, trial_change
                if abs(g_trial) < 1e-12:
                    break
                if g_trial < 0.0:
                    lo, g_lo = h, g_trial
                else:
                    hi, g_hi = h, g_trial
        rows.append((new.t, *row))
        state, change = new, new_change
        controls = None
        if fired:
            try:
                controls = on_event(state.t)
            except StopIteration:
                stopped = True
                break
            g = event(state.t, change, row[3])  # the event may have changed its level
        g_prev = g
    a = np.array(rows).T
    return _Track(*a, speed_kn=speed_kn, length=length, stopped=stopped)  # type: ignore[misc]


def _stop(t: float) -> Controls:
    raise StopIteration


def _row(state: Any) -> tuple[float, ...]:
    return (
        float(state.x[0]),
        float(state.y[0]),
        float(state.psi[0]),
        float(state.u[0]),
        float(state.v[0]),
        float(state.r[0]),
        float(state.delta[0]),
    )


def _wrap_pi(a: float) -> float:
    return (a + math.pi) % (2.0 * math.pi) - math.pi


def _side_sign(side: str) -> float:
    if side not in _SIDES:
        raise ValueError(f"side must be one of {_SIDES}, got {side!r}")
    return 1.0 if side == "starboard" else -1.0


def _frame(tr: _Track, sign: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Along, lateral (mirrored by ``sign``) and heading change (mirrored) from the start."""
    psi0 = tr.psi[0]
    dx, dy = tr.x - tr.x[0], tr.y - tr.y[0]
    along = dx * math.cos(psi0) + dy * math.sin(psi0)
    lateral = sign * (-dx * math.sin(psi0) + dy * math.cos(psi0))
    steps = (np.diff(tr.psi) + np.pi) % (2.0 * np.pi) - np.pi
    change = sign * np.concatenate(([0.0], np.cumsum(steps)))
    return along, lateral, change


def _crossing(level: float, series: np.ndarray, *others: np.ndarray) -> list[float]:
    """``others`` where ``series`` first reaches ``level`` from below (linear interpolation)."""
    hit = np.flatnonzero(series >= level)
    if hit.size == 0:
        return [math.nan] * len(others)
    k = int(hit[0])
    if k == 0:
        return [float(o[0]) for o in others]
    w = (level - series[k - 1]) / (series[k] - series[k - 1])
    return [float(o[k - 1] + w * (o[k] - o[k - 1])) for o in others]


def _fit_circle(x: np.ndarray, y: np.ndarray) -> float:
    """Diameter of the least-squares (Kasa) circle through the points; NaN for under 3."""
    if x.size < 3:
        return math.nan
    xm, ym = x.mean(), y.mean()
    xc, yc = x - xm, y - ym
    a = np.column_stack([xc, yc, np.ones_like(xc)])
    b = -(xc**2 + yc**2)
    (d, e, f), *_ = np.linalg.lstsq(a, b, rcond=None)
    return float(2.0 * math.sqrt(max(0.25 * (d * d + e * e) - f, 0.0)))


def _frozen(*arrays: np.ndarray) -> list[np.ndarray]:
    out = []
    for a in arrays:
        a = np.array(a, dtype=float)
        a.setflags(write=False)
        out.append(a)
    return out


def _table(rows: list[tuple[str, float, str]]) -> pd.DataFrame:
    df = pd.DataFrame(rows, columns=["figure", "value", "unit"]).set_index("figure")
    return df


def _axes(ax: Any) -> Any:
    if ax is None:
        import matplotlib.pyplot as plt

        _, ax = plt.subplots()
    return ax


# ---------------------------------------------------------------------------------------------
# turning circle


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
        final_speed_kn: speed over ground at 360 deg [kn].
        final_rate_of_turn_deg_min: rate of turn at 360 deg, towards the turn [deg/min].
        t, x, y, psi: the track as the state reports it [s, m, m, rad].
        along, lateral, heading_change: the track from the execute point along and across
            (towards the turn) the initial heading [m] and the heading change [rad] (mirrored).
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
        units = {"_s": "s", "_kn": "kn", "_deg_min": "deg/min"}
        rows = []
        for name, value in self.figures().items():
            unit = next((u for k, u in units.items() if name.endswith(k)), "m")
            rows.append((name, value, unit))
        return _table(rows)

    def plot(self, ax: Any = None) -> Any:
        """The standard turning-circle figure: track, advance, transfer, tactical diameter."""
        ax = _axes(ax)
        s = _side_sign(self.side)
        lat = s * self.lateral  # drawn to the side of the turn: starboard right, port left
        ax.plot(lat, self.along, "-", color="C0", label="track")
        ax.plot([0.0], [0.0], "o", color="k", label="rudder execute")
        if math.isfinite(self.advance):
            tr = s * self.transfer
            ax.annotate(
                "",
                (0.0, self.advance),
                (0.0, 0.0),
                arrowprops={"arrowstyle": "<->", "color": "C1"},
            )
            ax.text(0.0, 0.5 * self.advance, f" advance {self.advance:.0f} m", color="C1")
            ax.annotate(
                "", (tr, self.advance), (0.0, self.advance), arrowprops={"arrowstyle": "<->"}
            )
            ax.text(0.5 * tr, self.advance, f"transfer {self.transfer:.0f} m\n", ha="center")
        if math.isfinite(self.tactical_diameter):
            td = s * self.tactical_diameter
            (y180,) = _crossing(math.pi, self.heading_change, self.along)
            ax.annotate("", (td, y180), (0.0, y180), arrowprops={"arrowstyle": "<->", "color": "C2"})
            ax.text(
                0.5 * td,
                y180,
                f"tactical diameter {self.tactical_diameter:.0f} m\n",
                ha="center",
                color="C2",
            )
        ax.set_aspect("equal", adjustable="datalim")
        ax.set_xlabel("transfer [m]")
        ax.set_ylabel("advance [m]")
        ax.set_title(
            f"Turning circle, {self.rudder_deg:g} deg {self.side}, {self.approach_speed_kn:g} kn"
        )
        ax.grid(True, alpha=0.3)
        ax.legend(loc="best")
        return ax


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
    advance, transfer, t90 = _crossing(half, change, along, lateral, t)
    tactical, t180 = _crossing(math.pi, change, lateral, t)
    nan = np.full_like(t, np.nan)
    t360, u360, r360 = _crossing(
        2.0 * math.pi, change, t, nan if speed is None else speed, nan if rate is None else rate
    )
    lo, hi = np.radians(_STEADY_DEG)
    window = (change >= lo) & (change <= hi)
    if np.count_nonzero(window) and change[window][-1] - lo < math.radians(30.0):
        window[:] = False  # too short an arc for a meaningful fit
    return {
        "advance": advance,
        "transfer": transfer,
        "tactical_diameter": tactical,
        "steady_turning_diameter": _fit_circle(along[window], lateral[window]),
        "time_to_90_s": t90,
        "time_to_180_s": t180,
        "time_to_360_s": t360,
        "final_speed_kn": u360 / KNOT,
        "final_rate_of_turn_deg_min": math.degrees(r360) * 60.0,
    }


def turning_circle(
    ship: str | Mapping[str, Any] | ShipSpec,
    rudder_deg: float = 35.0,
    side: str = "starboard",
    speed_kn: float | None = None,
    dt: float = 1.0,
    max_time_s: float | None = None,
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

    Examples:
        >>> from shiplab.manoeuvres import turning_circle
        >>> tc = turning_circle("lifeboat")
        >>> bool(tc.tactical_diameter > tc.transfer > 0), bool(tc.advance > 0)
        (True, True)
        >>> abs(turning_circle("lifeboat", side="port").advance / tc.advance - 1) < 1e-6
        True
        >>> list(tc.table().columns)
        ['value', 'unit']
    """
    sign = _side_sign(side)
    spec = _spec(ship, speed_kn)
    stop_at = math.radians(_STEADY_DEG[1])

    def event(t: float, change: float, u: float) -> float:
        return sign * change - stop_at

    first = Controls(rudder=sign * math.radians(abs(rudder_deg)))
    tr = _run(spec, dt, max_time_s, first, event, _stop)
    along, lateral, change = _frame(tr, sign)
    figs = _turning_figures(tr.t, along, lateral, change, np.hypot(tr.u, tr.v), sign * tr.r)
    t, x, y, psi, along, lateral, change = _frozen(tr.t, tr.x, tr.y, tr.psi, along, lateral, change)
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
    )


# ---------------------------------------------------------------------------------------------
# zig-zag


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
        period_s: one full oscillation, second to fourth execute [s] (NaN if not reached).
        t, psi, delta: time [s], heading [rad] and rudder angle [rad, mirrored].
        heading_change: heading change from the start [rad] (mirrored).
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
    period_s: float
    t: np.ndarray
    psi: np.ndarray
    delta: np.ndarray
    heading_change: np.ndarray

    def table(self) -> pd.DataFrame:
        """The figures as a DataFrame (index ``figure``; columns ``value``, ``unit``)."""
        rows = [
            ("first_overshoot_deg", self.first_overshoot_deg, "deg"),
            ("second_overshoot_deg", self.second_overshoot_deg, "deg"),
            ("initial_turning_time_s", self.initial_turning_time_s, "s"),
            ("period_s", self.period_s, "s"),
        ]
        rows += [(f"execute_{k + 1}_s", v, "s") for k, v in enumerate(self.execute_times_s)]
        return _table(rows)

    def plot(self, ax: Any = None) -> Any:
        """Heading change and rudder angle against time, with the executes and overshoots."""
        ax = _axes(ax)
        ax.plot(self.t, np.degrees(self.heading_change), color="C0", label="heading change")
        ax.plot(self.t, np.degrees(self.delta), color="C1", label="rudder angle")
        for c in (self.check_deg, -self.check_deg):
            ax.axhline(c, color="0.5", lw=0.8, ls="--")
        for te in self.execute_times_s:
            ax.axvline(te, color="0.7", lw=0.8)
        ax.set_xlabel("time [s]")
        ax.set_ylabel("angle [deg]")
        ax.set_title(
            f"Zig-zag {self.rudder_deg:g}/{self.check_deg:g} {self.side}: overshoots "
            f"{self.first_overshoot_deg:.1f} / {self.second_overshoot_deg:.1f} deg"
        )
        ax.grid(True, alpha=0.3)
        ax.legend(loc="best")
        return ax


def _extreme(t: np.ndarray, h: np.ndarray, t0: float, t1: float) -> float:
    """Largest ``h`` in ``[t0, t1]``, refined by a parabola through the top sample and its two
    neighbours; NaN where the window's maximum lies on its end (not yet reached)."""
    idx = np.flatnonzero((t >= t0) & (t <= t1))
    if idx.size < 3:
        return math.nan
    k = int(idx[np.argmax(h[idx])])
    if k in (idx[0], idx[-1]) or k + 1 >= h.size:
        return math.nan
    a, b, c = h[k - 1], h[k], h[k + 1]
    den = a - 2.0 * b + c
    return float(b - 0.125 * (a - c) ** 2 / den) if den < 0 else float(b)


def zigzag(
    ship: str | Mapping[str, Any] | ShipSpec,
    angle_deg: float = 10.0,
    check_deg: float | None = None,
    speed_kn: float | None = None,
    dt: float = 1.0,
    max_time_s: float | None = None,
    side: str = "starboard",
    n_executes: int = 5,
) -> ZigzagResult:
    """Zig-zag trial ``angle_deg``/``check_deg`` (default 10/10), first rudder to ``side``.

    The rudder is reversed when the heading change reaches the check angle (the step that
    crosses it is redone with the fraction of ``dt`` that ends on it, so the executes do not
    depend on the step length); the run ends at the ``n_executes``-th execute or at
    ``max_time_s`` (default: 100 ship lengths at the approach speed).

    Examples:
        >>> from shiplab.manoeuvres import zigzag
        >>> z = zigzag("lifeboat")
        >>> bool(z.first_overshoot_deg > 0), len(z.execute_times_s)
        (True, 5)
    """
    if n_executes < 4:
        raise ValueError("n_executes must be at least 4 (for the second overshoot)")
    sign = _side_sign(side)
    check = math.radians(abs(angle_deg if check_deg is None else check_deg))
    rudder = math.radians(abs(angle_deg))
    spec = _spec(ship, speed_kn)
    executes = [0.0]
    direction = [1.0]  # current rudder direction, relative to ``side``

    def event(t: float, change: float, u: float) -> float:
        return direction[0] * sign * change - check

    def on_event(t: float) -> Controls:
        executes.append(t)
        if len(executes) >= n_executes:
            raise StopIteration
        direction[0] = -direction[0]
        return Controls(rudder=sign * direction[0] * rudder)

    tr = _run(spec, dt, max_time_s, Controls(rudder=sign * rudder), event, on_event)
    _, _, change = _frame(tr, sign)
    t = tr.t
    ex = executes + [math.inf] * 4
    first = _extreme(t, change, ex[1], ex[2]) - check
    second = _extreme(t, -change, ex[2], ex[3]) - check
    t_a = executes[1] if len(executes) > 1 else math.nan
    period = ex[3] - ex[1] if len(executes) >= 4 else math.nan
    t_arr, psi, delta, change = _frozen(t, tr.psi, sign * tr.delta, change)
    return ZigzagResult(
        side=side,
        rudder_deg=math.degrees(rudder),
        check_deg=math.degrees(check),
        approach_speed_kn=tr.speed_kn,
        dt=float(dt),
        first_overshoot_deg=math.degrees(first),
        second_overshoot_deg=math.degrees(second),
        execute_times_s=tuple(float(e) for e in executes),
        initial_turning_time_s=t_a,
        period_s=float(period),
        t=t_arr,
        psi=psi,
        delta=delta,
        heading_change=change,
    )


# ---------------------------------------------------------------------------------------------
# crash stop


@dataclass(frozen=True, eq=False)
class CrashStopResult:
    """Figures and track of a crash stop (full astern from the approach, rudder midships).

    Attributes:
        head_reach: along the initial heading, order point to where the surge speed first
            reaches 0 [m].
        track_reach: length of the track to that point [m].
        lateral_deviation: across the initial heading at that point, positive to starboard [m].
        time_to_stop: time until the surge speed first reaches 0 [s].
        t, x, y, psi, u: the track as the state reports it [s, m, m, rad, m/s].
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
        return _table(
            [
                ("head_reach", self.head_reach, "m"),
                ("track_reach", self.track_reach, "m"),
                ("lateral_deviation", self.lateral_deviation, "m"),
                ("time_to_stop", self.time_to_stop, "s"),
            ]
        )

    def plot(self, ax: Any = None) -> Any:
        """The track from the order point, with the head reach marked."""
        ax = _axes(ax)
        ax.plot(self.lateral, self.along, color="C0", label="track")
        ax.plot([0.0], [0.0], "o", color="k", label="full astern")
        if math.isfinite(self.head_reach):
            ax.plot([self.lateral_deviation], [self.head_reach], "x", color="C3", label="stopped")
            ax.axhline(self.head_reach, color="C3", lw=0.8, ls="--")
            ax.text(0.0, self.head_reach, f" head reach {self.head_reach:.0f} m\n", color="C3")
        ax.set_xlabel("lateral deviation [m]")
        ax.set_ylabel("head reach [m]")
        ax.set_title(f"Crash stop from {self.approach_speed_kn:g} kn: {self.time_to_stop:.0f} s")
        ax.grid(True, alpha=0.3)
        ax.legend(loc="best")
        return ax


def crash_stop(
    ship: str | Mapping[str, Any] | ShipSpec,
    speed_kn: float | None = None,
    dt: float = 1.0,
    max_time_s: float | None = None,
) -> CrashStopResult:
    """Crash stop: ``Controls(engine=-1.0)`` (full astern) at t = 0 from a steady approach.

    Runs until the surge speed first reaches 0 or ``max_time_s`` (default: 100 ship lengths at
    the approach speed).
    """
    spec = _spec(ship, speed_kn)

    def event(t: float, change: float, u: float) -> float:
        return -u

    tr = _run(spec, dt, max_time_s, Controls(engine=-1.0), event, _stop)
    along, lateral, _ = _frame(tr, 1.0)
    path = np.concatenate(([0.0], np.cumsum(np.hypot(np.diff(tr.x), np.diff(tr.y)))))
    if tr.stopped:  # the last step ends where the surge speed reaches 0
        t_stop, reach, lat, track = (float(v[-1]) for v in (tr.t, along, lateral, path))
    else:
        t_stop = reach = lat = track = math.nan
    t, x, y, psi, u, along, lateral = _frozen(tr.t, tr.x, tr.y, tr.psi, tr.u, along, lateral)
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
