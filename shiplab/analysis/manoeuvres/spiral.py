"""The direct (Dieudonne) spiral: steady yaw rate against rudder angle, and its hysteresis loop."""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np
import pandas as pd

from shiplab.analysis.manoeuvres.common import (
    ShipLike,
    SteadyDriver,
    frozen,
    trial_spec,
)
from shiplab.analysis.manoeuvres.geometry import zero_crossing
from shiplab.core.controls import Controls
from shiplab.core.units import KNOT

__all__ = ["SPIRAL_ANGLES_DEG", "SPIRAL_LOOP_TOL_DEG", "SpiralResult", "spiral"]

SPIRAL_LOOP_TOL_DEG = 0.1  # a narrower loop (numerical noise) counts as none
SPIRAL_ANGLES_DEG = (25.0, 20.0, 15.0, 10.0, 5.0, 2.0, 0.0, -2.0, -5.0, -10.0, -15.0, -20.0, -25.0)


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

    def styled(self) -> Any:
        """:meth:`table` as a pandas Styler: headers in words, two decimals (notebooks)."""
        from shiplab.analysis.manoeuvres.tables import style_steps

        return style_steps(self.table())

    def plot(self, ax: Any = None) -> Any:
        """Steady yaw rate against rudder angle, both branches, the loop width marked.

        Returns the matplotlib axes.
        """
        from shiplab.core.registry import figure_of

        return figure_of(self)(self, ax)  # shiplab.plots.manoeuvres.draw_spiral


def _loop_width(rudder: np.ndarray, rate: np.ndarray, branch: tuple[str, ...]) -> float:
    """Distance [deg] between the rudder angles where the down and up branch cross zero yaw rate.

    NaN without both branches.
    """
    br = np.asarray(branch)
    down = zero_crossing(rudder[br == "down"], rate[br == "down"])
    up = zero_crossing(rudder[br == "up"], rate[br == "up"])
    return abs(down - up)


def _plan(angles_deg: tuple[float, ...], both_branches: bool) -> list[tuple[float, str]]:
    """``(rudder angle [deg], branch)`` of every hold.

    The holds go down the angles, then (with ``both_branches``) back up without repeating the last.
    """
    angles = list(angles_deg)
    plan = [(a, "down") for a in angles]
    if both_branches:
        plan += [(a, "up") for a in angles[-2::-1]]
    return plan


def spiral(
    ship: ShipLike,
    angles_deg: tuple[float, ...] = SPIRAL_ANGLES_DEG,
    speed_kn: float | None = None,
    dt: float = 1.0,
    both_branches: bool = True,
    environment: Mapping[str, Any] | None = None,
) -> SpiralResult:
    """Direct (Dieudonne) spiral: the rudder stepped through ``angles_deg`` and back.

    ``environment``: current, wind, waves, depth as a file's ``environment:`` root; None: calm.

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
    spec = trial_spec(ship, speed_kn)
    drv = SteadyDriver(spec, dt, environment)
    rows = []
    for angle, name in _plan(angles_deg, both_branches):
        ok = drv.hold(Controls(rudder=math.radians(angle)))
        rows.append((angle, math.degrees(drv.r[-1]), drv.u[-1] / KNOT, ok, name))
    rud, rate, spd, steady, branch = zip(*rows, strict=True)
    rud_a, rate_a, spd_a = frozen(np.array(rud), np.array(rate), np.array(spd))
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
