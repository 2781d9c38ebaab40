"""A chart's lat/lon graticule over a scene, for every view of a scenario with a map origin.

:func:`graticule` computes the parallels and meridians at round steps (whole degrees down to
a tenth of a minute) over a scene's extent, each as a polyline in the scene's plane (x north,
y east [m], through :class:`shiplab.geo.LocalFrame`, so they curve exactly as the projection
makes them) with its chart label (``40°42'N``, ``74°01.5'W``). The views pick the finest step
whose lines stand at least a given number of pixels apart at their zoom (:func:`pick_level`):
the notebook player in the browser, the viser viewer and the trajectory plots.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

__all__ = [
    "MAX_LINES",
    "MIN_SPACING_PX",
    "STEPS_MIN",
    "format_lat",
    "format_lon",
    "graticule",
    "pick_level",
]

STEPS_MIN = (60.0, 30.0, 10.0, 5.0, 2.0, 1.0, 0.5, 0.2, 0.1)
"""Graticule steps [arc minutes], coarsest first (decimal minutes below one, as on charts)."""
MAX_LINES = 80
"""A step is offered only with at most this many lines each way over the extent."""
MIN_SPACING_PX = 90.0
"""Closest spacing of drawn graticule lines [px]: labels (about 60 px) never touch."""
POINTS_PER_LINE = 17
"""Points along each graticule polyline."""
NAUTICAL_MILE_M = 1852.0


def _dm(value_deg: float, step_min: float) -> tuple[int, str]:
    """Whole degrees and the minutes text of ``|value_deg|``, with the decimals ``step`` needs."""
    decimals = 0 if step_min >= 1.0 else (1 if round(step_min * 10) == step_min * 10 else 2)
    total = round(abs(value_deg) * 60.0, decimals)
    d = int(total // 60.0)
    m = total - 60.0 * d
    width = 2 if decimals == 0 else 3 + decimals
    return d, f"{m:0{width}.{decimals}f}"


def format_lat(lat_deg: float, step_min: float = 1.0) -> str:
    """A latitude as a chart labels it: ``40°42'N``; decimal minutes for steps under 1'.

    Examples:
        >>> format_lat(40.7, 1.0), format_lat(-33.875, 0.5), format_lat(60.0, 60.0)
        ("40°42'N", "33°52.5'S", "60°00'N")
    """
    d, m = _dm(lat_deg, step_min)
    return f"{d}°{m}'{'S' if lat_deg < 0 else 'N'}"


def format_lon(lon_deg: float, step_min: float = 1.0) -> str:
    """A longitude as a chart labels it: ``074°01'W`` (three-digit degrees); E or W.

    Examples:
        >>> format_lon(-74.0167, 1.0), format_lon(22.25, 0.1)
        ("074°01'W", "022°15.0'E")
    """
    d, m = _dm(lon_deg, step_min)
    return f"{d:03d}°{m}'{'W' if lon_deg < 0 else 'E'}"


def _bounds(frame: Any, extent: tuple[float, float, float, float]) -> tuple[float, ...]:
    """``(lat_min, lat_max, lon_min, lon_max)`` [deg] over the edge of ``extent``."""
    x0, x1, y0, y1 = extent
    t = np.linspace(0.0, 1.0, 33)
    xs = np.concatenate([x0 + (x1 - x0) * t, np.full(33, x1), x1 - (x1 - x0) * t, np.full(33, x0)])
    ys = np.concatenate([np.full(33, y0), y0 + (y1 - y0) * t, np.full(33, y1), y1 - (y1 - y0) * t])
    lat, lon = frame.to_latlon(xs, ys)
    return float(lat.min()), float(lat.max()), float(lon.min()), float(lon.max())


def graticule(
    origin: tuple[float, float] | None, extent: tuple[float, float, float, float]
) -> list[dict[str, Any]]:
    """The graticule levels over ``extent`` of a scene whose ``[0, 0]`` lies at ``origin``.

    Args:
        origin: ``(lat, lon)`` [deg] of the scene's ``[0, 0]``, or None (no graticule).
        extent: ``(x_min, x_max, y_min, y_max)`` [m] to cover (x north, y east).

    Returns:
        One dict per step of :data:`STEPS_MIN` that has at least one line and at most
        :data:`MAX_LINES` each way, coarsest first: ``{"step_min", "spacing_m": [between
        parallels, between meridians] [m], "lat": [{"deg", "label", "points": [[x, y], ...]}],
        "lon": [...]}`` (points in metres, :data:`POINTS_PER_LINE` along each line, over the
        extent). Empty without an origin.

    Examples:
        >>> levels = graticule((40.7, -74.01), (-2000.0, 2000.0, -2000.0, 2000.0))
        >>> one = next(lv for lv in levels if lv["step_min"] == 1.0)
        >>> [line["label"] for line in one["lat"]], [line["label"] for line in one["lon"]]
        (["40°41'N", "40°42'N", "40°43'N"], ["074°02'W", "074°01'W", "074°00'W"])
    """
    if origin is None:
        return []
    from shiplab.geo import LocalFrame

    frame = LocalFrame(*origin)
    lat0, lat1, lon0, lon1 = _bounds(frame, extent)
    levels = []
    for step in STEPS_MIN:
        d = step / 60.0
        lats = np.arange(math.ceil(lat0 / d - 1e-9), math.floor(lat1 / d + 1e-9) + 1) * d
        lons = np.arange(math.ceil(lon0 / d - 1e-9), math.floor(lon1 / d + 1e-9) + 1) * d
        if len(lats) + len(lons) == 0 or max(len(lats), len(lons)) > MAX_LINES:
            continue
        t = np.linspace(0.0, 1.0, POINTS_PER_LINE)
        out_lat = []
        for v in lats:
            x, y = frame.to_xy(np.full_like(t, v), lon0 + (lon1 - lon0) * t)
            pts = np.column_stack([x, y]).round(2).tolist()
            out_lat.append({"deg": float(v), "label": format_lat(float(v), step), "points": pts})
        out_lon = []
        for v in lons:
            x, y = frame.to_xy(lat0 + (lat1 - lat0) * t, np.full_like(t, v))
            pts = np.column_stack([x, y]).round(2).tolist()
            out_lon.append({"deg": float(v), "label": format_lon(float(v), step), "points": pts})
        mid = math.radians(0.5 * (lat0 + lat1))
        spacing = [step * NAUTICAL_MILE_M, step * NAUTICAL_MILE_M * math.cos(mid)]
        levels.append({"step_min": step, "spacing_m": spacing, "lat": out_lat, "lon": out_lon})
    return levels


def pick_level(levels: list[dict[str, Any]], m_per_px: float) -> dict[str, Any] | None:
    """The finest level whose lines stand :data:`MIN_SPACING_PX` apart at ``m_per_px``.

    The coarsest level when none does (zoomed far out); None without levels.

    Examples:
        >>> lv = [{"step_min": 1.0, "spacing_m": [1852.0, 1400.0]},
        ...       {"step_min": 0.5, "spacing_m": [926.0, 700.0]}]
        >>> pick_level(lv, 10.0)["step_min"], pick_level(lv, 5.0)["step_min"]
        (1.0, 0.5)
    """
    if not levels:
        return None
    ok = [lv for lv in levels if min(lv["spacing_m"]) / m_per_px >= MIN_SPACING_PX]
    return ok[-1] if ok else levels[0]
