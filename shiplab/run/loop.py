"""The one run loop: a scenario's orders each step, ``simulate`` and ``rollout``.

Every way of running a scenario goes through here: :func:`simulate` (headless), the notebook
player and the viewer (:mod:`shiplab.replay`), and the evaluation (:mod:`shiplab.training`).
The orders of a step are merged in one order of precedence, lowest first::

    scheduled orders (``orders:``) < agents (``agent:``) < an explicit policy < manual orders

where each level overrides the ones below ship by ship and field by field (NaN: no order), and
a ship with no order at all keeps its standing orders and its autopilot inside ``step``.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from typing import Any

import numpy as np

from shiplab.agents.loop import AgentLoop
from shiplab.agents.schedule import OrderSchedule
from shiplab.core.controls import Controls, merge_orders
from shiplab.core.layout import C
from shiplab.core.state import SimState
from shiplab.run.trajectory import StackedStates, Trajectory
from shiplab.scenario.compile import make_state
from shiplab.scenario.schema import Scenario
from shiplab.sim.engine import run_steps, step

__all__ = ["Policy", "RunOrders", "Trajectory", "packed_orders", "rollout", "simulate"]

Policy = Callable[[SimState], "Controls | np.ndarray | None"]


def packed_orders(orders: Controls | np.ndarray | None, state: SimState) -> np.ndarray | None:
    """``orders`` (Controls, a packed array, or None) as packed ``(K.COUNT, n_ships)`` rows."""
    if orders is None:
        return None
    if isinstance(orders, Controls):
        tb = state.params.table
        return orders.pack(state.n_ships, tb[C.N_MAX], tb[C.N_MIN])
    return np.asarray(orders, dtype=np.float64)


class RunOrders:
    """The orders of one run, step by step: scheduled < agents < ``policy`` < manual.

    The schedule's progress and the agents' memories live here, never in the state, so that
    stepping stays pure; :meth:`replay` rebuilds them over recorded states (for a branch).

    Args:
        scenarios: the scenarios of the run, in state order.
        initial: the run's initial state.
        agents: the caller's allowed agents ``{name: factory or agent}`` for the ships'
            ``agent:`` fields, or a ready :class:`~shiplab.agents.loop.AgentLoop`.
        overrides: agents over the files' ``agent:`` fields (see ``AgentLoop``).
        policy: a function of the state giving orders over the agents' (or None).
    """

    def __init__(
        self,
        scenarios: Sequence[Scenario],
        initial: SimState,
        *,
        agents: AgentLoop | Mapping[str, Any] | None = None,
        overrides: Mapping[Any, Any] | None = None,
        policy: Policy | None = None,
    ):
        self.scenarios = tuple(scenarios)
        self.initial = initial
        self.agents = agents
        self.overrides = overrides
        self.policy = policy
        self.schedule = OrderSchedule(self.scenarios, initial)
        self.loop = (
            agents
            if isinstance(agents, AgentLoop)
            else AgentLoop(self.scenarios, agents, overrides)
        )

    def __call__(self, state: SimState, manual: np.ndarray | None = None) -> np.ndarray | None:
        """The packed orders of the step from ``state`` (None: standing orders only)."""
        orders = packed_orders(self.policy(state), state) if self.policy is not None else None
        if not self.loop.empty:
            orders = merge_orders(self.loop(state), orders)
        if not self.schedule.empty:
            orders = merge_orders(self.schedule(state), orders)
        return merge_orders(orders, manual)

    def replay(self, states: Sequence[SimState]) -> RunOrders:
        """A fresh copy whose schedule and agents have seen ``states`` (their orders dropped).

        The copy continues a run from the state after ``states`` exactly as the original did.
        """
        agents = self.agents if not isinstance(self.agents, AgentLoop) else None
        fresh = RunOrders(
            self.scenarios,
            self.initial,
            agents=agents,
            overrides=self.overrides,
            policy=self.policy,
        )
        for s in states:
            if not fresh.loop.empty:
                fresh.loop(s)
            if not fresh.schedule.empty:
                fresh.schedule(s)
        return fresh


def simulate(
    scenario: Scenario | Sequence[Scenario],
    steps: int | None = None,
    *,
    policy: Policy | None = None,
    progress: bool = False,
    agents: Any = None,
) -> Trajectory:
    """Run ``scenario`` headless until every ship has arrived or collided, or ``steps`` steps.

    Args:
        scenario: a scenario, or several run side by side in one batch.
        steps: step limit; default the scenario's ``simulation.max_steps``.
        policy: optional function of the state that returns the orders of each step (e.g. an
            agent loop); ships steer by their autopilots and standing orders otherwise.
        progress: show a progress bar (tqdm).
        agents: the agent loop (:class:`shiplab.agents.loop.AgentLoop`), or the caller's allowed
            agents ``{name: factory or agent}`` for the ships' ``agent:`` fields (registered names
            need nothing); ships with an agent are driven by it, the ``policy`` overrides it.

    Examples:
        >>> import shiplab
        >>> sc = (shiplab.ScenarioBuilder("go").ship("boat", preset="lifeboat", position=(0, 0),
        ...       speed_kn=10, destination=(300, 300), autopilot=True).build())
        >>> traj = shiplab.simulate(sc, steps=300)
        >>> traj.final.status.tolist()
        [1]
    """
    items = [scenario] if isinstance(scenario, Scenario) else list(scenario)
    limit = steps if steps is not None else max(s.simulation.max_steps for s in items)
    state = make_state(items)
    orders = RunOrders(items, state, agents=agents, policy=policy)
    states = [state]
    bar = None
    if progress:
        from tqdm.auto import tqdm
    for _ in range(limit):
        if state.done:
            break
        state = step(state, orders(state))
        states.append(state)
        if bar is not None:
            bar.update(1)
        elif progress:  # from the end of the first step, so its compiling is not in the rate
            bar = tqdm(total=limit, unit="step", initial=1)  # stays after the run (leave=True)
    if progress and bar is None:  # nothing to step
        bar = tqdm(total=limit, unit="step")
    if bar is not None:
        bar.total = bar.n  # a run that ended early (all arrived) reads 100 %, not 46 %
        if hasattr(bar, "container"):  # tqdm.notebook: its bar widget keeps its own maximum
            bar.container.children[1].max = max(bar.n, 1)
        bar.close()
    return Trajectory(states=tuple(states), scenarios=tuple(items))


def rollout(
    state: SimState, n_steps: int, controls: Controls | np.ndarray | None = None
) -> Trajectory:
    """``n_steps`` steps from ``state`` in one compiled call, for planners and learners.

    The same states, bit for bit, as ``n_steps`` calls of :func:`shiplab.step` (so the same
    records), without a Python call per step; the steps run on even when every ship has
    arrived, as ``step`` does.  ``controls``: None keeps the standing orders (autopilots
    included); a :class:`Controls` or a packed ``(K.COUNT, n_ships)`` array is given at the
    first step and then stands (``step(state, c)`` followed by ``step(state)``); a
    ``(n_steps, K.COUNT, n_ships)`` array gives ``controls[k]`` at step ``k`` (NaN: no new
    order).  Agents and schedules are :func:`simulate`'s: a rollout runs the orders it is given.

    Returns:
        A :class:`Trajectory` of ``n_steps + 1`` states, ``state`` first (the states are made
        from one array when asked for).

    Raises:
        ValueError: a negative ``n_steps`` or controls of the wrong shape.
        NonFiniteStateError: as :func:`shiplab.step`.

    Examples:
        >>> import shiplab
        >>> sc = shiplab.ScenarioBuilder("r").ship("a", preset="lifeboat", position=(0, 0),
        ...                                        speed_kn=10).build()
        >>> s0 = shiplab.make_state(sc)
        >>> traj = shiplab.rollout(s0, 50, shiplab.Controls(rudder=0.2))
        >>> s = shiplab.step(s0, shiplab.Controls(rudder=0.2))
        >>> for _ in range(49):
        ...     s = shiplab.step(s)
        >>> len(traj), traj.final.data.tobytes() == s.data.tobytes(), traj.final.t == s.t
        (51, True, True)
    """
    stack, times = run_steps(state, n_steps, controls)
    return Trajectory(states=StackedStates(stack, times, state.step_index, state.params))
