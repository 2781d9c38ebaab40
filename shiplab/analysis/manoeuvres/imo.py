"""The IMO Standards for Ship Manoeuvrability (MSC.137(76) para 5.3): criteria and their check."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import pandas as pd

from shiplab.analysis.manoeuvres.common import SIDES, ShipLike, trial_environment, trial_spec
from shiplab.analysis.manoeuvres.criteria import (
    IMO_ADVANCE_L,
    IMO_INITIAL_TURNING_L,
    IMO_TACTICAL_L,
    IMO_TRACK_REACH_L,
    IMO_ZIGZAG20_FIRST_DEG,
    imo_overshoot_limits,
)
from shiplab.analysis.manoeuvres.stopping import crash_stop
from shiplab.analysis.manoeuvres.turning import turning_circle
from shiplab.analysis.manoeuvres.zigzag import zigzag
from shiplab.core.units import KNOT
from shiplab.scenario.schema import ShipSpec

__all__ = [
    "IMO_ADVANCE_L",
    "IMO_INITIAL_TURNING_L",
    "IMO_TACTICAL_L",
    "IMO_TRACK_REACH_L",
    "IMO_ZIGZAG20_FIRST_DEG",
    "check_imo",
    "imo_overshoot_limits",
]

_Row = tuple[str, str, float, float, str]  # criterion, side, measured, limit, unit


def _turning_rows(spec: ShipSpec, length: float, dt: float) -> list[_Row]:
    """5.3.1: advance and tactical diameter of the 35 deg turning circle, both sides."""
    rows: list[_Row] = []
    for side in SIDES:
        tc = turning_circle(spec, 35.0, side=side, speed_kn=spec.speed_kn, dt=dt)
        rows.append(("advance", side, tc.advance / length, IMO_ADVANCE_L, "L"))
        rows.append(("tactical_diameter", side, tc.tactical_diameter / length, IMO_TACTICAL_L, "L"))
    return rows


def _zigzag_10_rows(spec: ShipSpec, length: float, dt: float) -> list[_Row]:
    """5.3.2 and 5.3.3.1-2: initial turning distance and overshoots of the 10/10 zig-zag."""
    speed = abs(float(spec.speed_kn)) * KNOT
    first_limit, second_limit = imo_overshoot_limits(length / max(speed, 1e-9))
    rows: list[_Row] = []
    for side in SIDES:
        z = zigzag(spec, 10.0, side=side, speed_kn=spec.speed_kn, dt=dt)
        distance = z.initial_turning_distance / length
        rows.append(("initial_turning_distance", side, distance, IMO_INITIAL_TURNING_L, "L"))
        rows.append(("zigzag_10_first_overshoot", side, z.first_overshoot_deg, first_limit, "deg"))
        rows.append(
            ("zigzag_10_second_overshoot", side, z.second_overshoot_deg, second_limit, "deg")
        )
    return rows


def _zigzag_20_rows(spec: ShipSpec, dt: float) -> list[_Row]:
    """5.3.3.3: first overshoot of the 20/20 zig-zag."""
    rows: list[_Row] = []
    for side in SIDES:
        z = zigzag(spec, 20.0, side=side, speed_kn=spec.speed_kn, dt=dt)
        first = z.first_overshoot_deg
        rows.append(("zigzag_20_first_overshoot", side, first, IMO_ZIGZAG20_FIRST_DEG, "deg"))
    return rows


def _stopping_rows(spec: ShipSpec, length: float, dt: float) -> list[_Row]:
    """5.3.4: track reach of the full-astern crash stop."""
    stop = crash_stop(spec, speed_kn=spec.speed_kn, dt=dt)
    return [("track_reach", "ahead", stop.track_reach / length, IMO_TRACK_REACH_L, "L")]


def check_imo(
    ship: ShipLike,
    speed_kn: float | None = None,
    dt: float = 1.0,
    environment: Mapping[str, Any] | None = None,
) -> pd.DataFrame:
    """The IMO Standards for Ship Manoeuvrability (MSC.137(76) para 5.3), pass or fail.

    Runs the turning circle (35 deg), zig-zags 10/10 and 20/20 to both sides and the crash
    stop from the test speed (default: the ship's full-ahead speed; IMO asks for at least 90 % of
    the speed at 85 % of the maximum engine output) and compares each figure with its limit.
    Lengths are in ship lengths ``L`` (the ship's length; IMO uses the length between
    perpendiculars); ``V`` for the overshoot limits is the test speed [m/s].  The standards
    hold in calm, deep water only: an ``environment`` with current, wind, waves or a depth is
    refused (ValueError); None or a calm one is accepted.

    Returns:
        DataFrame, one row per criterion and side, with columns ``criterion``, ``side``,
        ``measured``, ``limit``, ``unit`` (``"L"`` or ``"deg"``), ``passed``.

    Examples:
        >>> from shiplab.analysis.manoeuvres import check_imo
        >>> df = check_imo("lifeboat")
        >>> sorted(set(df["criterion"]))[:2]
        ['advance', 'initial_turning_distance']
    """
    env = trial_environment(environment)
    if not env.calm or env.depth_m is not None:
        raise ValueError(
            "check_imo: the IMO Standards for Ship Manoeuvrability (MSC.137(76) para 4.2) hold "
            "for deep, unrestricted water in a calm sea, without wind or current; the "
            f"environment {dict(environment or {})!r} is not that.  Run the trials "
            "themselves (turning_circle, zigzag, crash_stop) with environment= instead"
        )
    spec = trial_spec(ship, speed_kn)
    length = float(spec.resolved["length_m"])
    rows = [
        *_turning_rows(spec, length, dt),
        *_zigzag_10_rows(spec, length, dt),
        *_zigzag_20_rows(spec, dt),
        *_stopping_rows(spec, length, dt),
    ]
    df = pd.DataFrame(rows, columns=["criterion", "side", "measured", "limit", "unit"])
    df["passed"] = df["measured"] <= df["limit"]  # NaN (not reached) fails
    return df
