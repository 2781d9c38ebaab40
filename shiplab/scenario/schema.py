"""The scenario data model: what a scenario file (or the builder) may say, validated by pydantic.

The format is the thesis's (ch. 4.2): a ``scenarios`` root of named scenarios with their ships, a
``map`` root (image, scale, size, offset) and a ``land`` root of obstacle polygons; shiplab adds a
``simulation`` root (step length, step limit, seed).  Keys carry their unit (``length_m``,
``heading_deg``, ``speed_kn``, ``mass_t``...); positions are ``[x, y]`` in metres, x north, y east.
Unknown keys are errors.
"""

from __future__ import annotations

from typing import Annotated, Any

from pydantic import BaseModel, ConfigDict, Field, field_validator, model_validator

from shiplab.sensors.params import DEFAULT as _SENSORS

__all__ = [
    "MANDATORY_PHYSICS",
    "AisSpec",
    "CameraSpec",
    "ImpactSpec",
    "LidarSpec",
    "MapSpec",
    "OrderSpec",
    "PaletteSpec",
    "Point",
    "Scenario",
    "SensorsSpec",
    "ShipSpec",
    "SimulationSpec",
]

Point = tuple[float, float]
Positive = Annotated[float, Field(gt=0)]

# Fields the thesis makes mandatory for the physics (4.2, 4.3.1); a preset can supply them.
MANDATORY_PHYSICS: tuple[str, ...] = (
    "length_m",
    "width_m",
    "mass_t",
    "speed_max_kn",
    "rudder_area_m2",
    "rudder_coef",
    "rudder_hard_over_s",
    "prop_coef",
    "prop_diameter_m",
    "rpm_max",
    "rpm_min",
)


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True, strict=False, allow_inf_nan=False)


class OrderSpec(_Strict):
    """One scheduled order of a ship (for trials such as turning circles and zig-zags).

    Orders fire one after another: each waits for the previous one, then for its trigger, either
    a time ``at_s`` [s] or a heading change ``when_heading_change_deg`` [deg] from the start heading
    (positive to starboard: fires once the change reaches the value; negative: once it falls to it).
    With no trigger an order fires at once.

    Attributes:
        at_s: simulated time at which the order fires [s].
        when_heading_change_deg: heading change that fires the order [deg].
        rudder_deg: rudder order [deg], positive to starboard.
        engine: telegraph order in [-1, 1] (fraction of full ahead / full astern revolutions).
        rpm: revolutions order [rev/min].
        heading_deg: heading set-point [deg].
        speed_kn: speed set-point [kn].
    """

    at_s: Annotated[float, Field(ge=0)] | None = None
    when_heading_change_deg: float | None = None
    rudder_deg: float | None = None
    engine: Annotated[float, Field(ge=-1, le=1)] | None = None
    rpm: float | None = None
    heading_deg: float | None = None
    speed_kn: float | None = None

    @model_validator(mode="after")
    def _one_trigger(self) -> OrderSpec:
        if self.at_s is not None and self.when_heading_change_deg is not None:
            raise ValueError("an order has either at_s or when_heading_change_deg, not both")
        return self


_AIS, _LIDAR, _CAMERA = _SENSORS.ais, _SENSORS.lidar, _SENSORS.camera


class _Sensor(_Strict):
    """A sensor: on or off (thesis 5.2: a boolean flag per sensor in the configuration file)."""

    enabled: bool = True


class AisSpec(_Sensor):
    """AIS: the other ships' position, heading and speed, as their transponders report them.

    Attributes:
        enabled: whether the ship has it (default on: thesis 5.2's default, every ship knows
            the position and conditions of all the others).
        range_m: reception range [m]; none = unlimited.
        interval_s: report interval [s]; 0 = every step (a report holds until the next one).
        noise_position_m: standard deviation of the reported position [m] (seeded).
        noise_heading_deg: standard deviation of the reported heading [deg].
        noise_speed_kn: standard deviation of the reported speed [kn].
    """

    range_m: Annotated[float, Field(gt=0)] | None = _AIS.range_m
    interval_s: Annotated[float, Field(ge=0)] = _AIS.interval_s
    noise_position_m: Annotated[float, Field(ge=0)] = _AIS.noise_position_m
    noise_heading_deg: Annotated[float, Field(ge=0)] = _AIS.noise_heading_deg
    noise_speed_kn: Annotated[float, Field(ge=0)] = _AIS.noise_speed_kn


