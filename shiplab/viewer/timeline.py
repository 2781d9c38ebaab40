"""What the viewer shows: the static fleet (sizes, routes, land) and a timeline of frames.

A frame is one ``(F.COUNT, n_ships)`` state array (rows of :class:`shiplab.core.state.F`), from a
:class:`~shiplab.analysis.trajectory.Trajectory`, from a records table (:func:`shiplab.load_records`) or from
a live simulation that appends to the timeline while the viewer plays it. The viewer never
simulates from a replay; it only indexes frames.
"""

from __future__ import annotations

import math
import threading
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
import pandas as pd
import shapely

from shiplab.analysis.records import STATUS_NAMES
from shiplab.analysis.trajectory import Trajectory
from shiplab.core.layout import C, F
from shiplab.core.state import ShipParams
from shiplab.core.units import KNOT
from shiplab.scenario.schema import Scenario

__all__ = [
    "DEFAULT_LENGTH_M",
    "DEFAULT_WIDTH_M",
    "Fleet",
    "Timeline",
    "fleet_from_params",
    "fleet_from_records",
    "land_polygons",
    "timeline_from_records",
    "timeline_from_trajectory",
]

DEFAULT_LENGTH_M = 100.0
"""Hull length drawn for a records file that carries no sizes and comes with no scenario [m]."""
DEFAULT_WIDTH_M = 16.0
"""Hull breadth drawn for a records file that carries no sizes and comes with no scenario [m]."""


@dataclass(frozen=True, eq=False, kw_only=True)
class Fleet:
    """Static facts about the ships and the world that the viewer draws.

    Attributes:
        ids: ``n_ships`` ship ids.
        labels: ``n_ships`` display names (``scenario/id`` when several scenarios are shown).
        scenario: ``(n_ships,)`` int scenario index of each ship.
        length: ``(n_ships,)`` length overall [m].
        width: ``(n_ships,)`` breadth [m].
        bow: ``(n_ships,)`` distance from the reference point forward to the bow [m].
        rudder_max_deg: ``(n_ships,)`` rudder limit [deg] (the range of the manual rudder order).
        routes: ``n_ships`` arrays ``(n_points, 2)`` of waypoints then destination, x north /
            y east [m] (empty when a ship has no destination).
        land: land and obstacle polygons (shapely, holes allowed), x north / y east [m].
        lidar_range: ``(n_ships,)`` lidar range [m] of the ships whose scenario enables the
            lidar (``ShipSpec.sensors.lidar``), NaN elsewhere; None: no sensor settings known.
        camera: ``(n_ships, 2)`` camera half-angle [rad] and range [m] where the scenario
            enables the camera, NaN elsewhere; None: no sensor settings known.
    """

    ids: tuple[str, ...]
    labels: tuple[str, ...]
    scenario: np.ndarray
    length: np.ndarray
    width: np.ndarray
    bow: np.ndarray
    rudder_max_deg: np.ndarray
    routes: tuple[np.ndarray, ...]
    land: tuple[Any, ...] = ()
    lidar_range: np.ndarray | None = None
    camera: np.ndarray | None = None

    @property
    def n_ships(self) -> int:
        return len(self.ids)

    @property
    def has_sensor_shapes(self) -> bool:
        """Whether any ship has a lidar or a camera to draw."""
        lid = self.lidar_range is not None and bool(np.any(np.isfinite(self.lidar_range)))
        cam = self.camera is not None and bool(np.any(np.isfinite(self.camera[:, 1])))
        return lid or cam


def sensor_settings(world: Any, n_ships: int) -> tuple[np.ndarray, np.ndarray]:
    """``(lidar_range (n,), camera (n, 2))`` from ``world.sensors`` (the
    :class:`~shiplab.sim.environment.Environment`'s one :class:`SensorsSpec` per ship): the
    lidar range [m] and the camera half-angle [rad] and range [m] of the ships that enable them,
    NaN elsewhere (and everywhere when the world has no sensor settings)."""
    lidar = np.full(n_ships, np.nan)
    camera = np.full((n_ships, 2), np.nan)
    specs = getattr(world, "sensors", None) if world is not None else None
    if specs is None or len(specs) != n_ships:
        return lidar, camera
    for i, spec in enumerate(specs):
        ld = getattr(spec, "lidar", None)
        if ld is not None and ld.enabled:
            lidar[i] = float(ld.range_m)
        cam = getattr(spec, "camera", None)
        if cam is not None and cam.enabled:
            camera[i] = (math.radians(float(cam.half_angle_deg)), float(cam.range_m))
    return lidar, camera


