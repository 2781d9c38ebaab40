"""The ``sb3`` agent: a trained stable-baselines3 model steering a ship of a scenario.

A scenario names it as ``agent: sb3`` with ``weights: path/to/model.zip``; ``load(path)`` reads
the model (the algorithm from the ``shiplab.json`` written beside it by
:func:`shiplab.training.train`, else by trying each supported algorithm) and ``predict`` is the
model's own.  The environment settings the model was trained with come along as ``config``, so
an agent loop can build its observations (:func:`shiplab.envs.observe`) and turn its actions
into orders (:func:`shiplab.envs.to_controls`) exactly as in training.

Examples:
    >>> from shiplab import agents
    >>> "sb3" in agents.names()
    True
"""

from __future__ import annotations

import json
import os
from pathlib import Path
from typing import Any

import numpy as np

from shiplab.core.state import SimState
from shiplab.observation.config import EnvConfig

__all__ = [
    "ALGOS",
    "SHIPPED_AGENT",
    "SB3Agent",
    "algo_class",
    "shipped_agent",
    "shipped_agent_path",
    "sidecar_path",
]

#: File name of the PPO agent shipped in ``shiplab/data/agents/`` (trained with ``shiplab train``
#: on the thesis's four encounters, 27 minutes on one CPU thread).
SHIPPED_AGENT = "ppo_encounters.zip"

#: Supported stable-baselines3 algorithms and their action kind.
ALGOS: dict[str, str] = {
    "dqn": "discrete",
    "ppo": "discrete",
    "sac": "continuous",
    "ddpg": "continuous",
}


def algo_class(name: str) -> Any:
    """The stable-baselines3 class of algorithm ``name`` (``dqn``, ``ppo``, ``sac``, ``ddpg``)."""
    import stable_baselines3 as sb3

    key = name.lower()
    if key not in ALGOS:
        raise ValueError(f"unknown algorithm {name!r}; choose one of {sorted(ALGOS)}")
    return getattr(sb3, key.upper())


def sidecar_path(weights: str | os.PathLike[str]) -> Path:
    """The ``<weights stem>.shiplab.json`` file beside a weights file (algorithm, config)."""
    p = Path(weights)
    return p.with_name(p.name.removesuffix(".zip") + ".shiplab.json")


class SB3Agent:
    """A trained stable-baselines3 model as a shiplab agent (the SB3 ``predict`` shape).

    Args:
        weights: weights file to load at once (else call :meth:`load`).
        algo: the algorithm (default: from the sidecar file, else tried in turn).
        deterministic: act greedily unless ``predict`` is told otherwise.
    """

    name = "sb3"

    def __init__(
        self,
        weights: str | os.PathLike[str] | None = None,
        algo: str | None = None,
        deterministic: bool = True,
    ) -> None:
        self.algo = algo
        self.deterministic = deterministic
        self.model: Any = None
        self.config = EnvConfig()
        self.weights: Path | None = None
        if weights is not None:
            self.load(weights)

    def load(self, path: str | os.PathLike[str]) -> SB3Agent:
        """Load the model from ``path`` (and its environment settings); returns ``self``."""
        p = Path(path)
        if not p.exists() and p.with_suffix(".zip").exists():
            p = p.with_suffix(".zip")
        if not p.exists():
            raise FileNotFoundError(f"no weights file {p}")
        side = sidecar_path(p)
        algo = self.algo
        if side.exists():
            meta = json.loads(side.read_text())
            algo = algo or meta.get("algo")
            self.config = EnvConfig.from_dict(meta["config"])
        names = [algo] if algo else list(ALGOS)
        err: Exception | None = None
        for name in names:
            try:
                self.model = algo_class(name).load(p, device="cpu")
                self.algo = name
                break
            except Exception as exc:  # try the next algorithm
                err = exc
        if self.model is None:
            raise ValueError(f"{p} is not a model of {names}: {err}")
        self.weights = p
        return self

    def predict(
        self,
        observation: Any,
        state: Any = None,
        episode_start: Any = None,
        deterministic: bool | None = None,
    ) -> tuple[Any, Any]:
        """The model's action for ``observation`` (see stable-baselines3 ``predict``)."""
        if self.model is None:
            raise RuntimeError("load weights first: SB3Agent(weights=...) or agent.load(path)")
        det = self.deterministic if deterministic is None else deterministic
        return self.model.predict(observation, state, episode_start, det)

    def observe(self, state: SimState, index: int) -> np.ndarray:
        """The observation of ship ``index`` as the model saw them in training."""
        from shiplab.observation.vector import observe

        return observe(state, index, self.config)

    def to_controls(self, action: Any, state: SimState, index: int) -> np.ndarray:
        """The packed orders ``(K.COUNT,)`` of ``action`` for ship ``index``."""
        from shiplab.observation.spaces import to_controls

        return to_controls(action, state, index, self.config)

    def __str__(self) -> str:
        return f"sb3:{self.algo or '?'}"


def shipped_agent_path() -> Path:
    """Path of the shipped agent's weights (``shiplab/data/agents/ppo_encounters.zip``)."""
    from importlib import resources

    return Path(str(resources.files("shiplab") / "data" / "agents" / SHIPPED_AGENT))


def shipped_agent() -> SB3Agent:
    """The shipped PPO agent, loaded."""
    return SB3Agent(shipped_agent_path())
