"""Fit a ship's free model coefficients to its pilot card (scipy least squares).

Every figure of a :class:`~shiplab.presets.pilot_cards.PilotCard` is simulated with the trials of
:mod:`shiplab.analysis.manoeuvres` (so at the midship point, IMO's reference):

* turning circle at the card's rudder angle to starboard from full ahead: advance, transfer and
  tactical diameter (and, where the card has them, the time to 360 deg and the speed there);
* crash stop, full ahead to full astern: time until the surge speed reaches 0 and head reach;
* every telegraph order: the steady straight-ahead speed at the order's revolutions.

:func:`calibrate` minimises the relative errors of the turning and stopping figures over the
free coefficients with :func:`scipy.optimize.least_squares` (bounded trust region; log-scaled
coefficients that must stay positive) and returns the fitted ship with the comparison table.  For
the thesis model the telegraph table enters as its thrust curve (``model_params``
``telegraph_*``, see :mod:`shiplab.physics.models.thesis`), which holds every order's steady
speed by construction; the free coefficients are then the propeller, rudder and yaw-damping
coefficients and the model's extensions (speed-proportional yaw damping, turn drag,
four-quadrant thrust).  Other models can be calibrated by naming their own free coefficients.

Examples:
    >>> from shiplab import calibration, pilot_cards
    >>> table = calibration.card_comparison("lifeboat", pilot_cards.load("lifeboat"))
    >>> list(table.columns)
    ['group', 'card', 'simulated', 'error_pct', 'unit']
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
import pandas as pd

from shiplab.core.units import KNOT
from shiplab.presets.pilot_cards import PilotCard
from shiplab.scenario.schema import ShipSpec

__all__ = [
    "THESIS_FREE",
    "Calibration",
    "FreeCoefficient",
    "calibrate",
    "card_comparison",
    "ship_fields",
    "steady_speeds",
]

MISSED = 10.0  # residual of a figure the run never reaches
CHECK_WEIGHT = 0.25  # weight of the 360 deg time and speed (wheelhouse poster, uncertain reading)
PRIOR_WEIGHT = 0.01  # weight of the priors that pick one optimum in a flat valley


@dataclass(frozen=True)
class FreeCoefficient:
    """A coefficient the fit may change.

    Attributes:
        name: ship field (``prop_coef``...) or ``model_params`` key (``turn_drag``...).
        lower, upper: bounds.
        log: fit the logarithm (positive coefficients of unknown scale).
        prior: value the fit is gently pulled toward where the figures do not decide (or None).
        prior_scale: the prior's scale (a residual of ``PRIOR_WEIGHT * (x - prior) / scale``).
    """

    name: str
    lower: float
    upper: float
    log: bool = False
    prior: float | None = None
    prior_scale: float = 1.0


# Free coefficients of the thesis model: three of the thesis, five extensions.
THESIS_FREE: tuple[FreeCoefficient, ...] = (
    FreeCoefficient("prop_coef", 1.0, 1e5, log=True),
    FreeCoefficient("rudder_coef", 1.0, 1e6, log=True),
    FreeCoefficient("yaw_damping_per_s", 1e-4, 10.0, log=True),
    FreeCoefficient("yaw_damping_speed_fraction", 0.0, 1.0, prior=0.5, prior_scale=1.0),
    FreeCoefficient("turn_drag", 0.0, 10.0, prior=2.0, prior_scale=2.0),
    FreeCoefficient("astern_thrust_slope", 0.0, 5.0, prior=0.0, prior_scale=1.0),
    FreeCoefficient("astern_drag_factor", 0.5, 20.0, log=True, prior=1.0, prior_scale=2.0),
    FreeCoefficient("pivot_shift", 0.0, 0.6, prior=0.0, prior_scale=0.5),
)
_SHIP_FIELDS = {"prop_coef", "rudder_coef", "yaw_damping_per_s", "drag_coef"}


def ship_fields(ship: str | Mapping[str, Any] | ShipSpec) -> dict[str, Any]:
    """Plain ship fields (preset applied) of a preset name, a field mapping or a ``ShipSpec``."""
    from shiplab.analysis.manoeuvres.common import spec_fields

    resolved = ShipSpec(id="card", **spec_fields(ship)).resolved  # resolved at validation
    keep = set(ShipSpec.model_fields) - {
        "id",
        "preset",
        "position",
        "orders",
        "destination",
        "waypoints",
        "autopilot",
        "agent",
        "weights",
        "train",
        "heading_deg",
        "speed_kn",
        "rudder_deg",
        "rpm",
        "target_speed_kn",
        "arrival_radius_m",
    }
    out = {k: v for k, v in resolved.items() if k in keep and v is not None}
    out["model_params"] = dict(resolved.get("model_params") or {})
    return out


def _with(fields: Mapping[str, Any], values: Mapping[str, float]) -> dict[str, Any]:
    out = dict(fields)
    params = dict(out.get("model_params") or {})
    for k, v in values.items():
        if k in _SHIP_FIELDS or k in ShipSpec.model_fields:
            out[k] = float(v)
        else:
            params[k] = float(v)
    out["model_params"] = params
    return out


def steady_speeds(
    ship: str | Mapping[str, Any] | ShipSpec, rpm: Sequence[float], dt: float = 10.0
) -> np.ndarray:
    """Steady straight-ahead speeds [kn] at revolutions ``rpm`` [rev/min], simulated.

    Each order is one ship of a batch, started at rest with the revolutions already set, run for
    40 surge time constants of the slowest order (at least 2000 s) in steps of ``dt``.
    """
    from shiplab.core.controls import Controls
    from shiplab.scenario.compile import make_state
    from shiplab.scenario.schema import Scenario, SimulationSpec
    from shiplab.sim.engine import step

    fields = ship_fields(ship)
    length = float(fields["length_m"])
    scenarios = [
        Scenario(
            name=f"order{k}",
            ships=(ShipSpec(id="s", position=(0.0, 4.0 * k * length), **fields),),
            simulation=SimulationSpec(dt_s=dt),
        )
        for k in range(len(rpm))
    ]
    state = make_state(scenarios)
    state = step(state, Controls(rpm=np.asarray(rpm, dtype=float)))
    tb = state.params.table
    from shiplab.core.layout import C
    from shiplab.physics.models.thesis import BD

    u_max = float(np.max(tb[C.U_MAX]))
    # surge rate 2 b_d |u| at the slowest order (the thesis model's drag row; others: 1/100 s)
    slow = [abs(r) / float(fields["rpm_max"]) * u_max for r in rpm]
    bd = float(tb[BD, 0]) if state.params.models[0] == "thesis" else 0.005 / u_max
    t_end = max(2000.0, 40.0 / (2.0 * bd * max(min(slow), 0.05 * u_max)))
    while state.t < t_end:
        state = step(state, None)
    return np.asarray(state.u, dtype=float) / KNOT


def _measure(fields: Mapping[str, Any], card: PilotCard, dt: float) -> dict[str, float]:
    from shiplab.analysis.manoeuvres import crash_stop, turning_circle

    tc = card.turning
    speed = None if tc.engine_pct >= 100.0 else float(fields["speed_max_kn"]) * tc.engine_pct / 100
    turn = turning_circle(fields, rudder_deg=tc.rudder_deg, speed_kn=speed, dt=dt)
    stop = crash_stop(fields, dt=dt)
    out = {
        "advance_m": turn.advance,
        "transfer_m": turn.transfer,
        "tactical_diameter_m": turn.tactical_diameter,
        "turn_360_time_s": turn.time_to_360_s,
        "turn_360_speed_kn": turn.final_speed_kn,
        "stop_time_s": stop.time_to_stop,
        "head_reach_m": stop.head_reach,
    }
    return out


def _card_values(card: PilotCard) -> dict[str, tuple[str, float, str]]:
    tc = card.turning
    out: dict[str, tuple[str, float, str]] = {
        "advance_m": ("turning", tc.advance_m, "m"),
        "transfer_m": ("turning", tc.transfer_m, "m"),
        "tactical_diameter_m": ("turning", tc.tactical_diameter_m, "m"),
    }
    if tc.final_time_s is not None:
        out["turn_360_time_s"] = ("turning (check)", tc.final_time_s, "s")
    if tc.final_speed_kn is not None:
        out["turn_360_speed_kn"] = ("turning (check)", tc.final_speed_kn, "kn")
    stop = card.stopping["FAH_to_FAS"]
    out["stop_time_s"] = ("stopping", stop.time_s, "s")
    out["head_reach_m"] = ("stopping", stop.head_reach_m, "m")
    return out


def card_comparison(
    ship: str | Mapping[str, Any] | ShipSpec, card: PilotCard, dt: float = 1.0
) -> pd.DataFrame:
    """Card value, simulated value and error [%] of every figure of ``card`` for ``ship``.

    Returns:
        DataFrame indexed by ``figure`` (``advance_m``, ..., ``speed_<order>_kn``) with columns
        ``group`` (turning, stopping, telegraph ahead/astern), ``card``, ``simulated``,
        ``error_pct`` (``100 (simulated / card - 1)``) and ``unit``.
    """
    fields = ship_fields(ship)
    sim = _measure(fields, card, dt)
    rows = []
    for name, (group, value, unit) in _card_values(card).items():
        rows.append((name, group, value, sim[name], unit))
    speeds = steady_speeds(fields, [o.signed_rpm for o in card.telegraph])
    for order, v in zip(card.telegraph, speeds, strict=True):
        group = "telegraph astern" if order.astern else "telegraph ahead"
        rows.append((f"speed {order.order}", group, order.speed_kn, float(v), "kn"))
    df = pd.DataFrame(rows, columns=["figure", "group", "card", "simulated", "unit"])
    df["error_pct"] = 100.0 * (df["simulated"] / df["card"] - 1.0)
    return df.set_index("figure")[["group", "card", "simulated", "error_pct", "unit"]]


@dataclass(frozen=True)
class Calibration:
    """The result of :func:`calibrate`.

    Attributes:
        ship: the fitted ship's fields (usable as ``ShipSpec(**ship, id=..., position=...)``).
        coefficients: the fitted values of the free coefficients.
        table: :func:`card_comparison` of the fitted ship.
        cost: half the sum of squared weighted residuals at the optimum.
        n_evaluations: model evaluations of the fit.
    """

    ship: dict[str, Any]
    coefficients: dict[str, float]
    table: pd.DataFrame
    cost: float
    n_evaluations: int


def _significant(x: float, digits: int) -> float:
    return x if x == 0 or not math.isfinite(x) else float(f"{x:.{digits - 1}e}")


def calibrate(
    ship: str | Mapping[str, Any] | ShipSpec,
    card: PilotCard,
    free: Sequence[FreeCoefficient] | None = None,
    fixed: Mapping[str, float] | None = None,
    dt: float = 1.0,
    digits: int = 5,
    max_evaluations: int = 400,
) -> Calibration:
    """Fit ``free`` coefficients of ``ship`` to ``card`` by least squares.

    The residuals are the relative errors of advance, transfer, tactical diameter, stopping time
    and head reach, the 360 deg time and speed where the card has them (weight
    :data:`CHECK_WEIGHT`) and weak priors (:data:`PRIOR_WEIGHT`).  For the thesis model the
    card's telegraph table is first set as the thrust curve (every order's steady speed).

    Args:
        ship: preset name, ship fields or ``ShipSpec``; its current values start the fit.
        card: the pilot card.
        free: coefficients to fit (default :data:`THESIS_FREE` for the thesis model).
        fixed: values set before the fit (ship fields or ``model_params``).
        dt: step of the simulated trials [s].
        digits: significant digits of the fitted coefficients (the table uses the rounded ones).
        max_evaluations: limit of model evaluations.

    Returns:
        The fitted ship, its coefficients and the comparison table.
    """
    from scipy.optimize import least_squares

    fields, free = _start_fields(ship, card, free, fixed)
    x0, lo, hi = _start_point(fields, free)
    sol = least_squares(
        _Residuals(fields, card, tuple(free), dt),
        x0,
        bounds=(lo, hi),
        diff_step=1e-4,
        xtol=1e-10,
        ftol=1e-10,
        max_nfev=max_evaluations,
    )
    coef = _rounded(free, _values(free, sol.x), digits)
    fitted = _with(fields, coef)
    return Calibration(
        ship=fitted,
        coefficients=coef,
        table=card_comparison(fitted, card, dt=dt),
        cost=float(sol.cost),
        n_evaluations=int(sol.nfev),
    )


def _start_fields(
    ship: str | Mapping[str, Any] | ShipSpec,
    card: PilotCard,
    free: Sequence[FreeCoefficient] | None,
    fixed: Mapping[str, float] | None,
) -> tuple[dict[str, Any], Sequence[FreeCoefficient]]:
    """The ship's fields that start the fit, and the free coefficients.

    The fields are those of the thesis model with the card's telegraph table as its thrust curve,
    ``fixed`` set; the free coefficients default, for the thesis model, to :data:`THESIS_FREE`.
    """
    fields = ship_fields(ship)
    if fields.get("model", "thesis") == "thesis":
        base = {k: v for k, v in fields["model_params"].items() if not k.startswith("telegraph_")}
        fields["model_params"] = {**base, **card.telegraph_params()}
        free = THESIS_FREE if free is None else free
    elif free is None:
        raise ValueError(f"name the free coefficients of model {fields['model']!r}")
    return _with(fields, fixed or {}), free


def _to_x(c: FreeCoefficient, v: float) -> float:
    """The fit's variable of coefficient ``c`` at value ``v`` (its logarithm where ``c.log``)."""
    return math.log(v) if c.log else v


