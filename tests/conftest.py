"""Fixtures shared by the test files of the player, the viewer and the agents."""

from __future__ import annotations

from collections.abc import Callable

import pytest

import shiplab


def _head_on(agent_a: str | None = "colreg", agent_b: str | None = None) -> shiplab.Scenario:
    """Two lifeboats head on, 400 m apart at 10 kn each: without an agent they collide at about
    step 38; ``a`` has a lidar (500 m) and a camera (30 deg either side, 800 m)."""
    return (
        shiplab.ScenarioBuilder("head_on")
        .ship(
            "a",
            preset="lifeboat",
            position=(0, 0),
            heading_deg=0,
            speed_kn=10,
            destination=(600, 0),
            autopilot=True,
            agent=agent_a,
            sensors={"lidar": {"range_m": 500.0}, "camera": {"half_angle_deg": 30, "range_m": 800}},
        )
        .ship(
            "b",
            preset="lifeboat",
            position=(400, 5),
            heading_deg=180,
            speed_kn=10,
            destination=(-300, 5),
            autopilot=True,
            agent=agent_b,
        )
        .simulation(max_steps=300)
        .build()
    )


@pytest.fixture(scope="session")
def head_on() -> Callable[..., shiplab.Scenario]:
    """``head_on(agent_a="colreg", agent_b=None)``: the head-on lifeboat pair with those agents."""
    return _head_on
