"""The batch simulation under every environment: N scenario slots in ONE ``SimState``.

Each slot (one environment) owns a fixed block of ``m`` columns of the batched state, ``m`` the
largest ship count of the candidate scenarios; a scenario with fewer ships pads its block with
parked ships (status arrived, far away: they neither move, collide nor appear in observations).
The ships of a slot carry the slot's scenario index, so ships only see ships of their own slot.

A step is one call of each compiled stage for the whole batch: actions -> orders
(:func:`~shiplab.observation.kernels.decode_discrete`), ``shiplab.step``, observation and reward
(:func:`~shiplab.observation.kernels.task_rows`), then, only with sensors on (lidar beams or a
configured AIS), the sensor slots from :mod:`shiplab.sensors`
(:mod:`shiplab.observation.sensing`).  A slot that ends is reset by splicing its initial columns
(one candidate scenario drawn with the slot's generator, optionally perturbed) into the batch data
(``SimState.replace(data=...)``); the static table is rebuilt only when a slot switches to another
candidate scenario (routes live in :class:`~shiplab.ShipParams`).  The candidates are compiled
once (:func:`make_templates`); the mutable parts of the batch are a few named records
(:class:`LearnerRows`, :class:`SlotArrays`, :class:`BatchTable`, :class:`StepBuffers`).

Each candidate's current, wind, waves and depth (``ShipParams.env``, ``env_grid``) travel with
its block: the batch steps the same physics as ``shiplab.simulate`` of that scenario.  With
``EnvConfig.randomize_environment`` each reset draws the slot's uniform current and steady wind
(:meth:`BatchSim._draw_sea`); with ``observe_environment`` the observations end with the sea at
the own ship (:mod:`shiplab.observation.sea`).

The single environment, the vector environment and the PettingZoo environment all run on this
class, so they compute the same numbers column by column.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any, NamedTuple

import numpy as np

from shiplab.core.angles import compass_unit, wrap_2pi
from shiplab.core.controls import merge_orders
from shiplab.core.layout import C, F, K
from shiplab.core.state import ShipParams, ShipStatus, SimState
from shiplab.core.units import KNOT
from shiplab.observation import kernels as task_kernels
from shiplab.observation.config import REWARD_TERMS, EnvConfig
from shiplab.observation.sea import N_SEA, sea_slots
from shiplab.observation.sensing import SlotSensing
from shiplab.observation.spaces import checked_actions
from shiplab.observation.vector import obs_size
from shiplab.physics.sea import E
from shiplab.scenario.compile import make_params
from shiplab.scenario.schema import CurrentSpec, Scenario, WindSpec
from shiplab.sim.batch_world import BatchWorld
from shiplab.sim.engine import step
from shiplab.world.world import World

__all__ = [
    "BatchSim",
    "SlotBlock",
    "SlotTemplates",
    "StepResult",
    "learner_indices",
    "make_templates",
]

PARK_X = 1.0e9  # north position of the parked padding ships [m]

#: ``policy(state) -> packed controls (K.COUNT, n_ships) or None`` for the ships that do not learn.
OtherPolicy = Callable[[SimState], np.ndarray | None]


def learner_indices(scenario: Scenario, ships: Sequence[str] | None = None) -> list[int]:
    """Indices of the learning ships of ``scenario``.

    They are the ships named in ``ships``, else the ships with ``train: true``, else the first ship.
    """
    ids = [s.id for s in scenario.ships]
    if ships is not None:
        missing = [s for s in ships if s not in ids]
        if missing:
            raise ValueError(f"scenario {scenario.name!r} has no ships {missing}; it has {ids}")
        return [ids.index(s) for s in ships]
    trained = [k for k, s in enumerate(scenario.ships) if s.train]
    return trained or [0]


# --- the candidate scenarios, compiled once ---------------------------------------------------
class SlotBlock(NamedTuple):
    """One candidate scenario padded to a slot's ``m`` columns: what a reset splices in.

    Attributes:
        table: ``(C.COUNT, m)`` static table (padding: copies of ship 0 without a route).
        data: ``(F.COUNT, m)`` initial dynamic data (padding: parked ships, status arrived).
        route: ``(m, n_pts, 2)`` route points [m], north and east (padding: zeros).
        env: ``(E.COUNT, m)`` current, wind and waves (:attr:`ShipParams.env`, padding: copies
            of ship 0), its grid offsets into :attr:`SlotTemplates.env_grid`; zeros (offsets -1)
            for a calm candidate.
    """

    table: np.ndarray
    data: np.ndarray
    route: np.ndarray
    env: np.ndarray


@dataclass(frozen=True, eq=False, kw_only=True)
class SlotTemplates:
    """The candidate scenarios compiled once; entry ``c`` of each tuple is candidate ``c``'s.

    Attributes:
        params: the candidate's own (unpadded) static parameters.
        blocks: its :class:`SlotBlock` of ``m`` columns.
        learners: ``(n_per_slot,)`` int64 columns of its learning ships in the block.
        goals: ``(n_per_slot, 2)`` each learner's goal, its last route point [m] (north, east).
        max_steps: its episode step limit at the batch's step length.
        m: columns per slot, the largest ship count of the candidates.
        env_grid: the grids and gust harmonics of every candidate, one after the other (the
            blocks' ``env`` offsets point into it).
        has_env: whether any candidate has an environment (else the batch runs calm water).
    """

    params: tuple[ShipParams, ...]
    blocks: tuple[SlotBlock, ...]
    learners: tuple[np.ndarray, ...]
    goals: tuple[np.ndarray, ...]
    max_steps: tuple[int, ...]
    m: int
    env_grid: np.ndarray
    has_env: bool

    @property
    def n_per_slot(self) -> int:
        """Learning ships per slot (the same in every candidate)."""
        return int(self.learners[0].size)

    @property
    def n_pts(self) -> int:
        """Route points per ship of the padded blocks."""
        return int(self.blocks[0].route.shape[1])


def make_templates(
    scenarios: Sequence[Scenario],
    learners: Sequence[Sequence[int]],
    config: EnvConfig,
    dt: float,
) -> SlotTemplates:
    """Compile the candidate ``scenarios`` once: padded blocks, learners, goals, step limits.

    Raises:
        ValueError: when a learning ship has no destination.
    """
    compiled = [make_params([_placeholder_sea(sc, config)]) for sc in scenarios]
    params = tuple(p for p, _ in compiled)
    m = max(p.n_ships for p in params)
    n_pts = max(p.route.shape[1] for p in params)
    learn = tuple(np.array(x, dtype=np.int64) for x in learners)
    base = np.cumsum([0] + [p.env_grid.size for p in params])
    grids = [p.env_grid for p in params]
    return SlotTemplates(
        params=params,
        blocks=tuple(
            _padded(p, data, m, n_pts, int(b)) for (p, data), b in zip(compiled, base, strict=False)
        ),
        learners=learn,
        goals=tuple(_goals(sc, p, k) for sc, p, k in zip(scenarios, params, learn, strict=True)),
        max_steps=tuple(_step_limit(sc, config, dt) for sc in scenarios),
        m=m,
        env_grid=np.concatenate(grids) if grids else np.zeros(0),
        has_env=any(p.env.shape[0] > 0 for p in params),
    )


def _placeholder_sea(sc: Scenario, config: EnvConfig) -> Scenario:
    """``sc`` with a uniform current and a steady wind where the config draws them at reset.

    Compiling it fills the ships' windage and leeway coefficients (``ShipParams.env``); each
    reset then writes the drawn velocities over the placeholder's (:meth:`BatchSim._draw_sea`).
    """
    rand = config.randomize_environment
    if not rand.active:
        return sc
    update: dict[str, Any] = {}
    if rand.current_kn is not None:
        update["current"] = CurrentSpec(speed_kn=1.0)
    if rand.wind_kn is not None:
        update["wind"] = WindSpec(speed_kn=1.0)
    return sc.model_copy(update={"environment": sc.environment.model_copy(update=update)})


def _padded(params: ShipParams, data: np.ndarray, m: int, n_pts: int, grid0: int) -> SlotBlock:
    """A candidate's table, data, route and environment padded to ``m`` columns, ``n_pts`` points.

    ``grid0`` is where the candidate's grids start in the batch's grid: its grid offsets are
    shifted by it.
    """
    table, route = params.table, params.route
    n = params.n_ships
    tb = np.repeat(table[:, :1], m, axis=1)
    tb[:, :n] = table
    tb[C.N_ROUTE, n:] = 0.0
    dd = np.repeat(data[:, :1], m, axis=1)
    dd[:, :n] = data
    for k in range(n, m):
        dd[:, k] = 0.0
        dd[F.X, k] = PARK_X + 1.0e4 * k
        dd[F.HEADING_ORDER, k] = np.nan
        dd[F.SPEED_ORDER, k] = np.nan
        dd[F.STATUS, k] = float(ShipStatus.ARRIVED)
    rt = np.zeros((m, n_pts, 2))
    rt[:n, : route.shape[1]] = route
    env = np.zeros((E.COUNT, m))
    env[[E.CUR_GRID, E.DEPTH_GRID, E.GUST]] = -1.0
    if params.env.shape[0] > 0:
        env[:] = params.env[:, :1]
        env[:, :n] = params.env
        for row in (E.CUR_GRID, E.DEPTH_GRID, E.GUST):
            env[row] = np.where(env[row] >= 0.0, env[row] + grid0, env[row])
    return SlotBlock(tb, dd, rt, env)


def _goals(sc: Scenario, p: ShipParams, learners: np.ndarray) -> np.ndarray:
    """``(n_per_slot, 2)`` the learners' goals: their last valid route points [m]."""
    for k in learners:
        if p.n_route[k] == 0:
            raise ValueError(f"learning ship {p.ids[k]!r} of {sc.name!r} needs a destination")
    return np.array([p.route[k, p.n_route[k] - 1] for k in learners], dtype=np.float64)


def _step_limit(sc: Scenario, config: EnvConfig, dt: float) -> int:
    """Episode step limit of ``sc``: the config's, else the scenario's time at step ``dt``."""
    if config.max_steps is not None:
        return int(config.max_steps)
    return max(1, math.ceil(sc.simulation.max_steps * sc.simulation.dt_s / dt))


def _batch_dt(scenarios: Sequence[Scenario], config: EnvConfig) -> float:
    """The batch's step length [s]: the config's, else the candidates' common one."""
    sc_dts = {s.simulation.dt_s for s in scenarios}
    if config.dt_s is None and len(sc_dts) > 1:
        raise ValueError("candidate scenarios have different dt_s; set EnvConfig.dt_s")
    return float(config.dt_s or sc_dts.pop())


def _learner_lists(
    scenarios: Sequence[Scenario], learners: Sequence[Sequence[int]] | None
) -> list[list[int]]:
    """Per candidate, its learners' indices (default :func:`learner_indices`), checked."""
    lidx = [list(x) for x in (learners or [learner_indices(s) for s in scenarios])]
    if len(lidx) != len(scenarios) or len({len(x) for x in lidx}) != 1:
        raise ValueError("give the same number of learning ships for every candidate scenario")
    return lidx


# --- the batch's mutable parts ----------------------------------------------------------------
@dataclass(frozen=True, eq=False)
class TaskArrays:
    """The environment settings as the compiled kernels read them.

    Attributes:
        packed: ``(8,)`` :meth:`EnvConfig.packed`.
        weights: ``(len(REWARD_TERMS),)`` reward weights.
        heading_changes: ``(n_h,)`` discrete heading changes [rad].
        speed_changes: ``(n_s,)`` discrete speed changes [m/s].
        discrete: whether actions are discrete.
    """

    packed: np.ndarray
    weights: np.ndarray
    heading_changes: np.ndarray
    speed_changes: np.ndarray
    discrete: bool

    @classmethod
    def of(cls, config: EnvConfig) -> TaskArrays:
        return cls(
            config.packed(),
            config.weights.array(),
            config.heading_changes(),
            config.speed_changes(),
            config.action == "discrete",
        )


@dataclass(frozen=True, eq=False)
class LearnerRows:
    """Per learner (``n_l = n_envs * n_per_slot`` rows, slot by slot), written at each reset.

    Attributes:
        slot: ``(n_l,)`` int64 the learner's slot.
        col: ``(n_l,)`` int64 its column in the batch.
        span: ``(n_l, 2)`` int64 first and past-the-last column of its slot.
        goal: ``(n_l, 2)`` its goal [m] (north, east).
        d0: ``(n_l,)`` its start distance to the goal [m], at least 1.
        prev_d: ``(n_l,)`` its distance to the goal after the last step [m].
        every: ``(n_l,)`` int64 ``0 .. n_l - 1`` (all rows).
    """

    slot: np.ndarray
    col: np.ndarray
    span: np.ndarray
    goal: np.ndarray
    d0: np.ndarray
    prev_d: np.ndarray
    every: np.ndarray

    @classmethod
    def empty(cls, n_envs: int, n_per_slot: int, m: int) -> LearnerRows:
        n_l = n_envs * n_per_slot
        slot = np.repeat(np.arange(n_envs), n_per_slot)
        return cls(
            slot=slot,
            col=np.zeros(n_l, dtype=np.int64),
            span=np.stack([slot * m, (slot + 1) * m], axis=1),
            goal=np.zeros((n_l, 2)),
            d0=np.ones(n_l),
            prev_d=np.zeros(n_l),
            every=np.arange(n_l, dtype=np.int64),
        )


@dataclass(frozen=True, eq=False)
class SlotArrays:
    """Per slot (``n_envs``), written at each reset.

    Attributes:
        candidate: ``(n_envs,)`` int64 the candidate scenario of its episode (-1: none yet).
        steps: ``(n_envs,)`` int64 steps of its episode so far.
        max_steps: ``(n_envs,)`` int64 its episode's step limit.
    """

    candidate: np.ndarray
    steps: np.ndarray
    max_steps: np.ndarray

    @classmethod
    def empty(cls, n_envs: int) -> SlotArrays:
        return cls(
            candidate=np.full(n_envs, -1, dtype=np.int64),
            steps=np.zeros(n_envs, dtype=np.int64),
            max_steps=np.ones(n_envs, dtype=np.int64),
        )


@dataclass(frozen=True, eq=False)
class BatchTable:
    """The batch's static parameters as assembled from each slot's candidate.

    Attributes:
        table: ``(C.COUNT, n_envs * m)`` static table.
        route: ``(n_envs * m, n_pts, 2)`` route points [m].
        ids: ship ids, one per column (padding: ``_parked<k>``).
        models: model names, one per column.
        names: scenario names, one per slot.
        env: ``(E.COUNT, n_envs * m)`` current, wind and waves (:attr:`ShipParams.env`).
        env_grid: the grids ``env`` points into (:attr:`SlotTemplates.env_grid`).
        has_env: whether any candidate has an environment (else ``env`` is not passed on).
    """

    table: np.ndarray
    route: np.ndarray
    ids: list[str]
    models: list[str]
    names: list[str]
    env: np.ndarray
    env_grid: np.ndarray
    has_env: bool

    @classmethod
    def empty(cls, n_envs: int, tp: SlotTemplates) -> BatchTable:
        n_cols = n_envs * tp.m
        return cls(
            np.zeros((C.COUNT, n_cols)),
            np.zeros((n_cols, tp.n_pts, 2)),
            [""] * n_cols,
            [""] * n_cols,
            [""] * n_envs,
            np.zeros((E.COUNT, n_cols)),
            tp.env_grid,
            tp.has_env,
        )

    def put(self, s: int, block: SlotBlock, own: ShipParams, name: str) -> None:
        """Write a candidate's padded ``block`` (its parameters ``own``) into slot ``s``."""
        m = block.data.shape[1]
        n = own.n_ships
        cols = slice(s * m, (s + 1) * m)
        self.table[:, cols] = block.table
        self.table[C.SCENARIO, cols] = s
        self.route[cols] = block.route
        self.env[:, cols] = block.env
        for k in range(m):
            self.ids[s * m + k] = own.ids[k] if k < n else f"_parked{k}"
            self.models[s * m + k] = own.models[min(k, n - 1)]
        self.names[s] = name

    def params(self, world: BatchWorld | World | None, dt: float) -> ShipParams:
        """The :class:`ShipParams` of the batch as it stands."""
        return ShipParams(
            ids=tuple(self.ids),
            scenario_names=tuple(self.names),
            table=self.table,
            route=self.route,
            models=tuple(self.models),
            world=world,
            dt=dt,
            **({"env": self.env, "env_grid": self.env_grid} if self.has_env else {}),
        )


@dataclass(frozen=True, eq=False)
class StepBuffers:
    """The arrays each step writes, reused (views of them are a :class:`StepResult`).

    Attributes:
        obs: ``(n_l, obs_size)`` float32 observations.
        terms: ``(n_l, len(REWARD_TERMS))`` weighted reward terms.
        reward: ``(n_l,)`` rewards.
        flags: ``(n_l,)`` int64, 0 sailing, 1 arrived, 2 collided.
        no_orders: ``(K.COUNT, n_cols)`` all NaN, the template of the packed controls.
    """

    obs: np.ndarray
    terms: np.ndarray
    reward: np.ndarray
    flags: np.ndarray
    no_orders: np.ndarray

    @classmethod
    def empty(cls, n_l: int, n_cols: int, config: EnvConfig) -> StepBuffers:
        return cls(
            obs=np.zeros((n_l, obs_size(config)), dtype=np.float32),
            terms=np.zeros((n_l, len(REWARD_TERMS))),
            reward=np.zeros(n_l),
            flags=np.zeros(n_l, dtype=np.int64),
            no_orders=np.full((K.COUNT, n_cols), np.nan),
        )


@dataclass(frozen=True, eq=False)
class SensorReadings:
    """The sensor part of the observations (lidar, configured AIS) of :mod:`shiplab.sensors`.

    Attributes:
        reader: the slots' sensor set-up.
        held: the last AIS reports of each learner (``SlotSensing.new_held``).
        seed: ``(n_envs,)`` int64 each slot's episode noise seed, drawn at reset.
    """

    reader: SlotSensing
    held: dict[str, np.ndarray]
    seed: np.ndarray


def make_sensors(
    scenarios: Sequence[Scenario],
    templates: SlotTemplates,
    config: EnvConfig,
    dt: float,
    n_envs: int,
) -> SensorReadings | None:
    """The sensor readings of the learners, or None when no sensor is read (the default)."""
    if not SlotSensing.needed(scenarios, [k.tolist() for k in templates.learners], config):
        return None
    reader = SlotSensing(
        scenarios,
        templates.blocks,
        templates.params,
        templates.learners,
        templates.m,
        config,
        dt,
    )
    held = reader.new_held(n_envs * templates.n_per_slot)
    return SensorReadings(reader, held, np.zeros(n_envs, dtype=np.int64))


class StepResult:
    """Views of the result buffers of one batch step (valid until the next step).

    Attributes:
        obs: ``(n_learners, obs_size)`` float32 observations.
        reward: ``(n_learners,)`` float64 rewards.
        terms: ``(n_learners, len(REWARD_TERMS))`` float64 weighted reward terms.
        flags: ``(n_learners,)`` int64, 0 sailing, 1 arrived, 2 collided.
        truncated: ``(n_learners,)`` bool, the slot's step limit reached.
    """

    __slots__ = ("flags", "obs", "reward", "terms", "truncated")

    def __init__(
        self,
        obs: np.ndarray,
        reward: np.ndarray,
        terms: np.ndarray,
        flags: np.ndarray,
        truncated: np.ndarray,
    ) -> None:
        self.obs = obs
        self.reward = reward
        self.terms = terms
        self.flags = flags
        self.truncated = truncated


# --- the batch ----------------------------------------------------------------------------
class BatchSim:
    """``n_envs`` slots of the candidate ``scenarios`` stepped as one batched state.

    Args:
        scenarios: candidate scenarios; each reset of a slot draws one (uniformly, with the
            slot's generator) when there are several.
        n_envs: number of slots.
        config: the environment settings.
        learners: per candidate scenario, the indices of its learning ships (the same number in
            every candidate); default :func:`learner_indices`.
        policy: orders of the other ships each step (default: their autopilots and standing
            orders, inside ``shiplab.step``); learners' orders override it.

    Attributes:
        templates: the candidates compiled once (:class:`SlotTemplates`).
        rows: the learners' columns, goals and distances (:class:`LearnerRows`).
        slots: each slot's candidate and step count (:class:`SlotArrays`).
        state: the batched state (None before the first reset); ``params`` its parameters.
    """

    def __init__(
        self,
        scenarios: Sequence[Scenario],
        n_envs: int = 1,
        config: EnvConfig | None = None,
        learners: Sequence[Sequence[int]] | None = None,
        policy: OtherPolicy | None = None,
    ) -> None:
        self.scenarios = list(scenarios)
        if not self.scenarios:
            raise ValueError("BatchSim needs at least one scenario")
        if n_envs < 1:
            raise ValueError(f"n_envs must be >= 1, got {n_envs}")
        self.config = config or EnvConfig()
        self.n_envs = int(n_envs)
        self.policy = policy
        self.dt = _batch_dt(self.scenarios, self.config)
        lidx = _learner_lists(self.scenarios, learners)
        self.templates = tp = make_templates(self.scenarios, lidx, self.config, self.dt)
        self.n_per_slot = tp.n_per_slot
        self.task = TaskArrays.of(self.config)
        self.rows = LearnerRows.empty(self.n_envs, tp.n_per_slot, tp.m)
        self.slots = SlotArrays.empty(self.n_envs)
        self.batch = BatchTable.empty(self.n_envs, tp)
        self.out = StepBuffers.empty(self.rows.every.size, self.n_envs * tp.m, self.config)
        self.sensors = make_sensors(self.scenarios, tp, self.config, self.dt, self.n_envs)
        self.state: SimState | None = None
        self.params: ShipParams | None = None

    # --- resets ----------------------------------------------------------------------------
    def reset_slots(self, slots: Sequence[int], rngs: Sequence[np.random.Generator]) -> None:
        """Start new episodes in ``slots``, each drawn and perturbed with its generator."""
        m = self.templates.m
        data = (
            np.array(self.state.data)
            if self.state is not None
            else np.zeros((F.COUNT, self.n_envs * m))
        )
        table_changed = self.state is None
        for s, rng in zip(slots, rngs, strict=True):
            c = int(rng.integers(len(self.scenarios))) if len(self.scenarios) > 1 else 0
            block = self._start_block(s, c, rng)
            data[:, s * m : (s + 1) * m] = block
            if self.slots.candidate[s] != c:
                own = self.templates.params[c]
                self.batch.put(s, self.templates.blocks[c], own, self.scenarios[c].name)
                self.slots.candidate[s] = c
                table_changed = True
            if self.config.randomize_environment.active:
                self._draw_sea(s, rng)
                table_changed = True
            self._start_rows(s, c, block)
        if table_changed or self.params is None:
            self.params = self.batch.params(self._batch_world(), self.dt)
        self.state = self._restarted(data, table_changed, len(slots) == self.n_envs)

    def _start_block(self, s: int, c: int, rng: np.random.Generator) -> np.ndarray:
        """Candidate ``c``'s initial columns for slot ``s``, perturbed with ``rng``.

        Draws the slot's sensor noise seed after the perturbation (so seeds reproduce it).
        """
        block = self.templates.blocks[c].data.copy()
        rand = self.config.randomize
        if rand.active:
            n = self.templates.params[c].n_ships
            _perturb(block, n, rand.position_m, rand.heading_deg, rand.speed_kn, rng)
        if self.sensors is not None:
            self.sensors.seed[s] = int(rng.integers(2**62))
        return block

    def _draw_sea(self, s: int, rng: np.random.Generator) -> None:
        """Draw slot ``s``'s current and wind for a new episode (``randomize_environment``)."""
        rand = self.config.randomize_environment
        env = self.batch.env
        cols = slice(s * self.templates.m, (s + 1) * self.templates.m)
        if rand.current_kn is not None:
            speed = float(rng.uniform(*rand.current_kn))
            north, east = compass_unit(float(rng.uniform(*rand.current_dir_deg)))
            env[E.CUR_N, cols] = speed * KNOT * north
            env[E.CUR_E, cols] = speed * KNOT * east
            env[E.CUR_GRID, cols] = -1.0
        if rand.wind_kn is not None:
            speed = float(rng.uniform(*rand.wind_kn))
            north, east = compass_unit(float(rng.uniform(*rand.wind_dir_deg)) + 180.0)  # FROM -> to
            env[E.WIND_N, cols] = speed * KNOT * north
            env[E.WIND_E, cols] = speed * KNOT * east
            env[E.GUST, cols] = -1.0

    def _start_rows(self, s: int, c: int, block: np.ndarray) -> None:
        """Slot ``s``'s learner rows and step count for a new episode of candidate ``c``."""
        rows, learn, goals = self.rows, self.templates.learners[c], self.templates.goals[c]
        lo, hi = s * self.n_per_slot, (s + 1) * self.n_per_slot
        rows.col[lo:hi] = s * self.templates.m + learn
        rows.goal[lo:hi] = goals
        pos = block[F.X : F.Y + 1, learn].T
        dist = np.hypot(*(goals - pos).T)
        rows.d0[lo:hi] = np.maximum(dist, 1.0)
        rows.prev_d[lo:hi] = dist
        self.slots.steps[s] = 0
        self.slots.max_steps[s] = self.templates.max_steps[c]

    def _restarted(self, data: np.ndarray, table_changed: bool, every: bool) -> SimState:
        """The batch state with the new ``data``.

        A fresh batch (every slot reset) restarts the clock, a partial reset keeps the batch's
        clock.
        """
        assert self.params is not None
        if self.state is None or table_changed or every:
            fresh = self.state is None or every
            t = 0.0 if fresh or self.state is None else self.state.t
            k = 0 if fresh or self.state is None else self.state.step_index
            return SimState(data=data, t=t, step_index=k, params=self.params)
        return self.state.replace(data=data)

    def _batch_world(self) -> BatchWorld | None:
        """The batch's static world (land, collision thresholds, sensors), one world per slot.

        ``None`` when no candidate has any.
        """
        worlds = [p.world for p in self.templates.params]
        if not any(isinstance(w, BatchWorld) and w.active for w in worlds):
            return None
        tmpl_worlds = [w for w in worlds if isinstance(w, BatchWorld)]
        if len(tmpl_worlds) != len(worlds):  # make_params gives every candidate one
            raise TypeError("every candidate's ShipParams.world must be a BatchWorld")
        m = self.templates.m
        cands = [int(c) for c in self.slots.candidate]
        sensors = []
        for c in cands:
            own = tmpl_worlds[c].sensors
            sensors += [own[min(k, len(own) - 1)] for k in range(m)]
        return BatchWorld(
            worlds=tuple(tmpl_worlds[c].worlds[0] for c in cands),
            scenario=self.batch.table[C.SCENARIO].astype(np.int64),
            land_range=np.array([tmpl_worlds[c].land_range[0] for c in cands]),
            seeds=tuple(int(self.scenarios[c].simulation.seed) for c in cands),
            sensors=tuple(sensors),
        )

    # --- steps -----------------------------------------------------------------------------
    def observe(self, learners: np.ndarray | None = None) -> np.ndarray:
        """Current observations ``(n, obs_size)`` of all learners, or of ``learners`` (indices)."""
        assert self.state is not None
        rows = self.rows
        if learners is None:
            idx, col, span, goal = rows.every, rows.col, rows.span, rows.goal
        else:
            idx = np.asarray(learners, dtype=np.int64)
            col = np.ascontiguousarray(rows.col[idx])
            span = np.ascontiguousarray(rows.span[idx])
            goal = np.ascontiguousarray(rows.goal[idx])
        out = np.empty((len(idx), self.out.obs.shape[1]), dtype=np.float32)
        task_kernels.observe_rows(
            self.state.data, self.params_table, col, span, goal, self.task.packed, out
        )
        self._scale_by_ship(out, col, span, goal)
        self._sense(out, idx)
        return out

    def _scale_by_ship(
        self, out: np.ndarray, col: np.ndarray, span: np.ndarray, goal: np.ndarray
    ) -> None:
        """With ``EnvConfig.range_lengths``: rewrite the rows of ``out`` at each ship's scales.

        The learners are grouped by length and top speed (one group per preset) and each group
        is observed again with :meth:`EnvConfig.for_ship` (nothing happens without it).
        """
        if self.config.range_lengths is None:
            return
        assert self.state is not None
        tb = self.params_table
        keys = np.stack([tb[C.LENGTH, col], tb[C.U_MAX, col]], axis=1)
        for key in np.unique(keys, axis=0):
            sel = np.flatnonzero(np.all(keys == key, axis=1))
            part = np.empty((sel.size, out.shape[1]), dtype=np.float32)
            packed = self.config.for_ship(float(key[0]), float(key[1])).packed()
            task_kernels.observe_rows(
                self.state.data,
                tb,
                np.ascontiguousarray(col[sel]),
                np.ascontiguousarray(span[sel]),
                np.ascontiguousarray(goal[sel]),
                packed,
                part,
            )
            out[sel] = part

    def _sense(self, out: np.ndarray, rows: np.ndarray) -> None:
        """Overwrite the sensor (and sea) slots of the observations ``out`` of learners ``rows``."""
        assert self.state is not None
        if self.config.observe_environment:
            out[:, -N_SEA:] = sea_slots(self.state.data, self.state.params, self.rows.col[rows])
        if self.sensors is None:
            return
        self.sensors.reader.fill(
            out,
            rows,
            self.state.data,
            self.rows.slot,
            self.slots.candidate,
            self.slots.steps,
            self.sensors.seed,
            self.sensors.held,
            self.state.params.table,
        )

    @property
    def params_table(self) -> np.ndarray:
        """The static table ``(C.COUNT, n_envs * m)`` of the batch."""
        assert self.params is not None
        return self.params.table

    def controls(self, actions: Any, active: np.ndarray | None = None) -> np.ndarray:
        """Packed controls ``(K.COUNT, n_cols)`` of the learners' ``actions`` (others NaN).

        Raises:
            ValueError: an action outside the action space, or not one per acting learner
                (:func:`~shiplab.observation.spaces.checked_actions`).
        """
        assert self.state is not None
        ctl = self.out.no_orders.copy()
        col = self.rows.col if active is None else np.ascontiguousarray(self.rows.col[active])
        task = self.task
        a = checked_actions(actions, col.shape[0], self.config)  # the decoders index with it
        if task.discrete:
            task_kernels.decode_discrete(
                a,
                self.state.data,
                self.params_table,
                col,
                task.heading_changes,
                task.speed_changes,
                ctl,
            )
        else:
            task_kernels.decode_continuous(a, self.params_table, col, ctl)
        return ctl

    def step(self, actions: Any, active: np.ndarray | None = None) -> StepResult:
        """One environment step of every slot: orders, ``shiplab.step``, observation, reward.

        Args:
            actions: one action per learner (``(n,)`` int64, or ``(n, 2)`` floats when
                continuous); with ``active``, one per active learner.
            active: indices of the learners that act (the others keep their standing orders).

        Returns:
            Views of the result buffers (overwritten by the next step).
        """
        state = self.state
        assert state is not None
        orders: np.ndarray | None = self.controls(actions, active)
        if self.policy is not None:  # the learners' orders over the other ships' policy
            orders = merge_orders(self.policy(state), orders)
        state = self.state = step(state, orders, self.dt)
        steps = self.slots.steps
        steps += 1
        rows, out = self.rows, self.out
        task_kernels.task_rows(
            state.data,
            state.params.table,
            rows.col,
            rows.span,
            rows.goal,
            rows.d0,
            rows.prev_d,
            self.task.packed,
            self.task.weights,
            self.dt,
            out.obs,
            out.terms,
            out.reward,
            out.flags,
        )
        self._scale_by_ship(out.obs, rows.col, rows.span, rows.goal)
        self._sense(out.obs, rows.every)
        truncated = steps >= self.slots.max_steps
        if self.n_per_slot != 1:
            truncated = truncated[rows.slot]
        return StepResult(out.obs, out.reward, out.terms, out.flags, truncated)


def _perturb(
    block: np.ndarray,
    n: int,
    position_m: float,
    heading_deg: float,
    speed_kn: float,
    rng: np.random.Generator,
) -> None:
    """Uniform perturbations of the first ``n`` ships of a slot block (in place)."""
    shift = rng.uniform(-1.0, 1.0, size=(4, n))
    block[F.X, :n] += position_m * shift[0]
    block[F.Y, :n] += position_m * shift[1]
    block[F.PSI, :n] = wrap_2pi(block[F.PSI, :n] + math.radians(heading_deg) * shift[2])
    u0 = block[F.U, :n].copy()
    u1 = np.maximum(u0 + speed_kn * KNOT * shift[3], 0.0)
    ratio = np.where(u0 > 0.0, u1 / np.where(u0 > 0.0, u0, 1.0), 1.0)
    block[F.U, :n] = u1
    block[F.N, :n] *= ratio
    block[F.N_ORDER, :n] *= ratio
    block[F.SPEED_ORDER, :n] *= ratio
