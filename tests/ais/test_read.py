"""Reading AIS: the shipped MarineCadastre hour, its gotchas, cleaning, and NMEA via pyais."""

from __future__ import annotations

import os

import numpy as np
import pandas as pd
import pytest

from shiplab import ais


@pytest.fixture(scope="module")
def hour() -> pd.DataFrame:
    return ais.read(ais.FIXTURE)


def test_the_new_york_hour(hour: pd.DataFrame) -> None:
    raw = pd.read_csv(ais.FIXTURE)
    assert len(raw) == 8689 and raw["MMSI"].nunique() == 295  # the counts
    assert list(hour.columns) == list(ais.COLUMNS)
    assert hour["mmsi"].nunique() == 295
    assert hour["time"].min() == pd.Timestamp("2020-06-30T00:00:00Z")
    assert hour["time"].max() < pd.Timestamp("2020-06-30T01:00:00Z")
    c = hour.attrs["cleaning"]
    assert c["rows_in"] == 8689
    assert c["duplicates"] == int(raw.duplicated(["MMSI", "BaseDateTime"]).sum())
    assert c["rows_out"] == 8689 - c["duplicates"] - c["outliers"] - c["position_invalid"]


def test_cog_heading_and_sizes_are_fixed(hour: pd.DataFrame) -> None:
    raw = pd.read_csv(ais.FIXTURE)
    c = hour.attrs["cleaning"]
    assert c["cog_missing"] == int(np.isclose(raw["COG"], -49.6).sum())  # "not available"
    assert c["cog_unwrapped"] == int(((raw["COG"] < 0) & ~np.isclose(raw["COG"], -49.6)).sum())
    assert c["heading_missing"] == int((raw["Heading"] == 511).sum())
    cog = hour["cog_deg"].dropna()
    assert cog.between(0.0, 360.0, inclusive="left").all()
    assert hour["heading_deg"].dropna().lt(360).all()
    # signed 12-bit: -60.6 is 409.6 - 60.6 = 349.0 deg
    row = hour[(hour["mmsi"] == 367000140) & (hour["time"] == pd.Timestamp("2020-06-30T00:00Z"))]
    assert row["cog_deg"].item() == pytest.approx(349.0)
    assert row["length_m"].item() == 94.0 and row["width_m"].item() == 21.0
    # moving ships steer the way they go: COG within 30 deg of the track between fixes
    moving = hour[(hour["sog_kn"] > 8) & hour["heading_deg"].notna()]
    diff = np.abs((moving["cog_deg"] - moving["heading_deg"] + 180) % 360 - 180)
    assert np.median(diff) < 10.0


def _csv(tmp_path: os.PathLike[str], rows: list[tuple]) -> str:
    df = pd.DataFrame(rows, columns=["BaseDateTime", "LON", "LAT", "MMSI", "SOG", "COG", "Heading"])
    path = os.path.join(tmp_path, "t.csv")
    df.to_csv(path, index=False)
    return path


def test_outliers_duplicates_and_gaps(tmp_path: os.PathLike[str]) -> None:
    # 10 kn north is 0.0463 deg of latitude per 1000 s; a jump of 0.1 deg in 60 s is 360 kn
    path = _csv(
        tmp_path,
        [
            ("2020-01-01T00:00:00", 0.0, 0.0000, 1, 10.0, 0.0, 0.0),
            ("2020-01-01T00:01:00", 0.0, 0.0028, 1, 10.0, 0.0, 0.0),
            ("2020-01-01T00:01:00", 0.0, 0.0028, 1, 10.0, 0.0, 0.0),  # duplicate
            ("2020-01-01T00:02:00", 0.0, 0.1000, 1, 10.0, 0.0, 0.0),  # jump
            ("2020-01-01T00:03:00", 0.0, 0.0083, 1, 10.0, 0.0, 511.0),
            ("2020-01-01T01:00:00", 0.0, 0.1600, 1, 10.0, 0.0, 0.0),  # after a 57 min gap
            ("2020-01-01T00:00:00", 1.0, 91.0, 2, 0.0, 0.0, 0.0),  # invalid position
        ],
    )
    df = ais.read(path)
    c = df.attrs["cleaning"]
    assert (c["duplicates"], c["outliers"], c["gaps"], c["position_invalid"]) == (1, 1, 1, 1)
    assert df["lat"].tolist() == [0.0, 0.0028, 0.0083, 0.16]
    assert df["segment"].tolist() == [0, 0, 0, 1]
    assert np.isnan(df["heading_deg"].iloc[2])


