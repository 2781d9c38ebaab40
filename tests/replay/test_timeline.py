"""The one replay timeline (``shiplab.replay``) that the player and the viewer show.

Every expected number comes from outside the timeline: a headless :func:`shiplab.simulate` of
the same scenario (with a ``policy`` standing in for the manual orders: both override the
schedule and the agents field by field), the lifeboat's pilot card (16 m x 5.34 m, rudder limit
35 deg), the thesis's pivot point (a third of the length behind the bow) and the documented
nominal hull of records without sizes (100 m x 16 m).
"""

from __future__ import annotations

import math
import threading
from typing import Any

import numpy as np
import pytest

import shiplab
from shiplab.agents.protocol import Action
from shiplab.core.layout import F
from shiplab.replay import (
    DEFAULT_LENGTH_M,
    DEFAULT_WIDTH_M,
    StaticInfo,
    Timeline,
    frames_from_records,
)

STEPS = 60
ANGLE_TOL = 1e-12  # rad: records keep headings in degrees, a round trip loses a few ulps
LIFEBOAT_LENGTH_M = 16.0  # pilot card
LIFEBOAT_WIDTH_M = 5.34  # pilot card
RUDDER_MAX_DEG = 35.0  # pilot card; also the schema's default
SCHEDULE_RUDDER_DEG = 10.0
AGENT_RUDDER_DEG = -10.0


class Port10:
    """A ship agent that orders 10 deg of port rudder every step."""

    observes = "state"

    def predict(
        self, obs: Any, state: Any = None, episode_start: Any = None, deterministic: bool = False
    ) -> tuple[Action, Any]:
        return Action(rudder=math.radians(AGENT_RUDDER_DEG)), state


AGENTS = {"port10": Port10}


def _scenario() -> shiplab.Scenario:
    """Ship ``a`` has a scheduled rudder order at 10 s, ship ``b`` is driven by ``Port10``; land,
    a waypoint and sensors for the static info."""
    return (
        shiplab.ScenarioBuilder("sched_agent")
        .ship(
            "a",
            preset="lifeboat",
            position=(0, 0),
            heading_deg=0,
            speed_kn=8,
            orders=[{"at_s": 10.0, "rudder_deg": SCHEDULE_RUDDER_DEG}],
            sensors={"lidar": {"range_m": 400.0}},
        )
        .ship(
            "b",
            preset="lifeboat",
            position=(0, 500),
            heading_deg=0,
            speed_kn=8,
            agent="port10",
            waypoints=[(300, 500)],
            destination=(900, 500),
            sensors={"camera": {"half_angle_deg": 20, "range_m": 600}},
        )
        .land([(600, 100), (800, 100), (800, 300)])
        .simulation(max_steps=STEPS)
        .build(allowed_agents=AGENTS)
    )


@pytest.fixture(scope="module")
def scenario() -> shiplab.Scenario:
    return _scenario()


@pytest.fixture(scope="module")
def plain(scenario: shiplab.Scenario) -> shiplab.Trajectory:
    return shiplab.simulate(scenario, steps=STEPS, agents=AGENTS)


def _schedule_step(plain: shiplab.Trajectory) -> int:
    """The step whose orders hold ship a's scheduled rudder order (its first frame, minus one)."""
    rudder = plain.stack[:, F.RUDDER_ORDER, 0]
    return int(np.argmax(np.isclose(rudder, math.radians(SCHEDULE_RUDDER_DEG)))) - 1


def test_live_timeline_is_simulate(scenario: shiplab.Scenario, plain: shiplab.Trajectory) -> None:
    tl = Timeline.from_source(scenario, agents=AGENTS)
    assert tl.live and tl.extend_to(STEPS) == STEPS and tl.done
    assert np.array_equal(tl.frames, plain.stack, equal_nan=True)
    assert np.array_equal(tl.times, plain.times)
    # both the schedule and the agent acted (ship b's agent order stands from step 0)
    assert plain.stack[-1, F.RUDDER_ORDER, 0] == pytest.approx(math.radians(SCHEDULE_RUDDER_DEG))
    assert plain.stack[1, F.RUDDER_ORDER, 1] == pytest.approx(math.radians(AGENT_RUDDER_DEG))


