"""Geometry of every ship pair: distance, true and relative bearing, aspect (thesis 1.1).

Examples:
    >>> import shiplab
    >>> from shiplab.sensors import pair_geometry
    >>> sc = (shiplab.ScenarioBuilder("p")
    ...       .ship("a", preset="lifeboat", position=(0, 0), heading_deg=90)
    ...       .ship("b", preset="lifeboat", position=(100, 0), heading_deg=180).build())
    >>> g = pair_geometry(shiplab.make_state(sc))
    >>> float(g.distance[0, 1]), float(g.bearing_deg[0, 1]), float(g.relative_bearing_deg[0, 1])
    (100.0, 0.0, 270.0)
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import shapely

from shiplab.core.angles import heading_deg
from shiplab.core.state import SimState
from shiplab.sensors.common import hulls, same_scenario

__all__ = ["PairGeometry", "pair_geometry"]


@dataclass(frozen=True, eq=False)
class PairGeometry:
    """Every pair of ships of a scenario.

    Row i is the observer, column j the other ship; NaN on the diagonal and across scenarios.

    Attributes:
        distance: ``(n, n)`` distance between reference points [m].
        hull_distance: ``(n, n)`` exact distance between the hulls [m] (0: touching).
        bearing_deg: ``(n, n)`` true bearing from i to j [deg], clockwise from north.
        relative_bearing_deg: ``(n, n)`` bearing of j relative to i's bow [deg], in [0, 360).
        heading_difference_deg: ``(n, n)`` heading of j minus heading of i [deg], in [0, 360).
    """

    distance: np.ndarray
    hull_distance: np.ndarray
    bearing_deg: np.ndarray
    relative_bearing_deg: np.ndarray
    heading_difference_deg: np.ndarray


def pair_geometry(state: SimState) -> PairGeometry:
    """The pair geometry of ``state`` (vectorised; hull distances by shapely)."""
    x, y, psi = state.x, state.y, state.psi
    mask = same_scenario(state)
    dx = x[None, :] - x[:, None]
    dy = y[None, :] - y[:, None]
    nan = np.nan
    bearing = np.arctan2(dy, dx)
    polys = shapely.polygons(hulls(state))
    i, j = np.nonzero(mask)
    hd = np.full(mask.shape, nan)
    hd[i, j] = shapely.distance(polys[i], polys[j])
    return PairGeometry(
        distance=np.where(mask, np.hypot(dx, dy), nan),
        hull_distance=hd,
        bearing_deg=np.where(mask, heading_deg(bearing), nan),
        relative_bearing_deg=np.where(mask, heading_deg(bearing - psi[:, None]), nan),
        heading_difference_deg=np.where(mask, heading_deg(psi[None, :] - psi[:, None]), nan),
    )
