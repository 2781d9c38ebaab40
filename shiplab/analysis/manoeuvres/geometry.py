"""Figures from sampled trial tracks: level crossings, circle fits, the steady-turn window.

The trials compute their figures with these and the trial figures draw with the same ones, so a
drawn dimension line is the number in the table.
"""

from __future__ import annotations

import math

import numpy as np

__all__ = [
    "MIN_ARC_DEG",
    "STEADY_DEG",
    "circle",
    "crossing",
    "fit_circle",
    "steady_window",
    "zero_crossing",
]

STEADY_DEG = (360.0, 540.0)  # heading-change window of the steady-turn circle fit
MIN_ARC_DEG = 30.0  # a shorter arc past 360 deg gives no steady-turn fit


def crossing(level: float, series: np.ndarray, *others: np.ndarray) -> list[float]:
    """``others`` where ``series`` first reaches ``level`` from below (linear interpolation)."""
    hit = np.flatnonzero(series >= level)
    if hit.size == 0:
        return [math.nan] * len(others)
    k = int(hit[0])
    if k == 0:
        return [float(o[0]) for o in others]
    w = (level - series[k - 1]) / (series[k] - series[k - 1])
    return [float(o[k - 1] + w * (o[k] - o[k - 1])) for o in others]


def fit_circle(x: np.ndarray, y: np.ndarray) -> float:
    """Diameter of the least-squares (Kasa) circle through the points; NaN for under 3."""
    return circle(x, y)[2]


def circle(x: np.ndarray, y: np.ndarray) -> tuple[float, float, float]:
    """Centre ``(x, y)`` and diameter of the least-squares (Kasa) circle; NaN for under 3."""
    if x.size < 3:
        return math.nan, math.nan, math.nan
    xm, ym = x.mean(), y.mean()
    xc, yc = x - xm, y - ym
    a = np.column_stack([xc, yc, np.ones_like(xc)])
    b = -(xc**2 + yc**2)
    (d, e, f), *_ = np.linalg.lstsq(a, b, rcond=None)
    diameter = float(2.0 * math.sqrt(max(0.25 * (d * d + e * e) - f, 0.0)))
    return float(xm - 0.5 * d), float(ym - 0.5 * e), diameter


def steady_window(change: np.ndarray) -> np.ndarray:
    """``(k,)`` the samples of the steady-turn fit: heading change 360 to 540 deg.

    None when the arc past 360 deg is under 30 deg.
    """
    lo, hi = np.radians(STEADY_DEG)
    window = (change >= lo) & (change <= hi)
    if np.count_nonzero(window) and change[window][-1] - lo < math.radians(MIN_ARC_DEG):
        window[:] = False  # too short an arc for a meaningful fit
    return window


def zero_crossing(rudder: np.ndarray, rate: np.ndarray) -> float:
    """Rudder angle [deg] where a branch's yaw rate first changes sign (interpolated)."""
    for k in range(rate.size - 1):
        a, b = rate[k], rate[k + 1]
        if a == 0.0:
            return float(rudder[k])
        if a * b < 0.0 or b == 0.0:
            return float(rudder[k] + (rudder[k + 1] - rudder[k]) * a / (a - b))
    return math.nan
