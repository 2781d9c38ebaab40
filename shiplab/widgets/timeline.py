"""The player's data: a timeline of recorded frames, replayed or grown live, with no widget code.

A :class:`Timeline` holds every frame the player can show as one packed array per step
(``(F.COUNT, n_ships)``, the rows of :class:`shiplab.core.state.SimState`) and, where it has them, the
:class:`SimState` objects themselves.  Three sources:

* a :class:`~shiplab.Scenario` (live): the timeline starts at ``make_state`` and grows by
  :func:`shiplab.step` under the scenario's autopilots, its scheduled orders, the agents its ships'
  ``agent:`` fields name (an :class:`~shiplab.agents.loop.AgentLoop`, merged exactly as
  :func:`shiplab.simulate` does: schedule < agents < policy), an optional policy and manual
  orders, recording each state: a live run is bit for bit ``simulate(scenario)``;
* a :class:`~shiplab.Trajectory` (replay): every state is there; :meth:`Timeline.branch` continues
  live from any of them;
* a records file or DataFrame (replay of :func:`shiplab.load_records`): the frames are rebuilt from
  the columns.  What records cannot give back: the heading controller's integral (not recorded, so
  set to NaN), the ships' hull sizes, routes and land (pass ``scenario=`` to get them; otherwise
  ships are drawn at a nominal size and without routes), and exact states: headings and angles
  went through degrees, so records cannot be re-stepped bit for bit and :meth:`Timeline.branch`
  refuses (it needs states).

Seeking only indexes recorded frames; it never re-simulates.  Only growing a live timeline past
its last frame steps the simulation.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from shiplab.agents.loop import AgentLoop
from shiplab.agents.schedule import OrderSchedule
from shiplab.analysis.records import STATUS_NAMES, load_records
from shiplab.analysis.trajectory import Trajectory
from shiplab.core.controls import Controls
from shiplab.core.layout import C, F, K
from shiplab.core.state import ShipParams, SimState
from shiplab.core.units import KNOT
from shiplab.scenario.compile import make_state
from shiplab.scenario.schema import Scenario
from shiplab.sim.engine import step

__all__ = [
    "Agent",
    "StaticInfo",
    "Timeline",
    "describe_orders",
    "frames_from_records",
    "is_ship_agent",
]

Agent = Any
"""Either a *policy*: a plain function ``f(state) -> Controls | packed array | None`` over all the
ships (as ``policy=`` of :func:`shiplab.simulate`; it overrides the ships' agents), or a *ship
agent*: a registered agent name (``"colreg"``) or an agent object with ``predict`` (the
:mod:`shiplab.agents` protocol), which replaces the ``agent:`` of the ships it is given to and is
run by the :class:`~shiplab.agents.loop.AgentLoop`."""


def is_ship_agent(agent: Agent) -> bool:
    """Whether ``agent`` is a ship agent (a name or an object with ``predict``), not a policy."""
    return isinstance(agent, str) or callable(getattr(agent, "predict", None))


@dataclass(frozen=True, eq=False, kw_only=True)
class StaticInfo:
    """What does not change along a timeline: ship names and sizes, routes, land.

    Attributes:
        ids: ``n_ships`` ship ids.
        scenario_names: name of each scenario index.
        scenario: ``(n_ships,)`` int scenario index of each ship.
        length: ``(n_ships,)`` length overall [m].
        width: ``(n_ships,)`` breadth [m].
        bow: ``(n_ships,)`` distance from the pivot point forward to the bow [m] (``L/3``).
        route: ``(n_ships, max_points, 2)`` waypoints then destination, x north / y east [m].
        n_route: ``(n_ships,)`` int number of valid route points (0: no destination).
        land: land polygons, each ``(m, 2)`` corners (x north, y east) [m].
        dt: step length [s].
        exact_sizes: False when hull sizes are nominal (records without a scenario).
        lidar_range: ``(n_ships,)`` lidar range [m]; NaN where a ship has no lidar.
        camera: ``(n_ships, 2)`` camera half opening [rad] and range [m]; NaN where none.
    """

    ids: tuple[str, ...]
    scenario_names: tuple[str, ...]
    scenario: np.ndarray
    length: np.ndarray
    width: np.ndarray
    bow: np.ndarray
    route: np.ndarray
    n_route: np.ndarray
    land: tuple[np.ndarray, ...]
    dt: float
    exact_sizes: bool = True
    lidar_range: np.ndarray | None = None
    camera: np.ndarray | None = None

    @property
    def n_ships(self) -> int:
        return len(self.ids)

    @property
    def destination(self) -> np.ndarray:
        """``(n_ships, 2)`` final route point [m]; NaN where a ship has none."""
        out = np.full((self.n_ships, 2), np.nan)
        idx = np.nonzero(self.n_route > 0)[0]
        out[idx] = self.route[idx, self.n_route[idx] - 1]
        return out

    @classmethod
    def from_params(cls, params: ShipParams, scenarios: Sequence[Scenario] = ()) -> StaticInfo:
        """From the static parameters of a run and its scenarios (for the land)."""
        tb = params.table
        lidar, camera = _sensor_shapes(params.world, params.n_ships)
        return cls(
            ids=params.ids,
            scenario_names=params.scenario_names,
            scenario=params.scenario,
            length=tb[C.LENGTH],
            width=tb[C.WIDTH],
            bow=tb[C.BOW],
            route=params.route,
            n_route=params.n_route,
            land=_land(scenarios, params.world),
            dt=params.dt,
            lidar_range=lidar,
            camera=camera,
        )


def _land(scenarios: Sequence[Scenario], world: Any) -> tuple[np.ndarray, ...]:
    """Land polygons ``(m, 2)`` [m] to draw: the world's (its ``polygons``, or those of the first
    scenario's world of an environment with ``worlds``) when it has any, else the first
    scenario's ``land`` obstacles.  Holes are not drawn."""
    worlds = getattr(world, "worlds", None)
    first = worlds[0] if worlds else world
    polys = []
    found = getattr(first, "polygons", None) if first is not None else None
    for p in found if found is not None else ():
        ring = getattr(p, "exterior", None)
        arr = np.asarray(ring.coords if ring is not None else p, dtype=np.float64)
        polys.append(arr.reshape(-1, arr.shape[-1])[:, :2])
    if not polys and scenarios:
        polys = [np.asarray(p, dtype=np.float64).reshape(-1, 2) for p in scenarios[0].land]
    return tuple(polys)


def _sensor_shapes(world: Any, n: int) -> tuple[np.ndarray, np.ndarray]:
    """Lidar ranges and camera cones of the ships, from ``world.sensors`` (one entry per ship,
    with ``lidar`` and ``camera`` settings) when the world has them."""
    lidar = np.full(n, np.nan)
    camera = np.full((n, 2), np.nan)
    sensors = getattr(world, "sensors", None) if world is not None else None
    if sensors is not None and len(sensors) == n:
        for i, spec in enumerate(sensors):
            ld = getattr(spec, "lidar", None)
            if ld is not None and getattr(ld, "enabled", False):
                lidar[i] = float(ld.range_m)
            cam = getattr(spec, "camera", None)
            if cam is not None and getattr(cam, "enabled", False):
                camera[i] = (math.radians(float(cam.half_angle_deg)), float(cam.range_m))
    return lidar, camera


def frames_from_records(
    df: pd.DataFrame,
) -> tuple[np.ndarray, np.ndarray, np.ndarray, list[tuple[str, str]]]:
    """Rebuild the packed frames of a records table.

    Returns:
        ``(stack, times, steps, ships)``: ``stack`` ``(n_steps, F.COUNT, n_ships)`` float64 (the
        heading integral row is NaN: records do not keep it), ``times`` ``(n_steps,)`` [s],
        ``steps`` ``(n_steps,)`` step indices and ``ships`` the ``(scenario, ship)`` of each column.
    """
    keys = list(dict.fromkeys(zip(df["scenario"], df["ship"], strict=True)))
    col = {k: j for j, k in enumerate(keys)}
    steps = np.unique(df["step"].to_numpy())
    row = np.searchsorted(steps, df["step"].to_numpy())
    j = np.array([col[k] for k in zip(df["scenario"], df["ship"], strict=True)], dtype=np.int64)
    stack = np.full((len(steps), F.COUNT, len(keys)), np.nan)
    status = {name: code for code, name in enumerate(STATUS_NAMES)}

    def put(field: int, values: Any) -> None:
        stack[row, field, j] = np.asarray(values, dtype=np.float64)

    put(F.X, df["x"])
    put(F.Y, df["y"])
    put(F.PSI, np.radians(df["heading_deg"].to_numpy()))
    put(F.U, df["u"])
    put(F.V, df["v"])
    put(F.R, df["r"])
    put(F.DELTA, np.radians(df["rudder_deg"].to_numpy()))
    put(F.N, df["rpm"].to_numpy() / 60.0)
    put(F.RUDDER_ORDER, np.radians(df["rudder_order_deg"].to_numpy()))
    put(F.N_ORDER, df["rpm_order"].to_numpy() / 60.0)
    put(F.HEADING_ORDER, np.radians(df["heading_order_deg"].to_numpy()))
    put(F.SPEED_ORDER, df["speed_order_kn"].to_numpy() * KNOT)
    put(F.STATUS, [status[s] for s in df["status"]])
    put(F.AUTOPILOT, df["autopilot"].astype(float))
    put(F.WAYPOINT, df["waypoint"])
    times = np.zeros(len(steps))
    times[row] = df["t"].to_numpy()
    return stack, times, steps, keys


def _agent_orders(agent: Agent, state: SimState) -> np.ndarray | None:
    """The packed orders a policy gives in ``state`` (None: no new orders)."""
    action = agent(state)
    if action is None:
        return None
    if isinstance(action, Controls):
        tb = state.params.table
        return action.pack(state.n_ships, tb[C.N_MAX], tb[C.N_MIN])
    return np.asarray(action, dtype=np.float64)


def _merge(base: np.ndarray | None, over: np.ndarray | None) -> np.ndarray | None:
    """``base`` orders overridden ship by ship (and field by field) where ``over`` gives any."""
    if base is None or over is None:
        return over if base is None else base
    return np.where(np.isnan(over), base, over)


class Timeline:
    """Frames to show, by step index; live timelines grow by stepping (see the module docstring).

    Attributes:
        static: the :class:`StaticInfo` of the ships.
        live: whether frames past the last one are made by stepping the simulation.
        max_steps: the step horizon of a live run.
        agent: the policy of live steps over all ships (None: the ships' agents, autopilots and
            standing orders).
        agents: the caller's allowed agents ``{name: factory or agent}`` for the ships'
            ``agent:`` fields (as ``agents=`` of :func:`shiplab.simulate`).
        overrides: ``{ship index: agent name or object}`` replacing ships' ``agent:`` fields.
    """

    def __init__(
        self,
        static: StaticInfo,
        frames: np.ndarray,
        times: np.ndarray,
        states: list[SimState] | None = None,
        scenarios: Sequence[Scenario] = (),
        *,
        live: bool = False,
        max_steps: int = 0,
        agent: Agent = None,
        agents: Mapping[str, Any] | None = None,
    ) -> None:
        self.static = static
        self.scenarios = tuple(scenarios)
        self._states = states
        n = len(times)
        self._buf = np.array(frames, dtype=np.float64)
        self._times = np.array(times, dtype=np.float64)
        self._n = n
        self._actions: list[np.ndarray | None] = [None] * n
        self.live = live
        self.max_steps = max(int(max_steps), n - 1)
        self.agents = dict(agents or {})
        self.overrides: dict[int, Any] = {}
        self.agent: Agent = None
        self._set_agent(agent, None)
        self._manual: np.ndarray | None = None
        self._schedule: OrderSchedule | None = None
        self._loop: AgentLoop | None = None
        if live:
            self._start_schedule(n - 1)

    # --- constructors ------------------------------------------------------------------------
    @classmethod
    def from_source(
        cls,
        source: Scenario | Trajectory | str | Path | pd.DataFrame,
        *,
        scenario: Scenario | None = None,
        agent: Agent = None,
        agents: Mapping[str, Any] | None = None,
    ) -> Timeline:
        """A live timeline of a scenario, or a replay of a trajectory or records (file or table).

        ``agent``: a policy over all ships, or a ship agent for every ship (see :data:`Agent`);
        ``agents``: the allowed agents of the ships' ``agent:`` fields."""
        if isinstance(source, Scenario):
            s0 = make_state(source)
            static = StaticInfo.from_params(s0.params, (source,))
            return cls(
                static,
                s0.data[None],
                np.array([s0.t]),
                [s0],
                (source,),
                live=True,
                max_steps=source.simulation.max_steps,
                agent=agent,
                agents=agents,
            )
        if isinstance(source, Trajectory):
            scs = source.scenarios or ((scenario,) if scenario is not None else ())
            static = StaticInfo.from_params(source.params, scs)
            max_steps = max((s.simulation.max_steps for s in scs), default=len(source) - 1)
            tl = cls(
                static,
                source.stack,
                source.times,
                list(source.states),
                scs,
                agent=agent,
                agents=agents,
            )
            tl.max_steps = max(max_steps, len(source) - 1)
            return tl
        df = source if isinstance(source, pd.DataFrame) else load_records(source)
        stack, times, _, keys = frames_from_records(df)
        static = _static_from_records(stack, keys, times, scenario)
        scs = (scenario,) if scenario is not None else ()
        return cls(static, stack, times, None, scs, agent=agent, agents=agents)

    # --- frames ------------------------------------------------------------------------------
    @property
    def n_frames(self) -> int:
        """Number of recorded frames (steps + 1)."""
        return self._n

    @property
    def has_states(self) -> bool:
        """Whether the timeline holds the :class:`SimState` objects (needed to branch)."""
        return self._states is not None

    @property
    def frames(self) -> np.ndarray:
        """``(n_frames, F.COUNT, n_ships)`` the recorded frames (a read-only view)."""
        v = self._buf[: self._n]
        v.flags.writeable = False
        return v

    @property
    def times(self) -> np.ndarray:
        """``(n_frames,)`` time of each frame [s]."""
        return self._times[: self._n]

    def frame(self, k: int) -> np.ndarray:
        """``(F.COUNT, n_ships)`` frame ``k``."""
        return self._buf[self._check(k)]

    def time(self, k: int) -> float:
        """Time of frame ``k`` [s]."""
        return float(self._times[self._check(k)])

    def state(self, k: int) -> SimState:
        """The :class:`SimState` of frame ``k`` (timelines with states only)."""
        if self._states is None:
            raise ValueError(
                "this timeline was rebuilt from records, which keep no SimState; "
                "replay a Trajectory (or pass a Scenario) to get states"
            )
        return self._states[self._check(k)]

    def action(self, k: int) -> np.ndarray | None:
        """``(K.COUNT, n_ships)`` packed orders given in frame ``k`` (live steps only), or None."""
        return self._actions[self._check(k)]

    def history(self, k: int, n_back: int) -> np.ndarray:
        """``(m, F.COUNT, n_ships)`` frames ``k - n_back .. k`` (fewer near the start)."""
        k = self._check(k)
        return self._buf[max(0, k - n_back) : k + 1]

    def index_at_time(self, t: float) -> int:
        """Index of the last recorded frame at or before time ``t`` [s] (0 before the start)."""
        k = int(np.searchsorted(self.times, t + 1e-9, side="right")) - 1
        return min(max(k, 0), self._n - 1)

    def _check(self, k: int) -> int:
        if not 0 <= k < self._n:
            raise IndexError(f"frame {k} is not recorded (0..{self._n - 1})")
        return k

    @property
    def done(self) -> bool:
        """Whether a live run has ended (all ships stopped, or the step horizon reached)."""
        last = self._buf[self._n - 1]
        sailing = bool(np.any(last[F.STATUS] == 0.0))
        return (not sailing) or self._n - 1 >= self.max_steps

    # --- live stepping -----------------------------------------------------------------------
    def _set_agent(self, agent: Agent, ship: int | None) -> None:
        """A policy replaces :attr:`agent`; a ship agent replaces the agent of ship ``ship``
        (None: of every ship) in :attr:`overrides`."""
        if agent is None:
            return
        if not is_ship_agent(agent):
            self.agent = agent
            return
        ships = range(self.static.n_ships) if ship is None else (int(ship),)
        for i in ships:
            self.overrides[i] = agent

    def _start_schedule(self, k: int) -> None:
        """Scheduled orders and the agents' memories as they were at frame ``k``: both are re-run
        on the recorded states ``0 .. k - 1`` (the agents' orders there are discarded)."""
        self._schedule = None
        self._loop = None
        if not self.scenarios or self._states is None:
            return
        schedule = OrderSchedule(self.scenarios, self._states[0])
        p = self._states[0].params
        over = {(p.scenario_names[p.scenario[i]], p.ids[i]): a for i, a in self.overrides.items()}
        loop = AgentLoop(self.scenarios, self.agents, over)
        for j in range(k):
            if not loop.empty:
                loop(self._states[j])
            if not schedule.empty:
                schedule(self._states[j])
        self._schedule = None if schedule.empty else schedule
        self._loop = None if loop.empty else loop

    def set_manual(
        self, ship: int, *, rudder: float | None = None, engine: float | None = None
    ) -> None:
        """Order ship ``ship`` (index) a rudder angle [rad] and/or telegraph in [-1, 1] at the
        next live step, through :class:`shiplab.Controls`."""
        if not self.live:
            raise ValueError("manual orders need a live timeline: branch first")
        n = self.static.n_ships
        rud = np.full(n, np.nan)
        eng = np.full(n, np.nan)
        if rudder is not None:
            rud[ship] = rudder
        if engine is not None:
            eng[ship] = engine
        tb = self.state(self._n - 1).params.table
        packed = Controls(rudder=rud, engine=eng).pack(n, tb[C.N_MAX], tb[C.N_MIN])
        self._manual = _merge(self._manual, packed)

    def step_once(self) -> bool:
        """Step a live timeline once; False when it has ended (nothing stepped)."""
        if not self.live:
            raise ValueError("replay timelines do not step: branch to continue live")
        if self.done:
            return False
        s = self.state(self._n - 1)
        orders = _agent_orders(self.agent, s) if self.agent is not None else None
        if self._loop is not None:
            orders = _merge(self._loop(s), orders)
        if self._schedule is not None:
            orders = _merge(self._schedule(s), orders)
        if self._manual is not None:
            orders = _merge(orders, self._manual)
            self._manual = None
        new = step(s, orders)
        self._actions[self._n - 1] = orders
        self._append(new)
        return True

    def extend_to(self, k: int) -> int:
        """Step a live timeline until frame ``k`` exists or the run ends; the last index."""
        while self._n - 1 < k and self.step_once():
            pass
        return self._n - 1

    def _append(self, state: SimState) -> None:
        if self._n == len(self._buf):
            grow = max(64, len(self._buf))
            self._buf = np.concatenate([self._buf, np.empty((grow, *self._buf.shape[1:]))])
            self._times = np.concatenate([self._times, np.empty(grow)])
        self._buf[self._n] = state.data
        self._times[self._n] = state.t
        assert self._states is not None
        self._states.append(state)
        self._actions.append(None)
        self._n += 1

    def branch(self, k: int, agent: Agent = None, ship: int | None = None) -> None:
        """Continue live from frame ``k``: frames after ``k`` are dropped and later steps start
        from the recorded state of frame ``k``, with the same scheduled orders and agents.

        Args:
            k: the frame to continue from.
            agent: None keeps the current agents and policy; a policy replaces the policy; a ship
                agent replaces the agent of ship ``ship`` only (None: of every ship).  The agents'
                memories are rebuilt by replaying them over frames ``0 .. k - 1``, so a branch
                with the same agents is bit for bit the original run.
            ship: the ship index whose agent a ship agent replaces.
        """
        state = self.state(k)
        assert self._states is not None
        del self._states[k + 1 :]
        del self._actions[k:]
        self._actions.append(None)
        self._n = k + 1
        self._manual = None
        self._set_agent(agent, ship)
        self.live = True
        self.max_steps = max(self.max_steps, state.step_index + 1)
        self._start_schedule(k)


def _static_from_records(
    stack: np.ndarray, keys: list[tuple[str, str]], times: np.ndarray, scenario: Scenario | None
) -> StaticInfo:
    """Static info of a records replay: from ``scenario`` when given, else nominal sizes."""
    names = tuple(dict.fromkeys(s for s, _ in keys))
    scen_idx = np.array([names.index(s) for s, _ in keys], dtype=np.int64)
    dt = float(np.median(np.diff(times))) if len(times) > 1 else 1.0
    if scenario is not None:
        params = make_state(scenario).params
        order = [params.index_of(ship) for _, ship in keys]
        full = StaticInfo.from_params(params, (scenario,))
        return StaticInfo(
            ids=tuple(s for _, s in keys),
            scenario_names=names,
            scenario=scen_idx,
            length=full.length[order],
            width=full.width[order],
            bow=full.bow[order],
            route=full.route[order],
            n_route=full.n_route[order],
            land=full.land,
            dt=dt,
        )
    x = stack[:, F.X]
    y = stack[:, F.Y]
    extent = max(float(np.nanmax(x) - np.nanmin(x)), float(np.nanmax(y) - np.nanmin(y)), 1.0)
    length = np.full(len(keys), max(50.0, extent / 60.0))
    return StaticInfo(
        ids=tuple(s for _, s in keys),
        scenario_names=names,
        scenario=scen_idx,
        length=length,
        width=length / 6.0,
        bow=length / 3.0,
        route=np.zeros((len(keys), 1, 2)),
        n_route=np.zeros(len(keys), dtype=np.int64),
        land=(),
        dt=dt if math.isfinite(dt) and dt > 0 else 1.0,
        exact_sizes=False,
    )


def describe_orders(packed: np.ndarray | None, i: int) -> str:
    """Human-readable orders of ship ``i`` from a packed ``(K.COUNT, n_ships)`` array."""
    if packed is None:
        return "none"
    parts = []
    col = packed[:, i]
    if not math.isnan(col[K.RUDDER]):
        parts.append(f"rudder {round(math.degrees(col[K.RUDDER]), 1) + 0.0:+.1f} deg")
    if not math.isnan(col[K.N]):
        parts.append(f"{col[K.N] * 60.0:.0f} rpm")
    if not math.isnan(col[K.HEADING]):
        parts.append(f"heading {math.degrees(col[K.HEADING]) % 360:.1f} deg")
    if not math.isnan(col[K.SPEED]):
        parts.append(f"speed {col[K.SPEED] / KNOT:.1f} kn")
    if not math.isnan(col[K.AUTOPILOT]):
        parts.append("autopilot " + ("on" if col[K.AUTOPILOT] else "off"))
    return ", ".join(parts) or "none"