def test_nmea_through_pyais(tmp_path: os.PathLike[str]) -> None:
    pyais = pytest.importorskip("pyais")
    t = 1593475200  # 2020-06-30T00:00:00Z
    lines = []
    for k, lat in enumerate((40.60, 40.61)):
        (sentence,) = pyais.encode_dict(
            {
                "type": 1,
                "mmsi": 366999618,
                "lat": lat,
                "lon": -74.04,
                "speed": 12.3,
                "course": 10.5,
                "heading": 12,
            }
        )
        lines.append(f"\\c:{t + 60 * k}*00\\{sentence}")
    lines += pyais.encode_dict(
        {
            "type": 5,
            "mmsi": 366999618,
            "shipname": "TEST SHIP",
            "ship_type": 70,
            "to_bow": 100,
            "to_stern": 20,
            "to_port": 8,
            "to_starboard": 9,
            "draught": 7.5,
        }
    )
    path = os.path.join(tmp_path, "t.nmea")
    with open(path, "w", encoding="ascii") as f:
        f.write("\n".join(lines) + "\n")
    df = ais.read(path)
    assert len(df) == 2 and df["mmsi"].unique().tolist() == [366999618]
    assert df["time"].tolist() == [pd.Timestamp(t, unit="s", tz="UTC"),
                                   pd.Timestamp(t + 60, unit="s", tz="UTC")]  # fmt: skip
    assert df["lat"].tolist() == pytest.approx([40.60, 40.61], abs=1e-5)
    assert df["sog_kn"].tolist() == [12.3, 12.3] and df["heading_deg"].tolist() == [12.0, 12.0]
    assert df["length_m"].tolist() == [120.0, 120.0] and df["width_m"].tolist() == [17.0, 17.0]
    assert df["type"].tolist() == [70, 70] and df["name"].tolist() == ["TEST SHIP"] * 2


def test_nmea_without_receive_times_says_how_to_give_them(tmp_path: os.PathLike[str]) -> None:
    """Issue 32: a log of bare sentences once read as one row of NaN."""
    pyais = pytest.importorskip("pyais")
    lines = ["# a capture without times"]
    for lat in (40.60, 40.61):
        (sentence,) = pyais.encode_dict({"type": 1, "mmsi": 366999618, "lat": lat, "lon": -74.04})
        lines.append(sentence)
    path = os.path.join(tmp_path, "bare.nmea")
    with open(path, "w", encoding="ascii") as f:
        f.write("\n".join(lines) + "\n")
    with pytest.raises(
        ValueError, match=r"bare\.nmea:2: 2 position report\(s\) and none with a receive time"
    ):
        ais.read(path)


def test_a_file_that_is_neither_is_named(tmp_path: os.PathLike[str]) -> None:
    path = os.path.join(tmp_path, "notes.txt")
    with open(path, "w", encoding="utf-8") as f:
        f.write("hello\n")
    with pytest.raises(ValueError, match=r"notes\.txt"):
        ais.read(path)
    csv = os.path.join(tmp_path, "x.csv")
    pd.DataFrame({"a": [1]}).to_csv(csv, index=False)
    with pytest.raises(ValueError, match=r"x\.csv.*BaseDateTime"):
        ais.read(csv)
