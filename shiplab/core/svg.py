"""SVG snapshots of a state and of a trajectory for notebooks' rich display (no matplotlib).

Screen convention of every view: east (y) to the right, north (x) up.  User strings (ship ids)
are escaped.
"""

from __future__ import annotations

from html import escape
from typing import TYPE_CHECKING

import numpy as np

from shiplab.core.hull import state_hull_corners
from shiplab.core.layout import F
from shiplab.core.palette import LAND_COLOUR, SHIP_COLOUR, TRACK_COLOURS, WATER_COLOUR

if TYPE_CHECKING:
    from shiplab.core.state import SimState
    from shiplab.run.trajectory import Trajectory

__all__ = ["state_svg", "trajectory_svg"]


def trajectory_svg(traj: Trajectory, size_px: int = 360, max_points: int = 400) -> str:
    """An SVG of ``traj``: land, each ship's track, its hull at the end and its destination.

    Each track is drawn with at most ``max_points`` points.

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
        colour = TRACK_COLOURS[i % len(TRACK_COLOURS)]
        track = px(x[::stride, i], y[::stride, i])
        parts.append(
            f'<polyline points="{track}" fill="none" stroke="{colour}" stroke-width="1.2"/>'
        )
        parts.append(
            f'<polygon points="{px(corners[:, 0], corners[:, 1])}" fill="{SHIP_COLOUR}" '
            f'stroke="#333" stroke-width="1">'
            f"<title>{escape(str(traj.params.ids[i]))}</title></polygon>"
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


def state_svg(state: SimState, size_px: int = 360) -> str:
    """An SVG snapshot of the ships of ``state`` (north up), for notebooks' ``_repr_html_``."""
    corners = state_hull_corners(state)  # (n, 4, 2) as (x north, y east)
    if corners.size == 0:
        return "<svg/>"
    ys = corners[..., 1]
    xs = corners[..., 0]
    span = max(float(np.ptp(ys)), float(np.ptp(xs)), 1.0) * 1.2
    cy = 0.5 * (ys.max() + ys.min())
    cx = 0.5 * (xs.max() + xs.min())

    def to_px(x: np.ndarray, y: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        return (y - cy) / span * size_px + size_px / 2, (cx - x) / span * size_px + size_px / 2

    shapes = []
    for i, c in enumerate(corners):
        px, py = to_px(c[:, 0], c[:, 1])
        pts = " ".join(f"{a:.1f},{b:.1f}" for a, b in zip(px, py, strict=True))
        shapes.append(
            f'<polygon points="{pts}" fill="{SHIP_COLOUR}" stroke="#333" stroke-width="1">'
            f"<title>{escape(str(state.params.ids[i]))}</title></polygon>"
        )
    head = (
        f'<svg xmlns="http://www.w3.org/2000/svg" width="{size_px}" height="{size_px}" '
        f'style="background:{WATER_COLOUR}">'
    )
    label = f'<text x="6" y="16" font-size="12">t = {state.t:g} s, {state.n_ships} ships</text>'
    return head + "".join(shapes) + label + "</svg>"
