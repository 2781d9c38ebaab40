"""Standard manoeuvring trials (IMO MSC.137(76)): turning circle, zig-zag, crash stop, spiral,
pull-out, and the IMO criteria check.

Each trial starts one ship on a steady straight approach (heading as given, default north, at
the revolutions that hold the approach speed; default the ship's full-ahead speed), gives the
trial's orders through :func:`shiplab.step` only, and measures the standard figures from the
track.  It therefore works for any registered dynamics model.

Conventions:

* positions are those of the **midship point** (the IMO reference, midway along the hull; the
  state's position reference may be elsewhere, e.g. the thesis model's pivot point ``L/3`` behind
  the bow: :func:`midship_position` converts), measured from where the midship point is when the
  first order is given, along (``advance``) and across (``transfer``) the initial heading;
* port trials are mirrored: lateral distances and heading changes are reported positive towards
  the side of the turn, so the figures of a symmetric ship are the same to both sides;
* turning-circle crossings (heading change reaching 90, 180, 360 deg) are interpolated linearly
  between steps; events that change the orders or end a run (zig-zag rudder reversals, the
  surge speed reaching 0) redo the step that crosses them with the fraction of ``dt`` that ends
  on them, so that they do not depend on the step length;
* a figure the run does not reach within ``max_time_s`` is NaN.

Examples:
    >>> from shiplab.analysis.manoeuvres import crash_stop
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

from shiplab.core.controls import Controls
from shiplab.core.layout import C
from shiplab.core.units import KNOT
from shiplab.scenario.compile import make_state
from shiplab.scenario.resolve import resolve_ship
from shiplab.scenario.schema import Scenario, ShipSpec, SimulationSpec
from shiplab.sim.engine import step

__all__ = [
    "CrashStopResult",
    "PullOutResult",
    "SpiralResult",
    "TurningCircleResult",
    "ZigzagResult",
    "check_imo",
    "crash_stop",
    "midship_position",
    "pull_out",
    "ship_with_model",
    "spiral",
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
    scenario = Scenario(name="trial", ships=(spec,), simulation=SimulationSpec(dt_s=dt))
    state = make_state(scenario)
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


def ship_with_model(preset: str, model: str | None) -> dict[str, Any]:
    """Ship fields of ``preset`` run by dynamics model ``model`` (None: the preset's own).

    A preset's ``model_params`` belong to its own model; with another model they are left out,
    so that model works from the common fields (length, mass, rudder, propeller...) and its own
    defaults.

    Examples:
        >>> ship_with_model("lifeboat", None)
        {'preset': 'lifeboat'}
        >>> f = ship_with_model("lifeboat", "nomoto")
        >>> f["model"], "model_params" in f, f["length_m"]
        ('nomoto', False, 16.0)
    """
    from shiplab import presets

    own = presets.load(preset).ship
    if model is None or model == own.get("model", "thesis"):
        return {"preset": preset} if model is None else {"preset": preset, "model": model}
    fields = {k: v for k, v in own.items() if k not in ("model_params", "model")}
    fields["model"] = model
    return fields


def midship_position(state: Any) -> tuple[np.ndarray, np.ndarray]:
    """``(x, y)`` of every ship's midship point [m], each ``(n_ships,)``, from its state.

    The state's position is the model's reference point, ``C.BOW`` metres behind the bow (the
    thesis model's pivot point, ``L/3``); the midship point lies ``L/2 - C.BOW`` behind it on the
    centreline.

    Examples:
        >>> import shiplab
        >>> sc = shiplab.ScenarioBuilder("m").ship("a", preset="lifeboat", position=(0, 0)).build()
        >>> x, y = midship_position(shiplab.make_state(sc))
        >>> round(float(x[0]), 6), round(float(y[0]), 6)  # L/6 = 16/6 m behind, heading north
        (-2.666667, 0.0)
    """
    tb = state.params.table
    back = 0.5 * tb[C.LENGTH] - tb[C.BOW]
    return state.x - back * np.cos(state.psi), state.y - back * np.sin(state.psi)


def _row(state: Any) -> tuple[float, ...]:
    """x, y (midship), heading, surge, sway of the midship point, yaw rate, rudder of ship 0."""
    xm, ym = midship_position(state)
    back = 0.5 * state.params.table[C.LENGTH, 0] - state.params.table[C.BOW, 0]
    return (
        float(xm[0]),
        float(ym[0]),
        float(state.psi[0]),
        float(state.u[0]),
        float(state.v[0] - back * state.r[0]),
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
        final_speed_kn: speed over ground of the midship point at 360 deg [kn].
        final_rate_of_turn_deg_min: rate of turn at 360 deg, towards the turn [deg/min].
        t, x, y, psi: time, midship point track and heading [s, m, m, rad].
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
            ax.annotate(
                "", (td, y180), (0.0, y180), arrowprops={"arrowstyle": "<->", "color": "C2"}
            )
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
        ax.legend(loc="lower right")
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
        >>> from shiplab.analysis.manoeuvres import turning_circle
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
        initial_turning_distance: track length of the midship point until then [m] (IMO 5.3:
            the initial turning ability of the 10/10 test).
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
    initial_turning_distance: float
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
            ("initial_turning_distance", self.initial_turning_distance, "m"),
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
        >>> from shiplab.analysis.manoeuvres import zigzag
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
    path = np.concatenate(([0.0], np.cumsum(np.hypot(np.diff(tr.x), np.diff(tr.y)))))
    d_a = float(np.interp(t_a, t, path)) if math.isfinite(t_a) else math.nan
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
        initial_turning_distance=d_a,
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
        half = max(float(np.max(np.abs(self.lateral))), 0.25 * float(np.max(self.along)), 1.0)
        ax.set_xlim(-half, half)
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
    engine: float = -1.0,
) -> CrashStopResult:
    """Crash stop: ``Controls(engine=engine)`` (default -1, full astern) at t = 0 from a steady
    approach (rudder midships).

    Runs until the surge speed first reaches 0 or ``max_time_s`` (default: 100 ship lengths at
    the approach speed).  ``engine`` in [-1, 0) is the astern telegraph order (fraction of the
    full-astern revolutions), e.g. -0.5 for a stop on half astern revolutions.
    """
    if not -1.0 <= engine < 0.0:
        raise ValueError(f"engine must be an astern order in [-1, 0), got {engine}")
    spec = _spec(ship, speed_kn)

    def event(t: float, change: float, u: float) -> float:
        return -u

    tr = _run(spec, dt, max_time_s, Controls(engine=engine), event, _stop)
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


# ---------------------------------------------------------------------------------------------
# spiral and pull-out: steady yaw rates

_STEADY_WINDOW_S = 60.0  # a yaw rate counts as steady when it held for this long (or 5 L/V) ...
_STEADY_REL = 5e-4  # ... changing by less than this fraction ...
_STEADY_ABS = math.radians(0.002)  # ... plus this [rad/s]
_HOLD_LENGTHS = 60.0  # longest hold of one rudder angle: this many ship lengths of travel
SPIRAL_LOOP_TOL_DEG = 0.1  # a narrower loop (numerical noise) counts as none
SPIRAL_ANGLES_DEG = (25.0, 20.0, 15.0, 10.0, 5.0, 2.0, 0.0, -2.0, -5.0, -10.0, -15.0, -20.0, -25.0)


class _Driver:
    """One trial ship stepped under changing orders, with a steadiness test on its yaw rate.

    Steady: over the last window (and its half and quarter) the yaw rate changed by less than
    ``_STEADY_REL`` of itself plus ``_STEADY_ABS`` and the speed by less than ``_STEADY_REL`` of
    itself plus 0.1 mm/s (several lags, so that the top of an overshoot does not look steady).
    """

    def __init__(self, spec: ShipSpec, dt: float) -> None:
        scenario = Scenario(name="trial", ships=(spec,), simulation=SimulationSpec(dt_s=dt))
        self.state = make_state(scenario)
        self.dt = dt
        self.length = float(self.state.params.table[C.LENGTH, 0])
        speed = max(abs(float(spec.speed_kn)) * KNOT, 0.1)
        self.window = max(_STEADY_WINDOW_S, 5.0 * self.length / speed)
        self.max_hold = max(_HOLD_LENGTHS * self.length / speed, 3.0 * self.window)
        self.t: list[float] = [0.0]
        self.r: list[float] = [float(self.state.r[0])]
        self.u: list[float] = [float(self.state.u[0])]
        self.delta: list[float] = [float(self.state.delta[0])]

    def _step(self, controls: Controls | None) -> None:
        self.state = step(self.state, controls)
        self.t.append(self.state.t)
        self.r.append(float(self.state.r[0]))
        self.u.append(float(np.hypot(self.state.u[0], self.state.v[0])))
        self.delta.append(float(self.state.delta[0]))

    def hold(self, controls: Controls | None) -> bool:
        """Step under ``controls`` until the yaw rate is steady (True) or the hold ends (False)."""
        start = self.state.t
        self._step(controls)
        lag = max(1, round(self.window / self.dt))
        while self.state.t - start < self.max_hold - 1e-9:
            self._step(None)
            if self.state.t - start >= self.window and len(self.r) > lag:
                if all(
                    abs(self.r[-1] - self.r[-1 - k]) <= _STEADY_REL * abs(self.r[-1]) + _STEADY_ABS
                    and abs(self.u[-1] - self.u[-1 - k]) <= _STEADY_REL * abs(self.u[-1]) + 1e-4
                    for k in (lag, max(1, lag // 2), max(1, lag // 4))
                ):
                    return True
        return False


@dataclass(frozen=True, eq=False)
class SpiralResult:
    """Steady yaw rates of a direct (Dieudonne) spiral.

    Attributes:
        rudder_deg: ``(n,)`` rudder angle of each step [deg], positive to starboard.
        yaw_rate_deg_s: ``(n,)`` steady yaw rate at it [deg/s], positive to starboard.
        speed_kn: ``(n,)`` speed at it [kn].
        steady: ``(n,)`` whether the yaw rate had settled (else: the hold's time ran out).
        branch: ``(n,)`` ``"down"`` (starboard to port) or ``"up"`` (back to starboard).
        approach_speed_kn: approach speed [kn].
        loop_width_deg: width of the hysteresis loop: the distance between the rudder angles at
            which the down and the up branch cross zero yaw rate [deg] (about 0 for a
            directionally stable ship; NaN with one branch only).
    """

    rudder_deg: np.ndarray
    yaw_rate_deg_s: np.ndarray
    speed_kn: np.ndarray
    steady: np.ndarray
    branch: tuple[str, ...]
    approach_speed_kn: float
    dt: float
    loop_width_deg: float

    @property
    def stable(self) -> bool:
        """Directionally stable: no hysteresis loop wider than :data:`SPIRAL_LOOP_TOL_DEG`."""
        return bool(self.loop_width_deg <= SPIRAL_LOOP_TOL_DEG)

    def table(self) -> pd.DataFrame:
        """One row per step: branch, rudder [deg], yaw rate [deg/s], speed [kn], steady."""
        return pd.DataFrame(
            {
                "branch": self.branch,
                "rudder_deg": self.rudder_deg,
                "yaw_rate_deg_s": self.yaw_rate_deg_s,
                "speed_kn": self.speed_kn,
                "steady": self.steady,
            }
        )

    def plot(self, ax: Any = None) -> Any:
        """Steady yaw rate against rudder angle, both branches."""
        ax = _axes(ax)
        br = np.asarray(self.branch)
        for name, style in (("down", "o-"), ("up", "s--")):
            k = br == name
            if np.any(k):
                ax.plot(self.rudder_deg[k], self.yaw_rate_deg_s[k], style, label=name)
        ax.axhline(0.0, color="0.5", lw=0.8)
        ax.axvline(0.0, color="0.5", lw=0.8)
        ax.set_xlabel("rudder angle [deg] (starboard +)")
        ax.set_ylabel("steady yaw rate [deg/s] (starboard +)")
        ax.set_title(
            f"Spiral from {self.approach_speed_kn:g} kn: "
            + ("stable" if self.stable else f"loop {self.loop_width_deg:.1f} deg wide")
        )
        ax.grid(True, alpha=0.3)
        ax.legend(loc="best")
        return ax


def spiral(
    ship: str | Mapping[str, Any] | ShipSpec,
    angles_deg: tuple[float, ...] = SPIRAL_ANGLES_DEG,
    speed_kn: float | None = None,
    dt: float = 1.0,
    both_branches: bool = True,
) -> SpiralResult:
    """Direct (Dieudonne) spiral: the rudder stepped through ``angles_deg`` and back.

    From the steady approach the rudder goes to the first angle; each angle is held until the
    yaw rate has been steady for a minute (or five ship lengths of travel, whichever is longer;
    at most 60 ship lengths), and the steady yaw rate and speed are recorded.  With
    ``both_branches`` the angles are then run back in reverse order (the ``"up"`` branch), so a
    hysteresis loop shows up.  The engine keeps the approach revolutions throughout.

    Examples:
        >>> from shiplab.analysis.manoeuvres import spiral
        >>> s = spiral("lifeboat", angles_deg=(10.0, 0.0, -10.0))
        >>> bool(s.yaw_rate_deg_s[0] > 0 > s.yaw_rate_deg_s[2]), s.stable, s.branch[-1]
        (True, True, 'up')
    """
    spec = _spec(ship, speed_kn)
    drv = _Driver(spec, dt)
    angles = list(angles_deg)
    plan = [(a, "down") for a in angles]
    if both_branches:
        plan += [(a, "up") for a in angles[-2::-1]]
    rows = []
    for angle, name in plan:
        ok = drv.hold(Controls(rudder=math.radians(angle)))
        rows.append((angle, math.degrees(drv.r[-1]), drv.u[-1] / KNOT, ok, name))
    rud, rate, spd, steady, branch = zip(*rows, strict=True)
    rud_a, rate_a, spd_a = _frozen(np.array(rud), np.array(rate), np.array(spd))
    steady_a = np.array(steady, dtype=bool)
    steady_a.setflags(write=False)
    return SpiralResult(
        rudder_deg=rud_a,
        yaw_rate_deg_s=rate_a,
        speed_kn=spd_a,
        steady=steady_a,
        branch=tuple(branch),
        approach_speed_kn=float(spec.speed_kn),
        dt=float(dt),
        loop_width_deg=_loop_width(rud_a, rate_a, tuple(branch)),
    )


def _zero_crossing(rudder: np.ndarray, rate: np.ndarray) -> float:
    """Rudder angle [deg] where a branch's yaw rate first changes sign (interpolated)."""
    for k in range(rate.size - 1):
        a, b = rate[k], rate[k + 1]
        if a == 0.0:
            return float(rudder[k])
        if a * b < 0.0 or b == 0.0:
            return float(rudder[k] + (rudder[k + 1] - rudder[k]) * a / (a - b))
    return math.nan


def _loop_width(rudder: np.ndarray, rate: np.ndarray, branch: tuple[str, ...]) -> float:
    """Distance [deg] between the rudder angles where the down and the up branch cross zero
    yaw rate (NaN without both branches)."""
    br = np.asarray(branch)
    down = _zero_crossing(rudder[br == "down"], rate[br == "down"])
    up = _zero_crossing(rudder[br == "up"], rate[br == "up"])
    return abs(down - up)


@dataclass(frozen=True, eq=False)
class PullOutResult:
    """Pull-out test to both sides: the yaw rate after the rudder returns amidships.

    Attributes:
        rudder_deg: rudder angle of the steady turns [deg].
        approach_speed_kn: approach speed [kn].
        steady_rate_deg_s: ``{side: yaw rate}`` of the steady turn before the pull-out [deg/s],
            positive towards the side of the turn.
        residual_rate_deg_s: ``{side: yaw rate}`` once it has settled after the rudder went to
            midships [deg/s], positive towards the side of the turn.
        t: ``{side: (k,) time}`` from the midships order [s].
        yaw_rate_deg_s: ``{side: (k,) yaw rate}`` from then on [deg/s] (towards the turn).
    """

    rudder_deg: float
    approach_speed_kn: float
    dt: float
    steady_rate_deg_s: Mapping[str, float]
    residual_rate_deg_s: Mapping[str, float]
    t: Mapping[str, np.ndarray]
    yaw_rate_deg_s: Mapping[str, np.ndarray]

    @property
    def stable(self) -> bool:
        """Both residual rates below 5 % of the steady rates (the yaw rate dies out)."""
        return all(
            abs(self.residual_rate_deg_s[s]) <= PULL_OUT_STABLE * abs(self.steady_rate_deg_s[s])
            for s in _SIDES
        )

    def table(self) -> pd.DataFrame:
        """Steady and residual yaw rate [deg/s] per side."""
        return pd.DataFrame(
            {
                "steady_rate_deg_s": [self.steady_rate_deg_s[s] for s in _SIDES],
                "residual_rate_deg_s": [self.residual_rate_deg_s[s] for s in _SIDES],
            },
            index=pd.Index(_SIDES, name="side"),
        )

    def plot(self, ax: Any = None) -> Any:
        """Yaw rate after the pull-out, both sides (towards the turn)."""
        ax = _axes(ax)
        for k, side in enumerate(_SIDES):
            ax.plot(self.t[side], self.yaw_rate_deg_s[side], color=f"C{k}", label=side)
        ax.axhline(0.0, color="0.5", lw=0.8)
        ax.set_xlabel("time after rudder midships [s]")
        ax.set_ylabel("yaw rate towards the turn [deg/s]")
        ax.set_title(
            f"Pull-out from {self.rudder_deg:g} deg turns: "
            + ("stable" if self.stable else "residual rate: unstable")
        )
        ax.grid(True, alpha=0.3)
        ax.legend(loc="best")
        return ax


PULL_OUT_STABLE = 0.05  # residual / steady yaw rate below which the yaw rate has died out


def pull_out(
    ship: str | Mapping[str, Any] | ShipSpec,
    rudder_deg: float = 20.0,
    speed_kn: float | None = None,
    dt: float = 1.0,
) -> PullOutResult:
    """Pull-out test: a steady turn at ``rudder_deg`` to each side, then rudder midships.

    Each side's turn is held until its yaw rate is steady (as in :func:`spiral`); the rudder is
    then ordered amidships and the run goes on until the yaw rate is steady again.

    Examples:
        >>> from shiplab.analysis.manoeuvres import pull_out
        >>> p = pull_out("lifeboat")
        >>> p.stable, bool(p.steady_rate_deg_s["port"] > 0)
        (True, True)
    """
    spec = _spec(ship, speed_kn)
    steady: dict[str, float] = {}
    residual: dict[str, float] = {}
    times: dict[str, np.ndarray] = {}
    rates: dict[str, np.ndarray] = {}
    for side in _SIDES:
        sign = _side_sign(side)
        drv = _Driver(spec, dt)
        drv.hold(Controls(rudder=sign * math.radians(abs(rudder_deg))))
        steady[side] = sign * math.degrees(drv.r[-1])
        k0 = len(drv.t) - 1
        drv.hold(Controls(rudder=0.0))
        residual[side] = sign * math.degrees(drv.r[-1])
        t_arr, r_arr = _frozen(
            np.asarray(drv.t[k0:]) - drv.t[k0], sign * np.degrees(np.asarray(drv.r[k0:]))
        )
        times[side], rates[side] = t_arr, r_arr
    return PullOutResult(
        rudder_deg=abs(float(rudder_deg)),
        approach_speed_kn=float(spec.speed_kn),
        dt=float(dt),
        steady_rate_deg_s=steady,
        residual_rate_deg_s=residual,
        t=times,
        yaw_rate_deg_s=rates,
    )


# ---------------------------------------------------------------------------------------------
# IMO MSC.137(76) criteria

IMO_ADVANCE_L = 4.5  # para 5.3.1: advance <= 4.5 L
IMO_TACTICAL_L = 5.0  # tactical diameter <= 5 L
IMO_INITIAL_TURNING_L = 2.5  # 5.3.2: distance to 10 deg heading change after 10 deg rudder
IMO_TRACK_REACH_L = 15.0  # 5.3.4: full-astern track reach (Administration may allow 20 L)
IMO_ZIGZAG20_FIRST_DEG = 25.0  # 5.3.3.3: 20/20 first overshoot


def imo_overshoot_limits(l_over_v: float) -> tuple[float, float]:
    """MSC.137(76) 5.3.3.1-2: limits [deg] of the 10/10 first and second overshoots at ``L/V`` [s].

    Examples:
        >>> imo_overshoot_limits(5.0), imo_overshoot_limits(20.0), imo_overshoot_limits(40.0)
        ((10.0, 25.0), (15.0, 32.5), (20.0, 40.0))
    """
    if l_over_v < 10.0:
        return 10.0, 25.0
    if l_over_v < 30.0:
        return 5.0 + 0.5 * l_over_v, 17.5 + 0.75 * l_over_v
    return 20.0, 40.0


def check_imo(
    ship: str | Mapping[str, Any] | ShipSpec, speed_kn: float | None = None, dt: float = 1.0
) -> pd.DataFrame:
    """The IMO Standards for Ship Manoeuvrability (MSC.137(76) para 5.3), pass or fail.

    Runs the turning circle (35 deg), zig-zags 10/10 and 20/20 to both sides and the crash
    stop from the test speed (default: the ship's full-ahead speed; IMO asks for at least 90 % of
    the speed at 85 % of the maximum engine output) and compares each figure with its limit.
    Lengths are in ship lengths ``L`` (the ship's length; IMO uses the length between
    perpendiculars); ``V`` for the overshoot limits is the test speed [m/s].

    Returns:
        DataFrame, one row per criterion and side, with columns ``criterion``, ``side``,
        ``measured``, ``limit``, ``unit`` (``"L"`` or ``"deg"``), ``passed``.

    Examples:
        >>> from shiplab.analysis.manoeuvres import check_imo
        >>> df = check_imo("lifeboat")
        >>> sorted(set(df["criterion"]))[:2]
        ['advance', 'initial_turning_distance']
    """
    spec = _spec(ship, speed_kn)
    length = float(resolve_ship(spec)["length_m"])
    speed = abs(float(spec.speed_kn)) * KNOT
    first_limit, second_limit = imo_overshoot_limits(length / max(speed, 1e-9))
    rows: list[tuple[str, str, float, float, str]] = []
    for side in _SIDES:
        tc = turning_circle(spec, 35.0, side=side, speed_kn=spec.speed_kn, dt=dt)
        rows.append(("advance", side, tc.advance / length, IMO_ADVANCE_L, "L"))
        rows.append(("tactical_diameter", side, tc.tactical_diameter / length, IMO_TACTICAL_L, "L"))
    for side in _SIDES:
        z = zigzag(spec, 10.0, side=side, speed_kn=spec.speed_kn, dt=dt)
        rows.append(
            (
                "initial_turning_distance",
                side,
                z.initial_turning_distance / length,
                IMO_INITIAL_TURNING_L,
                "L",
            )
        )
        rows.append(("zigzag_10_first_overshoot", side, z.first_overshoot_deg, first_limit, "deg"))
        rows.append(
            ("zigzag_10_second_overshoot", side, z.second_overshoot_deg, second_limit, "deg")
        )
    for side in _SIDES:
        z = zigzag(spec, 20.0, side=side, speed_kn=spec.speed_kn, dt=dt)
        rows.append(
            (
                "zigzag_20_first_overshoot",
                side,
                z.first_overshoot_deg,
                IMO_ZIGZAG20_FIRST_DEG,
                "deg",
            )
        )
    stop = crash_stop(spec, speed_kn=spec.speed_kn, dt=dt)
    rows.append(("track_reach", "ahead", stop.track_reach / length, IMO_TRACK_REACH_L, "L"))
    df = pd.DataFrame(rows, columns=["criterion", "side", "measured", "limit", "unit"])
    df["passed"] = df["measured"] <= df["limit"]  # NaN (not reached) fails
    return df
