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

from shiplab.sensors._common import (
    STREAM_LIDAR,
    environment,
    hulls,
    ray_hulls,
    rng_for,
)
from shiplab.state import SimState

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

    Args:
        state: the state.
        rng: generator of the noise; default one derived from the scenario seed and step.
    """
    env = environment(state)
    specs = env.sensors
    n = state.n_ships
    on = [i for i in range(n) if specs[i].lidar.enabled]
    width = max([specs[i].lidar.n_beams for i in on] + [1])
    dist = np.full((n, width), np.nan)
    rel = np.full((n, width), np.nan)
    what = np.full((n, width), -2, dtype=np.int64)
    if not on:
        return LidarReading(dist, rel, what)
    corners = hulls(state)
    scen = state.params.scenario
    x, y, psi = state.x, state.y, state.psi
    # land: every ray of every lidar of one world in one compiled call
    land_d = np.full((n, width), np.nan)
    for k_scen in np.unique(scen[on]):
        w = env.world_of(int(k_scen))
        if w is None or w.empty:
            continue
        rows = [i for i in on if scen[i] == k_scen]
        ang = np.full((len(rows), width), 0.0)
        rng_m = np.array([specs[i].lidar.range_m for i in rows])
        for r, i in enumerate(rows):
            kb = specs[i].lidar.n_beams
            ang[r, :] = psi[i] + 2.0 * np.pi * np.arange(width) / kb
        land_d[rows] = w.ray_distance(x[rows], y[rows], ang, rng_m)
    for i in on:
        spec = specs[i].lidar
        k = spec.n_beams
        b = 2.0 * np.pi * np.arange(k) / k
        ang = psi[i] + b
        rel[i, :k] = b
        others = np.nonzero((scen == scen[i]) & (np.arange(n) != i))[0]
        best = np.full(k, np.inf)
        hit = np.full(k, -2, dtype=np.int64)
        if others.size:
            dj, which = ray_hulls(
                np.full(k, x[i]), np.full(k, y[i]), ang, corners[others], spec.range_m
            )
            found = np.isfinite(dj)
            best[found] = dj[found]
            hit[found] = others[which[found]]
        dl = land_d[i, :k]
        closer = np.isfinite(dl) & (dl < best)
        best[closer] = dl[closer]
        hit[closer] = -1
        reading = np.where(np.isfinite(best) & (best <= spec.range_m), best, np.nan)
        if spec.noise_m > 0:
            g = rng_for(state, STREAM_LIDAR * 1_000_003 + i, rng)
            reading = np.clip(reading + spec.noise_m * g.standard_normal(k), 0.0, spec.range_m)
        dist[i, :k] = reading
        what[i, :k] = np.where(np.isfinite(reading), hit, -2)
    return LidarReading(dist, rel, what)
