"""Camera (thesis 5.2): the objects inside a cone ahead of each ship, with occlusion by land.

The cone opens ``half_angle_deg`` either side of the heading from the ship's reference point out to
``range_m``.  A ship is seen when its reference point or a hull corner lies in the cone with a clear
line of sight (no land boundary between).  Land is seen along a fan of rays across the cone, one
every ``RAY_SPACING_DEG``: a land piece is seen where a ray meets it first, so land hides the land
behind it too (a piece narrower than the fan's spacing at its distance may be missed).

Examples:
    >>> import shiplab
    >>> from shiplab.sensors import camera
    >>> sc = (shiplab.ScenarioBuilder("look")
    ...       .ship("a", preset="lifeboat", position=(0, 0), sensors={"camera": True})
    ...       .ship("b", preset="lifeboat", position=(500, 20))
    ...       .land([(1000, -50), (1000, 50), (1100, 50), (1100, -50)]).build())
    >>> [o.name for o in camera(shiplab.make_state(sc))[0]]
    ['b', 'land obstacle #1']
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from shiplab.core.angles import wrap_pi
from shiplab.core.state import SimState
from shiplab.sensors._common import environment, hulls, specs_of

__all__ = ["CameraObject", "camera"]

RAY_SPACING_DEG = 0.5  # angle between the rays of the land fan [deg]


class CameraObject(NamedTuple):
    """One object in a camera's view.

    Attributes:
        name: ship id or land name.
        kind: ``"ship"`` or ``"land"``.
        distance: distance from the camera [m] (to the nearest visible point).
        bearing_deg: bearing relative to the bow [deg], in (-180, 180], positive to starboard.
    """

    name: str
    kind: str
    distance: float
    bearing_deg: float


def camera(state: SimState) -> tuple[tuple[CameraObject, ...], ...]:
    """For every ship, the objects its camera sees, nearest first.

    Empty for ships without a camera.
    """
    env = environment(state)
    specs = specs_of(env, state.n_ships)
    n = state.n_ships
    out: list[tuple[CameraObject, ...]] = [() for _ in range(n)]
    on = [i for i in range(n) if specs[i].camera.enabled]
    if not on:
        return tuple(out)
    corners = hulls(state)
    pts = np.concatenate([np.stack([state.x, state.y], axis=-1)[:, None], corners], axis=1)
    scen = state.params.scenario
    ids = state.params.ids
    for i in on:
        spec = specs[i].camera
        half = np.radians(spec.half_angle_deg)
        x, y, psi = state.x[i], state.y[i], state.psi[i]
        world = env.world_of(int(scen[i]))
        seen: list[CameraObject] = []
        others = np.nonzero((scen == scen[i]) & (np.arange(n) != i))[0]
        if others.size:
            p = pts[others]  # (m, 5, 2)
            dx = p[..., 0] - x
            dy = p[..., 1] - y
            dist = np.hypot(dx, dy)
            rel = wrap_pi(np.arctan2(dy, dx) - psi)
            inside = (dist <= spec.range_m) & (np.abs(rel) <= half)
            if world is not None and not world.empty and inside.any():
                mi, ki = np.nonzero(inside)
                ray = world.ray_distance(
                    np.full(mi.size, x), np.full(mi.size, y),
                    np.arctan2(dy[mi, ki], dx[mi, ki])[:, None], dist[mi, ki],
                )[:, 0]  # fmt: skip
                blocked = np.isfinite(ray) & (ray < dist[mi, ki] - 1e-6)
                inside[mi[blocked], ki[blocked]] = False
            for m, j in enumerate(others):
                if inside[m].any():
                    k = int(np.argmin(np.where(inside[m], dist[m], np.inf)))
                    seen.append(
                        CameraObject(
                            ids[j], "ship", float(dist[m, k]), float(np.degrees(rel[m, k]))
                        )
                    )
        if world is not None and not world.empty:
            k = max(2, int(np.ceil(2.0 * spec.half_angle_deg / RAY_SPACING_DEG)) + 1)
            rel_fan = np.linspace(-half, half, k)
            d_fan, owner = world.ray_hits(
                np.array([x]), np.array([y]), (psi + rel_fan)[None, :], spec.range_m
            )
            d_fan, owner = d_fan[0], owner[0]
            for j in np.unique(owner[owner >= 0]):
                rays = np.nonzero(owner == j)[0]
                r = rays[np.argmin(d_fan[rays])]
                seen.append(
                    CameraObject(
                        world.names[j], "land", float(d_fan[r]), float(np.degrees(rel_fan[r]))
                    )
                )
        out[i] = tuple(sorted(seen, key=lambda o: o.distance))
    return tuple(out)
