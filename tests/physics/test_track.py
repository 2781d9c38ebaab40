"""Ships of model ``track``: recorded fixes interpolated in the compiled step, contacts, YAML."""

from __future__ import annotations

import math
import pickle
import re
from pathlib import Path

import numpy as np
import pytest
import yaml

import shiplab
from shiplab.core.layout import F, ShipStatus
from shiplab.core.state import ShipParams
from shiplab.scenario.errors import ScenarioError

EXACT_M = 1e-6  # the brief's tolerance on a track ship's position [m]

# hand-made fixes: t [s], x north [m], y east [m] (uneven times, turns, a stop)
T = [0.0, 37.0, 90.0, 150.0, 200.0]
X = [0.0, 370.0, 370.0, 100.0, 100.0]
Y = [0.0, 0.0, 530.0, 530.0, 530.0]


def _yaml(tmp_path: Path, ships: list[dict], land: list | None = None) -> dict:
    data: dict = {"scenarios": {"t": {"ships": ships}}}
    if land is not None:
        data["land"] = land
    path = tmp_path / "scenario.yaml"
    path.write_text(yaml.safe_dump(data))
    return shiplab.load_scenarios(path)


def _track_ship(ident: str = "a", **kw: object) -> dict:
    ship = {"id": ident, "model": "track", "length_m": 20.0, "width_m": 6.0}
    ship.update(kw)
    return ship


def _by_hand(t: float) -> tuple[float, float]:
    """Linear interpolation between the fixes around ``t``, written out."""
    for k in range(len(T) - 1):
        if T[k] <= t <= T[k + 1]:
            w = (t - T[k]) / (T[k + 1] - T[k])
            return X[k] + w * (X[k + 1] - X[k]), Y[k] + w * (Y[k + 1] - Y[k])
    raise AssertionError(t)


def test_a_track_ship_is_at_its_interpolated_fix(tmp_path: Path) -> None:
    fixes = [[t, x, y] for t, x, y in zip(T, X, Y, strict=True)]
    sc = _yaml(tmp_path, [_track_ship(track={"fixes": fixes})])["t"]
    s = shiplab.make_state(sc)
    assert (s.x[0], s.y[0]) == (0.0, 0.0) and sc.ships[0].position == (0.0, 0.0)
    for dt in (3.7, 8.55, 24.75, 0.5, 31.0, 12.3, 60.0, 0.01, 7.19):  # arbitrary times
        s = shiplab.step(s, None, dt)
        x, y = _by_hand(s.t)
        assert abs(s.x[0] - x) < EXACT_M and abs(s.y[0] - y) < EXACT_M, s.t
    assert s.status[0] == ShipStatus.SAILING


def test_heading_and_speed_of_a_turning_track(tmp_path: Path) -> None:
    # north at 10 m/s for 60 s, then east at 10 m/s: heading along the track, no sway
    fixes = [[0.0, 0.0, 0.0], [60.0, 600.0, 0.0], [120.0, 600.0, 600.0]]
    s = shiplab.make_state(_yaml(tmp_path, [_track_ship(track={"fixes": fixes})])["t"])
    s = shiplab.step(s, None, 30.0)
    assert math.degrees(s.psi[0]) == pytest.approx(0.0, abs=1e-9)
    assert (s.u[0], s.v[0], s.r[0]) == pytest.approx((10.0, 0.0, 0.0), abs=1e-9)
    s = shiplab.step(s, None, 60.0)  # t = 90 s: on the eastward leg
    assert math.degrees(s.psi[0]) == pytest.approx(90.0, abs=1e-9)
    assert (s.u[0], s.v[0], s.r[0]) == pytest.approx((10.0, 0.0, 0.0), abs=1e-9)
    # with headings given (0, 45, 90 deg) the heading turns steadily: at t = 30 s it is 22.5 deg,
    # the ship still makes 10 m/s north, so u = 10 cos 22.5 deg, v = -10 sin 22.5 deg, and
    # r = 45 deg per 60 s
    given = [[0.0, 0.0, 0.0, 0.0], [60.0, 600.0, 0.0, 45.0], [120.0, 600.0, 600.0, 90.0]]
    s = shiplab.make_state(_yaml(tmp_path, [_track_ship(track={"fixes": given})])["t"])
    s = shiplab.step(s, None, 30.0)
    a = math.radians(22.5)
    assert s.psi[0] == pytest.approx(a, abs=1e-12)
    assert (s.u[0], s.v[0]) == pytest.approx((10.0 * math.cos(a), -10.0 * math.sin(a)), abs=1e-9)
    assert s.r[0] == pytest.approx(math.radians(45.0) / 60.0, rel=1e-12)
    # headings 350 -> 10 deg turn the short way, through north
    wrap = [[0.0, 0.0, 0.0, 350.0], [100.0, 100.0, 0.0, 10.0]]
    s = shiplab.make_state(_yaml(tmp_path, [_track_ship(track={"fixes": wrap})])["t"])
    s = shiplab.step(s, None, 50.0)
    assert math.cos(s.psi[0]) == pytest.approx(1.0, abs=1e-12)


