"""The classical agents' own-ship prediction: the turn's speed loss, the current, land."""

from __future__ import annotations

import math

import numpy as np
import pytest

import shiplab
from shiplab.agents.scene import SPEED_LOSS, Scene, course_heading, predict_motion
from shiplab.core.units import KNOT


def _turning(preset: str, turn_deg: float) -> tuple[shiplab.Trajectory, float]:
    """A ship at 70 % of its top speed steering for a point far off at ``turn_deg``."""
    ship = shiplab.presets.load(preset).ship
    v = 0.7 * float(ship["speed_max_kn"])
    far = 1000.0 * float(ship["length_m"])
    a = math.radians(turn_deg)
    sc = (
        shiplab.ScenarioBuilder("turn")
        .ship("a", preset=preset, position=(0, 0), heading_deg=0, speed_kn=v,
              destination=(far * math.cos(a), far * math.sin(a)), autopilot=True)
        .simulation(max_steps=4000)
        .build()
    )  # fmt: skip
    steps = int(20 * float(ship["length_m"]) / (v * KNOT))
    return shiplab.simulate(sc, steps=steps), v * KNOT


def test_steady_speed_loss_by_hand() -> None:
    """A steady r' = 0.4 costs 1 - 1 / (1 + 2 x 0.16) = 24 % of the speed, as the tanker and
    KVLCC2 turning trials of the simulator lose (u / u0 = 0.74 and 0.76 at r' = 0.36, 0.41)."""
    assert 1.0 / (1.0 + SPEED_LOSS * 0.4**2) == pytest.approx(0.758, abs=1e-3)


@pytest.mark.parametrize("preset", ["oil_tanker", "kvlcc2"])
def test_predicted_turn_tracks_the_simulated_one_better_with_speed_loss(preset: str) -> None:
    """A 120 deg turn: the predicted track, with the speed loss, ends closer to the simulated
    one than the constant-speed prediction (the loss shortens the advance of a big ship)."""
    traj, u0 = _turning(preset, 120.0)
    sc = Scene(traj.states[0], 0)
    times = np.arange(traj.stack.shape[0], dtype=float)
    heading = np.array([math.radians(120.0)])
    with_loss = predict_motion(sc, heading, times)[0][0]
    sc.speed_loss = 0.0
    without = predict_motion(sc, heading, times)[0][0]
    actual = traj.stack[:, 0:2, 0]
    err_with = np.hypot(*(with_loss[-1] - actual[-1]))
    err_without = np.hypot(*(without[-1] - actual[-1]))
    assert err_with < err_without, (err_with, err_without)
    # and the loss is there: the simulated ship covered less than u0 t
    sailed = np.hypot(*np.diff(actual, axis=0).T).sum()
    assert sailed < 0.95 * u0 * times[-1]


def test_course_heading_cancels_a_cross_current() -> None:
    """A 2 kn current setting east, a ship at 10 kn that wants to make good north: it heads
    asin(2 / 10) = 11.54 deg to port of north; its velocity over ground then points north."""
    sc = (
        shiplab.ScenarioBuilder("tide")
        .ship("a", preset="lifeboat", position=(0, 0), heading_deg=0, speed_kn=10)
        .environment(current={"speed_kn": 2.0, "direction_deg": 90.0})
        .build()
    )
    s = Scene(shiplab.simulate(sc, steps=1).states[0], 0)
    assert s.current == pytest.approx([0.0, 2.0 * KNOT], abs=1e-9)
    psi = course_heading(s, 0.0)
    assert math.degrees(psi) - 360.0 == pytest.approx(-math.degrees(math.asin(0.2)), abs=1e-6)
    cog = s.u * np.array([math.cos(psi), math.sin(psi)]) + s.current
    assert abs(cog[1]) < 1e-9 and cog[0] > 0.0


def _head_on_pair() -> shiplab.Scenario:
    """Two lifeboats on reciprocal tracks 5 m apart, both to be driven by one agent."""
    return (
        shiplab.ScenarioBuilder("pair")
        .ship("a", preset="lifeboat", position=(0.0, 0.0), heading_deg=0.0, speed_kn=10.0,
              destination=(1500.0, 0.0), autopilot=True)
        .ship("b", preset="lifeboat", position=(1500.0, 5.0), heading_deg=180.0, speed_kn=10.0,
              destination=(0.0, 5.0), autopilot=True)
        .simulation(max_steps=600)
        .build()
    )  # fmt: skip


def test_reciprocal_velocity_obstacles_share_the_avoidance() -> None:
    """Two VO agents meeting head-on: told the other avoids too (RVO), each deviates less from
    its track than when it takes the whole avoidance on itself; both still pass two lengths
    (32 m) apart, hull to hull, and arrive."""
    from shiplab.agents import VelocityObstacleAgent
    from shiplab.agents.loop import AgentLoop
    from shiplab.analysis.metrics import min_hull_gap

    out = {}
    for rec in ((), ("*",)):
        agent = VelocityObstacleAgent(reciprocal=rec)
        sc = _head_on_pair()
        traj = shiplab.simulate(sc, agents=AgentLoop([sc], overrides={"a": agent, "b": agent}))
        dev = float(np.abs(traj.stack[:, 1, 0]).max())  # column 1: y (east) of ship a
        out[rec] = (dev, min_hull_gap(traj.stack, traj.params, 0), traj.final.status.tolist())
    (dev_full, gap_full, st_full), (dev_half, gap_half, st_half) = out[()], out[("*",)]
    assert dev_half < dev_full
    assert min(gap_full, gap_half) >= 2 * 16.0
    assert st_full == st_half == [1, 1]
