"""Live mode: a scenario stepped with its ships' agents (an
:class:`~shiplab.agents.loop.AgentLoop` for the ``agent:`` fields), autopilots and scheduled
orders, plus manual orders from the viewer, appending every state to a
:class:`~shiplab.viewer.timeline.Timeline`.

The simulation stays pure: each step is :func:`shiplab.step` on the last state with that step's
orders, merged as :func:`shiplab.simulate` merges them (schedule < agents < manual), so a live
run without manual orders is bit for bit ``simulate(scenario)``. Branching (an order given while
an earlier frame is shown) cuts the timeline at that frame and goes on from its state; the
scenario's order schedule and the agents' memories are rebuilt by replaying them over the kept
states, so the branch is what a run with that order would have been.
"""

from __future__ import annotations

import threading
from collections.abc import Mapping
from typing import Any

import numpy as np

from shiplab.agents.loop import AgentLoop
from shiplab.agents.schedule import OrderSchedule
from shiplab.core.controls import Controls
from shiplab.core.layout import C, K
from shiplab.core.state import SimState
from shiplab.scenario.compile import make_state
from shiplab.scenario.schema import Scenario
from shiplab.sim.engine import step
from shiplab.viewer.timeline import Timeline

__all__ = ["LiveSim"]


class LiveSim:
    """A scenario simulated on demand.

    Args:
        scenario: the scenario to run.
        world: the static world passed to :func:`shiplab.make_state` (or None).
        max_steps: step limit (default the scenario's ``simulation.max_steps``).
        agents: the caller's allowed agents ``{name: factory or agent}`` for the ships'
            ``agent:`` fields (as ``agents=`` of :func:`shiplab.simulate`).
    """

    def __init__(
        self,
        scenario: Scenario,
        world: object = None,
        max_steps: int | None = None,
        agents: Mapping[str, Any] | None = None,
    ):
        self.scenario = scenario
        self.agents = dict(agents or {})
        self.world = world
        self.max_steps = int(max_steps if max_steps is not None else scenario.simulation.max_steps)
        self._lock = threading.RLock()
        self.initial = make_state(scenario, world=world)
        self.states: list[SimState] = [self.initial]
        self.timeline = Timeline([self.initial.t], [self.initial.data])
        self._schedule = OrderSchedule([scenario], self.initial)
        self._loop = AgentLoop([scenario], self.agents)
        self._pending: np.ndarray | None = None

    @property
    def state(self) -> SimState:
        """The newest state."""
        return self.states[-1]

    @property
    def finished(self) -> bool:
        """Whether no ship sails any more or the step limit is reached."""
        return self.state.done or self.state.step_index >= self.max_steps

    def step(self) -> bool:
        """Take one step (if not finished); returns whether a step was taken."""
        with self._lock:
            if self.finished:
                return False
            s = self.state
            orders = self._loop(s) if not self._loop.empty else None
            if not self._schedule.empty:
                orders = _merge(self._schedule(s), orders)
            if self._pending is not None:
                pend = self._pending
                orders = pend if orders is None else np.where(np.isnan(pend), orders, pend)
                self._pending = None
            new = step(s, orders)
            self.states.append(new)
            self.timeline.append(new.t, new.data)
            return True

    def run_until(self, t: float) -> None:
        """Step until the newest state reaches time ``t`` [s] or the run is finished."""
        with self._lock:
            while self.state.t < t - 1e-9 and self.step():
                pass

    def branch(self, k: int) -> None:
        """Cut the run after frame ``k`` and go on from there."""
        with self._lock:
            if k >= len(self.states) - 1:
                return
            del self.states[k + 1 :]
            self.timeline.truncate(k + 1)
            self._schedule = OrderSchedule([self.scenario], self.initial)
            self._loop = AgentLoop([self.scenario], self.agents)
            for s in self.states[:-1]:
                if not self._loop.empty:
                    self._loop(s)
                if not self._schedule.empty:
                    self._schedule(s)
            self._pending = None

    def reset(self) -> None:
        """Back to the initial state, with no orders given."""
        self.branch(0)

    def order(
        self,
        i: int,
        *,
        rudder_deg: float | None = None,
        engine: float | None = None,
        autopilot: bool | None = None,
    ) -> None:
        """Give ship ``i`` an order for the next step (it then stands, as on a bridge).

        Args:
            i: the ship's index.
            rudder_deg: rudder order [deg], positive to starboard (switches the autopilot off).
            engine: telegraph in [-1, 1], fraction of full ahead / astern revolutions.
            autopilot: switch the autopilot on (True) or off (False).
        """
        with self._lock:
            n = self.initial.n_ships
            tb = self.initial.params.table
            row = np.full(n, np.nan)

            def one(v: float | None) -> np.ndarray | None:
                if v is None:
                    return None
                out = row.copy()
                out[i] = v
                return out

            c = Controls.from_degrees(
                rudder_deg=one(rudder_deg),
                engine=one(engine),
                autopilot=one(None if autopilot is None else float(autopilot)),
            )
            packed = c.pack(n, tb[C.N_MAX], tb[C.N_MIN])
            if self._pending is not None:
                packed = np.where(np.isnan(packed), self._pending, packed)
            assert packed.shape == (K.COUNT, n)
            self._pending = packed


def _merge(base: np.ndarray | None, over: np.ndarray | None) -> np.ndarray | None:
    """``base`` orders overridden ship by ship (and field by field) where ``over`` gives any."""
    if base is None or over is None:
        return over if base is None else base
    return np.where(np.isnan(over), base, over)
