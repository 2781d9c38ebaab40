"""Lidar (thesis 5.2): ``n_beams`` rays all round each ship, reading the first land or hull.

Beam ``k`` of a ship leaves its reference point (the pivot point) at bearing
``psi + 2 pi k / n_beams`` (beam 0 dead ahead, then clockwise) and reads the exact distance [m]
to the first land boundary (the world's compiled ray cast) or other hull of its scenario, NaN
beyond ``range_m``; seeded Gaussian noise of ``noise_m`` is added when set.

Examples:
    >>> import shiplab
    >>> from shiplab.sensors import lidar
    >>> sc = (shiplab.ScenarioBuilder("isle")
    ...       .ship("a", preset="lifeboat", position=(0, 0), sensors={"lidar": {"n_beams": 4}})
    ...       .land([(100, -50), (100, 50), (200, 50), (200, -50)]).build())
    >>> lidar(shiplab.make_state(sc)).distance[0].round(6).tolist()
    [100.0, nan, nan, nan]
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from shiplab.core.state import SimState
from shiplab.sensors.common import STREAM_LIDAR, batch_world, hulls, rng_for, specs_of
from shiplab.world import land_kernels

__all__ = ["LidarReading", "lidar"]


@dataclass(frozen=True, eq=False)
class LidarReading:
    """Lidar readings of every ship (NaN rows for ships without a lidar).

    Attributes:
        distance: ``(n_ships, max_beams)`` distance per beam [m], NaN: nothing within range
            (or no such beam).
        bearing: ``(n_ships, max_beams)`` beam bearing relative to the bow [rad], clockwise.
        what: ``(n_ships, max_beams)`` object hit: ``-1`` land, ``j >= 0`` ship j, ``-2`` nothing.
    """

    distance: np.ndarray
    bearing: np.ndarray
    what: np.ndarray

    @property
    def min_distance(self) -> np.ndarray:
        """``(n_ships,)`` shortest reading [m] (NaN: nothing seen)."""
        d = self.distance
        out = np.full(d.shape[0], np.nan)
        ok = np.any(np.isfinite(d), axis=1)
        out[ok] = np.nanmin(d[ok], axis=1)
        return out


def lidar(state: SimState, rng: np.random.Generator | None = None) -> LidarReading:
    """The lidar readings of every ship with a lidar in ``state``.

    Every beam of every lidar is cast in two compiled calls: one per world against its land,
    one against the other hulls of each ship's scenario.

    Args:
        state: the state.
        rng: generator of the noise; default one derived from the scenario seed and step.
    """
    env = batch_world(state)
    specs = specs_of(env, state.n_ships)
    n = state.n_ships
    on = np.array([i for i in range(n) if specs[i].lidar.enabled], dtype=np.int64)
    beams = np.array([specs[i].lidar.n_beams for i in on], dtype=np.int64)
    width = int(beams.max()) if on.size else 1
    dist = np.full((n, width), np.nan)
    rel = np.full((n, width), np.nan)
    what = np.full((n, width), -2, dtype=np.int64)
    if not on.size:
        return LidarReading(dist, rel, what)
    scen = state.params.scenario
    x, y, psi = state.x[on], state.y[on], state.psi[on]
    rng_m = np.array([specs[i].lidar.range_m for i in on])
    col = np.arange(width)
    valid = col[None, :] < beams[:, None]  # beam k of a lidar with fewer beams does not exist
    bearing = np.where(valid, 2.0 * np.pi * col[None, :] / beams[:, None], np.nan)
    ang = np.ascontiguousarray(psi[:, None] + np.where(valid, bearing, 0.0))
    # other hulls of the same scenario, then the land of each world
    best, hit = land_kernels.ray_hull_cast(
        x, y, ang, rng_m, on, scen[on].astype(np.int64), np.ascontiguousarray(hulls(state)),
        scen.astype(np.int64),
    )  # fmt: skip
    for k_scen in np.unique(scen[on]):
        w = env.world_of(int(k_scen))
        if w is None or w.empty:
            continue
        rows = np.nonzero(scen[on] == k_scen)[0]
        land_d = w.ray_distance(x[rows], y[rows], ang[rows], rng_m[rows])
        closer = land_d < best[rows]  # NaN (nothing) compares False
        best[rows] = np.where(closer, land_d, best[rows])
        hit[rows] = np.where(closer, -1, hit[rows])
    seen = valid & np.isfinite(best) & (best <= rng_m[:, None])
    reading = np.where(seen, best, np.nan)
    for r, i in enumerate(on):
        spec = specs[i].lidar
        if spec.noise_m > 0:
            k = spec.n_beams
            g = rng_for(state, STREAM_LIDAR * 1_000_003 + int(i), rng)
            reading[r, :k] = np.clip(
                reading[r, :k] + spec.noise_m * g.standard_normal(k), 0.0, spec.range_m
            )
    dist[on] = reading
    rel[on] = bearing
    what[on] = np.where(np.isfinite(reading), hit, -2)
    return LidarReading(dist, rel, what)
