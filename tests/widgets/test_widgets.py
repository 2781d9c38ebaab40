"""Notebook widgets without a browser: the Player's logic, its timeline, panel and map; rich
display; analysis plots and CPA (issue 6)."""

from __future__ import annotations

import io
import math
import subprocess
import sys
from pathlib import Path
from typing import ClassVar

import matplotlib
import numpy as np
import pandas as pd
import pytest
from PIL import Image

matplotlib.use("Agg")

import shiplab
from shiplab.core.layout import F
from shiplab.core.units import KNOT
from shiplab.plots import cpa, plot_cpa, plot_distances, plot_series, plot_tracks
from shiplab.replay import Timeline
from shiplab.replay.readout import ship_readout
from shiplab.widgets import Player
from shiplab.widgets.view import MapView, _nice_length

ROOT = Path(__file__).resolve().parents[2]
DT_TOL = 1e-9  # times are sums of dt = 1 s or 0.5 s: exact in binary, slack for rounding only


def _crossing(dt: float = 1.0, max_steps: int = 600) -> shiplab.Scenario:
    b = (
        shiplab.ScenarioBuilder("crossing")
        .ship(
            "a",
            preset="lifeboat",
            position=(0, 0),
            heading_deg=0,
            speed_kn=10,
            destination=(1500, 0),
            autopilot=True,
        )
        .ship(
            "b",
            preset="lifeboat",
            position=(900, 700),
            heading_deg=270,
            speed_kn=10,
            destination=(900, -800),
            autopilot=True,
        )
        .land([(300, 200), (500, 200), (500, 400), (300, 400)])
        .simulation(dt_s=dt, max_steps=max_steps)
    )
    return b.build()


@pytest.fixture(scope="module")
def scenario() -> shiplab.Scenario:
    return _crossing()


@pytest.fixture(scope="module")
def traj(scenario: shiplab.Scenario) -> shiplab.Trajectory:
    return shiplab.simulate(scenario, steps=300)


def _cell(player: Player, key: str) -> str:
    html = player.info.value
    start = html.index(f'data-key="{key}">') + len(f'data-key="{key}">')
    return html[start : html.index("</td>", start)]


