"""A small SVG picture of a trajectory (tracks, land, final hulls) for notebooks' rich display.

Screen convention as in :mod:`shiplab.plot`: east (y) to the right, north (x) up.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from shiplab._layout import F
from shiplab.geometry import state_hull_corners
from shiplab.plot import LAND_COLOUR, SHIP_COLOUR, WATER_COLOUR

if TYPE_CHECKING:
    from shiplab.simulate import Trajectory

__all__ = ["trajectory_svg"]

_TRACK_COLOURS = ("#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b", "#e377c2")


def trajectory_svg(traj: Trajectory, size_px: int = 360, max_points: int = 400) -> str:
    """An SVG of ``traj``: land, each ship's track (at most ``max_points`` points), its hull at
    the end and its destination.

    Examples:
        >>> import shiplab
        >>> sc = (shiplab.ScenarioBuilder("go").ship("boat", preset="lifeboat", position=(0, 0),
        ...       speed_kn=10, destination=(300, 300), autopilot=True).build())
        >>> trajectory_svg(shiplab.simulate(sc, steps=30)).count("<polyline")
        1
    """
    stack = traj.stack
    x = stack[:, F.X]
    y = stack[:, F.Y]
    land = [np.asarray(p, dtype=float) for sc in traj.scenarios[:1] for p in sc.land]
    dest = traj.params.destination
    pts = [np.stack([x.ravel(), y.ravel()], -1), state_hull_corners(traj.final).reshape(-1, 2)]
    pts += [d[None] for d in dest if np.isfinite(d[0])] + land
    allp = np.concatenate(pts)
    lo, hi = allp.min(axis=0), allp.max(axis=0)
    span = max(float(hi[0] - lo[0]), float(hi[1] - lo[1]), 1.0) * 1.1
    cx, cy = 0.5 * (lo + hi)

    def px(xn: np.ndarray, ye: np.ndarray) -> str:
        sx = (ye - cy) / span * size_px + size_px / 2
        sy = (cx - xn) / span * size_px + size_px / 2
        return " ".join(f"{a:.1f},{b:.1f}" for a, b in zip(sx, sy, strict=True))

    parts = [
        f'<svg xmlns="http://www.w3.org/2000/svg" width="{size_px}" height="{size_px}" '
        f'style="background:{WATER_COLOUR}">'
    ]
    for p in land:
        parts.append(f'<polygon points="{px(p[:, 0], p[:, 1])}" fill="{LAND_COLOUR}"/>')
    stride = max(1, len(stack) // max_points)
    for i, corners in enumerate(state_hull_corners(traj.final)):
        colour = _TRACK_COLOURS[i % len(_TRACK_COLOURS)]
        track = px(x[::stride, i], y[::stride, i])
        parts.append(
            f'<polyline points="{track}" fill="none" stroke="{colour}" stroke-width="1.2"/>'
        )
        parts.append(
            f'<polygon points="{px(corners[:, 0], corners[:, 1])}" fill="{SHIP_COLOUR}" '
            f'stroke="#333" stroke-width="1"><title>{traj.params.ids[i]}</title></polygon>'
        )
        if np.isfinite(dest[i, 0]):
            parts.append(
                f'<text x="0" y="0" transform="translate({px(dest[i, :1], dest[i, 1:])})" '
                f'font-size="12" fill="{colour}" text-anchor="middle">×</text>'
            )
    t_end = traj.times[-1]
    parts.append(
        f'<text x="6" y="16" font-size="12">{len(traj)} steps, t = {t_end:g} s, '
        f"{traj.params.n_ships} ships</text></svg>"
    )
    return "".join(parts)