class LidarSpec(_Sensor):
    """Lidar: ``n_beams`` rays all round from the ship's reference point, each reading the
    distance to the first land or other hull, up to ``range_m``.

    Attributes:
        enabled: whether the ship has it (default off).
        n_beams: number of beams, evenly spaced from dead ahead clockwise.
        range_m: beam length [m].
        noise_m: standard deviation of each reading [m] (seeded).
    """

    enabled: bool = _LIDAR.enabled
    n_beams: Annotated[int, Field(gt=0, le=4096)] = _LIDAR.n_beams
    range_m: Annotated[float, Field(gt=0)] = _LIDAR.range_m
    noise_m: Annotated[float, Field(ge=0)] = _LIDAR.noise_m


class CameraSpec(_Sensor):
    """Camera: the ships and land inside a cone ahead of the ship; land hides the ships behind it.

    Attributes:
        enabled: whether the ship has it (default off).
        half_angle_deg: half the cone's opening [deg] either side of the heading.
        range_m: how far the camera sees [m].
    """

    enabled: bool = _CAMERA.enabled
    half_angle_deg: Annotated[float, Field(gt=0, le=180)] = _CAMERA.half_angle_deg
    range_m: Annotated[float, Field(gt=0)] = _CAMERA.range_m


class ImpactSpec(_Sensor):
    """Impact sensor (thesis 4.3: a collision with land or another hull). Default on."""


def _flag(value: Any) -> Any:
    """``true``/``false`` in a file stand for the sensor with its defaults, switched on/off; a
    mapping of settings without ``enabled`` switches the sensor on."""
    if isinstance(value, bool):
        return {"enabled": value}
    if isinstance(value, dict) and "enabled" not in value:
        return {"enabled": True, **value}
    return value


class SensorsSpec(_Strict):
    """The sensors of a ship (``sensors:`` in a ship entry); each may be written as ``true`` or
    ``false`` (its defaults, on or off) or as a mapping of its settings (which switches it on
    unless it says ``enabled: false``).

    Attributes:
        ais: :class:`AisSpec` (on by default).
        lidar: :class:`LidarSpec` (off by default).
        camera: :class:`CameraSpec` (off by default).
        impact: :class:`ImpactSpec` (on by default).
    """

    ais: AisSpec = Field(default_factory=AisSpec)
    lidar: LidarSpec = Field(default_factory=LidarSpec)
    camera: CameraSpec = Field(default_factory=CameraSpec)
    impact: ImpactSpec = Field(default_factory=ImpactSpec)

    @field_validator("ais", "lidar", "camera", "impact", mode="before")
    @classmethod
    def _bool_flag(cls, value: Any) -> Any:
        return _flag(value)


