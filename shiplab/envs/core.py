"""The batch simulation under every environment: N scenario slots in ONE ``SimState``.

Each slot (one environment) owns a fixed block of ``m`` columns of the batched state, ``m`` the
largest ship count of the candidate scenarios; a scenario with fewer ships pads its block with
parked ships (status arrived, far away: they neither move, collide nor appear in observations).
The ships of a slot carry the slot's scenario index, so ships only see ships of their own slot.

A step is one call of each compiled stage for the whole batch: actions -> orders
(:func:`~shiplab.observation.kernels.decode_discrete`), ``shiplab.step``, observation and reward
(:func:`~shiplab.observation.kernels.task_rows`), then, only with sensors on (lidar beams or a
configured AIS), the sensor slots from :mod:`shiplab.sensors` (:mod:`shiplab.observation.sensing`).  A slot that ends is reset by splicing its initial
columns (one candidate scenario drawn with the slot's generator, optionally perturbed) into the
batch data (``SimState.replace(data=...)``); the static table is rebuilt only when a slot
switches to another candidate scenario (routes live in :class:`~shiplab.ShipParams`).

The single environment, the vector environment and the PettingZoo environment all run on this
class, so they compute the same numbers column by column.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence

import numpy as np

from shiplab.core.layout import C, F, K
from shiplab.core.state import ShipParams, ShipStatus, SimState
from shiplab.core.units import KNOT
from shiplab.observation import kernels as KR
from shiplab.observation.config import REWARD_TERMS, EnvConfig
from shiplab.observation.sensing import SlotSensing
from shiplab.observation.vector import obs_size
from shiplab.scenario.compile import make_params
from shiplab.scenario.schema import Scenario
from shiplab.sim.engine import step

__all__ = ["BatchSim", "StepResult", "learner_indices"]

PARK_X = 1.0e9  # north position of the parked padding ships [m]

#: ``policy(state) -> packed controls (K.COUNT, n_ships) or None`` for the ships that do not learn.
OtherPolicy = Callable[[SimState], np.ndarray | None]


def learner_indices(scenario: Scenario, ships: Sequence[str] | None = None) -> list[int]:
    """Indices of the learning ships of ``scenario``: those named in ``ships``, else the ships
    with ``train: true``, else the first ship."""
    ids = [s.id for s in scenario.ships]
    if ships is not None:
        missing = [s for s in ships if s not in ids]
        if missing:
            raise ValueError(f"scenario {scenario.name!r} has no ships {missing}; it has {ids}")
        return [ids.index(s) for s in ships]
    trained = [k for k, s in enumerate(scenario.ships) if s.train]
    return trained or [0]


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
        sc_dts = {s.simulation.dt_s for s in self.scenarios}
        if self.config.dt_s is None and len(sc_dts) > 1:
            raise ValueError("candidate scenarios have different dt_s; set EnvConfig.dt_s")
        self.dt = float(self.config.dt_s or sc_dts.pop())
        lidx = [list(x) for x in (learners or [learner_indices(s) for s in self.scenarios])]
        if len(lidx) != len(self.scenarios) or len({len(x) for x in lidx}) != 1:
            raise ValueError("give the same number of learning ships for every candidate scenario")
        self.n_per_slot = len(lidx[0])
        self._tmpl: list[tuple[np.ndarray, np.ndarray, np.ndarray, ShipParams]] = []
        for sc in self.scenarios:
            params, data = make_params([sc])
            self._tmpl.append((params.table, data, params.route, params))
        self.m = max(t[3].n_ships for t in self._tmpl)
        n_pts = max(t[2].shape[1] for t in self._tmpl)
        self._blocks = [self._padded(c, n_pts) for c in range(len(self.scenarios))]
        self._learn = [np.array(x, dtype=np.int64) for x in lidx]
        self._goals: list[np.ndarray] = []
        for c, sc in enumerate(self.scenarios):
            p = self._tmpl[c][3]
            for k in self._learn[c]:
                if p.n_route[k] == 0:
                    raise ValueError(
                        f"learning ship {p.ids[k]!r} of {sc.name!r} needs a destination"
                    )
            # the goal is the last valid route point
            self._goals.append(
                np.array([p.route[k, p.n_route[k] - 1] for k in self._learn[c]], dtype=np.float64)
            )
        self._max_steps = [
            int(self.config.max_steps)
            if self.config.max_steps is not None
            else max(1, math.ceil(sc.simulation.max_steps * sc.simulation.dt_s / self.dt))
            for sc in self.scenarios
        ]
        n_cols = self.n_envs * self.m
        n_l = self.n_envs * self.n_per_slot
        self.slot_of = np.repeat(np.arange(self.n_envs), self.n_per_slot)
        self.lcol = np.zeros(n_l, dtype=np.int64)
        self.span = np.stack([self.slot_of * self.m, (self.slot_of + 1) * self.m], axis=1)
        self.goal = np.zeros((n_l, 2))
        self.d0 = np.ones(n_l)
        self.prev_d = np.zeros(n_l)
        self.steps = np.zeros(self.n_envs, dtype=np.int64)
        self.max_steps = np.ones(self.n_envs, dtype=np.int64)
        self.candidate = np.full(self.n_envs, -1, dtype=np.int64)
        self._table = np.zeros((C.COUNT, n_cols))
        self._route = np.zeros((n_cols, n_pts, 2))
        self._ids: list[str] = [""] * n_cols
        self._models: list[str] = [""] * n_cols
        self._names: list[str] = [""] * self.n_envs
        self._cfg = self.config.packed()
        self._weights = self.config.weights.array()
        self._dh = self.config.heading_changes()
        self._ds = self.config.speed_changes()
        self._discrete = self.config.action == "discrete"
        self._nan_controls = np.full((K.COUNT, n_cols), np.nan)
        self._obs = np.zeros((n_l, obs_size(self.config)), dtype=np.float32)
        self._terms = np.zeros((n_l, len(REWARD_TERMS)))
        self._reward = np.zeros(n_l)
        self._flags = np.zeros(n_l, dtype=np.int64)
        self.state: SimState | None = None
        self.params: ShipParams | None = None
        # sensor readings (lidar, configured AIS) of shiplab.sensors; None: sensors off
        self.sensing: SlotSensing | None = None
        if SlotSensing.needed(self.scenarios, lidx, self.config):
            self.sensing = SlotSensing(
                self.scenarios,
                self._blocks,
                [t[3] for t in self._tmpl],
                self._learn,
                self.m,
                self.config,
                self.dt,
            )
        self._sense_seed = np.zeros(self.n_envs, dtype=np.int64)
        self._held = self.sensing.new_held(n_l) if self.sensing is not None else {}
        self._all_rows = np.arange(n_l, dtype=np.int64)

    # --- templates -------------------------------------------------------------------------
    def _padded(self, c: int, n_pts: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Candidate ``c``'s table, data and route padded to ``m`` columns and ``n_pts`` points."""
        table, data, route, params = self._tmpl[c]
        n = params.n_ships
        tb = np.repeat(table[:, :1], self.m, axis=1)
        tb[:, :n] = table
        tb[C.N_ROUTE, n:] = 0.0
        dd = np.repeat(data[:, :1], self.m, axis=1)
        dd[:, :n] = data
        for k in range(n, self.m):
            dd[:, k] = 0.0
            dd[F.X, k] = PARK_X + 1.0e4 * k
            dd[F.HEADING_ORDER, k] = np.nan
            dd[F.SPEED_ORDER, k] = np.nan
            dd[F.STATUS, k] = float(ShipStatus.ARRIVED)
        rt = np.zeros((self.m, n_pts, 2))
        rt[:n, : route.shape[1]] = route
        return tb, dd, rt

    def ship_ids(self, slot: int) -> tuple[str, ...]:
        """Ids of the ships of ``slot``'s current scenario (without padding)."""
        c = int(self.candidate[slot])
        return self._tmpl[c][3].ids

    # --- resets ----------------------------------------------------------------------------
    def reset_slots(self, slots: Sequence[int], rngs: Sequence[np.random.Generator]) -> None:
        """Start new episodes in ``slots``, each drawn and perturbed with its generator."""
        data = (
            np.array(self.state.data)
            if self.state is not None
            else np.zeros((F.COUNT, self.n_envs * self.m))
        )
        table_changed = self.state is None
        rand = self.config.randomize
        for s, rng in zip(slots, rngs, strict=True):
            c = int(rng.integers(len(self.scenarios))) if len(self.scenarios) > 1 else 0
            tb, dd, rt = self._blocks[c]
            block = dd.copy()
            n = self._tmpl[c][3].n_ships
            if rand.active:
                self._perturb(block, n, rand.position_m, rand.heading_deg, rand.speed_kn, rng)
            if self.sensing is not None:
                # the episode's sensor noise, from the slot's generator (so seeds reproduce it)
                self._sense_seed[s] = int(rng.integers(2**62))
            cols = slice(s * self.m, (s + 1) * self.m)
            data[:, cols] = block
            if self.candidate[s] != c:
                self._table[:, cols] = tb
                self._table[C.SCENARIO, cols] = s
                self._route[cols] = rt
                ids = self._tmpl[c][3].ids
                models = self._tmpl[c][3].models
                for k in range(self.m):
                    self._ids[s * self.m + k] = ids[k] if k < n else f"_parked{k}"
                    self._models[s * self.m + k] = models[min(k, n - 1)]
                self._names[s] = self.scenarios[c].name
                self.candidate[s] = c
                table_changed = True
            lo, hi = s * self.n_per_slot, (s + 1) * self.n_per_slot
            self.lcol[lo:hi] = s * self.m + self._learn[c]
            self.goal[lo:hi] = self._goals[c]
            pos = block[F.X : F.Y + 1, self._learn[c]].T
            dist = np.hypot(*(self._goals[c] - pos).T)
            self.d0[lo:hi] = np.maximum(dist, 1.0)
            self.prev_d[lo:hi] = dist
            self.steps[s] = 0
            self.max_steps[s] = self._max_steps[c]
        if table_changed or self.params is None:
            self.params = ShipParams(
                ids=tuple(self._ids),
                scenario_names=tuple(self._names),
                table=self._table,
                route=self._route,
                models=tuple(self._models),
                world=self._environment(),
                dt=self.dt,
            )
        if self.state is None or table_changed or len(slots) == self.n_envs:
            # a fresh batch restarts the clock; a partial reset keeps the batch's clock
            every = self.state is None or len(slots) == self.n_envs
            t = 0.0 if every or self.state is None else self.state.t
            k = 0 if every or self.state is None else self.state.step_index
            self.state = SimState(data=data, t=t, step_index=k, params=self.params)
        else:
            self.state = self.state.replace(data=data)

    def _environment(self) -> object:
        """The batch's world environment (land, collision thresholds, sensors) of
        :mod:`shiplab.world`, one world per slot; ``None`` when no candidate has any."""
        tmpl_worlds = [t[3].world for t in self._tmpl]
        if not any(getattr(w, "active", False) for w in tmpl_worlds):
            return None
        from shiplab.sim.environment import Environment

        cands = [int(c) for c in self.candidate]
        sensors = []
        for c in cands:
            own = tmpl_worlds[c].sensors
            sensors += [own[min(k, len(own) - 1)] for k in range(self.m)]
        return Environment(
            worlds=tuple(tmpl_worlds[c].worlds[0] for c in cands),
            scenario=self._table[C.SCENARIO].astype(np.int64),
            land_range=np.array([tmpl_worlds[c].land_range[0] for c in cands]),
            seeds=tuple(int(self.scenarios[c].simulation.seed) for c in cands),
            sensors=tuple(sensors),
        )

    @staticmethod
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
        block[F.PSI, :n] = np.mod(
            block[F.PSI, :n] + math.radians(heading_deg) * shift[2], 2 * np.pi
        )
        u0 = block[F.U, :n].copy()
        u1 = np.maximum(u0 + speed_kn * KNOT * shift[3], 0.0)
        ratio = np.where(u0 > 0.0, u1 / np.where(u0 > 0.0, u0, 1.0), 1.0)
        block[F.U, :n] = u1
        block[F.N, :n] *= ratio
        block[F.N_ORDER, :n] *= ratio
        block[F.SPEED_ORDER, :n] *= ratio

    # --- steps -----------------------------------------------------------------------------
    def observe(self, learners: np.ndarray | None = None) -> np.ndarray:
        """Current observations ``(n, obs_size)`` of all learners, or of ``learners`` (indices)."""
        assert self.state is not None
        if learners is None:
            out = np.empty_like(self._obs)
            KR.observe_rows(
                self.state.data, self.params_table, self.lcol, self.span, self.goal, self._cfg, out
            )
            self._sense(out, self._all_rows)
            return out
        idx = np.asarray(learners, dtype=np.int64)
        out = np.empty((len(idx), self._obs.shape[1]), dtype=np.float32)
        KR.observe_rows(
            self.state.data,
            self.params_table,
            np.ascontiguousarray(self.lcol[idx]),
            np.ascontiguousarray(self.span[idx]),
            np.ascontiguousarray(self.goal[idx]),
            self._cfg,
            out,
        )
        self._sense(out, idx)
        return out

    def _sense(self, out: np.ndarray, rows: np.ndarray) -> None:
        """Overwrite the sensor slots of the observations ``out`` of learners ``rows``."""
        if self.sensing is None:
            return
        assert self.state is not None
        self.sensing.fill(
            out,
            rows,
            self.state.data,
            self.slot_of,
            self.candidate,
            self.steps,
            self._sense_seed,
            self._held,
        )

    @property
    def params_table(self) -> np.ndarray:
        assert self.params is not None
        return self.params.table

    def controls(self, actions: np.ndarray, active: np.ndarray | None = None) -> np.ndarray:
        """Packed controls ``(K.COUNT, n_cols)`` of the learners' ``actions`` (others NaN)."""
        assert self.state is not None
        ctl = self._nan_controls.copy()
        lcol = self.lcol if active is None else np.ascontiguousarray(self.lcol[active])
        if self._discrete:
            a = actions if actions.dtype == np.int64 else actions.astype(np.int64)
            KR.decode_discrete(
                a.reshape(-1), self.state.data, self.params_table, lcol, self._dh, self._ds, ctl
            )
        else:
            a = np.ascontiguousarray(actions, dtype=np.float64).reshape(-1, 2)
            KR.decode_continuous(a, self.params_table, lcol, ctl)
        return ctl

    def step(self, actions: np.ndarray, active: np.ndarray | None = None) -> StepResult:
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
        ctl = self.controls(actions, active)
        if self.policy is not None:
            other = self.policy(state)
            if other is not None:
                ctl = np.where(np.isnan(ctl), other, ctl)
        state = self.state = step(state, ctl, self.dt)
        steps = self.steps
        steps += 1
        KR.task_rows(
            state.data,
            state.params.table,
            self.lcol,
            self.span,
            self.goal,
            self.d0,
            self.prev_d,
            self._cfg,
            self._weights,
            self.dt,
            self._obs,
            self._terms,
            self._reward,
            self._flags,
        )
        self._sense(self._obs, self._all_rows)
        truncated = steps >= self.max_steps
        if self.n_per_slot != 1:
            truncated = truncated[self.slot_of]
        return StepResult(self._obs, self._reward, self._terms, self._flags, truncated)
