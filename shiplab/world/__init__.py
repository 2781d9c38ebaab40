"""The world the ships sail in (thesis 4.5): land from map images, polygons and GeoJSON files.

* :mod:`shiplab.world.raster`: land masks and exact polygons from map images (:class:`Palette`,
  :func:`load_map_image`, :func:`make_archipelago_image`).
* :class:`World` (:mod:`shiplab.world.world`): the land of a scenario, immutable, with one
  spatial index and exact compiled distance, ray and collision queries.
* :func:`build_world` (:mod:`shiplab.world.build`): a world from a map image, obstacle
  polygons and GeoJSON files (cached, built once); the scenario compiler
  (:func:`shiplab.scenario.compile.world_from_scenario`) calls it with a scenario's land.
"""

from shiplab.world.build import LandError, build_world, load_geojson
from shiplab.world.raster import (
    DEFAULT_PALETTE,
    LAKE_RGB,
    LAND_RGB,
    SAND_RGB,
    WATER_RGB,
    Palette,
    land_mask,
    load_map_image,
    make_archipelago_image,
    mask_to_polygons,
)
from shiplab.world.world import World

__all__ = [
    "DEFAULT_PALETTE",
    "LAKE_RGB",
    "LAND_RGB",
    "SAND_RGB",
    "WATER_RGB",
    "LandError",
    "Palette",
    "World",
    "build_world",
    "land_mask",
    "load_geojson",
    "load_map_image",
    "make_archipelago_image",
    "mask_to_polygons",
]
