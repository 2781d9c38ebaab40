"""The encounter table of a run and its record columns (CPA, TCPA, COLREG situation)."""

from __future__ import annotations

import numpy as np
import pytest

import shiplab
from shiplab.analysis import (
    encounters,
)
from shiplab.training.evaluation import standard_scenarios


# --- encounter table and record columns ------------------------------------------------------
def test_encounter_table_and_records_of_the_thesis_files() -> None:
    expected = {
        "head_on": "head_on",
        "overtaking": "overtaking",
        "crossing_left": "crossing_stand_on",
        "crossing_right": "crossing_give_way",
    }
    for sc in standard_scenarios():
        traj = shiplab.simulate(sc, steps=5)
        table = encounters(traj)
        first = table[(table["step"] == 0) & (table["ship"] == "own")].iloc[0]
        assert first["encounter"] == expected[sc.name]
        rec = traj.to_dataframe()
        row = rec[(rec["step"] == 0) & (rec["ship"] == "own")].iloc[0]
        assert row["encounter_closest"] == expected[sc.name]
        assert row["cpa_closest_m"] == pytest.approx(first["cpa_m"])
        assert row["tcpa_closest_s"] == pytest.approx(first["tcpa_s"])
    # head-on by hand: 7000 m apart, closing at 2 x 12 kn; 30 m offset
    sc = standard_scenarios()[0]
    t0 = encounters(shiplab.simulate(sc, steps=1)).iloc[0]
    closing = 2 * 12 * 1852 / 3600
    assert t0["tcpa_s"] == pytest.approx(7000 / closing, rel=1e-9)
    assert t0["cpa_m"] == pytest.approx(30.0, abs=1e-6)


def test_record_columns_round_trip_csv(tmp_path) -> None:  # type: ignore[no-untyped-def]
    traj = shiplab.simulate(standard_scenarios()[3], steps=3)
    df = traj.to_dataframe()
    back = shiplab.load_records(traj.save(tmp_path / "r.csv"))
    assert back["encounter_closest"].tolist() == df["encounter_closest"].tolist()
    assert np.allclose(back["cpa_closest_m"], df["cpa_closest_m"])
