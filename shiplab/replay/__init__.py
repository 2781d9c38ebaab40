"""The one replay timeline that the notebook player and the viewer show (recorded or live).

:class:`Timeline` holds the frames of a run, recorded (a Trajectory, or records and the
scenarios they came from) or live (a Scenario stepped with :class:`shiplab.run.RunOrders`),
branches from any frame with bit-identical re-stepping, and takes manual orders for the next
step; :class:`StaticInfo` is what does not change along it (ids, sizes, routes, land, sensor
shapes).  No widget or viewer code: :mod:`shiplab.widgets` and :mod:`shiplab.viewer` draw it.
"""

from shiplab.replay.records import frames_from_records
from shiplab.replay.static import (
    DEFAULT_LENGTH_M,
    DEFAULT_RUDDER_MAX,
    DEFAULT_WIDTH_M,
    StaticInfo,
    land_polygons,
    sensor_shapes,
)
from shiplab.replay.timeline import Agent, Source, Timeline, is_ship_agent, load_source

__all__ = [
    "DEFAULT_LENGTH_M",
    "DEFAULT_RUDDER_MAX",
    "DEFAULT_WIDTH_M",
    "Agent",
    "Source",
    "StaticInfo",
    "Timeline",
    "frames_from_records",
    "is_ship_agent",
    "land_polygons",
    "load_source",
    "sensor_shapes",
]
