"""The sea a timeline's views draw: the current and the wind of its scenario, as plain data.

:func:`environment_payload` reads the compiled environment (:mod:`shiplab.physics.sea`)
of a run's :class:`~shiplab.core.state.ShipParams` (:func:`timeline_params`) into JSON-able
vectors: the notebook player's canvas (:mod:`shiplab.widgets.canvas`) and the viser viewer
(:mod:`shiplab.viewer.scene`) both draw from it, so they show the same current and wind.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from shiplab.core.layout import C
from shiplab.core.units import KNOT
from shiplab.physics.sea import E, current_field

__all__ = ["CURRENT_ARROWS", "environment_payload", "timeline_params"]

CURRENT_ARROWS = 10
"""Arrows along each side of a current grid's drawn field (at most; fewer grid points, fewer)."""


def timeline_params(timeline: Any) -> Any:
    """The compiled :class:`~shiplab.core.state.ShipParams` of a timeline, or None.

    From its first state, or (records replays keep none) compiled from its scenarios.
    """
    try:
        return timeline.state(0).params
    except ValueError:
        pass
    if not timeline.scenarios:
        return None
    from shiplab.scenario.compile import make_state

    return make_state(list(timeline.scenarios)).params


def _compass_deg(north: float, east: float) -> float:
    """Direction [deg] in [0, 360) clockwise from north of the vector ``(north, east)``."""
    return round(math.degrees(math.atan2(east, north)) % 360.0, 6) % 360.0


def environment_payload(params: Any, ship: int = 0) -> dict[str, Any]:
    """The current and the wind of ship ``ship``'s scenario, as the views draw them.

    Args:
        params: the compiled :class:`~shiplab.core.state.ShipParams` (None: calm).
        ship: whose scenario's environment (each ship holds its scenario's).

    Returns:
        ``{"current": ..., "wind": ...}``, each None in calm water. The current:
        ``{"kind": "uniform", "vector": [c_N, c_E] [m/s], "speed_kn", "towards_deg"}`` (the way
        it sets), or ``{"kind": "grid", "points": [[x, y], ...] [m], "vectors": [[c_N, c_E],
        ...] [m/s], "max_kn"}``: at most :data:`CURRENT_ARROWS` by :data:`CURRENT_ARROWS`
        points over the grid, the values as the step interpolates them. The wind (its mean,
        without gusts): ``{"vector": [w_N, w_E] [m/s] (the way it blows), "speed_kn",
        "from_deg"}`` (where it blows FROM, as reported).
    """
    out: dict[str, Any] = {"current": None, "wind": None}
    if params is None or params.env.shape[0] != E.COUNT or params.table[C.ENV, ship] <= 0.0:
        return out
    et, grid = params.env, params.env_grid
    off = int(et[E.CUR_GRID, ship])
    if off >= 0:
        nx, ny = int(grid[off]), int(grid[off + 1])
        x0, dx, y0, dy = (float(v) for v in grid[off + 2 : off + 6])
        xs = np.linspace(x0, x0 + dx * (nx - 1), min(nx, CURRENT_ARROWS))
        ys = np.linspace(y0, y0 + dy * (ny - 1), min(ny, CURRENT_ARROWS))
        gx, gy = (a.ravel() for a in np.meshgrid(xs, ys, indexing="ij"))
        n = params.table.shape[1]
        px, py = np.zeros((len(gx), n)), np.zeros((len(gx), n))
        px[:, ship], py[:, ship] = gx, gy
        field = current_field(params.table, et, grid, px, py)
        assert field is not None  # the ship has an environment
        vec = np.column_stack([field[0][:, ship], field[1][:, ship]])
        out["current"] = {
            "kind": "grid",
            "points": np.column_stack([gx, gy]).round(2).tolist(),
            "vectors": vec.round(4).tolist(),
            "max_kn": round(float(np.hypot(vec[:, 0], vec[:, 1]).max()) / KNOT, 3),
        }
    else:
        cn: float = float(et[E.CUR_N, ship])
        ce: float = float(et[E.CUR_E, ship])
        if cn or ce:
            out["current"] = {
                "kind": "uniform",
                "vector": [cn, ce],
                "speed_kn": round(math.hypot(cn, ce) / KNOT, 3),
                "towards_deg": _compass_deg(cn, ce),
            }
    wn, we = float(et[E.WIND_N, ship]), float(et[E.WIND_E, ship])
    if wn or we:
        out["wind"] = {
            "vector": [wn, we],
            "speed_kn": round(math.hypot(wn, we) / KNOT, 3),
            "from_deg": _compass_deg(-wn, -we),
        }
    return out