class ShipSpec(_Strict):
    """One ship of a scenario, as written in the file (before its preset is applied).

    Attributes:
        id: ship name, unique within the scenario (mandatory).
        preset: name of a preset (``shiplab.presets.names()``) whose fields fill the ones not given.
        model: registered dynamics model (``shiplab.physics.models.names()``); default ``thesis``.
        position: ``[x, y]`` start position of the pivot point [m], x north, y east (mandatory).
        heading_deg: start heading [deg], clockwise from north.
        speed_kn: start surge speed [kn].
        rudder_deg: start rudder angle [deg], positive to starboard.
        rpm: start propeller revolutions [rev/min]; default: the revolutions that hold ``speed_kn``.
        target_speed_kn: speed set-point [kn] held by the speed controller; default: none.
        destination: ``[x, y]`` goal [m]; mandatory when ``autopilot`` is on.
        waypoints: ``[[x, y], ...]`` route points before the destination [m].
        autopilot: whether the autopilot steers the ship along its route.
        agent: registered agent name that controls the ship; empty means no agent.
        weights: file of the agent's weights (optional).
        train: whether this is the ship trained upon.
        arrival_radius_m: distance to a route point that counts as reached; default one length.
        length_m, width_m, mass_t: length overall [m], breadth [m], displacement [t].
        speed_max_kn, speed_min_kn: speed limits ahead and astern [kn]; ``speed_min_kn <= 0``
            (thesis default 0: the ship cannot go astern).
        rudder_max_deg: rudder limit [deg] (thesis default 35).
        rudder_area_m2, rudder_coef: total rudder area [m^2] and rudder coefficient K_rd [kg/m^3].
        rudder_hard_over_s: time from hard over to hard over [s] (pilot card); sets the rudder rate.
        prop_coef, prop_diameter_m: propeller thrust coefficient K_pt [kg/m^3] and diameter [m].
        rpm_max, rpm_min: revolutions limits ahead and astern [rev/min] (``rpm_min <= 0``).
        engine_reversal_s: time from full ahead to full astern revolutions [s]; default 20 s.
        drag_coef: hull drag coefficient b_d [1/m]; default from ``speed_max_kn``.
        yaw_damping_per_s: yaw resistance coefficient b_y [1/s]; default ``u_max / (2 L)``.
        model_params: further coefficients of the chosen model, by name.
        orders: scheduled orders (see :class:`OrderSpec`), e.g. the rudder of a turning circle.
        sensors: the ship's sensors and their settings (see :class:`SensorsSpec`).
    """

    id: str = Field(min_length=1)
    preset: str | None = None
    model: str | None = None
    position: Point
    heading_deg: float = 0.0
    speed_kn: float = 0.0
    rudder_deg: float = 0.0
    rpm: float | None = None
    target_speed_kn: float | None = None
    destination: Point | None = None
    waypoints: tuple[Point, ...] = ()
    autopilot: bool = False
    agent: str | None = None
    weights: str | None = None
    train: bool = False
    arrival_radius_m: Positive | None = None
    length_m: Positive | None = None
    width_m: Positive | None = None
    mass_t: Positive | None = None
    speed_max_kn: Positive | None = None
    speed_min_kn: Annotated[float, Field(le=0)] | None = None
    rudder_max_deg: Annotated[float, Field(gt=0, le=90)] | None = None
    rudder_area_m2: Positive | None = None
    rudder_coef: Positive | None = None
    rudder_hard_over_s: Positive | None = None
    prop_coef: Positive | None = None
    prop_diameter_m: Positive | None = None
    rpm_max: Positive | None = None
    rpm_min: Annotated[float, Field(le=0)] | None = None
    engine_reversal_s: Positive | None = None
    drag_coef: Positive | None = None
    yaw_damping_per_s: Positive | None = None
    model_params: dict[str, float] = Field(default_factory=dict)
    orders: tuple[OrderSpec, ...] = ()
    sensors: SensorsSpec = Field(default_factory=SensorsSpec)

    @model_validator(mode="after")
    def _autopilot_needs_destination(self) -> ShipSpec:
        if self.autopilot and self.destination is None:
            raise ValueError("autopilot is on but no destination is given")
        return self


RGB = tuple[
    Annotated[int, Field(ge=0, le=255)],
    Annotated[int, Field(ge=0, le=255)],
    Annotated[int, Field(ge=0, le=255)],
]


class PaletteSpec(_Strict):
    """Which map colours are land and which water (``map: {palette: ...}``); omitted fields keep
    the default palette's (:data:`shiplab.world.DEFAULT_PALETTE`).

    Attributes:
        land: land colours ``[[r, g, b], ...]`` (0..255).
        water: water colours ``[[r, g, b], ...]`` (0..255).
        tolerance: largest RGB distance from a pixel to its nearest listed colour (0..255 units).
    """

    land: tuple[RGB, ...] | None = Field(default=None, min_length=1)
    water: tuple[RGB, ...] | None = Field(default=None, min_length=1)
    tolerance: Annotated[float, Field(ge=0)] | None = None


