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

from typing import TYPE_CHECKING, NamedTuple

import numpy as np

from shiplab.core.angles import wrap_pi
from shiplab.core.state import SimState
from shiplab.sensors.common import batch_world, hulls, specs_of

if TYPE_CHECKING:
    from shiplab.sim.batch_world import BatchWorld
    from shiplab.world.world import World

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

    Empty for ships without a camera.  Vectorised over every camera and every other ship of its
    scenario at once (no loop over ships): the cone test on all pairs, one compiled ray cast per
    world for the lines of sight and one for the land fans of all its cameras.
    """
    env = batch_world(state)
    specs = specs_of(env, state.n_ships)
    n = state.n_ships
    out: list[tuple[CameraObject, ...]] = [() for _ in range(n)]
    on = np.array([i for i in range(n) if specs[i].camera.enabled], dtype=np.int64)
    if not on.size:
        return tuple(out)
    half = np.radians(np.array([specs[i].camera.half_angle_deg for i in on]))
    reach = np.array([specs[i].camera.range_m for i in on])
    seen: list[list[CameraObject]] = [[] for _ in range(on.size)]
    _ships_seen(state, env, on, half, reach, seen)
    _land_seen(state, env, on, half, reach, [specs[i].camera.half_angle_deg for i in on], seen)
    for r, i in enumerate(on):
        out[i] = tuple(sorted(seen[r], key=lambda o: o.distance))
    return tuple(out)


def _worlds(env: BatchWorld, scen: np.ndarray, on: np.ndarray) -> list[tuple[World, np.ndarray]]:
    """Each world with land and the rows of ``on`` (cameras) that sail in it."""
    groups: dict[int, tuple[World, list[int]]] = {}
    for r, i in enumerate(on):
        w = env.world_of(int(scen[i]))
        if w is not None and not w.empty:
            groups.setdefault(id(w), (w, []))[1].append(r)
    return [(w, np.array(rows, dtype=np.int64)) for w, rows in groups.values()]


def _ships_seen(
    state: SimState,
    env: BatchWorld,
    on: np.ndarray,
    half: np.ndarray,
    reach: np.ndarray,
    seen: list[list[CameraObject]],
) -> None:
    """The other ships each camera ``on[r]`` sees (appended to ``seen[r]``, in ship order)."""
    n = state.n_ships
    scen = state.params.scenario
    corners = hulls(state)
    pts = np.concatenate([np.stack([state.x, state.y], axis=-1)[:, None], corners], axis=1)
    pair = (scen[on][:, None] == scen[None, :]) & (on[:, None] != np.arange(n)[None, :])
    rr, jj = np.nonzero(pair)  # camera row, other ship: by camera, then ship order
    if not rr.size:
        return
    cam = on[rr]
    p = pts[jj]  # (n_pairs, 5, 2)
    dx = p[..., 0] - state.x[cam][:, None]
    dy = p[..., 1] - state.y[cam][:, None]
    dist = np.hypot(dx, dy)
    rel = wrap_pi(np.arctan2(dy, dx) - state.psi[cam][:, None])
    inside = (dist <= reach[rr][:, None]) & (np.abs(rel) <= half[rr][:, None])
    for w, rows in _worlds(env, scen, on):
        mi, ki = np.nonzero(inside & np.isin(rr, rows)[:, None])
        if not mi.size:
            continue
        c = cam[mi]
        ray = w.ray_distance(
            state.x[c], state.y[c], np.arctan2(dy[mi, ki], dx[mi, ki])[:, None], dist[mi, ki]
        )[:, 0]
        blocked = np.isfinite(ray) & (ray < dist[mi, ki] - 1e-6)
        inside[mi[blocked], ki[blocked]] = False
    any_in = inside.any(axis=1)
    k = np.argmin(np.where(inside, dist, np.inf), axis=1)
    m = np.nonzero(any_in)[0]
    ids = state.params.ids
    d_seen = dist[m, k[m]].tolist()
    b_seen = np.degrees(rel[m, k[m]]).tolist()
    for q, mq in enumerate(m.tolist()):
        seen[rr[mq]].append(CameraObject(ids[jj[mq]], "ship", d_seen[q], b_seen[q]))


def _land_seen(
    state: SimState,
    env: BatchWorld,
    on: np.ndarray,
    half: np.ndarray,
    reach: np.ndarray,
    half_deg: list[float],
    seen: list[list[CameraObject]],
) -> None:
    """The land pieces each camera ``on[r]`` sees along its fan (appended to ``seen[r]``)."""
    scen = state.params.scenario
    for w, rows in _worlds(env, scen, on):
        # cameras of the same opening share one fan of rays
        widths = np.array([max(2, int(np.ceil(2.0 * half_deg[r] / RAY_SPACING_DEG)) + 1)
                           for r in rows])  # fmt: skip
        for width in np.unique(widths):
            sub = rows[widths == width]
            fans = np.stack([np.linspace(-h, h, int(width)) for h in half[sub]])
            c = on[sub]
            d_fan, owner = w.ray_hits(
                state.x[c], state.y[c], state.psi[c][:, None] + fans, reach[sub]
            )
            q, ray = np.nonzero(owner >= 0)
            if not q.size:
                continue
            # per (camera, land piece) the nearest ray, the first one of equal distance
            order = np.lexsort((ray, d_fan[q, ray], owner[q, ray], q))
            q, ray = q[order], ray[order]
            first = np.ones(q.size, dtype=bool)
            first[1:] = (q[1:] != q[:-1]) | (owner[q[1:], ray[1:]] != owner[q[:-1], ray[:-1]])
            q, ray = q[first], ray[first]
            dist = d_fan[q, ray].tolist()
            bearing = np.degrees(fans[q, ray]).tolist()
            for e, (qq, rr_) in enumerate(zip(q.tolist(), ray.tolist(), strict=True)):
                piece = w.names[owner[qq, rr_]]
                seen[sub[qq]].append(CameraObject(piece, "land", dist[e], bearing[e]))