def land_polygons(scenarios: Sequence[Scenario], world: Any = None) -> tuple[Any, ...]:
    """Every land polygon as a shapely polygon (x north, y east [m]).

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


def fleet_from_params(params: ShipParams, scenarios: Sequence[Scenario] = ()) -> Fleet:
    """The fleet of a state's static parameters (and the land of its scenarios and world)."""
    tb = params.table
    n_route = params.n_route
    several = params.n_scenarios > 1
    scen = params.scenario
    lidar, camera = sensor_settings(params.world, params.n_ships)
    labels = tuple(
        f"{params.scenario_names[s]}/{i}" if several else i
        for i, s in zip(params.ids, scen, strict=True)
    )
    return Fleet(
        ids=params.ids,
        labels=labels,
        scenario=scen.astype(np.int64),
        length=np.array(tb[C.LENGTH]),
        width=np.array(tb[C.WIDTH]),
        bow=np.array(tb[C.BOW]),
        rudder_max_deg=np.degrees(tb[C.RUDDER_MAX]),
        routes=tuple(np.array(params.route[i, : n_route[i]]) for i in range(params.n_ships)),
        land=land_polygons(scenarios, params.world),
        lidar_range=lidar,
        camera=camera,
    )


class Timeline:
    """Frames in time order, safe to read while another thread appends (live mode).

    Args:
        times: initial frame times [s].
        frames: initial ``(F.COUNT, n_ships)`` state arrays, one per time.
    """

    def __init__(self, times: Sequence[float], frames: Sequence[np.ndarray]):
        if len(times) != len(frames) or not len(times):
            raise ValueError("a timeline needs at least one frame and one time per frame")
        self._lock = threading.Lock()
        self._times: list[float] = [float(t) for t in times]
        self._frames: list[np.ndarray] = list(frames)

    def __len__(self) -> int:
        return len(self._times)

    @property
    def t_first(self) -> float:
        """Time of the first frame [s]."""
        return self._times[0]

    @property
    def t_last(self) -> float:
        """Time of the last frame [s]."""
        with self._lock:
            return self._times[-1]

    def time(self, k: int) -> float:
        """Time of frame ``k`` [s]."""
        with self._lock:
            return self._times[k]

    def frame(self, k: int) -> np.ndarray:
        """The ``(F.COUNT, n_ships)`` state array of frame ``k``."""
        with self._lock:
            return self._frames[k]

    def index_at(self, t: float) -> int:
        """Index of the last frame at or before ``t`` [s] (0 before the first)."""
        with self._lock:
            k = int(np.searchsorted(np.asarray(self._times), t + 1e-9, side="right")) - 1
        return max(k, 0)

    def window(self, k0: int, k1: int) -> np.ndarray:
        """``(k1 - k0, F.COUNT, n_ships)`` the frames ``k0 .. k1 - 1`` stacked."""
        with self._lock:
            return np.stack(self._frames[k0:k1])

    def append(self, t: float, frame: np.ndarray) -> None:
        """Add a frame at the end (time must grow)."""
        with self._lock:
            if t <= self._times[-1]:
                raise ValueError(f"frame time {t} does not follow {self._times[-1]}")
            self._times.append(float(t))
            self._frames.append(frame)

    def truncate(self, n: int) -> None:
        """Keep only the first ``n >= 1`` frames (a branch point in live mode)."""
        with self._lock:
            n = max(1, n)
            del self._times[n:]
            del self._frames[n:]


def timeline_from_trajectory(traj: Trajectory) -> Timeline:
    """The frames of a run."""
    stack = traj.stack
    return Timeline(traj.times.tolist(), [stack[k] for k in range(stack.shape[0])])


def _ship_keys(df: pd.DataFrame) -> list[tuple[str, str]]:
    first = df.drop_duplicates(["scenario", "ship"])
    return list(zip(first["scenario"].astype(str), first["ship"].astype(str), strict=True))


