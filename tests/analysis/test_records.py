"""Runs and records: simulate, the DataFrame's columns, Parquet/CSV round trips, summary, events."""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
import pytest

import shiplab
from shiplab.analysis.records import load_records
from shiplab.run import simulate
from shiplab.scenario.schema import OrderSpec, Scenario, ShipSpec, SimulationSpec

REQUIRED = [
    "t",
    "ship",
    "x",
    "y",
    "heading_deg",
    "speed_kn",
    "rudder_deg",
    "rpm",
    "status",
    "dist_destination",
    "dist_closest_ship",
]


def _two_ships(max_steps: int = 400) -> Scenario:
    return Scenario(
        name="pair",
        ships=(
            ShipSpec(
                id="a",
                preset="lifeboat",
                position=(0, 0),
                speed_kn=10,
                destination=(1000, 0),
                autopilot=True,
            ),
            ShipSpec(
                id="b",
                preset="lifeboat",
                position=(0, 300),
                speed_kn=8,
                destination=(1000, 300),
                autopilot=True,
            ),
        ),
        simulation=SimulationSpec(max_steps=max_steps),
    )


def test_dataframe_has_one_row_per_ship_per_step_and_the_contract_columns():
    traj = simulate(_two_ships(), steps=50)
    df = traj.to_dataframe()
    assert len(df) == 2 * len(traj) == 2 * 51
    for col in REQUIRED:
        assert col in df.columns, col
    assert df["t"].iloc[-1] == pytest.approx(50.0)


def test_closest_ship_distance_and_bearing_match_a_hand_calculation():
    df = simulate(_two_ships(), steps=1).to_dataframe()
    first = df[df["step"] == 0].set_index("ship")
    # a at (0, 0), b at (0, 300): 300 m apart, b bears 090 from a and a bears 270 from b
    assert first.loc["a", "dist_closest_ship"] == pytest.approx(300.0)
    assert first.loc["a", "bearing_closest_ship_deg"] == pytest.approx(90.0)
    assert first.loc["b", "bearing_closest_ship_deg"] == pytest.approx(270.0)
    assert first.loc["a", "closest_ship"] == "b"
    assert first.loc["a", "dist_destination"] == pytest.approx(1000.0)


def test_run_ends_when_every_ship_has_arrived_and_summary_reports_it():
    traj = simulate(_two_ships())
    assert traj.final.done
    summary = traj.summary().set_index("ship")
    assert (summary["status"] == "arrived").all()
    # lifeboat at 10 kn (5.14 m/s) covers ~1000 m less one arrival radius (16 m) in ~190 s
    assert 150 < summary.loc["a", "time_to_complete_s"] < 260
    assert summary.loc["a", "min_dist_ship_m"] == pytest.approx(300.0, abs=30.0)
    events = traj.events
    assert set(events["event"]) == {"arrived"}
    assert len(events) == 2


@pytest.mark.parametrize("suffix", [".parquet", ".csv"])
def test_records_round_trip_without_loss(tmp_path, suffix):
    traj = simulate(_two_ships(), steps=60)
    df = traj.to_dataframe()
    path = traj.save(tmp_path / f"records{suffix}")
    back = load_records(path)
    pd.testing.assert_frame_equal(back, df, check_exact=True)


def test_collision_is_an_event_and_stops_both_ships():
    sc = Scenario(
        name="bump",
        ships=(
            ShipSpec(id="a", preset="lifeboat", position=(0, 0), heading_deg=0, speed_kn=10),
            ShipSpec(id="b", preset="lifeboat", position=(200, 0), heading_deg=180, speed_kn=10),
        ),
    )
    traj = simulate(sc, steps=100)
    assert traj.final.status.tolist() == [2, 2]
    assert traj.final.done
    ev = traj.events
    assert list(ev["event"]) == ["collided", "collided"]
    assert set(ev["with"]) == {"a", "b"}
    # they close at 2 x 5.14 m/s; bows touch when the gap between pivots is L/3 + L/3 = 10.7 m
    t_expected = (200 - 2 * 16 / 3) / (2 * 10 * 1852 / 3600)
    assert ev["t"].iloc[0] == pytest.approx(math.ceil(t_expected), abs=1.0)


def test_scheduled_orders_fire_on_time_and_on_heading_change():
    sc = Scenario(
        name="zz",
        ships=(
            ShipSpec(
                id="a",
                preset="lifeboat",
                position=(0, 0),
                speed_kn=18,
                orders=(
                    OrderSpec(at_s=5, rudder_deg=20),
                    OrderSpec(when_heading_change_deg=20, rudder_deg=-20),
                ),
            ),
        ),
    )
    df = simulate(sc, steps=60).to_dataframe()
    order = df["rudder_order_deg"].to_numpy()
    assert np.all(order[:6] == 0.0)  # states at t = 0..5 s were taken before the order fired
    assert order[6] == pytest.approx(20.0)
    flip = int(np.argmax(order < 0))
    assert flip > 6
    # the flip happens on the first state after the heading change passed +20 deg
    assert df["heading_deg"].iloc[flip - 1] >= 20.0
    assert df["heading_deg"].iloc[flip - 2] < 20.0


