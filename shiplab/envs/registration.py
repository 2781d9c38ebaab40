"""Gymnasium ids under ``shiplab/``: one per scenario family, and one for any scenario file.

Examples:
    >>> "shiplab/HeadOn-v0" in ENV_IDS
    True
"""

from __future__ import annotations

from shiplab.envs.sources import FAMILIES

__all__ = ["ENV_IDS", "register_envs"]

#: Every registered id (the families', then ``shiplab/Scenario-v0``).
ENV_IDS: tuple[str, ...] = (*(f"shiplab/{name}-v0" for name in FAMILIES), "shiplab/Scenario-v0")


def register_envs() -> None:
    """Register the ids with Gymnasium (idempotent)."""
    import gymnasium as gym

    for name in FAMILIES:
        env_id = f"shiplab/{name}-v0"
        if env_id not in gym.registry:
            gym.register(
                id=env_id,
                entry_point="shiplab.envs.single:ShipEnv",
                kwargs={"scenario": f"family:{name}"},
            )
    if "shiplab/Scenario-v0" not in gym.registry:
        gym.register(id="shiplab/Scenario-v0", entry_point="shiplab.envs.single:ShipEnv")