def test_before_and_after_its_record(tmp_path: Path) -> None:
    fixes = [[-30.0, 0.0, 0.0], [50.0, 800.0, 0.0]]  # bracketing t = 0: 10 m/s north
    late = [[20.0, 0.0, 500.0], [40.0, 100.0, 500.0]]  # starts at 20 s
    sc = _yaml(tmp_path, [_track_ship(track={"fixes": fixes}),
                          _track_ship("b", track={"fixes": late})])["t"]  # fmt: skip
    assert sc.ships[0].position == pytest.approx((300.0, 0.0)) and sc.ships[0].speed_kn > 19
    s = shiplab.step(shiplab.make_state(sc), None, 10.0)
    assert (s.x[1], s.y[1], s.u[1]) == (0.0, 500.0, 0.0)  # waits at its first fix
    s = shiplab.step(s, None, 20.0)  # t = 30
    assert s.x[1] == pytest.approx(50.0) and s.u[1] == pytest.approx(5.0)
    s = shiplab.step(s, None, 25.0)  # t = 55: both records are over
    assert s.status.tolist() == [ShipStatus.ARRIVED, ShipStatus.ARRIVED]
    assert (s.x[0], s.x[1], s.u[0]) == (800.0, 100.0, 0.0)


def test_a_track_ship_collides_with_a_simulated_ship_not_with_land(tmp_path: Path) -> None:
    across = [[0.0, 0.0, -500.0], [100.0, 0.0, 500.0]]  # east at 10 m/s through the origin
    sc = _yaml(
        tmp_path,
        [
            _track_ship("rec", track={"fixes": across}),
            {"id": "sim", "preset": "lifeboat", "position": [0.0, 0.0]},  # lies in its way
            _track_ship("over_land", track={"fixes": [[0.0, 3000.0, -500.0], [100.0, 3000, 500]]}),
        ],
        land=[[[2900.0, -50.0], [3100.0, -50.0], [3100.0, 50.0], [2900.0, 50.0]]],
    )["t"]
    traj = shiplab.simulate(sc, steps=100)
    p = traj.params
    rec, sim = p.index_of("rec"), p.index_of("sim")
    assert traj.final.status[rec] == traj.final.status[sim] == ShipStatus.COLLIDED
    # by hand: the track ship's bow is half its length (10 m) ahead of its position, the
    # lifeboat (heading north) is 5.34 m wide: they touch when y = -10 - 2.67 m, at
    # t = (500 - 12.67) / 10 = 48.733 s, and the collided ships are put back to that moment
    touch_y, touch_t = -10.0 - 5.34 / 2, (500.0 - 10.0 - 5.34 / 2) / 10.0
    first = int(np.argmax(traj.stack[:, F.STATUS, rec] == ShipStatus.COLLIDED))
    assert first == math.ceil(touch_t)
    assert traj.final.y[rec] == pytest.approx(touch_y, abs=0.01)
    assert traj.final.status[p.index_of("over_land")] == ShipStatus.ARRIVED  # crossed the island


def test_two_tracks_pass_through_each_other(tmp_path: Path) -> None:
    a = [[0.0, 0.0, -500.0], [100.0, 0.0, 500.0]]
    b = [[0.0, 0.0, 500.0], [100.0, 0.0, -500.0]]
    sc = _yaml(
        tmp_path, [_track_ship("a", track={"fixes": a}), _track_ship("b", track={"fixes": b})]
    )
    traj = shiplab.simulate(sc["t"], steps=100)
    assert traj.final.status.tolist() == [ShipStatus.ARRIVED, ShipStatus.ARRIVED]
    assert traj.final.y.tolist() == [500.0, -500.0]


def test_a_track_file_relative_to_the_scenario_and_its_ship_rows(tmp_path: Path) -> None:
    (tmp_path / "fixes.csv").write_text(
        "ship,t,x,y\nb,0,0,0\nb,10,0,100\na,-5,0,0\na,5,100,0\na,15,100,100\n"
    )
    sc = _yaml(tmp_path, [_track_ship(track={"file": "fixes.csv"}),
                          _track_ship("other", track={"file": "fixes.csv", "ship": "b"})])["t"]  # fmt: skip
    assert sc.ships[0].track.file == str(tmp_path / "fixes.csv")
    assert sc.ships[0].position == (50.0, 0.0) and sc.ships[0].heading_deg == 0.0
    assert sc.ships[1].heading_deg == pytest.approx(90.0)
    s = shiplab.step(shiplab.make_state(sc), None, 7.5)
    assert (s.x.tolist(), s.y.tolist()) == ([100.0, 0.0], [25.0, 75.0])
    # a dumped scenario loads again to the same start
    path = shiplab.dump_scenario(sc, tmp_path / "again.yaml")
    again = shiplab.load_scenario(path)
    assert again.ships[0].position == sc.ships[0].position