def timeline_from_records(df: pd.DataFrame) -> Timeline:
    """The frames of a records table (columns in :mod:`shiplab.analysis.records`), one per step.

    Every dynamic field the records carry is restored (SI, radians); the heading controller's
    integral, which records do not keep, is zero.
    """
    keys = _ship_keys(df)
    steps, row_t = np.unique(df["step"].to_numpy(), return_inverse=True)
    ship_of = {k: i for i, k in enumerate(keys)}
    row_s = np.array(
        [ship_of[k] for k in zip(df["scenario"].astype(str), df["ship"].astype(str), strict=True)]
    )
    n_t, n = len(steps), len(keys)

    def col(name: str) -> np.ndarray:
        out = np.full((n_t, n), np.nan)
        out[row_t, row_s] = df[name].to_numpy(dtype=np.float64)
        return out

    stack = np.zeros((n_t, F.COUNT, n))
    stack[:, F.X] = col("x")
    stack[:, F.Y] = col("y")
    stack[:, F.PSI] = np.radians(col("heading_deg"))
    stack[:, F.U] = col("u")
    stack[:, F.V] = col("v")
    stack[:, F.R] = col("r")
    stack[:, F.DELTA] = np.radians(col("rudder_deg"))
    stack[:, F.N] = col("rpm") / 60.0
    stack[:, F.RUDDER_ORDER] = np.radians(col("rudder_order_deg"))
    stack[:, F.N_ORDER] = col("rpm_order") / 60.0
    stack[:, F.HEADING_ORDER] = np.radians(col("heading_order_deg"))
    stack[:, F.SPEED_ORDER] = col("speed_order_kn") * KNOT
    codes = {name: float(k) for k, name in enumerate(STATUS_NAMES)}
    stack[:, F.STATUS][row_t, row_s] = [codes[v] for v in df["status"].astype(str)]
    stack[:, F.AUTOPILOT] = col("autopilot")
    stack[:, F.WAYPOINT] = col("waypoint")
    times = np.full(n_t, np.nan)
    times[row_t] = df["t"].to_numpy(dtype=np.float64)
    return Timeline(times.tolist(), [stack[k] for k in range(n_t)])


def fleet_from_records(df: pd.DataFrame, scenarios: Sequence[Scenario] = ()) -> Fleet:
    """The fleet of a records table.

    Sizes come from ``length_m``/``width_m`` columns when the table has them, else from a matching
    ship of ``scenarios`` (which also gives routes and land), else :data:`DEFAULT_LENGTH_M` and
    :data:`DEFAULT_WIDTH_M`; the bow is a third of the length ahead (the thesis's pivot point).
    """
    keys = _ship_keys(df)
    names = sorted({s for s, _ in keys}, key=[s for s, _ in keys].index)
    params = None
    if scenarios:
        from shiplab.scenario.compile import make_state

        params = make_state(list(scenarios)).params
    first = df.drop_duplicates(["scenario", "ship"]).set_index(["scenario", "ship"])
    sizes: dict[str, dict[Any, Any]] = {
        c: first[c].to_dict() for c in ("length_m", "width_m") if c in first.columns
    }
    n = len(keys)
    length = np.full(n, DEFAULT_LENGTH_M)
    width = np.full(n, DEFAULT_WIDTH_M)
    bow = np.full(n, math.nan)
    rudder = np.full(n, 35.0)
    routes: list[np.ndarray] = [np.zeros((0, 2)) for _ in range(n)]
    lidar = np.full(n, np.nan)
    camera = np.full((n, 2), np.nan)
    sens = sensor_settings(params.world, params.n_ships) if params is not None else None
    for i, (scen, ship) in enumerate(keys):
        if params is not None and scen in params.scenario_names:
            try:
                j = params.index_of(ship, scen)
            except KeyError:
                j = -1
            if j >= 0:
                tb = params.table
                length[i], width[i], bow[i] = tb[C.LENGTH, j], tb[C.WIDTH, j], tb[C.BOW, j]
                rudder[i] = math.degrees(tb[C.RUDDER_MAX, j])
                routes[i] = np.array(params.route[j, : params.n_route[j]])
                if sens is not None:
                    lidar[i], camera[i] = sens[0][j], sens[1][j]
        if "length_m" in sizes:
            length[i] = float(sizes["length_m"][(scen, ship)])
        if "width_m" in sizes:
            width[i] = float(sizes["width_m"][(scen, ship)])
    bow = np.where(np.isnan(bow), length / 3.0, bow)
    several = len(names) > 1
    return Fleet(
        ids=tuple(ship for _, ship in keys),
        labels=tuple(f"{s}/{i}" if several else i for s, i in keys),
        scenario=np.array([names.index(s) for s, _ in keys], dtype=np.int64),
        length=length,
        width=width,
        bow=bow,
        rudder_max_deg=rudder,
        routes=tuple(routes),
        land=land_polygons(scenarios, params.world if params is not None else None),
        lidar_range=lidar,
        camera=camera,
    )
