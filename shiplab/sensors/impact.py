"""Impact sensor (thesis 4.3): which ships have collided, and with what.

Examples:
    >>> import shiplab
    >>> from shiplab.sensors import contacts, impact
    >>> sc = (shiplab.ScenarioBuilder("bump")
    ...       .ship("a", preset="lifeboat", position=(0, 0))
    ...       .land([(3, -50), (3, 50), (100, 50), (100, -50)]).build())
    >>> s = shiplab.step(shiplab.make_state(sc))
    >>> impact(s).tolist(), contacts(s)
    ([True], (('land obstacle #1',),))
"""

from __future__ import annotations

import numpy as np
import shapely

from shiplab.core.layout import C
from shiplab.core.state import ShipStatus, SimState
from shiplab.sensors.common import batch_world, hulls, sensor_specs

__all__ = ["contacts", "impact"]

TOUCH_M = 1e-6  # slack of the touch test [m] (rounding of the hull corners)


def impact(state: SimState) -> np.ndarray:
    """``(n_ships,)`` bool: the ship's impact sensor has fired (it has collided).

    False for ships whose impact sensor is off.
    """
    on = np.array([s.impact.enabled for s in sensor_specs(state)], dtype=bool)
    return (state.status == ShipStatus.COLLIDED) & on


def contacts(state: SimState, slack: float | None = None) -> tuple[tuple[str, ...], ...]:
    """For every ship, the land pieces and ships near enough to its hull to collide.

    They are the names of the land pieces and the ship ids within its scenario's collision
    distance (plus ``slack`` [m], default a micrometre) of its hull.
    """
    env = batch_world(state)
    n = state.n_ships
    corners = hulls(state)
    polys = shapely.polygons(corners)
    scen = state.params.scenario
    reach = state.params.table[C.COLLISION_DISTANCE] + (TOUCH_M if slack is None else slack)
    out: list[tuple[str, ...]] = []
    for i in range(n):
        names: list[str] = []
        w = env.world_of(int(scen[i]))
        if w is not None and w.n_land:
            hits = w.tree.query(polys[i], predicate="dwithin", distance=reach[i])
            names += [w.names[j] for j in sorted(hits)]
        others = np.nonzero((scen == scen[i]) & (np.arange(n) != i))[0]
        if others.size:
            d = shapely.distance(polys[i], polys[others])
            names += [state.params.ids[j] for j in others[d <= reach[i]]]
        out.append(tuple(names))
    return tuple(out)
