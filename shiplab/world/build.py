"""Build a scenario's :class:`~shiplab.world.world.World`: map image + obstacles + GeoJSON files.

The three sources of land (thesis 4.5.1-4.5.3, plus files) become one list of named polygons and
one spatial index.  Worlds are immutable, so equal specifications share one built world (a small
cache keyed by the specification and the files' modification times): loading a scenario checks
its land by building it, and ``make_state`` then finds it ready.

GeoJSON positions are ``[easting, northing]`` in metres (a projected coordinate system, as GIS
tools export them); they are swapped into shiplab's ``(x north, y east)``.

Examples:
    >>> from shiplab.world.build import build_world
    >>> w = build_world(land=[[(0, 0), (0, 100), (100, 100), (100, 0)]])
    >>> w.names, w.polygons[0].area
    (('land obstacle #1',), 10000.0)
"""

from __future__ import annotations

import json
import os
from collections import OrderedDict
from collections.abc import Sequence
from pathlib import Path
from typing import Any, Protocol

import numpy as np
import shapely

from shiplab.world.world import World

Point = tuple[float, float]


class PaletteSpec(Protocol):
    """Colours of a map image (a scenario's ``map.palette``; any object with these fields)."""

    @property
    def land(self) -> Sequence[tuple[int, int, int]] | None: ...
    @property
    def water(self) -> Sequence[tuple[int, int, int]] | None: ...
    @property
    def tolerance(self) -> float | None: ...


class MapSpec(Protocol):
    """Where a map image lies (a scenario's ``map:``; any object with these fields)."""

    @property
    def image(self) -> str | None: ...
    @property
    def scale(self) -> float: ...
    @property
    def offset(self) -> Point: ...
    @property
    def palette(self) -> PaletteSpec | None: ...
    @property
    def extent_m(self) -> tuple[float, float, float, float] | None: ...


__all__ = [
    "LandError",
    "build_world",
    "check_polygon",
    "load_geojson",
    "palette_of",
]

_CACHE: OrderedDict[Any, World | None] = OrderedDict()
_CACHE_SIZE = 8


class LandError(ValueError):
    """Bad land input.

    ``item`` is its location in the scenario file (``("map", "image")``, ``("land", k)``),
    ``message`` the text without the location.
    """

    def __init__(self, message: str, item: tuple[Any, ...]) -> None:
        self.item = item
        self.message = message
        super().__init__(message)


def check_polygon(corners: Any) -> str | None:
    """Why ``corners`` ``[(x, y), ...]`` [m] is not a usable land polygon, or None.

    A polygon whose edges cross each other is refused; one whose corners are all on a line is a
    zero-area obstacle and is accepted (it still blocks ships).
    """
    listed = [(float(x), float(y)) for x, y in corners]
    distinct = len(set(listed))
    if distinct < 3:
        return f"a polygon needs at least 3 distinct corners, got {distinct}"
    if len(listed) == 3:  # a triangle: valid unless its corners are on a line (then accepted)
        return None
    pts = np.asarray(listed, dtype=np.float64)
    sv = np.linalg.svd(pts - pts.mean(axis=0), compute_uv=False)
    if sv[1] <= 1e-9 * sv[0]:
        return None  # all corners on one line
    poly = shapely.Polygon(pts)
    if poly.is_valid:
        return None
    reason = shapely.is_valid_reason(poly)
    where = reason[reason.find("[") :] if "[" in reason else ""
    if reason.startswith("Self-intersection") or reason.startswith("Ring Self-intersection"):
        return f"the polygon crosses itself (edges meet at {where.strip()})"
    return f"the polygon is not valid: {reason}"


def palette_of(spec: PaletteSpec | None) -> Any:
    """The raster :class:`~shiplab.world.raster.Palette` of a scenario's palette settings."""
    from shiplab.world.raster import DEFAULT_PALETTE, Palette

    if spec is None:
        return DEFAULT_PALETTE
    return Palette(
        land=tuple(spec.land) if spec.land is not None else DEFAULT_PALETTE.land,
        water=tuple(spec.water) if spec.water is not None else DEFAULT_PALETTE.water,
        tolerance=spec.tolerance if spec.tolerance is not None else DEFAULT_PALETTE.tolerance,
    )


def _swap(geom: Any) -> Any:
    return shapely.transform(geom, lambda c: c[:, ::-1])


