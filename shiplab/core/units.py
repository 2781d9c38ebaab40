"""Unit conversions at the edges (SI inside: metres, seconds, radians, kilograms, rev/s).

Examples:
    >>> round(knots_to_ms(15.6), 3)
    8.025
    >>> CABLE_M
    185.2
"""

from __future__ import annotations

import numpy as np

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


def wrap_deg(deg: np.ndarray | float) -> np.ndarray | float:
    """Angle in degrees wrapped to [0, 360)."""
    return np.mod(deg, 360.0)


def heading_deg(psi: np.ndarray | float) -> np.ndarray | float:
    """Heading [rad] to compass degrees in [0, 360)."""
    return np.mod(np.degrees(psi), 360.0)


__all__ = [
    "CABLE_M",
    "KNOT",
    "TONNE",
    "heading_deg",
    "knots_to_ms",
    "ms_to_knots",
    "rpm_to_rps",
    "wrap_deg",
]
