"""Unit conversions at the edges (SI inside: metres, seconds, radians, kilograms, rev/s).

Examples:
    >>> round(knots_to_ms(15.6), 3)
    8.025
    >>> CABLE_M
    185.2
"""

from __future__ import annotations

KNOT = 1852.0 / 3600.0  # m/s per knot
CABLE_M = 185.2  # one cable (a tenth of a nautical mile) [m]
TONNE = 1000.0  # kg per tonne


def knots_to_ms(kn: float) -> float:
    """Knots to metres per second."""
    return kn * KNOT


def ms_to_knots(ms: float) -> float:
    """Metres per second to knots."""
    return ms / KNOT


def rpm_to_rps(rpm: float) -> float:
    """Revolutions per minute to revolutions per second."""
    return rpm / 60.0


__all__ = [
    "CABLE_M",
    "KNOT",
    "TONNE",
    "knots_to_ms",
    "ms_to_knots",
    "rpm_to_rps",
]
