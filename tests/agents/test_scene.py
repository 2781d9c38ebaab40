"""The classical agents' own-ship prediction: the turn's speed loss, the current, land."""

from __future__ import annotations

import math

import numpy as np
import pytest

import shiplab
from shiplab.agents.protocol import Action, AgentObservation, StateAgent
from shiplab.agents.scene import SPEED_LOSS, Scene, course_heading, predict_motion
from shiplab.core.layout import F
from shiplab.core.units import KNOT


def _turning_scenario(preset: str, turn_deg: float) -> shiplab.Scenario:
    """A ship at 70 % of its top speed steering for a point far off at ``turn_deg``."""
    ship = shiplab.presets.load(preset).ship
    v = 0.7 * float(ship["speed_max_kn"])
    far = 1000.0 * float(ship["length_m"])
    a = math.radians(turn_deg)
    return (
        shiplab.ScenarioBuilder("turn")
        .ship("a", preset=preset, position=(0, 0), heading_deg=0, speed_kn=v,
              destination=(far * math.cos(a), far * math.sin(a)), autopilot=True)
        .simulation(max_steps=4000)
        .build()
    )  # fmt: skip


def _turning(preset: str, turn_deg: float) -> tuple[shiplab.Trajectory, float]:
    """The run of :func:`_turning_scenario` over 20 ``L / u``, and its speed [m/s]."""
    ship = shiplab.presets.load(preset).ship
    v = 0.7 * float(ship["speed_max_kn"])
    steps = int(20 * float(ship["length_m"]) / (v * KNOT))
    return shiplab.simulate(_turning_scenario(preset, turn_deg), steps=steps), v * KNOT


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


def _pair(dx: float, dy: float, t_heading_deg: float, **target: object) -> Scene:
    """The scene of a lifeboat at the origin heading north and another ``(dx, dy)`` off it."""
    sc = (
        shiplab.ScenarioBuilder("pair")
        .ship("a", preset="lifeboat", position=(0.0, 0.0), heading_deg=0.0, speed_kn=8.0)
        .ship("b", preset="lifeboat", position=(dx, dy), heading_deg=t_heading_deg, **target)
        .build()
    )
    return Scene(shiplab.simulate(sc, steps=1).states[0], 0)


@pytest.mark.parametrize(
    ("dx", "dy", "t_heading"),
    [(100.0, 0.0, 0.0), (-100.0, 0.0, 180.0), (0.0, 100.0, 0.0), (0.0, -100.0, 90.0)],
    ids=["bow_to_stern", "stern_to_stern", "beam_on", "beam_to_bow"],
)
def test_hull_allowance_makes_the_distance_the_metric_hull_gap(
    dx: float, dy: float, t_heading: float
) -> None:
    """End on or beam on, the distance between reference points less the hull allowance is the
    hull-to-hull gap the benchmark measures (:func:`shiplab.analysis.records.hull_gaps`), and
    by hand: the 16 m lifeboat with its reference point ``bow`` aft of the bow and its 5.34 m
    breadth reaches ``bow`` forward, ``16 - bow`` aft and 2.67 m abeam."""
    from shiplab.agents.scene import hull_allowance
    from shiplab.analysis.records import hull_gaps
    from shiplab.core.hull import hull_corners

    s = _pair(dx, dy, t_heading)
    times = np.array([0.0, 1.0])
    tracks, psi = predict_motion(s, np.array([s.psi]), times)
    allow = hull_allowance(s, tracks, psi, times)[0, 0, 0]
    bow, aft, half = s.bow, s.length - s.bow, 0.5 * s.width
    assert s.length == 16.0 and s.width == pytest.approx(5.34)
    by_hand = {
        "bow_to_stern": bow + aft,
        "stern_to_stern": aft + aft,
        "beam_on": half + half,
        "beam_to_bow": half + bow,
    }
    key = {(100.0, 0.0): "bow_to_stern", (-100.0, 0.0): "stern_to_stern"}.get(
        (dx, dy), "beam_on" if dy > 0 else "beam_to_bow"
    )
    assert allow == pytest.approx(by_hand[key], abs=1e-9)
    corners = hull_corners(
        np.array([0.0, dx]), np.array([0.0, dy]), np.radians([0.0, t_heading]),
        np.full(2, s.length), np.full(2, s.width), np.full(2, s.bow),
    )  # fmt: skip
    assert 100.0 - allow == pytest.approx(float(hull_gaps(corners[0], corners[1])), abs=1e-6)


