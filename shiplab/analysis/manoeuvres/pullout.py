"""The pull-out test: does the yaw rate die out when the rudder returns amidships?"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np
import pandas as pd

from shiplab.analysis.manoeuvres.common import (
    SIDES,
    ShipLike,
    SteadyDriver,
    frozen,
    side_sign,
    trial_spec,
)
from shiplab.core.controls import Controls
from shiplab.scenario.schema import ShipSpec

__all__ = ["PULL_OUT_STABLE", "PullOutResult", "pull_out"]

PULL_OUT_STABLE = 0.05  # residual / steady yaw rate below which the yaw rate has died out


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
            for s in SIDES
        )

    def table(self) -> pd.DataFrame:
        """Steady and residual yaw rate [deg/s] per side."""
        return pd.DataFrame(
            {
                "steady_rate_deg_s": [self.steady_rate_deg_s[s] for s in SIDES],
                "residual_rate_deg_s": [self.residual_rate_deg_s[s] for s in SIDES],
            },
            index=pd.Index(SIDES, name="side"),
        )

    def styled(self) -> Any:
        """:meth:`table` as a pandas Styler: headers in words, two decimals (notebooks)."""
        from shiplab.analysis.manoeuvres.tables import style_steps

        return style_steps(self.table())

    def plot(self, ax: Any = None) -> Any:
        """Yaw rate after the pull-out, both sides (towards the turn); returns the axes."""
        from shiplab.core.registry import figure_of

        return figure_of(self)(self, ax)  # shiplab.plots.manoeuvres.draw_pull_out


@dataclass(frozen=True)
class _Side:
    """One side's pull-out: steady and residual yaw rate, and the yaw rate against time.

    Yaw rates are in [deg/s], towards the turn; time [s] runs from the midships order.
    """

    steady: float
    residual: float
    t: np.ndarray
    rate: np.ndarray


def _pull_out_side(
    spec: ShipSpec, dt: float, rudder_deg: float, side: str, environment: Any = None
) -> _Side:
    """A steady turn at ``rudder_deg`` to ``side``, then the rudder amidships until steady."""
    sign = side_sign(side)
    drv = SteadyDriver(spec, dt, environment)
    drv.hold(Controls(rudder=sign * math.radians(abs(rudder_deg))))
    steady = sign * math.degrees(drv.r[-1])
    k0 = len(drv.t) - 1
    drv.hold(Controls(rudder=0.0))
    residual = sign * math.degrees(drv.r[-1])
    t, rate = frozen(np.asarray(drv.t[k0:]) - drv.t[k0], sign * np.degrees(np.asarray(drv.r[k0:])))
    return _Side(steady=steady, residual=residual, t=t, rate=rate)


def pull_out(
    ship: ShipLike,
    rudder_deg: float = 20.0,
    speed_kn: float | None = None,
    dt: float = 1.0,
    environment: Mapping[str, Any] | None = None,
) -> PullOutResult:
    """Pull-out test: a steady turn at ``rudder_deg`` to each side, then rudder midships.

    ``environment``: current, wind, waves, depth as a file's ``environment:`` root; None: calm.

    Each side's turn is held until its yaw rate is steady (as in :func:`spiral`); the rudder is
    then ordered amidships and the run goes on until the yaw rate is steady again.

    Examples:
        >>> from shiplab.analysis.manoeuvres import pull_out
        >>> p = pull_out("lifeboat")
        >>> p.stable, bool(p.steady_rate_deg_s["port"] > 0)
        (True, True)
    """
    spec = trial_spec(ship, speed_kn)
    sides = {side: _pull_out_side(spec, dt, rudder_deg, side, environment) for side in SIDES}
    return PullOutResult(
        rudder_deg=abs(float(rudder_deg)),
        approach_speed_kn=float(spec.speed_kn),
        dt=float(dt),
        steady_rate_deg_s={s: r.steady for s, r in sides.items()},
        residual_rate_deg_s={s: r.residual for s, r in sides.items()},
        t={s: r.t for s, r in sides.items()},
        yaw_rate_deg_s={s: r.rate for s, r in sides.items()},
    )
