"""``shiplab.rollout``: n steps in one compiled call, the same bits as n calls of ``step``."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

import shiplab
from shiplab.core.layout import K
from shiplab.sim.engine import NonFiniteStateError


def _batch() -> shiplab.SimState:
    """Every compiled model, an autopilot on a route, a collision, current and wind, a track."""
    models = (
        shiplab.ScenarioBuilder("models")
        .ship("thesis", preset="lifeboat", position=(0, 0), speed_kn=10, rudder_deg=20)
        .ship(
            "mmg",
            preset="kvlcc2",
            position=(3000, 0),
            speed_kn=12,
            destination=(6000, 2500),
            autopilot=True,
        )
        .ship("nomoto", preset="mariner_nomoto", position=(-4000, 0), speed_kn=14, rudder_deg=-10)
        .build()
    )
    collision = (
        shiplab.ScenarioBuilder("collision")
        .ship("p", preset="lifeboat", position=(0, 0), heading_deg=0, speed_kn=8)
        .ship("q", preset="lifeboat", position=(150, 0), heading_deg=180, speed_kn=8)
        .build()
    )
    sea = (
        shiplab.ScenarioBuilder("sea")
        .ship("tanker", preset="oil_tanker", position=(0, 0), speed_kn=8, rudder_deg=10)
        .environment(
            current={"speed_kn": 1.5, "direction_deg": 90.0},
            wind={"speed_kn": 30.0, "direction_deg": 200.0},
        )
        .build()
    )
    return shiplab.make_state([models, collision, sea])


def _stepped(state: shiplab.SimState, controls: list) -> list[shiplab.SimState]:
    states = [state]
    for c in controls:
        states.append(shiplab.step(states[-1], c))
    return states


def _same_bits(traj: shiplab.Trajectory, states: list[shiplab.SimState]) -> None:
    assert len(traj) == len(states)
    for got, want in zip(traj, states, strict=True):
        assert got.data.tobytes() == want.data.tobytes()  # bit for bit, NaN and -0.0 too
        assert (got.t, got.step_index) == (want.t, want.step_index)


def test_standing_orders_give_the_states_of_step_by_step() -> None:
    s0 = _batch()
    traj = shiplab.rollout(s0, 120)
    _same_bits(traj, _stepped(s0, [None] * 120))
    statuses = set(traj.final.status.tolist())
    assert int(shiplab.ShipStatus.COLLIDED) in statuses  # the head-on pair met


def test_orders_given_once_then_standing() -> None:
    s0 = _batch()
    c = shiplab.Controls(heading=np.radians([90.0, 45.0, 300.0, 0.0, 0.0, 180.0]))
    traj = shiplab.rollout(s0, 60, c)
    _same_bits(traj, _stepped(s0, [c] + [None] * 59))


def test_orders_per_step_are_each_steps_orders() -> None:
    s0 = _batch()
    n, ships = 40, s0.n_ships
    rng = np.random.default_rng(7)
    per = np.full((n, K.COUNT, ships), np.nan)
    give = rng.random((n, ships)) < 0.2  # a new rudder order now and then
    per[:, K.RUDDER][give] = np.radians(rng.uniform(-35.0, 35.0, give.sum()))
    per[10, K.N] = 1.0  # everyone slows to 1 rev/s at step 10
    traj = shiplab.rollout(s0, n, per)
    _same_bits(traj, _stepped(s0, list(per)))


def test_records_are_those_of_the_steps() -> None:
    s0 = _batch()
    traj = shiplab.rollout(s0, 30)
    by_hand = shiplab.Trajectory(states=tuple(_stepped(s0, [None] * 30)))
    pd.testing.assert_frame_equal(traj.to_dataframe(), by_hand.to_dataframe(), check_exact=True)
    assert traj.times[-1] == by_hand.times[-1] == 30.0
    assert traj[-1].step_index == 30 and traj[5:7][0].step_index == 5


def test_land_steps_one_call_at_a_time_with_the_same_result() -> None:
    sc = shiplab.load_scenario("scenarios/archipelago.yaml")
    s0 = shiplab.make_state(sc)
    traj = shiplab.rollout(s0, 25)
    _same_bits(traj, _stepped(s0, [None] * 25))


def test_zero_steps_is_the_state_itself() -> None:
    s0 = _batch()
    traj = shiplab.rollout(s0, 0)
    assert len(traj) == 1 and traj.final.data.tobytes() == s0.data.tobytes()


def test_a_rollout_from_a_later_state_counts_on() -> None:
    s5 = _stepped(_batch(), [None] * 5)[-1]
    traj = shiplab.rollout(s5, 3)
    assert [s.step_index for s in traj] == [5, 6, 7, 8]
    assert traj.times.tolist() == [5.0, 6.0, 7.0, 8.0]


@pytest.mark.parametrize(
    ("n_steps", "controls", "match"),
    [
        (-1, None, "n_steps"),
        (2.5, None, "n_steps"),
        (3, np.zeros((K.COUNT, 2)), "packed controls must have shape"),
        (3, np.zeros((2, K.COUNT, 6)), "controls per step must have shape"),
    ],
)
def test_bad_arguments_say_what_was_expected(n_steps, controls, match) -> None:
    with pytest.raises(ValueError, match=match):
        shiplab.rollout(_batch(), n_steps, controls)


def test_a_state_that_goes_non_finite_is_refused_at_its_step() -> None:
    from shiplab.scenario import parse_scenarios
    from shiplab.scenario.limits import Limits

    calm = {"id": "calm", "preset": "lifeboat", "position": [0, 0], "speed_kn": 5}
    wild = {"id": "wild", "preset": "lifeboat", "position": [0, 500], "mass_t": 1e-300}
    data = {"scenarios": {"s": [calm, {**wild, "speed_kn": 5, "rudder_deg": 35}]}}
    sc = parse_scenarios(data, limits=Limits(unchecked_ranges=True))["s"]
    s0 = shiplab.make_state(sc)
    with pytest.raises(NonFiniteStateError) as by_step:
        shiplab.step(s0)
    with pytest.raises(NonFiniteStateError) as by_rollout:
        shiplab.rollout(s0, 10)
    assert str(by_rollout.value) == str(by_step.value)
    assert by_rollout.value.step_index == by_step.value.step_index == 1