def _problem(tmp_path: Path, ship: dict) -> str:
    with pytest.raises(ScenarioError) as exc:
        _yaml(tmp_path, [ship])
    return str(exc.value)


@pytest.mark.parametrize(
    ("ship", "expected"),
    [
        (
            {"track": {"fixes": [[0, 0, 0], [0, 1, 1]]}},
            r"field 'track.fixes'.*fix 2: t = 0 s is not after",
        ),
        ({"track": {"fixes": [[0, 0, 0], [5, 1]]}}, r"field 'track.fixes'.*\[t, x, y\]"),
        ({"track": {"fixes": [[-9, 0, 0], [-1, 1, 1]]}}, r"ends at t = -1 s, before"),
        ({"track": {"file": "none.csv"}}, r"field 'track.file'.*track file .*none.csv.* not found"),
        ({"track": {"file": "bad.csv"}}, r"cannot read track file.*missing: y"),
        ({"track": {"file": "text.csv"}}, r"column x holds values that are not numbers"),
        ({"track": {"file": "good.csv", "fixes": [[0, 0, 0], [9, 9, 9]]}}, r"a file .* or inline"),
        ({"track": {"fixes": [[0, 0, 0], [9, 9, 9]]}, "agent": "colreg"}, r"'agent'.*takes no"),
        ({"track": {"fixes": [[0, 0, 0], [9, 9, 9]]}, "position": [5, 5]}, r"'position'.*t = 0"),
        ({"track": {"fixes": [[0, 0, 0], [9, 9, 9]]}, "script": "x"}, r"'script'"),
        (
            {"model": "thesis", "preset": "lifeboat", "track": {"fixes": [[0, 0, 0], [9, 9, 9]]}},
            r"'track'.*model: track ships, not 'thesis'",
        ),
        ({"position": [0, 0]}, r"'track'.*needs its track"),
    ],
)
def test_bad_tracks_are_located_errors(tmp_path: Path, ship: dict, expected: str) -> None:
    (tmp_path / "bad.csv").write_text("t,x\n0,0\n")
    (tmp_path / "text.csv").write_text("t,x,y\n0,zero,0\n")
    (tmp_path / "good.csv").write_text("t,x,y\n0,0,0\n9,9,9\n")
    message = _problem(tmp_path, _track_ship(**ship))
    assert "scenario 't', ship 'a'" in message
    assert re.search(expected, message) and "problems" not in message, message


def test_a_track_file_is_bounded(tmp_path: Path) -> None:
    rows = "".join(f"{k},{k},0\n" for k in range(2000))
    (tmp_path / "big.csv").write_text("t,x,y\n" + rows)
    data = {"scenarios": {"t": [_track_ship(track={"file": str(tmp_path / "big.csv")})]}}
    with pytest.raises(ScenarioError, match=r"track file.*(larger than|bytes)"):
        shiplab.load_scenarios(data, limits={"file_bytes": 1000})


def test_track_runs_are_deterministic_and_params_round_trip(tmp_path: Path) -> None:
    fixes = [[t, x, y] for t, x, y in zip(T, X, Y, strict=True)]
    sc = _yaml(tmp_path, [_track_ship(track={"fixes": fixes}),
                          {"id": "b", "preset": "lifeboat", "position": [900, 900]}])["t"]  # fmt: skip
    a = shiplab.simulate(sc, steps=120)
    b = shiplab.simulate(sc, steps=120)
    assert np.array_equal(a.stack, b.stack, equal_nan=True)
    p = pickle.loads(pickle.dumps(a.params))
    assert np.array_equal(p.track, a.params.track) and not p.track.flags.writeable
    s = shiplab.step(shiplab.SimState(data=a.states[40].data, t=40.0, step_index=40, params=p))
    assert np.array_equal(s.data, a.states[41].data, equal_nan=True)
    bare = ShipParams(ids=p.ids, scenario_names=p.scenario_names, table=p.table, route=p.route,
                      models=p.models)  # fmt: skip
    with pytest.raises(ValueError, match=r"'a' sails a recorded track.*ShipParams\.track"):
        shiplab.step(shiplab.SimState(data=a.states[0].data, t=0.0, step_index=0, params=bare))
