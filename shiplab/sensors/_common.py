"""What the sensors share: the environment of a state, random streams, hull geometry, rays."""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from shiplab._layout import C
from shiplab.geometry import hull_corners
from shiplab.scenario.schema import SensorsSpec
from shiplab.state import SimState
from shiplab.world.environment import Environment

__all__ = ["environment", "hulls", "ray_hulls", "rng_for", "same_scenario", "sensor_specs"]

STREAM_AIS = 1
STREAM_LIDAR = 2


def environment(state: SimState) -> Environment:
    """The state's :class:`Environment` (a default one for states built without it)."""
    env = state.params.world
    if isinstance(env, Environment):
        return env
    from shiplab.world.world import World

    return Environment.single(env if isinstance(env, World) else None, state.n_ships)


def sensor_specs(state: SimState) -> tuple[SensorsSpec, ...]:
    """The sensor settings of every ship of ``state``."""
    return environment(state).sensors


def rng_for(state: SimState, stream: int, rng: np.random.Generator | None) -> np.random.Generator:
    """``rng``, or the generator of ``stream`` at this step: ``default_rng((seeds..., step, stream))``,
    so the same state always reads the same noise."""
    if rng is not None:
        return rng
    seeds = environment(state).seeds
    return np.random.default_rng([*(abs(int(s)) for s in seeds), state.step_index, stream])


def hulls(state: SimState) -> np.ndarray:
    """``(n_ships, 4, 2)`` hull corners [m]."""
    tb = state.params.table
    return hull_corners(state.x, state.y, state.psi, tb[C.LENGTH], tb[C.WIDTH], tb[C.BOW])


def same_scenario(state: SimState) -> np.ndarray:
    """``(n, n)`` bool: ships ``i`` and ``j != i`` share a scenario."""
    sc = state.params.scenario
    m = sc[:, None] == sc[None, :]
    np.fill_diagonal(m, False)
    return m


def ray_hulls(
    ox: np.ndarray, oy: np.ndarray, angle: np.ndarray, corners: np.ndarray, max_range: float
) -> tuple[np.ndarray, np.ndarray]:
    """``(n_rays,)`` distance [m] along each ray to the first hull edge of ``corners``
    ``(m, 4, 2)`` (NaN: none within ``max_range``) and ``(n_rays,)`` the hull met (-1: none);
    rays start at ``(ox, oy)`` [m], bearing ``angle`` [rad] clockwise from north.  Vectorised
    over rays and edges."""
    n = np.size(angle)
    if corners.shape[0] == 0 or n == 0:
        return np.full(n, np.nan), np.full(n, -1, dtype=np.int64)
    a = corners.reshape(-1, 4, 2)
    p0 = a.reshape(-1, 2)
    p1 = np.roll(a, -1, axis=1).reshape(-1, 2)
    dx = np.cos(angle).reshape(-1, 1)
    dy = np.sin(angle).reshape(-1, 1)
    ex = (p1[:, 0] - p0[:, 0])[None]
    ey = (p1[:, 1] - p0[:, 1])[None]
    qx = p0[:, 0][None] - np.reshape(ox, (-1, 1))
    qy = p0[:, 1][None] - np.reshape(oy, (-1, 1))
    den = dx * ey - dy * ex
    with np.errstate(divide="ignore", invalid="ignore"):
        t = (qx * ey - qy * ex) / den
        u = (qx * dy - qy * dx) / den
    ok = (np.abs(den) > 1e-12) & (t >= 0) & (t <= max_range) & (u >= 0) & (u <= 1)
    tt = np.where(ok, t, np.inf)
    edge = np.argmin(tt, axis=1)
    dist = tt[np.arange(n), edge]
    found = np.isfinite(dist)
    return np.where(found, dist, np.nan), np.where(found, edge // 4, -1)


def wrap_deg(a: Any) -> Any:
    """Angles [deg] wrapped to [0, 360)."""
    return np.mod(a, 360.0)


TWO_PI = 2.0 * math.pi