@pytest.mark.parametrize("k", [0, 5, 11, 30])
def test_branch_re_steps_bit_identically(
    scenario: shiplab.Scenario, plain: shiplab.Trajectory, k: int
) -> None:
    # from a replay: the schedule (before and after it fired) and the agent are rebuilt
    tl = Timeline.from_source(plain, agents=AGENTS)
    assert not tl.live
    tl.branch(k)
    assert tl.live and tl.n_frames == k + 1
    tl.extend_to(STEPS)
    assert np.array_equal(tl.frames, plain.stack, equal_nan=True)
    for j in (k + 1, STEPS):
        assert np.array_equal(tl.state(j).data, plain[j].data, equal_nan=True)
    # from a live run that went further: the same again
    live = Timeline.from_source(scenario, agents=AGENTS)
    live.extend_to(STEPS)
    live.branch(k)
    live.extend_to(STEPS)
    assert np.array_equal(live.frames, plain.stack, equal_nan=True)


def test_manual_orders_override_the_schedule_and_the_agents(
    scenario: shiplab.Scenario, plain: shiplab.Trajectory
) -> None:
    k = _schedule_step(plain)
    assert k > 0
    manual_deg = (-20.0, 20.0)

    def at_k(state: shiplab.SimState) -> shiplab.Controls | None:
        if state.step_index != k:
            return None
        return shiplab.Controls.from_degrees(rudder_deg=list(manual_deg))

    ref = shiplab.simulate(scenario, steps=STEPS, agents=AGENTS, policy=at_k)
    tl = Timeline.from_source(scenario, agents=AGENTS)
    tl.extend_to(k)
    tl.order(0, rudder=math.radians(manual_deg[0]))
    tl.order(1, rudder=math.radians(manual_deg[1]))
    tl.extend_to(STEPS)
    assert np.array_equal(tl.frames, ref.stack, equal_nan=True)
    # without the manual orders step k gives the scheduled order (a) and the agent's (b) ...
    np.testing.assert_allclose(
        np.degrees(plain.stack[k + 1, F.RUDDER_ORDER]),
        [SCHEDULE_RUDDER_DEG, AGENT_RUDDER_DEG],
        rtol=1e-12,
    )
    # ... with them the manual ones; then a keeps its order (the schedule has fired), b's agent
    # orders again
    np.testing.assert_allclose(np.degrees(tl.frame(k + 1)[F.RUDDER_ORDER]), manual_deg, rtol=1e-12)
    np.testing.assert_allclose(
        np.degrees(tl.frame(k + 2)[F.RUDDER_ORDER]), [manual_deg[0], AGENT_RUDDER_DEG], rtol=1e-12
    )
    assert np.isnan(tl.action(k + 1)[0, 0]) and tl.action(k + 1)[0, 1] == pytest.approx(
        math.radians(AGENT_RUDDER_DEG)
    )


def test_orders_before_one_step_add_up_field_by_field(scenario: shiplab.Scenario) -> None:
    tl = Timeline.from_source(scenario, agents=AGENTS)
    tl.extend_to(3)
    s3 = tl.state(3)
    tl.order(0, rudder=math.radians(20.0))
    tl.order(0, engine=0.5)
    tl.order(0, rudder=math.radians(5.0))  # the later rudder order wins
    tl.step_once()
    agent_b = [np.nan, AGENT_RUDDER_DEG]
    expect = shiplab.step(
        s3,
        shiplab.Controls.from_degrees(rudder_deg=[5.0, agent_b[1]], engine=[0.5, np.nan]),
    )
    assert np.array_equal(tl.state(4).data, expect.data, equal_nan=True)
    rpm_max = shiplab.presets.load("lifeboat").ship["rpm_max"]
    assert tl.frame(4)[F.N_ORDER, 0] * 60.0 == pytest.approx(0.5 * rpm_max, rel=1e-12)
    # a branch drops orders not yet stepped
    tl.order(1, rudder=0.0)
    tl.branch(4)
    tl.step_once()
    assert tl.frame(5)[F.RUDDER_ORDER, 1] == pytest.approx(math.radians(AGENT_RUDDER_DEG))