def test_another_ship_is_predicted_to_stop_at_its_destination() -> None:
    """A ship 200 m from the end of its route at 10 kn stops within its arrival radius of it:
    after ``(200 - radius) / u`` s, and stays there (the engine freezes arrived ships)."""
    from shiplab.agents.scene import target_tracks
    from shiplab.core.layout import C

    s = _pair(0.0, 500.0, 0.0, speed_kn=10.0, destination=(200.0, 500.0), autopilot=True)
    u = float(np.hypot(*s.t_vel[0]))
    radius = float(shiplab.simulate(_pair_scenario(), steps=1).params.table[C.ARRIVAL_RADIUS, 1])
    assert u == pytest.approx(10.0 * KNOT, rel=1e-3)
    assert s.t_stop[0] == pytest.approx((200.0 - radius) / u, rel=1e-6)
    at = target_tracks(s, np.array([0.0, s.t_stop[0], s.t_stop[0] + 600.0]))[0]
    assert at[1, 0] == pytest.approx(200.0 - radius, abs=0.5)
    assert at[2] == pytest.approx(at[1])
    # one without a route is predicted straight on
    assert math.isinf(_pair(0.0, 500.0, 0.0, speed_kn=10.0).t_stop[0])


def _pair_scenario() -> shiplab.Scenario:
    """The scenario of the stopping test (for its compiled arrival radius)."""
    return (
        shiplab.ScenarioBuilder("pair")
        .ship("a", preset="lifeboat", position=(0.0, 0.0), heading_deg=0.0, speed_kn=8.0)
        .ship("b", preset="lifeboat", position=(0.0, 500.0), heading_deg=0.0, speed_kn=10.0,
              destination=(200.0, 500.0), autopilot=True)
        .build()
    )  # fmt: skip


class _SteadyAt(StateAgent[None]):
    """Leaves the ship to its autopilot until step ``at``, then orders its heading of then."""

    def __init__(self, at: int) -> None:
        self.at = at

    def decide(self, observation: AgentObservation, memory: None) -> tuple[Action | None, None]:
        """The one order, at step ``at``."""
        s, i = observation.state, observation.index
        if s.step_index == self.at:
            return Action(heading=float(s.data[F.PSI, i])), None
        return None, None


@pytest.mark.parametrize("preset", ["lifeboat", "kvlcc2"])
def test_prediction_from_a_turn_in_progress(preset: str) -> None:
    """Halfway through a 90 deg turn the ship is ordered to steady on its present heading: the
    closed loop from the present turn rate (it swings on past the order before it settles)
    predicts the simulated headings better than the same loop started from rest."""
    from shiplab.agents.loop import AgentLoop

    traj, _ = _turning(preset, 90.0)
    k = int(np.argmax(np.unwrap(traj.stack[:, F.PSI, 0]) > math.radians(45.0)))
    s = Scene(traj.states[k], 0)
    assert abs(s.r) > 0.0
    scenario = _turning_scenario(preset, 90.0)
    steps = k + int(6.0 * s.length / s.u)
    run = shiplab.simulate(
        scenario, steps=steps, agents=AgentLoop([scenario], overrides={"a": _SteadyAt(k)})
    )
    actual = np.unwrap(run.stack[k:, F.PSI, 0])
    times = np.arange(actual.size, dtype=float)
    order = np.array([s.psi])
    with_rate = np.unwrap(predict_motion(s, order, times)[1][0])
    s.r = 0.0
    from_rest = np.unwrap(predict_motion(s, order, times)[1][0])
    err_rate = np.abs(with_rate - actual).max()
    err_rest = np.abs(from_rest - actual).max()
    assert err_rate < 0.5 * err_rest, (math.degrees(err_rate), math.degrees(err_rest))