class MapSpec(_Strict):
    """The map root (thesis 4.5.1): ``size`` in pixels, metres = pixels / ``scale``.

    Row 0 of the image is its north edge and column 0 its west edge; ``offset`` is the map's
    south-west corner (see :mod:`shiplab.world.raster`).

    Attributes:
        image: path of a map image (relative to the scenario file; stored absolute once loaded),
            or none for open water.
        scale: pixels per metre of the image (thesis default 0.1: 800 px span 8000 m).
        size: ``[width, height]`` in pixels (taken from the image when one is given).
        offset: ``[x, y]`` of the map's origin (south-west corner) [m].
        palette: land and water colours of the image; default :data:`shiplab.world.DEFAULT_PALETTE`.
    """

    image: str | None = None
    scale: Positive = 0.1
    size: tuple[Annotated[int, Field(gt=0)], Annotated[int, Field(gt=0)]] = (800, 600)
    offset: Point = (0.0, 0.0)
    palette: PaletteSpec | None = None

    @property
    def extent_m(self) -> tuple[float, float, float, float]:
        """``(x_min, x_max, y_min, y_max)`` of the map [m]: width spans y (east), height x (north)."""
        width_m = self.size[0] / self.scale
        height_m = self.size[1] / self.scale
        x0, y0 = self.offset
        return (x0, x0 + height_m, y0, y0 + width_m)


class SimulationSpec(_Strict):
    """How to run the scenario.

    Attributes:
        dt_s: simulated seconds per step (thesis: 1 s).
        max_steps: step limit of ``simulate`` (default 3600).
        seed: seed of every random stream of the run.
        collision_distance_m: a ship collides when its hull comes this close to land or another
            hull [m] (thesis 4.7.1: a threshold, or 0 = on touch).
        land_range_m: range of the recorded distance to land ``dist_land`` [m] (NaN beyond).
    """

    dt_s: Positive = 1.0
    max_steps: Annotated[int, Field(gt=0)] = 3600
    seed: int = 0
    collision_distance_m: Annotated[float, Field(ge=0)] = 0.0
    land_range_m: Positive = 2000.0


class Scenario(_Strict):
    """One scenario: ships, map, land and run settings.

    Attributes:
        name: scenario name (the key under the ``scenarios`` root).
        ships: the ships, in file order.
        map: the map root.
        land: obstacle polygons, each ``[[x, y], ...]`` with at least three corners [m].
        land_files: GeoJSON files of land polygons (``land: [{file: coast.geojson}]``; paths
            relative to the scenario file, stored absolute once loaded).
        simulation: run settings.
    """

    name: str = Field(min_length=1)
    ships: tuple[ShipSpec, ...] = Field(min_length=1)
    map: MapSpec = Field(default_factory=MapSpec)
    land: tuple[tuple[Point, ...], ...] = ()
    land_files: tuple[str, ...] = ()
    simulation: SimulationSpec = Field(default_factory=SimulationSpec)

    @model_validator(mode="after")
    def _unique_ids(self) -> Scenario:
        seen: set[str] = set()
        for ship in self.ships:
            if ship.id in seen:
                raise ValueError(f"duplicate ship id {ship.id!r}")
            seen.add(ship.id)
        for k, poly in enumerate(self.land):
            if len(poly) < 3:
                raise ValueError(
                    f"land obstacle #{k} has {len(poly)} corners; at least 3 are needed"
                )
        return self

    def ship(self, ship_id: str) -> ShipSpec:
        """The ship named ``ship_id``."""
        for s in self.ships:
            if s.id == ship_id:
                return s
        raise KeyError(ship_id)

    def to_dict(self) -> dict[str, Any]:
        """Plain data of the scenario file format (only fields that differ from the defaults)."""
        ships = [s.model_dump(exclude_defaults=True, mode="json") for s in self.ships]
        out: dict[str, Any] = {"scenarios": {self.name: {"ships": ships}}}
        m = self.map.model_dump(exclude_defaults=True, mode="json")
        if m:
            out["map"] = m
        if self.land or self.land_files:
            out["land"] = [[list(p) for p in poly] for poly in self.land] + [
                {"file": f} for f in self.land_files
            ]
        sim = self.simulation.model_dump(exclude_defaults=True, mode="json")
        if sim:
            out["simulation"] = sim
        return out