def test_replays_refuse_to_step_and_records_to_branch(plain: shiplab.Trajectory) -> None:
    tl = Timeline.from_source(plain)
    with pytest.raises(ValueError, match="branch"):
        tl.step_once()
    with pytest.raises(ValueError, match="branch first"):
        tl.order(0, rudder=0.1)
    rec = Timeline.from_source(plain.to_dataframe())
    assert not rec.has_states and rec.n_frames == len(plain)
    with pytest.raises(ValueError, match="records"):
        rec.branch(3)


def _assert_same_static(a: StaticInfo, b: StaticInfo) -> None:
    assert type(a) is type(b) is StaticInfo
    assert a.ids == b.ids and a.scenario_names == b.scenario_names and a.dt == b.dt
    for name in ("scenario", "length", "width", "bow", "rudder_max", "n_route"):
        assert np.array_equal(getattr(a, name), getattr(b, name)), name
    assert np.array_equal(a.lidar_range, b.lidar_range, equal_nan=True)
    assert np.array_equal(a.camera, b.camera, equal_nan=True)
    for ra, rb in zip(a.routes, b.routes, strict=True):
        assert np.array_equal(ra, rb)
    assert [p.wkt for p in a.land] == [p.wkt for p in b.land]
    assert a.exact_sizes and b.exact_sizes


def test_recorded_and_live_share_one_static_info(
    scenario: shiplab.Scenario, plain: shiplab.Trajectory, tmp_path: Any
) -> None:
    live = Timeline.from_source(scenario, agents=AGENTS).static
    replay = Timeline.from_source(plain).static
    records = Timeline.from_source(plain.save(tmp_path / "r.parquet"), scenario=scenario).static
    for other in (replay, records):
        _assert_same_static(live, other)
    # the numbers, from the pilot card, the thesis's pivot point and the scenario
    assert live.ids == ("a", "b") and live.labels == ("a", "b")
    np.testing.assert_array_equal(live.length, [LIFEBOAT_LENGTH_M] * 2)
    np.testing.assert_array_equal(live.width, [LIFEBOAT_WIDTH_M] * 2)
    np.testing.assert_allclose(live.bow, [LIFEBOAT_LENGTH_M / 3] * 2, rtol=1e-12)
    np.testing.assert_allclose(np.degrees(live.rudder_max), [RUDDER_MAX_DEG] * 2, rtol=1e-12)
    assert len(live.routes[0]) == 0
    np.testing.assert_array_equal(live.routes[1], [[300, 500], [900, 500]])
    np.testing.assert_array_equal(live.destination[1], [900, 500])
    assert np.all(np.isnan(live.destination[0]))
    assert list(live.land[0].exterior.coords) == [(600, 100), (800, 100), (800, 300), (600, 100)]
    np.testing.assert_array_equal(live.lidar_range, [400.0, np.nan])
    np.testing.assert_allclose(live.camera[1], [math.radians(20.0), 600.0], rtol=1e-12)
    assert np.all(np.isnan(live.camera[0])) and live.has_sensor_shapes
    assert live.dt == scenario.simulation.dt_s
    # the land geometry: distance from ship a's start (0, 0) to the triangle's corner (600, 100)
    import shapely

    d = shapely.distance(live.land_geometry, shapely.Point(0.0, 0.0))
    assert d == pytest.approx(math.hypot(600.0, 100.0), rel=1e-12)


