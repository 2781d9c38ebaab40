"""Closest point of approach (CPA) and time to it (TCPA), vectorised over any number of pairs.

Both ships are assumed to keep their present velocity over ground.  With the relative position
``p = p_target - p_own`` [m] and relative velocity ``w = v_target - v_own`` [m/s]::

    tcpa = -(p . w) / |w|^2          (0 when |w| = 0: the distance never changes)
    dcpa = |p + w * tcpa|

``tcpa`` is signed: negative means the closest point is already behind (the ships open).

Examples:
    >>> import numpy as np
    >>> d, t = cpa_tcpa(np.array([1000.0, 0.0]), np.array([-10.0, 0.0]))
    >>> float(d), float(t)
    (0.0, 100.0)
    >>> d, t = cpa_tcpa(np.array([1000.0, 300.0]), np.array([-10.0, 0.0]))
    >>> float(d), float(t)
    (300.0, 100.0)
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

__all__ = ["cpa_tcpa", "pairwise_cpa", "velocity_over_ground"]

_EPS = 1e-12


def velocity_over_ground(psi: ArrayLike, u: ArrayLike, v: ArrayLike) -> np.ndarray:
    """``(..., 2)`` velocity over ground (north, east) [m/s] from heading and body speeds.

    Args:
        psi: heading [rad], clockwise from north.
        u: surge [m/s], along the bow.
        v: sway [m/s], positive to starboard.
    """
    psi = np.asarray(psi, dtype=np.float64)
    u = np.asarray(u, dtype=np.float64)
    v = np.asarray(v, dtype=np.float64)
    c, s = np.cos(psi), np.sin(psi)
    return np.stack([u * c - v * s, u * s + v * c], axis=-1)


def cpa_tcpa(rel_pos: ArrayLike, rel_vel: ArrayLike) -> tuple[np.ndarray, np.ndarray]:
    """Distance at CPA [m] and signed time to CPA [s] of pairs.

    Args:
        rel_pos: ``(..., 2)`` target position minus own position [m] (north, east).
        rel_vel: ``(..., 2)`` target velocity minus own velocity [m/s].

    Returns:
        ``dcpa`` ``(...)`` [m] and ``tcpa`` ``(...)`` [s] (negative: the CPA is past).
    """
    p = np.asarray(rel_pos, dtype=np.float64)
    w = np.asarray(rel_vel, dtype=np.float64)
    ww = np.sum(w * w, axis=-1)
    pw = np.sum(p * w, axis=-1)
    tcpa = np.where(ww > _EPS, -pw / np.maximum(ww, _EPS), 0.0)
    closest = p + w * tcpa[..., None]
    return np.hypot(closest[..., 0], closest[..., 1]), tcpa


def pairwise_cpa(
    position: ArrayLike, velocity: ArrayLike
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Distance, CPA and TCPA of every ordered pair of ships.

    Args:
        position: ``(..., n, 2)`` positions [m].
        velocity: ``(..., n, 2)`` velocities over ground [m/s].

    Returns:
        ``(..., n, n)`` arrays ``distance`` [m], ``dcpa`` [m], ``tcpa`` [s]; entry ``[i, j]`` is
        ship ``j`` seen from ship ``i`` (the diagonal is 0 distance, 0 CPA, 0 TCPA).
    """
    p = np.asarray(position, dtype=np.float64)
    v = np.asarray(velocity, dtype=np.float64)
    rel_p = p[..., None, :, :] - p[..., :, None, :]
    rel_v = v[..., None, :, :] - v[..., :, None, :]
    dcpa, tcpa = cpa_tcpa(rel_p, rel_v)
    return np.hypot(rel_p[..., 0], rel_p[..., 1]), dcpa, tcpa
