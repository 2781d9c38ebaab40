"""AIS (thesis 5.2): the position, heading and speed of the other ships, as they report them.

Each ship with AIS on receives every other ship of its scenario within ``range_m`` (unlimited by
default).  Reports carry seeded Gaussian noise (``noise_position_m``, ``noise_heading_deg``,
``noise_speed_kn``) from a generator derived from the state (same state, same reading).  With a
report interval the reading is fresh only at report instants (``fresh``); the records hold the
last report in between.

Examples:
    >>> import shiplab
    >>> from shiplab.sensors import ais
    >>> sc = (shiplab.ScenarioBuilder("two")
    ...       .ship("a", preset="lifeboat", position=(0, 0))
    ...       .ship("b", preset="lifeboat", position=(300, 400), heading_deg=90).build())
    >>> r = ais(shiplab.make_state(sc))
    >>> r.targets(0), round(float(r.distance[0, 1]), 6), round(float(r.heading_deg[0, 1]), 6)
    (['b'], 500.0, 90.0)
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from shiplab.core.angles import heading_deg, wrap_deg
from shiplab.core.state import SimState
from shiplab.core.units import KNOT
from shiplab.sensors.common import STREAM_AIS, rng_for, same_scenario, sensor_specs

__all__ = ["AisReading", "ais"]


@dataclass(frozen=True, eq=False)
class AisReading:
    """AIS reports received by every ship (row: receiver, column: sender).

    Attributes:
        ids: ship ids (columns).
        visible: ``(n, n)`` bool, ship i receives ship j.
        x, y: ``(n, n)`` reported position of j [m] (NaN where not received).
        heading_deg: ``(n, n)`` reported heading of j [deg], clockwise from north.
        speed_kn: ``(n, n)`` reported speed over ground of j [kn].
        distance: ``(n, n)`` distance from i to the reported position of j [m].
        bearing_deg: ``(n, n)`` true bearing from i to the reported position of j [deg].
        fresh: ``(n,)`` bool, the reading is a new report (always, without an interval).
    """

    ids: tuple[str, ...]
    visible: np.ndarray
    x: np.ndarray
    y: np.ndarray
    heading_deg: np.ndarray
    speed_kn: np.ndarray
    distance: np.ndarray
    bearing_deg: np.ndarray
    fresh: np.ndarray

    def targets(self, i: int) -> list[str]:
        """Ids of the ships that ship ``i`` receives."""
        return [self.ids[j] for j in np.nonzero(self.visible[i])[0]]


def ais(state: SimState, rng: np.random.Generator | None = None) -> AisReading:
    """What every ship's AIS receives in ``state`` (vectorised over all pairs).

    Args:
        state: the state.
        rng: generator of the noise; default one derived from the scenario seed and step.
    """
    specs = sensor_specs(state)
    n = state.n_ships
    on = np.array([s.ais.enabled for s in specs], dtype=bool)
    rng_m = np.array([s.ais.range_m if s.ais.range_m is not None else np.inf for s in specs])
    x, y, psi = state.x, state.y, state.psi
    sog = state.speed / KNOT
    cog = np.degrees(state.course)
    dx = x[None, :] - x[:, None]
    dy = y[None, :] - y[:, None]
    true_dist = np.hypot(dx, dy)
    visible = same_scenario(state) & on[:, None] & (true_dist <= rng_m[:, None])
    sig_p = np.array([s.ais.noise_position_m for s in specs])[:, None]
    sig_h = np.array([s.ais.noise_heading_deg for s in specs])[:, None]
    sig_s = np.array([s.ais.noise_speed_kn for s in specs])[:, None]
    noisy = bool(np.any(sig_p > 0) or np.any(sig_h > 0) or np.any(sig_s > 0))
    if noisy:
        g = rng_for(state, STREAM_AIS, rng)
        e = g.standard_normal((4, n, n))
    else:
        e = np.zeros((4, n, n))
    rx = np.where(visible, x[None, :] + sig_p * e[0], np.nan)
    ry = np.where(visible, y[None, :] + sig_p * e[1], np.nan)
    heading = np.where(visible, wrap_deg(np.degrees(psi)[None, :] + sig_h * e[2]), np.nan)
    speed = np.where(visible, np.maximum(sog[None, :] + sig_s * e[3], 0.0), np.nan)
    del cog
    rdx = rx - x[:, None]
    rdy = ry - y[:, None]
    interval = np.array([s.ais.interval_s for s in specs])
    dt = state.params.dt
    t = state.t
    with np.errstate(divide="ignore", invalid="ignore"):
        fresh = (interval <= 0) | (
            np.floor(t / np.where(interval > 0, interval, 1.0) + 1e-9)
            != np.floor((t - dt) / np.where(interval > 0, interval, 1.0) + 1e-9)
        )
    if state.step_index == 0:
        fresh = np.ones(n, dtype=bool)
    with np.errstate(invalid="ignore"):  # NaN: not visible (see shiplab.core.angles)
        bearing = heading_deg(np.arctan2(rdy, rdx))
    return AisReading(
        ids=state.params.ids,
        visible=visible,
        x=rx,
        y=ry,
        heading_deg=heading,
        speed_kn=speed,
        distance=np.hypot(rdx, rdy),
        bearing_deg=bearing,
        fresh=fresh & on,
    )


_ = math
