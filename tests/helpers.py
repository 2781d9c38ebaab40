"""Helpers shared by the test files: small scenario builders and an independent hull outline.

Import them as ``from tests.helpers import ...`` (pytest puts the repository root on the path,
``pythonpath`` in pyproject.toml).
"""

from __future__ import annotations

import math
import threading
from collections.abc import Callable
from typing import Any

import numpy as np

import shiplab
from shiplab import presets
from shiplab.scenario.schema import Scenario, ShipSpec, SimulationSpec


def preset_length(preset: str) -> float:
    """The preset's length [m]."""
    return float(presets.load(preset).ship["length_m"])


def make_scenario(name: str, ships: list[ShipSpec], dt: float = 1.0) -> Scenario:
    """A scenario of ``ships`` with time step ``dt`` [s]."""
    return Scenario(name=name, ships=ships, simulation=SimulationSpec(dt_s=dt))


def one_ship(preset: str, dt: float = 1.0, **kw: Any) -> shiplab.SimState:
    """The initial state of one ship ``a`` of ``preset`` (at the origin unless ``position``)."""
    kw.setdefault("position", (0.0, 0.0))
    return shiplab.make_state(make_scenario("t", [ShipSpec(id="a", preset=preset, **kw)], dt))


def ship_column(
    preset: str, dt: float, n: int = 1, spacing_m: float = 4000.0, **kw: Any
) -> Scenario:
    """``n`` ships ``s0 .. s{n-1}`` of ``preset`` heading north, ``spacing_m`` apart eastward."""
    ships = [
        ShipSpec(id=f"s{j}", preset=preset, position=(0.0, spacing_m * j), **kw) for j in range(n)
    ]
    return make_scenario("t", ships, dt)


def add_lifeboat(
    builder: shiplab.ScenarioBuilder, ship_id: str, **kw: Any
) -> shiplab.ScenarioBuilder:
    """``builder`` with a lifeboat ``ship_id`` added."""
    return builder.ship(ship_id, preset="lifeboat", **kw)


def hull_outline(
    x: float, y: float, psi: float, length: float, width: float, bow: float
) -> np.ndarray:
    """``(4, 2)`` corners [m] of a rectangular hull, computed here by hand (not by shiplab).

    The reference point ``(x, y)`` lies ``bow`` metres behind the bow on the centre line;
    heading ``psi`` [rad] clockwise from north (x north, y east).  Corners in the order bow-port,
    bow-starboard, stern-starboard, stern-port.
    """
    fwd = np.array([math.cos(psi), math.sin(psi)])
    stbd = np.array([-math.sin(psi), math.cos(psi)])
    p = np.array([x, y])
    front, back = p + bow * fwd, p - (length - bow) * fwd
    half = 0.5 * width * stbd
    return np.array([front - half, front + half, back + half, back - half])


def head_on_pair(agent_a: str | None = "colreg", agent_b: str | None = None) -> shiplab.Scenario:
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


def in_own_thread(fn: Callable[[], None], timeout: float = 120.0) -> None:
    """Run ``fn`` in a fresh thread and re-raise what it raised.

    Playwright's sync API refuses a thread whose asyncio loop another test left running, so the
    browser tests drive Chromium from a thread of their own.
    """
    errors: list[BaseException] = []

    def target() -> None:
        try:
            fn()
        except BaseException as exc:
            errors.append(exc)

    th = threading.Thread(target=target, name="browser-test")
    th.start()
    th.join(timeout)
    assert not th.is_alive(), "the browser test thread did not finish"
    if errors:
        raise errors[0]


def on_the_earth(
    sc: Scenario,
    lat: float = 40.7,
    lon: float = -74.0,
    replay_at: tuple[float, float] | None = None,
) -> Scenario:
    """``sc`` with its ``[0, 0]`` at ``(lat, lon)`` (default 40°42'N 074°00'W, New York).

    With ``replay_at`` (x, y) [m], a copy of its first ship there, id ``366999001`` (an MMSI),
    driven by the ``ais_replay`` agent: a replay ship beside the own ship.
    """
    data = sc.model_dump()
    data["map"]["origin"] = {"lat": lat, "lon": lon}
    if replay_at is not None:
        own = data["ships"][0]
        target = {**own, "id": "366999001", "position": replay_at, "agent": "ais_replay"}
        data["ships"] = [own, target]
    return Scenario.model_validate(data)