def load_geojson(path: str | os.PathLike[str]) -> list[Any]:
    """The polygons [m] of a GeoJSON file (geometry, Feature or FeatureCollection).

    Raises:
        LandError: missing or unreadable file, not GeoJSON, no polygon in it, or a polygon whose
            edges cross (the message names the file and the feature).
    """
    name = os.fspath(path)
    try:
        text = Path(name).read_text(encoding="utf-8")
    except FileNotFoundError:
        raise LandError(f"GeoJSON file {name} not found", ("file",)) from None
    except (OSError, UnicodeDecodeError) as exc:
        raise LandError(f"cannot read GeoJSON file {name}: {exc}", ("file",)) from None
    try:
        data = json.loads(text)
    except json.JSONDecodeError as exc:
        raise LandError(f"{name} is not JSON: {exc}", ("file",)) from None
    if not isinstance(data, dict) or "type" not in data:
        raise LandError(f"{name} is not GeoJSON (no 'type' member)", ("file",))
    features = data.get("features") if data["type"] == "FeatureCollection" else [data]
    if not isinstance(features, list):
        raise LandError(f"{name}: 'features' is not a list", ("file",))
    out: list[Any] = []
    for k, feat in enumerate(features):
        geom_data = (
            feat.get("geometry")
            if isinstance(feat, dict) and feat.get("type") == "Feature"
            else feat
        )
        label = f"{name}, feature #{k + 1}"
        if geom_data is None:
            continue
        try:
            geom = shapely.from_geojson(json.dumps(geom_data))
        except Exception as exc:  # shapely raises GEOSException for malformed geometries
            raise LandError(f"{label}: not a GeoJSON geometry ({exc})", ("file",)) from None
        for part in shapely.get_parts(geom):
            if not isinstance(part, shapely.Polygon):
                continue
            for ring in (part.exterior, *part.interiors):
                why = check_polygon(shapely.get_coordinates(ring)[:-1][:, ::-1])
                if why is not None:
                    raise LandError(f"{label}: {why}", ("file",))
            out.append(_swap(part))
    if not out:
        raise LandError(f"{name} holds no polygon", ("file",))
    return out


def _key(
    map_spec: MapSpec | None,
    land: Sequence[Sequence[Point]],
    land_files: Sequence[str],
    cell_m: float | None,
) -> Any:
    def stamp(p: str | None) -> Any:
        if p is None:
            return None
        try:
            st = os.stat(p)
        except OSError:
            return (p, None)
        return (p, st.st_mtime_ns, st.st_size)

    m = None
    if map_spec is not None and map_spec.image is not None:
        m = (stamp(map_spec.image), map_spec.scale, map_spec.offset, map_spec.palette)
    return (
        m,
        tuple(tuple(map(tuple, poly)) for poly in land),
        tuple(stamp(f) for f in land_files),
        cell_m,
    )


def build_world(
    map_spec: MapSpec | None = None,
    land: Sequence[Sequence[Point]] = (),
    land_files: Sequence[str] = (),
    *,
    cell_m: float | None = None,
) -> World | None:
    """The world of a map image, obstacle polygons and GeoJSON files; None when there is no land.

    Args:
        map_spec: the map root (its ``image``, ``scale``, ``offset`` and ``palette``); the image
            path must be absolute or relative to the working folder.
        land: obstacle polygons ``[[x, y], ...]`` [m].
        land_files: GeoJSON files of polygons.
        cell_m: cell side of the world's pruning grid [m] (default: automatic).

    Raises:
        LandError: a missing or unreadable image or file, colours that match no palette entry, a
            polygon with fewer than three corners or crossing edges; ``item`` locates it.
    """
    key = _key(map_spec, land, land_files, cell_m)
    if key in _CACHE:
        _CACHE.move_to_end(key)
        return _CACHE[key]
    polys: list[Any] = []
    names: list[str] = []
    extent = map_spec.extent_m if map_spec is not None else None
    if map_spec is not None and map_spec.image is not None:
        from shiplab.world.raster import load_map_image

        try:
            found = load_map_image(
                map_spec.image, map_spec.scale, map_spec.offset, palette_of(map_spec.palette)
            )
        except (OSError, ValueError) as exc:
            raise LandError(str(exc), ("map", "image")) from None
        polys += found
        names += [f"map land #{k + 1}" for k in range(len(found))]
    for k, poly in enumerate(land):
        why = check_polygon(poly)
        if why is not None:
            raise LandError(why, ("land", k))
        polys.append(shapely.Polygon(np.asarray(poly, dtype=np.float64)))
        names.append(f"land obstacle #{k + 1}")
    for k, f in enumerate(land_files):
        try:
            found = load_geojson(f)
        except LandError as exc:
            raise LandError(exc.message, ("land_files", k)) from None
        stem = Path(f).name
        polys += found
        names += [f"{stem} #{j + 1}" for j in range(len(found))]
    world = World.from_polygons(polys, names, extent=extent, cell_m=cell_m) if polys else None
    _CACHE[key] = world
    while len(_CACHE) > _CACHE_SIZE:
        _CACHE.popitem(last=False)
    return world
