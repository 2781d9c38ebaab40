"""Hull geometry: every ship's outline as a rectangle of its length and width, computed at once.

The position reference point is the pivot point, one third of the length behind the bow (thesis
4.3.1): the bow lies ``L/3`` ahead of it and the stern ``2L/3`` behind.  Corners run bow-port,
bow-starboard, stern-starboard, stern-port (x north, y east [m]).

Examples:
    >>> import numpy as np
    >>> c = hull_corners(np.array([0.0]), np.array([0.0]), np.array([0.0]),
    ...                  np.array([30.0]), np.array([6.0]), np.array([10.0]))
    >>> c[0].round(6).tolist()
    [[10.0, -3.0], [10.0, 3.0], [-20.0, 3.0], [-20.0, -3.0]]
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
import shapely

from shiplab.core.layout import C

if TYPE_CHECKING:
    from shiplab.core.state import SimState

__all__ = ["hull_corners", "hull_polygons", "state_hull_corners"]


def hull_corners(
    x: np.ndarray,
    y: np.ndarray,
    psi: np.ndarray,
    length: np.ndarray,
    width: np.ndarray,
    bow: np.ndarray,
) -> np.ndarray:
    """``(n, 4, 2)`` hull corners [m] of ships at ``(x, y)`` with heading ``psi`` [rad].

    ``bow`` is the distance [m] from the reference point forward to the bow (``L/3`` for the
    thesis's pivot point).  Vectorised over ships (and over any leading shape of the inputs).
    """
    fwd = np.stack([np.cos(psi), np.sin(psi)], axis=-1)  # unit vector along the bow
    stb = np.stack([-np.sin(psi), np.cos(psi)], axis=-1)  # unit vector to starboard
    p = np.stack([x, y], axis=-1)
    ahead = bow[..., None] * fwd
    astern = (bow - length)[..., None] * fwd
    half = 0.5 * width[..., None] * stb
    return np.stack(
        [p + ahead - half, p + ahead + half, p + astern + half, p + astern - half], axis=-2
    )


def state_hull_corners(state: SimState) -> np.ndarray:
    """``(n_ships, 4, 2)`` hull corners of every ship of ``state`` [m]."""
    tb = state.params.table
    return hull_corners(state.x, state.y, state.psi, tb[C.LENGTH], tb[C.WIDTH], tb[C.BOW])


def hull_polygons(state: SimState) -> np.ndarray:
    """``(n_ships,)`` shapely polygons of every ship's hull (one vectorised shapely call)."""
    return shapely.polygons(state_hull_corners(state))
