"""Pictures of runs: a top-down trajectory plot (matplotlib).

Screen convention, in this one place: east (y) to the right, north (x) up.
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Any, cast

import numpy as np

from shiplab.analysis.drawing import CYCLE, legend_outside, new_axes, readable_ticks
from shiplab.core.hull import state_hull_corners
from shiplab.core.layout import F
from shiplab.core.palette import (
    COLLIDED_COLOUR,
    LAND_COLOUR,
    LAND_EDGE_COLOUR,
    SHIP_COLOUR,
    WATER_COLOUR,
)

if TYPE_CHECKING:
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

    from shiplab.run.trajectory import Trajectory

__all__ = ["plot_trajectory", "save_trajectory_plot"]


def plot_trajectory(
    traj: Trajectory, ax: Axes | None = None, outline_every_s: float | None = None
) -> Figure:
    """Tracks of every ship, hull outlines along them, destinations, land and events.

    Args:
        traj: the run.
        ax: axes to draw into (a new figure when omitted).
        outline_every_s: draw hull outlines this often [s] (default: about ten per run).
    """
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch

    ax = new_axes(ax, (9.0, 7.0))
    fig = cast("Figure", ax.figure)  # a Figure on every matplotlib (typed so from 3.11)
    ax.set_facecolor(WATER_COLOUR)
    stack = traj.stack
    p = traj.params
    for poly in _land_outlines(traj):
        ax.fill(poly[:, 1], poly[:, 0], color=LAND_COLOUR, edgecolor=LAND_EDGE_COLOUR, zorder=1)
    t_total = traj.times[-1] - traj.times[0]
    every = outline_every_s or max(t_total / 10.0, p.dt)
    marks = np.unique(
        np.searchsorted(traj.times, np.arange(traj.times[0], traj.times[-1] + 1e-9, every))
    )
    dest = p.destination
    kinds = {"hull": False, "destination": False, "collision": False}
    replay = _replay_ships(traj)
    for i, ship in enumerate(p.ids):
        colour = REPLAY_COLOUR if replay[i] else CYCLE[i % len(CYCLE)]
        label = ship if p.n_scenarios == 1 else f"{p.scenario_names[p.scenario[i]]}/{ship}"
        ax.plot(
            stack[:, F.Y, i], stack[:, F.X, i], "-", color=colour, lw=1.2, label=label, zorder=3
        )
        ax.plot(stack[0, F.Y, i], stack[0, F.X, i], "s", color=colour, ms=5, zorder=5)
        for k in marks:
            c = state_hull_corners(traj[int(k)])[i]
            kinds["hull"] = True
            ax.fill(
                c[:, 1],
                c[:, 0],
                facecolor="none" if replay[i] else SHIP_COLOUR,
                edgecolor=colour,
                lw=0.8,
                alpha=0.8,
                zorder=4,
            )
        if not np.isnan(dest[i, 0]):
            ax.plot(dest[i, 1], dest[i, 0], "x", color=colour, ms=9, mew=2, zorder=5)
            kinds["destination"] = True
    ev = traj.events
    for _, e in ev[ev["event"] == "collided"].iterrows():
        ax.plot(e["y"], e["x"], "*", color=COLLIDED_COLOUR, ms=14, zorder=6)
        kinds["collision"] = True
    ax.set_aspect("equal", adjustable="datalim")
    _draw_graticule(ax, traj)
    readable_ticks(ax)
    ax.set_xlabel("y, east [m]")
    ax.set_ylabel("x, north [m]")
    names = ", ".join(p.scenario_names)
    ax.set_title(f"{names}: tracks over {t_total:,.0f} s")
    handles = ax.get_legend_handles_labels()[0]
    handles.append(Line2D([], [], marker="s", ls="", color="0.3", label="start"))
    if kinds["hull"]:
        label = f"hull every {every:,.0f} s"
        handles.append(Patch(facecolor=SHIP_COLOUR, edgecolor="0.3", label=label))
    if kinds["destination"]:
        handles.append(Line2D([], [], marker="x", mew=2, ls="", color="0.3", label="destination"))
    if kinds["collision"]:
        handles.append(
            Line2D([], [], marker="*", ms=10, ls="", color=COLLIDED_COLOUR, label="collision")
        )
    legend_outside(ax, handles)
    return fig


REPLAY_COLOUR = "#6b7b8c"
"""Replay (AIS) ships: grey tracks and hollow hulls (the notebook player's ``REPLAY_EDGE``)."""


def _replay_ships(traj: Trajectory) -> list[bool]:
    """Whether each ship of the run replays recorded traffic (``is_replay_ship``)."""
    from shiplab.replay.static import StaticInfo

    return [bool(r) for r in StaticInfo.from_params(traj.params, traj.scenarios).replay]


GRATICULE_COLOUR = "#5a7189"
"""Colour of the lat/lon graticule (the notebook player's and the viewer's)."""
AXES_PX = 600.0
"""About the axes' width on screen [px] at the saved size: picks the graticule step."""


def _draw_graticule(ax: Axes, traj: Trajectory) -> None:
    """With a map origin: the lat/lon graticule, labelled on the top (meridians) and right.

    The step is the finest that keeps lines :data:`~shiplab.replay.graticule.MIN_SPACING_PX`
    apart on :data:`AXES_PX`, so its labels never touch.
    """
    from shiplab.replay.graticule import graticule, pick_level
    from shiplab.replay.static import map_origin

    origin = map_origin(traj.scenarios)
    if origin is None:
        return
    stack = traj.stack
    xs, ys = stack[:, F.X].ravel(), stack[:, F.Y].ravel()
    pad = max(float(np.ptp(xs)), float(np.ptp(ys)), 500.0)
    extent = (xs.min() - pad, xs.max() + pad, ys.min() - pad, ys.max() + pad)
    level = pick_level(graticule(origin, extent), 2.0 * pad / AXES_PX)
    if level is None:
        return
    x_mid, y_mid = 0.5 * (xs.min() + xs.max()), 0.5 * (ys.min() + ys.max())
    lat_at, lon_at = [], []
    # the lines reach past the tracks: they take no part in the axes' limits
    style: dict[str, Any] = {"color": GRATICULE_COLOUR, "lw": 0.6, "alpha": 0.6, "zorder": 0.5}
    for line in level["lat"]:
        pts = np.asarray(line["points"])
        ax.plot(pts[:, 1], pts[:, 0], "-", scalex=False, scaley=False, **style)
        lat_at.append((float(np.interp(y_mid, pts[:, 1], pts[:, 0])), line["label"]))
    for line in level["lon"]:
        pts = np.asarray(line["points"])
        ax.plot(pts[:, 1], pts[:, 0], "-", scalex=False, scaley=False, **style)
        lon_at.append((float(np.interp(x_mid, pts[:, 0], pts[:, 1])), line["label"]))
    top = ax.secondary_xaxis("top")
    top.set_xticks([v for v, _ in lon_at], [t for _, t in lon_at], fontsize=8)
    right = ax.secondary_yaxis("right")
    right.set_yticks([v for v, _ in lat_at], [t for _, t in lat_at], fontsize=8)


def _land_outlines(traj: Trajectory) -> list[np.ndarray]:
    """Exterior outlines ``(k, 2)`` [m] of the first scenario's land.

    They are the World's polygons (map image, obstacles, GeoJSON files) when there is one, else
    the scenario's ``land:`` polygons.
    """
    from shiplab.sim.batch_world import world_of

    world = world_of(traj.params, 0)
    if world is not None and len(world.polygons):
        return [np.asarray(p.exterior.coords) for p in world.polygons]
    return [np.array(poly) for sc in traj.scenarios[:1] for poly in sc.land]


def save_trajectory_plot(traj: Trajectory, path: str | Path, **kwargs: Any) -> Path:
    """Draw :func:`plot_trajectory` and save it (PNG, SVG or PDF by the suffix)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig = plot_trajectory(traj, **kwargs)
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=150, bbox_inches="tight")
    plt.close(fig)
    return path
