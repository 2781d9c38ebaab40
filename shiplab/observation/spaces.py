"""Gymnasium spaces of the environments, and the orders an action stands for.

Discrete actions (like the thesis's DQN): ``a = i_h * n_s + i_s`` is the heading change
``heading_changes_deg[i_h]`` (a heading set-point relative to the current heading, positive to
starboard) together with the speed change ``speed_changes_kn[i_s]`` (a speed set-point relative
to the current surge speed; 0 keeps the engine order).  Continuous actions: ``[rudder, engine]``
in [-1, 1]: the rudder order as a fraction of hard over (positive to starboard) and the engine
telegraph (fraction of full ahead revolutions, or of full astern when negative).

Examples:
    >>> import shiplab
    >>> from shiplab.observation.config import EnvConfig
    >>> sc = shiplab.load_scenario("scenarios/head_on.yaml")
    >>> col = to_controls(4, shiplab.make_state(sc), 0)   # +30 deg, engine order kept
    >>> round(float(np.degrees(col[2])), 1), bool(np.isnan(col[3]))
    (30.0, True)
    >>> decode_action(4, shiplab.make_state(sc), 0)
    {'heading': 0.5235987755982988}
"""

from __future__ import annotations

from typing import Any

import numpy as np

from shiplab.core.layout import K
from shiplab.core.state import SimState
from shiplab.observation import kernels as task_kernels
from shiplab.observation.config import EnvConfig
from shiplab.observation.vector import obs_size

__all__ = ["action_space", "decode_action", "observation_space", "to_controls"]

_DEFAULT = EnvConfig()


def observation_space(config: EnvConfig | None = None) -> Any:
    """``Box(-1, 1, (obs_size,), float32)``."""
    from gymnasium import spaces

    n = obs_size(config)
    return spaces.Box(-1.0, 1.0, shape=(n,), dtype=np.float32)


def action_space(config: EnvConfig | None = None) -> Any:
    """``Discrete(n_heading * n_speed)`` or ``Box(-1, 1, (2,), float32)``."""
    from gymnasium import spaces

    cfg = config or _DEFAULT
    if cfg.action == "discrete":
        return spaces.Discrete(cfg.n_actions)
    return spaces.Box(-1.0, 1.0, shape=(2,), dtype=np.float32)


def to_controls(
    action: Any, state: SimState, index: int, config: EnvConfig | None = None
) -> np.ndarray:
    """The packed orders ``(K.COUNT,)`` of ship ``index`` for ``action`` (NaN = keep the order).

    This is what the environments do with an action; an agent loop outside them (e.g. for a
    trained model steering a ship of a scenario) uses it to turn the model's action into orders.
    """
    cfg = config or _DEFAULT
    out = np.full((K.COUNT, state.n_ships), np.nan)
    lcol = np.array([index], dtype=np.int64)
    tb = state.params.table
    if cfg.action == "discrete":
        a = np.asarray(action, dtype=np.int64).reshape(1)
        if not 0 <= int(a[0]) < cfg.n_actions:
            raise ValueError(f"discrete action must lie in [0, {cfg.n_actions}), got {int(a[0])}")
        task_kernels.decode_discrete(
            a, state.data, tb, lcol, cfg.heading_changes(), cfg.speed_changes(), out
        )
    else:
        a2 = np.asarray(action, dtype=np.float64).reshape(1, 2)
        task_kernels.decode_continuous(a2, tb, lcol, out)
    return out[:, index].copy()


def decode_action(
    action: Any, state: SimState, index: int, config: EnvConfig | None = None
) -> dict[str, float]:
    """``action`` of ship ``index`` as named orders (SI) for an agent loop.

    The orders are ``heading`` [rad] and ``speed`` [m/s] (discrete), or ``rudder`` [rad] and
    ``engine`` (continuous); orders that keep what stands are left out.
    """
    col = to_controls(action, state, index, config)
    names = {K.HEADING: "heading", K.SPEED: "speed", K.RUDDER: "rudder"}
    out = {name: float(col[row]) for row, name in names.items() if not np.isnan(col[row])}
    cfg = config or _DEFAULT
    if cfg.action == "continuous":
        out["engine"] = float(np.clip(np.asarray(action, dtype=np.float64).reshape(2)[1], -1, 1))
    return out