def _from_x(c: FreeCoefficient, x: float) -> float:
    """The value of coefficient ``c`` at the fit's variable ``x``."""
    return math.exp(x) if c.log else x


def _values(free: Sequence[FreeCoefficient], x: np.ndarray) -> dict[str, float]:
    """``{name: value}`` of the free coefficients at the fit's variables ``x``."""
    return {c.name: _from_x(c, float(xi)) for c, xi in zip(free, x, strict=True)}


def _start_point(
    fields: Mapping[str, Any], free: Sequence[FreeCoefficient]
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Start, lower and upper bound of the fit's variables.

    The start is each coefficient's current value (default its prior, else its lower bound),
    clipped to its bounds.
    """

    def current(name: str, default: float) -> float:
        if name in fields and name != "model_params":
            return float(fields[name])
        return float(fields["model_params"].get(name, default))

    x0, lo, hi = [], [], []
    for c in free:
        v = min(max(current(c.name, c.prior if c.prior is not None else c.lower), c.lower), c.upper)
        x0.append(_to_x(c, v))
        lo.append(_to_x(c, c.lower))
        hi.append(_to_x(c, c.upper))
    return np.asarray(x0), np.asarray(lo), np.asarray(hi)


class _Residuals:
    """The fit's residuals at the variables ``x``.

    They are the weighted relative error of every card figure (:data:`MISSED` where the run does
    not reach it), then one prior term per free coefficient (0 without a prior).
    """

    def __init__(
        self,
        fields: Mapping[str, Any],
        card: PilotCard,
        free: tuple[FreeCoefficient, ...],
        dt: float,
    ) -> None:
        self.fields, self.card, self.free, self.dt = fields, card, free, dt
        self.card_values = _card_values(card)
        self.weights = {
            k: (CHECK_WEIGHT if "check" in g else 1.0) for k, (g, _, _) in self.card_values.items()
        }

    def __call__(self, x: np.ndarray) -> np.ndarray:
        trial = _with(self.fields, _values(self.free, x))
        try:
            sim = _measure(trial, self.card, self.dt)
        except ValueError:
            return np.full(len(self.card_values) + len(self.free), MISSED)
        res = [
            self.weights[k] * (sim[k] / v - 1.0 if math.isfinite(sim[k]) else MISSED)
            for k, (_, v, _) in self.card_values.items()
        ]
        for c, xi in zip(self.free, x, strict=True):
            if c.prior is not None:
                res.append(PRIOR_WEIGHT * (_from_x(c, float(xi)) - c.prior) / c.prior_scale)
            else:
                res.append(0.0)
        return np.asarray(res)


def _rounded(
    free: Sequence[FreeCoefficient], values: Mapping[str, float], digits: int
) -> dict[str, float]:
    """The fitted values to ``digits`` significant digits; one on its bound is the bound."""
    coef = {}
    for c, (k, v) in zip(free, values.items(), strict=True):
        for bound in (c.lower, c.upper):  # a coefficient on its bound is written as the bound
            if abs(v - bound) <= 1e-8 * max(1.0, abs(bound)):
                v = bound
        coef[k] = _significant(v, digits)
    return coef