def test_import_shiplab_does_not_import_ipywidgets() -> None:
    code = (
        "import sys, shiplab; print('ipywidgets' in sys.modules, 'shiplab.widgets' in sys.modules)"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.split() == ["False", "False"]


def test_slider_value_shows_that_steps_state_in_the_panel(traj: shiplab.Trajectory) -> None:
    p = Player(traj)
    p.slider.value = 137
    s = traj[137]
    assert p.index == 137 and p.t == pytest.approx(137.0, abs=DT_TOL)
    assert _cell(p, "ship") == "a"
    assert _cell(p, "t") == "137.0 s"
    assert _cell(p, "x") == f"{s.x[0]:.1f} m"
    assert _cell(p, "y") == f"{s.y[0]:.1f} m"
    # speed over ground from u, v by hand: sqrt(u^2 + v^2) / (1852 / 3600)
    assert _cell(p, "speed_kn") == f"{math.hypot(s.u[0], s.v[0]) * 3600 / 1852:.2f} kn"
    assert _cell(p, "heading_deg") == f"{math.degrees(s.psi[0]) % 360:.1f} deg"
    assert _cell(p, "rpm") == f"{s.n[0] * 60:.1f} rpm"
    # selecting ship b in the panel shows b, with the distance between the two by hand
    p.ship_select.value = 1
    assert p.selected == 1 and _cell(p, "ship") == "b"
    d = math.hypot(s.x[1] - s.x[0], s.y[1] - s.y[0])
    assert _cell(p, "dist_closest_ship_m") == f"{d:.0f} m (a)"
    assert _cell(p, "dist_destination_m") == f"{math.hypot(900 - s.x[1], -800 - s.y[1]):.0f} m"


def test_panel_distance_to_land_by_hand(scenario: shiplab.Scenario) -> None:
    s0 = shiplab.make_state(scenario)
    tl = Timeline.from_source(scenario)
    info = ship_readout(tl.static, s0.data, 0.0, 0, land=tl.static.land_geometry)
    # ship a at the origin heading north, breadth B = lifeboat width; land square starts at
    # y = 200 m and x = 300 m: the nearest land corner (300, 200) from the hull's bow-starboard
    # corner (L/3, B/2)
    length, width = tl.static.length[0], tl.static.width[0]
    expect = math.hypot(300 - length / 3, 200 - width / 2)
    assert info.dist_land_m == pytest.approx(expect, rel=1e-9)
    assert info.status == "sailing" and info.sog_kn == pytest.approx(10.0, rel=1e-12)


def test_reset_returns_to_step_zero(traj: shiplab.Trajectory) -> None:
    p = Player(traj)
    p.seek(200.0)
    p.play()
    assert p.playing
    p.reset()
    assert p.index == 0 and not p.playing and _cell(p, "t") == "0.0 s"
    assert p.canvas.index == 0 and not p.canvas.playing  # the browser map is told


def test_jump_to_time_lands_on_the_right_step() -> None:
    sc = _crossing(dt=0.5)
    traj = shiplab.simulate(sc, steps=200)
    p = Player(traj)
    p.jump.value = 37.3  # the time box: last step at or before 37.3 s with dt = 0.5 s: 74
    assert p.index == 74 and p.t == pytest.approx(37.0, abs=DT_TOL)
    assert p.seek(50.0) == 100
    assert p.seek(1e6) == len(traj) - 1  # past the end: the last step
    assert p.seek(-5.0) == 0


def test_speed_sets_steps_per_tick() -> None:
    # a tick is 40 ms of the browser's playback: steps per tick = speed x 0.04 s / dt, rounded
    # up (at least one step: the browser itself interpolates between steps)
    players: dict[float, Player] = {}
    for dt, speed, interval_ms, steps in [
        (1.0, 1.0, 40, 1),  # 0.04 steps
        (1.0, 10.0, 40, 1),
        (1.0, 100.0, 40, 4),  # 100 x 0.04 s / 1 s
        (1.0, 1000.0, 40, 40),
        (0.5, 100.0, 40, 8),
        (0.5, 2.0, 40, 1),
    ]:
        if dt not in players:
            players[dt] = Player(
                shiplab.simulate(_crossing(dt=dt), steps=400), width_px=160, height_px=120
            )
        p = players[dt]
        p.set_speed(speed)
        assert (p.interval_ms, p.steps_per_tick) == (interval_ms, steps), (dt, speed)
        assert p.canvas.speed == speed  # the browser plays at that speed
        p.seek_step(3)
        p.play()
        assert p.tick() == 3 + steps
    p.set_speed(10.0)
    p.toggle_10_100.value = True
    assert p.speed == 100.0 and p.steps_per_tick == 8
    p.toggle_10_100.value = False
    assert p.speed == 10.0 and (p.interval_ms, p.steps_per_tick) == (40, 1)  # 10 x 0.04 s / 0.5 s
    p.set_speed(math.inf)  # as fast as possible, replay: 1 % of the run per tick (4 s a run)
    assert p.interval_ms == 40 and p.steps_per_tick == math.ceil(p.timeline.n_frames / 100)
    assert p.canvas.speed == -1.0 and p.canvas.max_rate == p.timeline.n_frames / 4.0
    with pytest.raises(ValueError, match="speed must be one of"):
        p.set_speed(3.0)


def test_play_stops_at_the_end(traj: shiplab.Trajectory) -> None:
    p = Player(traj)
    p.set_speed(1000.0)
    p.seek_step(len(traj) - 20)
    p.play()
    p.tick()
    assert p.index == len(traj) - 1 and not p.playing


def test_branch_re_steps_bit_identically(traj: shiplab.Trajectory) -> None:
    p = Player(traj)
    p.seek(120.0)
    p.branch()
    assert p.timeline.live and p.timeline.n_frames == 121
    p.seek_step(260)
    # the same as the original run (autopilots, no agent) ...
    assert np.array_equal(p.timeline.frames[:261], traj.stack[:261], equal_nan=True)
    # ... and as a fresh run from the state at that step
    s = traj[120]
    for k in range(121, 261):
        s = shiplab.step(s, None)
        assert np.array_equal(p.timeline.state(k).data, s.data, equal_nan=True)
        assert p.timeline.state(k).t == s.t


def test_branch_with_another_agent_matches_a_fresh_run(traj: shiplab.Trajectory) -> None:
    def hard_starboard(state: shiplab.SimState) -> shiplab.Controls:
        return shiplab.Controls.from_degrees(rudder_deg=[35.0, np.nan])

    p = Player(traj)
    p.seek_step(50)
    p.branch(agent=hard_starboard)
    p.seek_step(120)
    s = traj[50]
    for _ in range(70):
        s = shiplab.step(s, hard_starboard(s))
    assert np.array_equal(p.timeline.frames[120], s.data, equal_nan=True)
    assert not np.array_equal(p.timeline.frames[120], traj.stack[120], equal_nan=True)
    assert "rudder +35.0 deg" in _cell(p, "action") or p.index == p.timeline.n_frames - 1


def test_branch_keeps_scheduled_orders_in_step() -> None:
    sc = shiplab.load_scenario(ROOT / "scenarios" / "zigzag.yaml")
    traj = shiplab.simulate(sc, steps=400)
    p = Player(traj)
    p.seek_step(150)
    p.branch()
    p.seek_step(400)
    assert np.array_equal(p.timeline.frames[:401], traj.stack[:401], equal_nan=True)


def test_live_scenario_records_the_same_states_as_simulate(scenario: shiplab.Scenario) -> None:
    p = Player(scenario)
    assert p.timeline.live and p.slider.max == scenario.simulation.max_steps
    p.set_speed(100.0)
    p.play()
    for _ in range(25):  # 4 steps per 40 ms tick at 100x
        p.tick()
    assert p.index == 100
    ref = shiplab.simulate(scenario, steps=100)
    assert np.array_equal(p.timeline.frames, ref.stack, equal_nan=True)
    p.step_back()
    assert p.index == 99 and p.timeline.n_frames == 101  # stepping back replays the record


def test_manual_orders_go_through_controls(traj: shiplab.Trajectory) -> None:
    p = Player(traj)
    p.seek_step(40)
    p.select("b")
    p.order(rudder_deg=20.0, engine=-0.5)  # a replay: branches first
    assert p.timeline.live and p.timeline.n_frames == 41
    p.step_forward()
    s1 = p.timeline.state(41)
    expect = shiplab.step(
        traj[40], shiplab.Controls.from_degrees(rudder_deg=[np.nan, 20.0], engine=[np.nan, -0.5])
    )
    assert np.array_equal(s1.data, expect.data, equal_nan=True)
    assert s1.data[F.RUDDER_ORDER, 1] == pytest.approx(math.radians(20.0), rel=1e-15)
    assert not s1.autopilot[1] and s1.autopilot[0]
    # the rudder buttons of the panel do the same for the selected ship
    p.seek_step(30)  # back in the live history: a button press branches there
    next(b for b in _buttons(p) if b.description == "Stbd 35").click()
    p.step_forward()
    assert p.timeline.n_frames == 32
    assert p.timeline.frame(31)[F.RUDDER_ORDER, 1] == pytest.approx(math.radians(35.0), rel=1e-15)


def _buttons(p: Player) -> list:
    import ipywidgets as w

    out, todo = [], [p.widget]
    while todo:
        x = todo.pop()
        if isinstance(x, w.Button):
            out.append(x)
        todo.extend(getattr(x, "children", ()))
    return out


def test_buttons_step_reset_and_branch(traj: shiplab.Trajectory) -> None:
    p = Player(traj)
    by = {b.description: b for b in _buttons(p)}
    by["step ▶"].click()
    by["step ▶"].click()
    by["◀ step"].click()
    assert p.index == 1
    p.seek_step(90)
    by["reset"].click()
    assert p.index == 0
    p.seek_step(10)
    by["branch"].click()
    assert p.timeline.live and p.timeline.n_frames == 11


def test_replay_from_records_file(
    traj: shiplab.Trajectory, scenario: shiplab.Scenario, tmp_path
) -> None:
    for suffix in (".parquet", ".csv"):
        path = traj.save(tmp_path / f"rec{suffix}")
        p = Player(path, scenario=scenario)
        assert p.timeline.n_frames == len(traj) and not p.timeline.has_states
        p.seek(77.0)
        s = traj[77]
        assert _cell(p, "x") == f"{s.x[0]:.1f} m"
        assert np.allclose(p.timeline.frame(77)[F.PSI], s.psi, rtol=1e-12, atol=1e-12)
        assert np.array_equal(p.timeline.static.length, traj.params.table[0])
        with pytest.raises(ValueError, match="records"):
            p.branch()
    nominal = Player(tmp_path / "rec.parquet")  # no scenario: nominal hull sizes
    assert not nominal.timeline.static.exact_sizes


def test_frames_change_and_render_deterministically(traj: shiplab.Trajectory) -> None:
    p = Player(traj, width_px=320, height_px=240)
    p.seek_step(0)
    a = np.asarray(Image.open(io.BytesIO(p.snapshot_png())))
    p.seek_step(200)
    b = np.asarray(Image.open(io.BytesIO(p.snapshot_png())))
    assert a.shape == (240, 320, 3)
    assert np.count_nonzero(np.any(a != b, axis=-1)) > 50  # the ships moved on the map
    p.seek_step(0)
    assert np.array_equal(np.asarray(Image.open(io.BytesIO(p.snapshot_png()))), a)


def test_map_zoom_pan_and_scale_bar(traj: shiplab.Trajectory) -> None:
    tl = Timeline.from_source(traj)
    v = MapView(tl.static, 400, 300)
    v.fit(tl.frames)
    span = v.span
    v.zoom(2.0)
    assert v.span == pytest.approx(span / 2.0, rel=1e-12)
    c = v.center.copy()
    v.pan(0.1, -0.2)
    assert np.allclose(v.center, c + np.array([0.1, -0.2]) * v.span, rtol=0, atol=1e-9)
    # scale bar: a round 1/2/5 x 10^k length of at most a fifth of the view
    assert [_nice_length(s) for s in (1234.0, 999.0, 60.0, 26000.0)] == [200.0, 100.0, 10.0, 5000.0]
    v.follow(float(v.center[0]) + 10 * v.span, 0.0)
    assert v.center[0] == pytest.approx(c[0] + 0.1 * v.span + 10 * v.span)


def test_world_polygons_are_drawn_as_land(scenario: shiplab.Scenario) -> None:
    import dataclasses

    import shapely

    tri = [[1000.0, 1000.0], [1100.0, 1000.0], [1100.0, 1100.0]]

    class World:  # the shape of shiplab.world.World: shapely polygons
        polygons: ClassVar[list[object]] = [shapely.Polygon(tri)]

    class Environment:  # a batch's environment: one world per scenario
        worlds: ClassVar[tuple[object, ...]] = (World(),)

    state = shiplab.make_state(scenario)
    for world in (World(), Environment()):
        params = dataclasses.replace(state.params, world=world)
        s = shiplab.SimState(data=state.data, params=params)
        tl = Timeline.from_source(shiplab.Trajectory(states=(s,), scenarios=(scenario,)))
        assert len(tl.static.land) == 1
        assert np.array_equal(tl.static.land[0].exterior.coords, np.array([*tri, tri[0]]))
    # no world land: the scenario's obstacles (a closed ring of the four corners)
    params = dataclasses.replace(state.params, world=None)
    s = shiplab.SimState(data=state.data, params=params)
    tl = Timeline.from_source(shiplab.Trajectory(states=(s,), scenarios=(scenario,)))
    square = [(300, 200), (500, 200), (500, 400), (300, 400), (300, 200)]
    assert len(tl.static.land) == 1
    assert np.array_equal(tl.static.land[0].exterior.coords, square)


def test_sensor_shapes_lidar_circle_and_camera_cone(scenario: shiplab.Scenario) -> None:
    import dataclasses
    from types import SimpleNamespace as NS

    off = NS(enabled=False)
    sensors = (
        NS(lidar=NS(enabled=True, range_m=500.0), camera=off),
        NS(lidar=off, camera=NS(enabled=True, half_angle_deg=30.0, range_m=800.0)),
    )
    state = shiplab.make_state(scenario)
    params = dataclasses.replace(state.params, world=NS(sensors=sensors))
    s = shiplab.SimState(data=state.data, params=params)
    tl = Timeline.from_source(shiplab.Trajectory(states=(s,), scenarios=(scenario,)))
    v = MapView(tl.static, 320, 240)
    v.fit(tl.frames)
    circle, cone = v.sensor_shapes(s.data)
    # lidar: every outline point 500 m from ship a at the origin
    assert np.allclose(np.hypot(circle[:, 0] - s.x[0], circle[:, 1] - s.y[0]), 500.0, rtol=1e-12)
    # camera of ship b (heading 270 deg = west): apex at the ship, arc from 240 to 300 deg
    assert np.allclose(cone[0], [s.x[1], s.y[1]], rtol=0, atol=1e-9)
    ends = cone[[1, -1]] - cone[0]
    bearings = np.degrees(np.arctan2(ends[:, 1], ends[:, 0])) % 360
    assert np.allclose(bearings, [240.0, 300.0], rtol=0, atol=1e-9)
    assert np.allclose(np.hypot(ends[:, 0], ends[:, 1]), 800.0, rtol=1e-12)
    v.draw(s.data, s.data[None], 0.0, 0)
    on = v.rgba().copy()
    v.show_sensors = False
    v.draw(s.data, s.data[None], 0.0, 0)
    assert np.count_nonzero(np.any(on != v.rgba(), axis=-1)) > 100


def test_rich_display_of_state_and_trajectory(traj: shiplab.Trajectory) -> None:
    assert traj[0]._repr_html_().startswith("<svg")
    svg = traj._repr_html_()
    assert svg.startswith("<svg") and svg.count("<polyline") == 2 and svg.count("<polygon") == 3


def test_cpa_by_hand() -> None:
    # a: origin, north at 5 m/s; b: 1000 m north, 100 m east, heading south at 5 m/s
    # p = (1000, 100), w = (-10, 0): TCPA = 1000/10 = 100 s, DCPA = 100 m
    # one step later (t = 10 s): p = (900, 100): TCPA 90 s, DCPA 100 m
    df = pd.DataFrame(
        {
            "t": [0.0, 0.0, 10.0, 10.0],
            "scenario": "s",
            "ship": ["a", "b", "a", "b"],
            "x": [0.0, 1000.0, 50.0, 950.0],
            "y": [0.0, 100.0, 0.0, 100.0],
            "heading_deg": [0.0, 180.0, 0.0, 180.0],
            "u": 5.0,
            "v": 0.0,
        }
    )
    r = cpa(df, "a", "b")
    assert np.allclose(r["tcpa_s"], [100.0, 90.0], rtol=1e-12)
    assert np.allclose(r["dcpa_m"], [100.0, 100.0], rtol=1e-12)
    assert np.allclose(r["distance_m"], [math.hypot(1000, 100), math.hypot(900, 100)], rtol=1e-12)
    # sway counts: a drifting to starboard at 1 m/s while heading north moves east
    df2 = df.assign(u=[0.0, 0.0, 0.0, 0.0], v=[1.0, 0.0, 1.0, 0.0])
    r2 = cpa(df2, "a", "b")  # w = (0, -1), p = (1000, 100): TCPA = 100 s, DCPA = 1000 m
    assert np.allclose(r2[["tcpa_s", "dcpa_m"]].iloc[0], [100.0, 1000.0], rtol=1e-12)


def test_cpa_of_a_run_matches_the_recorded_closest_approach(traj: shiplab.Trajectory) -> None:
    r = cpa(traj, "a", "b")
    df = traj.to_dataframe()
    dmin = df.loc[df["ship"] == "a", "dist_closest_ship"].to_numpy()
    assert np.allclose(r["distance_m"], dmin, rtol=1e-12)
    k = int(np.argmin(dmin))
    # near the closest approach, DCPA predicts the distance, TCPA is about zero (< one step)
    assert abs(r["tcpa_s"].iloc[k]) <= traj.params.dt
    assert r["dcpa_m"].iloc[k] == pytest.approx(dmin[k], abs=1.0)


def test_analysis_plots_take_and_return_ax(traj: shiplab.Trajectory) -> None:
    import matplotlib.pyplot as plt

    fig, axs = plt.subplots(2, 3)
    df = traj.to_dataframe()
    assert plot_tracks(traj, axs[0, 0], mark_every_s=100.0) is axs[0, 0]
    n_marks = math.floor(traj.times[-1] / 100.0) + 1  # at 0, 100, 200 ... s, for each ship
    assert len(axs[0, 0].texts) == 2 * n_marks
    assert plot_distances(df, axs[0, 1]) is axs[0, 1]
    assert len(axs[0, 1].get_lines()) == 4
    for ax, q in zip(axs[1], ("heading", "rudder", "rpm"), strict=True):
        assert plot_series(df, q, ax) is ax
        line = ax.get_lines()[0]
        col = {"heading": "heading_deg", "rudder": "rudder_deg", "rpm": "rpm"}[q]
        assert np.array_equal(line.get_ydata(), df.loc[df["ship"] == "a", col].to_numpy())
    assert plot_cpa(traj, "a", "b", axs[0, 2]) is axs[0, 2]
    assert "closest" in axs[0, 2].get_title()
    plt.close(fig)
    assert KNOT == pytest.approx(1852 / 3600, rel=1e-15)


# --- live mode with the scenario's agents (the ships' ``agent:`` fields) ---------------------


AGENT_STEPS = 80


@pytest.fixture(scope="module")
def colreg_traj(head_on) -> shiplab.Trajectory:
    return shiplab.simulate(head_on(), steps=AGENT_STEPS)


def test_live_player_steps_the_scenarios_agents_as_simulate(
    colreg_traj: shiplab.Trajectory, head_on
) -> None:
    p = Player(head_on())
    p.seek_step(AGENT_STEPS)
    assert p.index == AGENT_STEPS
    assert np.array_equal(p.timeline.frames, colreg_traj.stack, equal_nan=True)
    # the agent mattered: without it the boats collide before step 40
    plain = shiplab.simulate(head_on(None), steps=AGENT_STEPS)
    assert len(plain) < 40 and plain.final.status.tolist() == [2, 2]
    assert not np.any(colreg_traj.stack[:, F.STATUS] == 2.0)
    # the agent's orders are the recorded actions (autopilots alone record none)
    assert any(p.timeline.action(k) is not None for k in range(AGENT_STEPS))


def test_branch_with_the_same_agents_re_steps_bit_identically(
    colreg_traj: shiplab.Trajectory,
) -> None:
    p = Player(colreg_traj)
    p.seek_step(25)  # mid-avoidance: the agent's memory is replayed over steps 0..24
    p.branch()
    p.seek_step(AGENT_STEPS)
    assert np.array_equal(p.timeline.frames, colreg_traj.stack, equal_nan=True)


def test_branch_with_another_agent_replaces_the_selected_ships_agent_only(
    colreg_traj: shiplab.Trajectory, head_on
) -> None:
    # from step 0, selected ship b gets colreg: ship a keeps its own (colreg) agent
    p = Player(colreg_traj)
    p.select("b")
    p.seek_step(0)
    p.branch(agent="colreg")
    assert p.timeline.overrides == {1: "colreg"}
    p.seek_step(60)
    both = shiplab.simulate(head_on("colreg", "colreg"), steps=60)
    assert np.array_equal(p.timeline.frames, both.stack, equal_nan=True)
    # ship a switched to keep_course at step 20: the history is kept, b still has no agent
    q = Player(colreg_traj)
    q.seek_step(20)
    q.branch(agent="keep_course")
    assert q.timeline.overrides == {0: "keep_course"}
    q.seek_step(60)
    assert np.array_equal(q.timeline.frames[:21], colreg_traj.stack[:21], equal_nan=True)
    assert not np.array_equal(q.timeline.frames[60], colreg_traj.stack[60], equal_nan=True)


def test_player_sensor_shapes_from_the_scenarios_sensor_settings(head_on) -> None:
    p = Player(head_on(), width_px=320, height_px=240)
    st = p.timeline.static
    assert st.lidar_range is not None and st.camera is not None
    assert st.lidar_range[0] == 500.0 and math.isnan(st.lidar_range[1])
    assert np.allclose(st.camera[0], [math.radians(30.0), 800.0], rtol=0, atol=1e-12)
    assert np.all(np.isnan(st.camera[1]))
    circle, cone = p.view.sensor_shapes(p.timeline.frame(0))
    # ship a at the origin heading north: lidar circle of 500 m; camera cone apex (0, 0), arc
    # ends at bearings -30 and +30 deg, 800 m out: (800 cos 30, -+800 sin 30) = (692.82, -+400)
    assert np.allclose(np.hypot(circle[:, 0], circle[:, 1]), 500.0, rtol=1e-12)
    assert np.allclose(cone[0], [0.0, 0.0], rtol=0, atol=1e-9)
    assert np.allclose(cone[[1, -1]], [[692.8203230, -400.0], [692.8203230, 400.0]], atol=1e-6)
    on = p.snapshot_png()
    p.sensors_box.value = False
    assert not p.view.show_sensors and not p.canvas.sensors and p.snapshot_png() != on
