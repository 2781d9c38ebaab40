"""The limits of the IMO Standards for Ship Manoeuvrability (MSC.137(76) para 5.3).

:mod:`~shiplab.analysis.manoeuvres.imo` checks trials against them; the trial figures draw them.
"""

from __future__ import annotations

__all__ = [
    "IMO_ADVANCE_L",
    "IMO_INITIAL_TURNING_L",
    "IMO_TACTICAL_L",
    "IMO_TRACK_REACH_L",
    "IMO_ZIGZAG20_FIRST_DEG",
    "imo_overshoot_limits",
]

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
