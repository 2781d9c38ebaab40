"""What does not change along a timeline: ship ids and sizes, routes, land, sensor shapes.

One :class:`StaticInfo` serves every view (the notebook player and the viewer), whether the
timeline comes from a run's :class:`~shiplab.core.state.ShipParams` or from a records table.
Records keep no hull sizes: a ship of a records table takes its sizes from ``length_m`` /
``width_m`` columns when the table has them, else from the matching ship of the scenarios it
came from, else the nominal :data:`DEFAULT_LENGTH_M` x :data:`DEFAULT_WIDTH_M` (and the bow a
third of the length ahead of the reference point: the thesis's pivot point).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field, fields
from functools import cached_property
from typing import Any

import numpy as np
import pandas as pd
import shapely

from shiplab.analysis.records import hull_gaps
from shiplab.core.hull import hull_corners
from shiplab.core.layout import C, F
from shiplab.core.state import ShipParams
from shiplab.scenario.schema import Scenario, ShipSpec

__all__ = [
    "DEFAULT_LENGTH_M",
    "DEFAULT_RUDDER_MAX",
    "DEFAULT_WIDTH_M",
    "REPLAY_AGENTS",
    "REPLAY_MODELS",
    "StaticInfo",
    "is_replay_ship",
    "land_polygons",
    "map_origin",
    "scene_extent",
    "sensor_shapes",
]

REPLAY_AGENTS = frozenset({"ais_replay"})
"""Agents that replay recorded traffic (AIS): their ships are drawn as replay ships."""
REPLAY_MODELS = frozenset({"track"})
"""Dynamics models that replay a recorded track: their ships are drawn as replay ships."""


def is_replay_ship(spec: ShipSpec) -> bool:
    """Whether a scenario ship replays recorded traffic (the one place that decides it).

    A replay ship is driven by the ``ais_replay`` agent or sails the ``track`` model; the views
    draw it as an AIS target (hollow, grey-edged), apart from the simulated own ships.

    Examples:
        >>> from shiplab.scenario.schema import ShipSpec
        >>> is_replay_ship(ShipSpec(id="a", preset="lifeboat", position=(0, 0)))
        False
    """
    return spec.agent in REPLAY_AGENTS or spec.model in REPLAY_MODELS


def map_origin(scenarios: Sequence[Scenario]) -> tuple[float, float] | None:
    """``(lat, lon)`` [deg] of the first scenario's ``[0, 0]`` on the Earth, or None.

    The map's ``origin``, else the centre of its first coast's box (the plane its coast land
    lies in, :attr:`shiplab.scenario.schema.Scenario.earth_origin`).
    """
    for sc in scenarios[:1]:
        o = sc.earth_origin
        if o is not None:
            return (float(o.lat), float(o.lon))
    return None


def _replay_flags(keys: Sequence[tuple[str, str]], scenarios: Sequence[Scenario]) -> np.ndarray:
    """``(n,)`` bool: whether the ship ``(scenario name, ship id)`` of each key is a replay ship."""
    specs = {(sc.name, ship.id): ship for sc in scenarios for ship in sc.ships}
    return np.array([(k in specs and is_replay_ship(specs[k])) for k in keys], dtype=bool).reshape(
        len(keys)
    )


DEFAULT_LENGTH_M = 100.0
"""Hull length of a records ship with no size columns and no scenario ship [m]."""
DEFAULT_WIDTH_M = 16.0
"""Hull breadth of a records ship with no size columns and no scenario ship [m]."""
DEFAULT_RUDDER_MAX = math.radians(35.0)
"""Rudder limit of a records ship with no scenario ship [rad] (the schema's default)."""


@dataclass(frozen=True, eq=False, kw_only=True)
class StaticInfo:
    """The static facts of the ships and the world that a timeline's views draw.

    Attributes:
        ids: ``n_ships`` ship ids.
        scenario_names: name of each scenario index.
        scenario: ``(n_ships,)`` int scenario index of each ship.
        length: ``(n_ships,)`` length overall [m].
        width: ``(n_ships,)`` breadth [m].
        bow: ``(n_ships,)`` distance from the reference point forward to the bow [m].
        rudder_max: ``(n_ships,)`` rudder limit [rad] (the range of a manual rudder order).
        route: ``(n_ships, max_points, 2)`` waypoints then destination, x north / y east [m].
        n_route: ``(n_ships,)`` int number of valid route points (0: no destination).
        land: land and obstacle polygons (shapely, holes allowed), x north / y east [m].
        dt: step length [s].
        lidar_range: ``(n_ships,)`` lidar range [m] of the ships whose scenario enables the
            lidar, NaN elsewhere.
        camera: ``(n_ships, 2)`` camera half-angle [rad] and range [m] where the scenario
            enables the camera, NaN elsewhere.
        exact_sizes: False when some hull size is nominal (records without it).
        replay: ``(n_ships,)`` bool, True for the ships that replay recorded traffic
            (:func:`is_replay_ship`; all False when unknown).
        origin: ``(lat, lon)`` [deg] of ``[0, 0]`` (:func:`map_origin`), or None: no geography.

    Examples:
        >>> import shiplab
        >>> sc = shiplab.ScenarioBuilder("go").ship("boat", preset="lifeboat", position=(0, 0),
        ...       speed_kn=10).build()
        >>> df = shiplab.simulate(sc, steps=5).to_dataframe()
        >>> StaticInfo.from_records(df, [sc]).length.tolist()  # the lifeboat's pilot card
        [16.0]
        >>> nominal = StaticInfo.from_records(df)
        >>> nominal.length.tolist(), nominal.width.tolist(), nominal.exact_sizes
        ([100.0], [16.0], False)
    """

    ids: tuple[str, ...]
    scenario_names: tuple[str, ...]
    scenario: np.ndarray
    length: np.ndarray
    width: np.ndarray
    bow: np.ndarray
    rudder_max: np.ndarray
    route: np.ndarray
    n_route: np.ndarray
    land: tuple[Any, ...]
    dt: float
    lidar_range: np.ndarray
    camera: np.ndarray
    exact_sizes: bool = True
    replay: np.ndarray = field(default_factory=lambda: np.zeros(0, dtype=bool))
    origin: tuple[float, float] | None = None

    def __post_init__(self) -> None:
        if len(self.replay) != len(self.ids):  # not given: no replay ships
            object.__setattr__(self, "replay", np.zeros(len(self.ids), dtype=bool))
        for f in fields(self):
            value = getattr(self, f.name)
            if isinstance(value, np.ndarray):
                arr = np.array(value)
                arr.setflags(write=False)
                object.__setattr__(self, f.name, arr)

    @property
    def n_ships(self) -> int:
        """Number of ships."""
        return len(self.ids)

    @property
    def labels(self) -> tuple[str, ...]:
        """``n_ships`` display names: ``scenario/id`` when there are several scenarios."""
        if len(self.scenario_names) <= 1:
            return self.ids
        names = self.scenario_names
        return tuple(f"{names[s]}/{i}" for i, s in zip(self.ids, self.scenario, strict=True))

    @property
    def routes(self) -> tuple[np.ndarray, ...]:
        """``n_ships`` arrays ``(n_points, 2)`` of each ship's route points [m] (may be empty)."""
        return tuple(self.route[i, : int(self.n_route[i])] for i in range(self.n_ships))

    @property
    def destination(self) -> np.ndarray:
        """``(n_ships, 2)`` final route point [m]; NaN where a ship has none."""
        out = np.full((self.n_ships, 2), np.nan)
        idx = np.nonzero(self.n_route > 0)[0]
        out[idx] = self.route[idx, self.n_route[idx] - 1]
        return out

    @property
    def has_sensor_shapes(self) -> bool:
        """Whether any ship has a lidar or a camera to draw."""
        return bool(np.any(np.isfinite(self.lidar_range)) or np.any(np.isfinite(self.camera)))

    @cached_property
    def land_geometry(self) -> Any:
        """All land polygons as one valid shapely geometry (x north, y east), or None."""
        if not self.land:
            return None
        return shapely.make_valid(shapely.union_all(list(self.land)))

    def corners(self, frame: np.ndarray) -> np.ndarray:
        """``(n_ships, 4, 2)`` hull corners [m] of every ship in ``frame`` (``(F.COUNT, n)``)."""
        return hull_corners(frame[F.X], frame[F.Y], frame[F.PSI], self.length, self.width, self.bow)

    def gaps(self, frame: np.ndarray, i: int) -> tuple[int, float, float]:
        """Ship ``i``'s closest ship and gaps in ``frame``: what the panel and the viewer show.

        The same definitions as the records (:func:`shiplab.analysis.records.hull_gaps`): the
        closest ship is the one of the same scenario closest by centre, its gap hull to hull;
        the land gap is from the hull outline to the nearest land.

        Returns:
            ``(closest ship index or -1 when alone, hull-to-hull gap to it [m] (NaN when
            alone), hull-to-land gap [m] (NaN without land))``.
        """
        c = self.corners(frame)
        n = np.arange(self.n_ships)
        same = np.nonzero((self.scenario == self.scenario[i]) & (n != i))[0]
        j, gap_ship = -1, math.nan
        if same.size:
            d = np.hypot(frame[F.X, same] - frame[F.X, i], frame[F.Y, same] - frame[F.Y, i])
            j = int(same[int(np.argmin(d))])
            gap_ship = float(hull_gaps(c[i], c[j]))
        land = self.land_geometry
        gap_land = (
            math.nan if land is None else float(shapely.distance(shapely.Polygon(c[i]), land))
        )
        return j, gap_ship, gap_land

    @classmethod
    def from_params(cls, params: ShipParams, scenarios: Sequence[Scenario] = ()) -> StaticInfo:
        """From the static parameters of a run (and the land of its world or scenarios)."""
        tb = params.table
        lidar, camera = sensor_shapes(params.world, params.n_ships)
        return cls(
            ids=params.ids,
            scenario_names=params.scenario_names,
            scenario=params.scenario.astype(np.int64),
            length=tb[C.LENGTH],
            width=tb[C.WIDTH],
            bow=tb[C.BOW],
            rudder_max=tb[C.RUDDER_MAX],
            route=params.route,
            n_route=params.n_route.astype(np.int64),
            land=land_polygons(scenarios, params.world),
            dt=params.dt,
            lidar_range=lidar,
            camera=camera,
            replay=_replay_flags(
                [
                    (params.scenario_names[k], i)
                    for k, i in zip(params.scenario, params.ids, strict=True)
                ],
                scenarios,
            ),
            origin=map_origin(scenarios),
        )

    @classmethod
    def from_records(cls, df: pd.DataFrame, scenarios: Sequence[Scenario] = ()) -> StaticInfo:
        """From a records table and the scenarios it came from (see the module docstring).

        Ships are in the order of their first row; a ship of the table that no scenario has
        keeps the nominal size, no route, no sensors and the default rudder limit.
        """
        keys = ship_keys(df)
        names = tuple(dict.fromkeys(s for s, _ in keys))
        params = _scenario_params(scenarios)
        j = np.array([_index_in(params, scen, ship) for scen, ship in keys], dtype=np.int64)
        found = j >= 0
        n = len(keys)
        length = np.full(n, DEFAULT_LENGTH_M)
        width = np.full(n, DEFAULT_WIDTH_M)
        bow = np.full(n, math.nan)
        rudder = np.full(n, DEFAULT_RUDDER_MAX)
        route = np.zeros((n, 1, 2))
        n_route = np.zeros(n, dtype=np.int64)
        lidar, camera = np.full(n, np.nan), np.full((n, 2), np.nan)
        if params is not None:
            tb, k = params.table, j[found]
            length[found], width[found], bow[found] = tb[C.LENGTH, k], tb[C.WIDTH, k], tb[C.BOW, k]
            rudder[found] = tb[C.RUDDER_MAX, k]
            route = np.zeros((n, params.route.shape[1], 2))
            route[found], n_route[found] = params.route[k], params.n_route[k]
            p_lidar, p_camera = sensor_shapes(params.world, params.n_ships)
            lidar[found], camera[found] = p_lidar[k], p_camera[k]
        first = df.drop_duplicates(["scenario", "ship"])
        for col, out in (("length_m", length), ("width_m", width)):
            if col in first.columns:
                out[:] = first[col].to_numpy(dtype=np.float64)
        sized = "length_m" in first.columns and "width_m" in first.columns
        bow = np.where(np.isnan(bow), length / 3.0, bow)
        return cls(
            ids=tuple(ship for _, ship in keys),
            scenario_names=names,
            scenario=np.array([names.index(s) for s, _ in keys], dtype=np.int64),
            length=length,
            width=width,
            bow=bow,
            rudder_max=rudder,
            route=route,
            n_route=n_route,
            land=land_polygons(scenarios, params.world if params is not None else None),
            dt=_records_dt(df),
            lidar_range=lidar,
            camera=camera,
            exact_sizes=sized or bool(np.all(found)),
            replay=_replay_flags(keys, scenarios),
            origin=map_origin(scenarios),
        )


def ship_keys(df: pd.DataFrame) -> list[tuple[str, str]]:
    """The ``(scenario, ship)`` of each ship of a records table, in the order of first rows."""
    first = df.drop_duplicates(["scenario", "ship"])
    return list(zip(first["scenario"].astype(str), first["ship"].astype(str), strict=True))


def _scenario_params(scenarios: Sequence[Scenario]) -> ShipParams | None:
    if not scenarios:
        return None
    from shiplab.scenario.compile import make_state

    return make_state(list(scenarios)).params


def _index_in(params: ShipParams | None, scenario: str, ship: str) -> int:
    """Index of ship ``ship`` of ``scenario`` in ``params``; -1 where it has none."""
    if params is None or scenario not in params.scenario_names:
        return -1
    try:
        return params.index_of(ship, scenario)
    except KeyError:
        return -1


def _records_dt(df: pd.DataFrame) -> float:
    """The step length of a records table [s]: the median time between steps (1 s if unknown)."""
    t = np.unique(df["t"].to_numpy(dtype=np.float64))
    dt = float(np.median(np.diff(t))) if len(t) > 1 else 1.0
    return dt if math.isfinite(dt) and dt > 0 else 1.0


def land_polygons(scenarios: Sequence[Scenario], world: Any = None) -> tuple[Any, ...]:
    """Every land polygon as a shapely polygon (x north, y east [m], holes kept).

    The land of ``world`` (``ShipParams.world``: an environment whose ``worlds`` have
    ``polygons``, or one world with ``polygons``) when it has any: it holds the scenarios' map
    land and ``land`` obstacles. Otherwise the scenarios' ``land`` lists.
    """
    worlds = getattr(world, "worlds", None)
    if worlds is None:
        worlds = (world,) if world is not None else ()
    out: list[Any] = []
    seen: set[int] = set()
    for w in worlds:
        polys = getattr(w, "polygons", None)
        if polys is None or id(w) in seen:
            continue
        seen.add(id(w))
        for poly in polys:
            geom = poly if hasattr(poly, "geom_type") else shapely.Polygon(np.asarray(poly)[:, :2])
            out.extend(g for g in getattr(geom, "geoms", [geom]) if g.geom_type == "Polygon")
    if not out:
        for sc in scenarios:
            out.extend(shapely.Polygon(np.asarray(poly, dtype=np.float64)) for poly in sc.land)
    return tuple(out)


def sensor_shapes(world: Any, n_ships: int) -> tuple[np.ndarray, np.ndarray]:
    """``(lidar_range (n,), camera (n, 2))`` from ``world.sensors``.

    ``world.sensors`` is the :class:`~shiplab.sim.batch_world.BatchWorld`'s one sensor setting
    per ship: the lidar range [m] and the camera half-angle [rad] and range [m] of the ships that
    enable them, NaN elsewhere (and everywhere when the world has no sensor settings).
    """
    lidar = np.full(n_ships, np.nan)
    camera = np.full((n_ships, 2), np.nan)
    specs = getattr(world, "sensors", None) if world is not None else None
    if specs is None or len(specs) != n_ships:
        return lidar, camera
    for i, spec in enumerate(specs):
        ld = getattr(spec, "lidar", None)
        if ld is not None and getattr(ld, "enabled", False):
            lidar[i] = float(ld.range_m)
        cam = getattr(spec, "camera", None)
        if cam is not None and getattr(cam, "enabled", False):
            camera[i] = (math.radians(float(cam.half_angle_deg)), float(cam.range_m))
    return lidar, camera


def scene_extent(
    static: StaticInfo, timeline: Any, margin: float = 0.15
) -> tuple[float, float, float, float]:
    """``(x_min, x_max, y_min, y_max)`` [m] (x north, y east) around everything recorded.

    The bounds hold every recorded position of ``timeline`` (a
    :class:`~shiplab.replay.timeline.Timeline`), route point and land corner, widened by
    ``margin`` of the span (at least 300 m each way). The viewer's scene and the views'
    graticule cover it.
    """
    st = timeline.window(0, len(timeline))
    pts = [np.stack([st[:, F.X].ravel(), st[:, F.Y].ravel()], axis=1)]
    pts += [r for r in static.routes if len(r)]
    pts += [np.asarray(p.exterior.coords) for p in static.land]
    allp = np.vstack(pts)
    allp = allp[np.isfinite(allp).all(axis=1)]  # a ship missing steps has no position there
    if not len(allp):
        allp = np.zeros((1, 2))
    lo, hi = allp.min(axis=0), allp.max(axis=0)
    pad = np.maximum(margin * (hi - lo), 300.0)
    return (lo[0] - pad[0], hi[0] + pad[0], lo[1] - pad[1], hi[1] + pad[1])
