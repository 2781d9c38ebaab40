"""The Gymnasium environment: one ship learns, the others follow their autopilots (or a policy).

A thin stateful shell over :class:`~shiplab.envs.core.BatchSim` with one slot: each ``step`` is
one compiled action decode, one ``shiplab.step`` and one compiled observation-and-reward call.

Episodes end (``terminated``) when the learning ship arrives or collides, and are truncated at the
step limit.  ``info["reward_terms"]`` has the weighted reward terms by name (they sum to the
reward); ``info["arrived"]``, ``info["collided"]`` and ``info["scenario"]`` say how and where;
at an episode's end ``info["is_success"]`` says whether the ship arrived (SB3's success rate).

Examples:
    >>> from shiplab.envs import ShipEnv
    >>> env = ShipEnv("scenarios/head_on.yaml")
    >>> obs, info = env.reset(seed=0)
    >>> obs, reward, terminated, truncated, info = env.step(2)    # hold heading, keep speed
    >>> sorted(info["reward_terms"])
    ['arrival', 'collision', 'colreg', 'near_miss', 'progress', 'rudder']
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import gymnasium as gym
import numpy as np

from shiplab.core.state import SimState
from shiplab.envs.core import BatchSim, OtherPolicy, learner_indices
from shiplab.envs.sources import ScenarioSource, as_scenarios
from shiplab.observation.config import REWARD_TERMS, EnvConfig
from shiplab.observation.spaces import action_space, observation_space

__all__ = ["ShipEnv", "make_config"]


def make_config(config: EnvConfig | dict[str, Any] | None, overrides: dict[str, Any]) -> EnvConfig:
    """An :class:`EnvConfig` from a config, a dict of its fields, or none, with ``overrides``."""
    if config is None:
        base = EnvConfig()
    elif isinstance(config, dict):
        base = EnvConfig.from_dict(config)
    else:
        base = config
    if overrides:
        merged = base.to_dict() | overrides
        base = EnvConfig.from_dict(merged)
    return base


class ShipEnv(gym.Env):
    """One learning ship in a scenario drawn at random from ``scenario`` at every reset.

    Args:
        scenario: a scenario, a scenario file, ``"family:NAME"`` or a sequence of these.
        config: environment settings (or a dict of them); keyword ``overrides`` replace fields.
        ship: id of the learning ship (default: the ship with ``train: true``, else the first).
        policy: orders of the other ships, ``policy(state) -> packed controls or None``.
        render_mode: ``None`` or ``"rgb_array"`` (a matplotlib picture of the scene).
    """

    metadata = {"render_modes": ["rgb_array"], "render_fps": 10}  # noqa: RUF012 (gymnasium)

    def __init__(
        self,
        scenario: ScenarioSource = "family:Encounters",
        config: EnvConfig | dict[str, Any] | None = None,
        ship: str | None = None,
        policy: OtherPolicy | None = None,
        render_mode: str | None = None,
        **overrides: Any,
    ) -> None:
        self.config = make_config(config, overrides)
        self.scenarios = as_scenarios(scenario)
        ships: Sequence[str] | None = None if ship is None else [ship]
        learners = [learner_indices(sc, ships) for sc in self.scenarios]
        self.sim = BatchSim(self.scenarios, 1, self.config, learners, policy)
        self.observation_space = observation_space(self.config)
        self.action_space = action_space(self.config)
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(f"render_mode must be None or 'rgb_array', got {render_mode!r}")
        self.render_mode = render_mode
        self._started = False
        self._scenario_name = ""

    @property
    def state(self) -> SimState:
        """The simulation state of the current episode."""
        if self.sim.state is None:
            raise RuntimeError("call reset() first")
        return self.sim.state

    @property
    def scenario_name(self) -> str:
        """Name of the scenario of the current episode."""
        return self.scenarios[int(self.sim.slots.candidate[0])].name

    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[np.ndarray, dict[str, Any]]:
        """Start a new episode (reseeded if ``seed`` is given): first observation and info.

        The info dict holds the ``scenario`` name of the episode.
        """
        super().reset(seed=seed)
        self.sim.reset_slots([0], [self.np_random])
        self._started = True
        self._scenario_name = self.scenario_name
        return self.sim.observe()[0], {"scenario": self._scenario_name}

    def step(self, action: Any) -> tuple[np.ndarray, float, bool, bool, dict[str, Any]]:
        """Apply ``action`` for one step.

        Returns:
            ``(observation, reward, terminated, truncated, info)``; ``info`` holds the named
            ``reward_terms``, ``arrived``, ``collided`` and ``scenario``.

        Raises:
            RuntimeError: if :meth:`reset` has not been called.
        """
        if not self._started:
            raise RuntimeError("call reset() before step()")
        r = self.sim.step(action)  # checked against the space there (BatchSim.controls)
        flag = int(r.flags[0])
        terminated = flag != 0
        truncated = bool(r.truncated[0]) and not terminated
        info = {
            "reward_terms": dict(zip(REWARD_TERMS, r.terms[0].tolist(), strict=True)),
            "arrived": flag == 1,
            "collided": flag == 2,
            "scenario": self._scenario_name,
        }
        if terminated or truncated:  # SB3's success rate reads it at the episode's end
            info["is_success"] = flag == 1
        return r.obs[0].copy(), float(r.reward[0]), terminated, truncated, info

    def render(self) -> np.ndarray | None:  # type: ignore[override, unused-ignore]  # gymnasium 1.2
        """A top view of the hulls and goals as an RGB array, or None unless ``rgb_array``."""
        if self.render_mode != "rgb_array":
            return None
        import matplotlib

        matplotlib.use("Agg", force=False)
        import matplotlib.pyplot as plt
        from matplotlib.backends.backend_agg import FigureCanvasAgg

        from shiplab.core.hull import state_hull_corners

        st = self.state
        fig = plt.Figure(figsize=(4, 4), dpi=80)
        FigureCanvasAgg(fig)
        ax = fig.add_subplot()
        real = [k for k, i in enumerate(st.params.ids) if not i.startswith("_parked")]
        corners = state_hull_corners(st)[real]
        for poly in corners:
            ax.fill(poly[:, 1], poly[:, 0], alpha=0.7)
        ax.plot(self.sim.rows.goal[:, 1], self.sim.rows.goal[:, 0], "k*")
        ax.set_aspect("equal")
        fig.canvas.draw()
        buf = np.asarray(fig.canvas.buffer_rgba())  # type: ignore[attr-defined]
        return np.array(buf[..., :3])