def test_the_player_and_the_viewer_show_that_static_info(scenario: shiplab.Scenario) -> None:
    pytest.importorskip("ipywidgets")
    viewer = pytest.importorskip("shiplab.viewer")
    from shiplab.widgets import Player

    ref = Timeline.from_source(scenario, agents=AGENTS).static
    player = Player(scenario, agents=AGENTS, width_px=160, height_px=120)
    _assert_same_static(ref, player.timeline.static)
    with viewer.serve(scenario, agents=AGENTS) as v:
        _assert_same_static(ref, v.static)
        assert v.timeline.static is v.static and isinstance(v.timeline, Timeline)


def test_records_without_sizes_get_the_nominal_hull(plain: shiplab.Trajectory) -> None:
    df = plain.to_dataframe()
    st = Timeline.from_source(df).static
    assert (DEFAULT_LENGTH_M, DEFAULT_WIDTH_M) == (100.0, 16.0)
    np.testing.assert_array_equal(st.length, [100.0, 100.0])
    np.testing.assert_array_equal(st.width, [16.0, 16.0])
    np.testing.assert_allclose(st.bow, [100.0 / 3.0] * 2, rtol=1e-12)  # pivot point: L/3
    np.testing.assert_allclose(np.degrees(st.rudder_max), [RUDDER_MAX_DEG] * 2, rtol=1e-12)
    assert not st.exact_sizes and st.land == () and not st.has_sensor_shapes
    assert all(len(r) == 0 for r in st.routes)
    assert st.dt == plain.params.dt
    # size columns, where a table has them, win over the nominal hull
    sized = df.assign(length_m=np.where(df["ship"] == "a", 30.0, 40.0), width_m=7.0)
    st = Timeline.from_source(sized).static
    np.testing.assert_array_equal(st.length, [30.0, 40.0])
    np.testing.assert_array_equal(st.width, [7.0, 7.0])
    np.testing.assert_allclose(st.bow, [10.0, 40.0 / 3.0], rtol=1e-12)
    assert st.exact_sizes
    # a ship the scenario does not have keeps the nominal hull
    one = shiplab.ScenarioBuilder("sched_agent").ship("b", preset="lifeboat", position=(0, 0))
    one = one.build()
    st = Timeline.from_source(df, scenario=one).static
    np.testing.assert_array_equal(st.length, [100.0, LIFEBOAT_LENGTH_M])
    assert not st.exact_sizes


def test_records_frames_are_the_trajectorys(plain: shiplab.Trajectory) -> None:
    stack, times, steps, keys = frames_from_records(plain.to_dataframe())
    assert keys == [("sched_agent", "a"), ("sched_agent", "b")]
    np.testing.assert_array_equal(steps, np.arange(len(plain)))
    np.testing.assert_array_equal(times, plain.times)
    ref = plain.stack
    for f in (F.X, F.Y, F.U, F.V, F.R, F.STATUS, F.AUTOPILOT, F.WAYPOINT):
        np.testing.assert_array_equal(stack[:, f], ref[:, f])
    for f in (F.PSI, F.DELTA, F.RUDDER_ORDER):
        np.testing.assert_allclose(
            np.exp(1j * stack[:, f]), np.exp(1j * ref[:, f]), rtol=0, atol=ANGLE_TOL
        )
    assert np.all(np.isnan(stack[:, F.HEADING_INT]))  # records do not keep it


def test_a_thread_steps_while_another_reads(
    scenario: shiplab.Scenario, plain: shiplab.Trajectory
) -> None:
    tl = Timeline.from_source(scenario, agents=AGENTS)
    errors: list[BaseException] = []

    def grow() -> None:
        try:
            while tl.step_once():
                pass
        except BaseException as exc:  # pragma: no cover - reported below
            errors.append(exc)

    th = threading.Thread(target=grow)
    th.start()
    while th.is_alive():
        n = len(tl)
        last = tl.frame(n - 1)
        assert tl.window(0, n).shape[0] == n and np.array_equal(
            last, plain.stack[n - 1], equal_nan=True
        )
        assert tl.index_at(tl.time(n - 1)) >= n - 1
    th.join()
    assert not errors
    assert np.array_equal(tl.frames, plain.stack, equal_nan=True)