def test_trajectory_indexing_gives_states_and_jump_to_time():
    traj = simulate(_two_ships(), steps=30)
    assert isinstance(traj[10], shiplab.SimState)
    assert traj[10].step_index == 10
    assert traj.at_time(12.4).t == 12.0


# ------------------------------------------------------------------------------------------
# Malformed records files (issue 17, finding 6): each is refused, naming file, column and row
# ------------------------------------------------------------------------------------------


@pytest.fixture(scope="module")
def good_records() -> pd.DataFrame:
    return simulate(_two_ships(max_steps=20)).to_dataframe()


def _refused(df: pd.DataFrame, tmp_path, suffix: str, *needles: str) -> str:
    from shiplab.analysis.records import RecordsError, save_records

    path = tmp_path / f"bad{suffix}"
    if suffix == ".csv":
        df.to_csv(path, index=False)
    else:
        save_records(df, path)
    with pytest.raises(RecordsError) as info:
        load_records(path)
    text = str(info.value)
    assert text.startswith(str(path)), text
    for needle in needles:
        assert needle in text, text
    return text


@pytest.mark.parametrize("suffix", [".csv", ".parquet"])
def test_all_steps_zero_is_refused(good_records, tmp_path, suffix):
    df = good_records.copy()
    df["step"] = 0
    _refused(df, tmp_path, suffix, "column 'step'", "row 3", "appears twice (first at row 1)")


@pytest.mark.parametrize("suffix", [".csv", ".parquet"])
def test_duplicated_rows_are_refused(good_records, tmp_path, suffix):
    df = pd.concat([good_records, good_records.iloc[[5]]], ignore_index=True)
    _refused(df, tmp_path, suffix, "column 'step'", f"row {len(df)}", "first at row 6")


def test_two_ships_with_one_id_are_refused(good_records, tmp_path):
    df = good_records.copy()
    df["ship"] = "a"
    _refused(df, tmp_path, ".csv", "step 0 of ship 'a'", "row 2 (line 3)")


def test_autopilot_maybe_is_refused(good_records, tmp_path):
    df = good_records.copy().astype({"autopilot": object})
    df.loc[7, "autopilot"] = "maybe"
    _refused(df, tmp_path, ".csv", "column 'autopilot', row 8 (line 9)", "'maybe'")


@pytest.mark.parametrize("column", ["step", "ship", "x", "t"])
def test_missing_columns_are_refused(good_records, tmp_path, column):
    _refused(good_records.drop(columns=[column]), tmp_path, ".csv", f"missing column(s) '{column}'")


@pytest.mark.parametrize(
    ("column", "value", "expected"),
    [
        ("step", "three", "expected a whole number"),
        ("step", "1.5", "expected a whole number"),
        ("x", "north", "expected a number"),
        ("x", "nan", "expected a finite number"),
        ("y", "inf", "expected a finite number"),
        ("status", "sunk", "expected one of sailing"),
        ("waypoint", "", "expected a whole number"),
    ],
)
def test_wrong_types_are_refused(good_records, tmp_path, column, value, expected):
    df = good_records.copy().astype({column: object})
    df.loc[4, column] = value
    _refused(df, tmp_path, ".csv", f"column {column!r}, row 5", expected)


def test_steps_going_back_are_refused(good_records, tmp_path):
    df = good_records.copy()
    df.loc[df.index[-1], "step"] = 0  # the last row of ship b goes back to step 0
    text = _refused(df, tmp_path, ".csv", "column 'step'")
    assert "appears twice" in text or "go back" in text


def test_not_a_regular_file_and_garbage_are_refused(tmp_path):
    import os

    from shiplab.analysis.records import RecordsError

    fifo = tmp_path / "pipe.csv"
    os.mkfifo(fifo)
    with pytest.raises(RecordsError, match="not a regular file"):
        load_records(fifo)
    junk = tmp_path / "junk.parquet"
    junk.write_bytes(b"PAR1 not really")
    with pytest.raises(RecordsError, match=r"junk\.parquet: cannot read records"):
        load_records(junk)
    with pytest.raises(RecordsError, match="no such records file"):
        load_records(tmp_path / "none.csv")


def test_replay_refuses_malformed_tables_with_a_located_error(good_records):
    from shiplab.analysis.records import RecordsError
    from shiplab.replay.records import frames_from_records

    with pytest.raises(RecordsError, match="missing column"):
        frames_from_records(good_records.drop(columns=["rpm"]), "run.parquet")
    stack, _, steps, ships = frames_from_records(good_records)
    assert stack.shape[0] == len(steps) == 21 and len(ships) == 2
