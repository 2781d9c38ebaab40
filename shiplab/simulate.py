"""Headless runs: ``simulate`` steps a scenario to its end and returns a :class:`Trajectory`."""

from __future__ import annotations

from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass
from functools import cached_property
from pathlib import Path
from typing import Any, overload

import numpy as np
import pandas as pd

from shiplab._layout import C, F
from shiplab.controls import Controls
from shiplab.engine import make_state, step
from shiplab.orders import OrderSchedule
from shiplab.records import STATUS_NAMES, records_frame, save_records
from shiplab.scenario.schema import Scenario
from shiplab.state import ShipParams, ShipStatus, SimState

__all__ = ["Policy", "Trajectory", "simulate"]

Policy = Callable[[SimState], "Controls | np.ndarray | None"]


@dataclass(frozen=True, eq=False)
class Trajectory:
    """The states of a run, step by step; ``traj[k]`` is the :class:`SimState` after ``k`` steps.

    Attributes:
        states: the states, from the initial one to the last.
        scenarios: the scenarios that were run (one, or the batch).
    """

    states: tuple[SimState, ...]
    scenarios: tuple[Scenario, ...] = ()

    def __len__(self) -> int:
        return len(self.states)

    @overload
    def __getitem__(self, k: int) -> SimState: ...
    @overload
    def __getitem__(self, k: slice) -> tuple[SimState, ...]: ...
    def __getitem__(self, k: int | slice) -> SimState | tuple[SimState, ...]:
        return self.states[k]

    def __iter__(self) -> Iterator[SimState]:
        return iter(self.states)

    def _repr_html_(self) -> str:
        from shiplab.plots.svg import trajectory_svg

        return trajectory_svg(self)

    @property
    def params(self) -> ShipParams:
        """The static ship parameters shared by every state."""
        return self.states[0].params

    @property
    def final(self) -> SimState:
        """The last state."""
        return self.states[-1]

    @cached_property
    def times(self) -> np.ndarray:
        """``(n_steps,)`` simulated time of each state [s]."""
        return np.array([s.t for s in self.states])

    @cached_property
    def stack(self) -> np.ndarray:
        """``(n_steps, F.COUNT, n_ships)`` all state arrays stacked (read-only)."""
        out = np.stack([s.data for s in self.states])
        out.setflags(write=False)
        return out

    def at_time(self, t: float) -> SimState:
        """The last state at or before time ``t`` [s]."""
        k = int(np.searchsorted(self.times, t + 1e-9, side="right")) - 1
        return self.states[max(k, 0)]

    def to_dataframe(self) -> pd.DataFrame:
        """One row per ship per step (columns in :mod:`shiplab.records`)."""
        steps = np.array([s.step_index for s in self.states])
        return records_frame(self.stack, self.times, steps, self.params)

    def save(self, path: str | Path) -> Path:
        """Write the records to ``.parquet`` or ``.csv``."""
        return save_records(self.to_dataframe(), path)

    @cached_property
    def events(self) -> pd.DataFrame:
        """Status changes (arrivals, collisions): ``t``, ``step``, ``scenario``, ``ship``, ``event``,
        ``x``, ``y``, and for collisions ``with``: what the ship hit, the ship ids and land names
        within the scenario's collision distance of its hull (``land``: the land names alone)."""
        from shiplab.sensors.impact import contacts

        touching: dict[int, tuple[tuple[str, ...], ...]] = {}
        st = self.stack[:, F.STATUS]
        rows = []
        p = self.params
        scen = p.scenario
        for k in range(1, st.shape[0]):
            changed = np.nonzero(st[k] != st[k - 1])[0]
            for i in changed:
                code = int(st[k, i])
                others = ""
                land = ""
                if code == ShipStatus.COLLIDED:
                    if k not in touching:
                        touching[k] = contacts(self.states[k])
                    hit = touching[k][i]
                    land = ",".join(h for h in hit if h not in p.ids)
                    if not hit:  # rounding at the touch: the ships that collided in this step
                        same = np.nonzero(
                            (scen == scen[i]) & (st[k] == code) & (st[k - 1] != code)
                        )[0]
                        hit = tuple(p.ids[j] for j in same if j != i)
                    others = ",".join(hit)
                rows.append(
                    {
                        "t": self.times[k],
                        "step": self.states[k].step_index,
                        "scenario": p.scenario_names[scen[i]],
                        "ship": p.ids[i],
                        "event": STATUS_NAMES[code],
                        "with": others,
                        "land": land,
                        "x": self.stack[k, F.X, i],
                        "y": self.stack[k, F.Y, i],
                    }
                )
        cols = ["t", "step", "scenario", "ship", "event", "with", "land", "x", "y"]
        return pd.DataFrame(rows, columns=cols)

    def summary(self) -> pd.DataFrame:
        """Per ship: final status, time to complete [s] (NaN if it did not arrive), distance sailed
        [m], minimum distance to another ship [m] and when, minimum distance to destination [m]."""
        df = self.to_dataframe()
        rows = []
        for (scen, ship), g in df.groupby(["scenario", "ship"], sort=False):
            arrived = g.loc[g["status"] == "arrived", "t"]
            step_len = np.hypot(np.diff(g["x"].to_numpy()), np.diff(g["y"].to_numpy()))
            dmin = g["dist_closest_ship"]
            k: Any = dmin.idxmin() if dmin.notna().any() else None
            rows.append(
                {
                    "scenario": scen,
                    "ship": ship,
                    "status": g["status"].iloc[-1],
                    "time_to_complete_s": float(arrived.iloc[0]) if len(arrived) else np.nan,
                    "distance_sailed_m": float(step_len.sum()),
                    "min_dist_ship_m": float(dmin.min()) if k is not None else np.nan,
                    "min_dist_ship_t": float(g.loc[k, "t"]) if k is not None else np.nan,
                    "closest_ship": str(g.loc[k, "closest_ship"]) if k is not None else "",
                    "min_dist_destination_m": float(g["dist_destination"].min()),
                    "collided": bool((g["status"] == "collided").any()),
                }
            )
        return pd.DataFrame(rows)


def _merge(scheduled: np.ndarray | None, given: np.ndarray | None) -> np.ndarray | None:
    """Scheduled orders, overridden ship by ship by the policy's orders where it gives any."""
    if scheduled is None or given is None:
        return given if scheduled is None else scheduled
    return np.where(np.isnan(given), scheduled, given)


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
    schedule = OrderSchedule(items, state)
    from shiplab.agents.loop import AgentLoop

    loop = agents if isinstance(agents, AgentLoop) else AgentLoop(items, agents)
    states = [state]
    bar = None
    if progress:
        from tqdm.auto import tqdm

        bar = tqdm(total=limit, unit="step", leave=False)
    for _ in range(limit):
        if state.done:
            break
        orders = policy(state) if policy is not None else None
        if isinstance(orders, Controls):
            tb = state.params.table
            orders = orders.pack(state.n_ships, tb[C.N_MAX], tb[C.N_MIN])
        if not loop.empty:
            orders = _merge(loop(state), orders)
        if not schedule.empty:
            orders = _merge(schedule(state), orders)
        state = step(state, orders)
        states.append(state)
        if bar is not None:
            bar.update(1)
    if bar is not None:
        bar.close()
    return Trajectory(states=tuple(states), scenarios=tuple(items))
