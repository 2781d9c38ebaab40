"""The one conversion from shiplab's frame to the viewer's world frame.

shiplab: x north, y east [m], heading ``psi`` clockwise from north [rad] (marine NED, seen from
above). The viewer (viser, z up): ``X`` east, ``Y`` north, ``Z`` up [m], so a top-down camera with
``up = (0, 1, 0)`` shows north up and east to the right; a yaw ``pi/2 - psi`` about ``Z`` turns a
body whose bow points along its local ``+X`` onto the ship's heading (its local ``+Y`` is port).

Examples:
    >>> import numpy as np
    >>> to_viewer_xyz(np.array([100.0]), np.array([200.0])).tolist()
    [[200.0, 100.0, 0.0]]
    >>> np.round(heading_wxyz(np.array([np.pi / 2])), 6).tolist()  # heading east: no yaw
    [[1.0, 0.0, 0.0, 0.0]]
"""

from __future__ import annotations

from typing import Any

import numpy as np
import shapely

__all__ = ["VIEWER_UP", "heading_wxyz", "heading_yaw", "to_viewer_geometry", "to_viewer_xyz"]

VIEWER_UP = (0.0, 1.0, 0.0)
"""The camera's screen-up direction in the viewer frame: north."""


def to_viewer_xyz(x: np.ndarray, y: np.ndarray, z: float | np.ndarray = 0.0) -> np.ndarray:
    """``(..., 3)`` float64 viewer points ``(east, north, up)`` of shiplab points ``(x, y)`` [m].

    Args:
        x: ``(...)`` north coordinate [m].
        y: ``(...)`` east coordinate [m].
        z: height above the water [m], scalar or ``(...)``.
    """
    x = np.asarray(x, dtype=np.float64)
    y = np.asarray(y, dtype=np.float64)
    return np.stack([y, x, np.broadcast_to(np.asarray(z, dtype=np.float64), x.shape)], axis=-1)


def heading_yaw(psi: np.ndarray) -> np.ndarray:
    """``(...)`` yaw [rad] about the viewer's ``Z`` of headings ``psi`` [rad].

    The yaw is counter-clockwise from east, the heading clockwise from north.
    """
    return 0.5 * np.pi - np.asarray(psi, dtype=np.float64)


def heading_wxyz(psi: np.ndarray) -> np.ndarray:
    """``(..., 4)`` unit quaternions ``(w, x, y, z)`` turning a bow along local ``+X`` to ``psi``.

    The heading ``psi`` [rad] is clockwise from north.
    """
    half = 0.5 * heading_yaw(psi)
    zero = np.zeros_like(half)
    return np.stack([np.cos(half), zero, zero, np.sin(half)], axis=-1)


def to_viewer_geometry(geom: Any) -> Any:
    """A shapely geometry in shiplab's ``(x north, y east)`` moved to the viewer's ground plane.

    The viewer's plane is ``(east, north)`` [m]; holes and parts are kept.
    """
    return shapely.transform(geom, lambda c: to_viewer_xyz(c[:, 0], c[:, 1])[:, :2])
