"""Immutable simulation state: every ship of every scenario in one struct-of-arrays.

Frames and units (said once, kept everywhere): x points north, y points east, both in metres;
heading ``psi`` is measured clockwise from north in radians; surge ``u`` is along the bow, sway
``v`` to starboard (m/s); yaw rate ``r`` is positive turning to starboard (rad/s); rudder ``delta``
is positive to starboard (a positive rudder angle turns the ship to starboard); propeller
revolutions ``n`` are in revolutions per second inside (rpm only at the edges).

The dynamic state (:class:`SimState`) and the static ship parameters (:class:`ShipParams`) are
apart: stepping makes a new ``SimState`` that shares the same ``ShipParams`` object by reference.

All arrays are read-only. ``pickle`` and ``copy.deepcopy`` rebuild the objects through their
constructors (``__reduce__``), so the copies are read-only too.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np

from shiplab.core.angles import wrap_2pi
from shiplab.core.layout import C, F, ShipStatus

if TYPE_CHECKING:  # the layers above that fill ShipParams.world
    from shiplab.sim.batch_world import BatchWorld
    from shiplab.world.world import World

__all__ = ["C", "F", "ShipParams", "ShipStatus", "SimState"]


def _frozen(a: Any, dtype: Any) -> np.ndarray:
    """A read-only C-ordered array of ``dtype``, copied where needed.

    Copied when the input could still be written by its owner, or is laid out otherwise (the
    compiled step takes one array type).
    """
    arr = np.asarray(a, dtype=dtype)
    base = arr.base
    if (
        arr.flags.writeable
        or (isinstance(base, np.ndarray) and base.flags.writeable)
        or not arr.flags.c_contiguous
    ):
        arr = np.array(arr, dtype=dtype, copy=True, order="C")
        arr.setflags(write=False)
    return arr


_NO_ENV = np.zeros((0, 0))
_NO_ENV.setflags(write=False)
_NO_GRID = np.zeros(0)
_NO_GRID.setflags(write=False)
_NO_TRACK = np.zeros((4, 0))
_NO_TRACK.setflags(write=False)


@dataclass(frozen=True, eq=False, kw_only=True)
class ShipParams:
    """Static ship parameters, shared by reference between all states of a run.

    Attributes:
        ids: ``n_ships`` ship ids, unique within each scenario.
        scenario_names: name of each scenario index.
        table: ``(C.COUNT, n_ships)`` float64 static parameters, one row per quantity (rows in
            :class:`C`): length [m], width [m], mass [kg], rudder limit [rad] and rate [rad/s],
            revolution limits [rev/s] and rate [rev/s^2], speed limits [m/s], arrival radius [m],
            controller data, scenario index, route length, model id, then ``C.N_COEF`` rows of the
            ship's model coefficients (named by the model's ``coef_names``, NaN-padded).
        route: ``(n_ships, max_points, 2)`` float64 waypoints then destination, x north / y east
            [m].
        models: the dynamics-model name of each ship.
        world: the batch's static surroundings (:class:`shiplab.sim.batch_world.BatchWorld`:
            land, land ranges, seeds, sensors), a bare :class:`shiplab.world.World`, or
            ``None`` for open water.
        dt: default step length [s].
        env: ``(E.COUNT, n_ships)`` float64 current, wind and waves of each ship (rows in
            :class:`shiplab.physics.sea.E`), or ``(0, 0)`` when every ship is in calm
            water (``C.ENV`` 0).
        env_grid: ``(n,)`` float64 grids and gust harmonics that ``env`` points into.
        track: ``(4, n_fixes)`` float64 recorded fixes of the ships of model ``track``, one
            column per fix (rows time [s], x north [m], y east [m], heading [rad]); each such
            ship's coefficient rows say where its fixes start and how many there are
            (:mod:`shiplab.physics.models.track`); ``(4, 0)`` without track ships.
    """

    ids: tuple[str, ...]
    scenario_names: tuple[str, ...]
    table: np.ndarray
    route: np.ndarray
    models: tuple[str, ...]
    world: BatchWorld | World | None = None
    dt: float = 1.0
    env: np.ndarray = field(default_factory=lambda: _NO_ENV)
    env_grid: np.ndarray = field(default_factory=lambda: _NO_GRID)
    track: np.ndarray = field(default_factory=lambda: _NO_TRACK)

    def __post_init__(self) -> None:
        n = len(self.ids)
        object.__setattr__(self, "track", _frozen(self.track, np.float64).reshape(4, -1))
        object.__setattr__(self, "env", _frozen(self.env, np.float64))
        object.__setattr__(self, "env_grid", _frozen(self.env_grid, np.float64))
        object.__setattr__(self, "table", _frozen(self.table, np.float64))
        route = np.asarray(self.route, dtype=np.float64).reshape(n, -1, 2)
        object.__setattr__(self, "route", _frozen(route, np.float64))
        if self.table.shape != (C.COUNT, n):
            raise ValueError(f"table must have shape {(C.COUNT, n)}, got {self.table.shape}")
        if len(self.models) != n:
            raise ValueError("models must name one dynamics model per ship")
        object.__setattr__(self, "dt", float(self.dt))

    @property
    def n_ships(self) -> int:
        """Number of ships, over all scenarios."""
        return len(self.ids)

    @property
    def n_scenarios(self) -> int:
        """Number of scenarios sharing these parameters."""
        return len(self.scenario_names)

    @property
    def common(self) -> np.ndarray:
        """``(C.COEF0, n_ships)`` the model-independent rows of ``table``."""
        return self.table[: C.COEF0]

    @property
    def coef(self) -> np.ndarray:
        """``(C.N_COEF, n_ships)`` the model-coefficient rows of ``table``."""
        return self.table[C.COEF0 :]

    @property
    def scenario(self) -> np.ndarray:
        """``(n_ships,)`` int32 scenario index of each ship."""
        return self.table[C.SCENARIO].astype(np.int32)

    @property
    def n_route(self) -> np.ndarray:
        """``(n_ships,)`` int32 number of route points (0: no destination)."""
        return self.table[C.N_ROUTE].astype(np.int32)

    @property
    def length(self) -> np.ndarray:
        """``(n_ships,)`` length overall [m]."""
        return self.table[C.LENGTH]

    @property
    def width(self) -> np.ndarray:
        """``(n_ships,)`` breadth [m]."""
        return self.table[C.WIDTH]

    @property
    def destination(self) -> np.ndarray:
        """``(n_ships, 2)`` final route point [m]; NaN where a ship has no destination."""
        out = np.full((self.n_ships, 2), np.nan)
        n_route = self.n_route
        idx = np.nonzero(n_route > 0)[0]
        out[idx] = self.route[idx, n_route[idx] - 1]
        return out

    def index_of(self, ship_id: str, scenario: int | str = 0) -> int:
        """Position of ship ``ship_id`` of ``scenario`` (index or name) in the state arrays."""
        s = self.scenario_names.index(scenario) if isinstance(scenario, str) else scenario
        for i, (sid, sc) in enumerate(zip(self.ids, self.scenario, strict=True)):
            if sid == ship_id and sc == s:
                return i
        raise KeyError(f"no ship {ship_id!r} in scenario {s}")

    def __reduce__(self) -> tuple[Any, ...]:
        fields = {
            "ids": self.ids,
            "scenario_names": self.scenario_names,
            "table": self.table,
            "route": self.route,
            "models": self.models,
            "world": self.world,
            "dt": self.dt,
            "env": self.env,
            "env_grid": self.env_grid,
            "track": self.track,
        }
        return (_rebuild, (ShipParams, fields))


@dataclass(frozen=True, eq=False, kw_only=True)
class SimState:
    """The dynamic state of all ships at one instant.

    Attributes:
        data: ``(F.COUNT, n_ships)`` float64 dynamic fields, one row per field (rows in :class:`F`):
            position ``x``, ``y`` [m]; heading ``psi`` [rad]; ``u``, ``v`` [m/s]; ``r`` [rad/s];
            rudder ``delta`` [rad]; revolutions ``n`` [rev/s]; the standing orders (rudder [rad],
            revolutions [rev/s], heading set-point [rad] or NaN, speed set-point [m/s] or NaN), the
            heading controller's integral [rad s], the status code, the autopilot flag and the
            route-point index (the last three as floats; see ``status``, ``autopilot``,
            ``waypoint`` for typed views).
        t: simulated time [s].
        step_index: number of steps taken since the initial state.
        params: the static :class:`ShipParams`, shared by reference.
    """

    data: np.ndarray
    t: float = 0.0
    step_index: int = 0
    params: ShipParams

    def __post_init__(self) -> None:
        n = self.params.n_ships
        data = _frozen(self.data, np.float64)
        if data.shape != (F.COUNT, n):
            raise ValueError(f"data must have shape {(F.COUNT, n)}, got {data.shape}")
        object.__setattr__(self, "data", data)
        object.__setattr__(self, "t", float(self.t))
        object.__setattr__(self, "step_index", int(self.step_index))

    @classmethod
    def _trusted(cls, data: np.ndarray, t: float, step_index: int, params: ShipParams) -> SimState:
        """Fast constructor for an array the step kernel has just made (and nobody else holds)."""
        data.setflags(write=False)
        self = object.__new__(cls)
        d = self.__dict__
        d["data"] = data
        d["t"] = t
        d["step_index"] = step_index
        d["params"] = params
        return self

    def __reduce__(self) -> tuple[Any, ...]:
        fields = {
            "data": self.data,
            "t": self.t,
            "step_index": self.step_index,
            "params": self.params,
        }
        return (_rebuild, (SimState, fields))

    def replace(self, **changes: Any) -> SimState:
        """A copy with ``changes``: dataclass fields, or ``data`` row names such as ``x``, ``u``."""
        rows = {k: v for k, v in changes.items() if hasattr(F, k.upper()) and k not in ("t",)}
        rest = {k: v for k, v in changes.items() if k not in rows}
        data = np.array(rest.pop("data", self.data), dtype=np.float64, copy=True)
        for k, v in rows.items():
            data[getattr(F, k.upper())] = v
        fields: dict[str, Any] = {
            "data": data,
            "t": self.t,
            "step_index": self.step_index,
            "params": self.params,
        }
        fields.update(rest)
        return SimState(**fields)

    # --- named views of the rows -------------------------------------------------------------
    @property
    def n_ships(self) -> int:
        """Number of ships, over all scenarios (as in ``params``)."""
        return self.params.n_ships

    @property
    def x(self) -> np.ndarray:
        """``(n_ships,)`` north position [m]."""
        return self.data[F.X]

    @property
    def y(self) -> np.ndarray:
        """``(n_ships,)`` east position [m]."""
        return self.data[F.Y]

    @property
    def psi(self) -> np.ndarray:
        """``(n_ships,)`` heading [rad], clockwise from north, in [0, 2 pi)."""
        return self.data[F.PSI]

    @property
    def u(self) -> np.ndarray:
        """``(n_ships,)`` surge speed [m/s]."""
        return self.data[F.U]

    @property
    def v(self) -> np.ndarray:
        """``(n_ships,)`` sway speed [m/s], positive to starboard."""
        return self.data[F.V]

    @property
    def r(self) -> np.ndarray:
        """``(n_ships,)`` yaw rate [rad/s], positive to starboard."""
        return self.data[F.R]

    @property
    def delta(self) -> np.ndarray:
        """``(n_ships,)`` rudder angle [rad], positive to starboard."""
        return self.data[F.DELTA]

    @property
    def n(self) -> np.ndarray:
        """``(n_ships,)`` propeller revolutions [rev/s]."""
        return self.data[F.N]

    @property
    def position(self) -> np.ndarray:
        """``(n_ships, 2)`` position (x north, y east) [m]."""
        return self.data[F.X : F.Y + 1].T

    @property
    def speed(self) -> np.ndarray:
        """``(n_ships,)`` speed over ground [m/s]."""
        return np.hypot(self.data[F.U], self.data[F.V])

    @property
    def course(self) -> np.ndarray:
        """``(n_ships,)`` course over ground [rad], clockwise from north, in [0, 2 pi)."""
        return wrap_2pi(self.data[F.PSI] + np.arctan2(self.data[F.V], self.data[F.U]))

    @property
    def status(self) -> np.ndarray:
        """``(n_ships,)`` int8 :class:`ShipStatus` code of each ship."""
        return self.data[F.STATUS].astype(np.int8)

    @property
    def autopilot(self) -> np.ndarray:
        """``(n_ships,)`` bool, whether the autopilot steers the ship along its route."""
        return self.data[F.AUTOPILOT] != 0.0

    @property
    def waypoint(self) -> np.ndarray:
        """``(n_ships,)`` int32 index of the route point each ship is heading for."""
        return self.data[F.WAYPOINT].astype(np.int32)

    @property
    def scenario(self) -> np.ndarray:
        """``(n_ships,)`` scenario index of each ship (static, from ``params``)."""
        return self.params.scenario

    @property
    def done(self) -> bool:
        """True when no ship is still sailing."""
        return not bool(np.any(self.data[F.STATUS] == ShipStatus.SAILING))

    def _repr_html_(self) -> str:
        from shiplab.core.svg import state_svg

        return state_svg(self)

    def __repr__(self) -> str:
        return (
            f"SimState(t={self.t:g} s, step={self.step_index}, n_ships={self.n_ships}, "
            f"n_scenarios={self.params.n_scenarios})"
        )


def _rebuild(cls: type, fields: dict[str, Any]) -> Any:
    return cls(**fields)
