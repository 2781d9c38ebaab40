"""Records are read exactly or refused with the column and row, never converted in silence
(issue 32)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd
import pytest

import shiplab
from shiplab.analysis.records import HEADER_BYTES, RecordsError, load_records


@pytest.fixture(scope="module")
def table() -> pd.DataFrame:
    sc = (
        shiplab.ScenarioBuilder("r")
        .ship("a", preset="lifeboat", position=(0, 0), speed_kn=5)
        .ship("b", preset="lifeboat", position=(0, 200), speed_kn=5)
        .build()
    )
    return shiplab.simulate(sc, 4).to_dataframe()


def test_a_timestamp_time_column_is_refused(tmp_path: Path, table: pd.DataFrame) -> None:
    bad = table.assign(t=pd.to_datetime(table["t"], unit="s"))  # 1 s would read as 1e9 ns
    path = tmp_path / "r.parquet"
    bad.to_parquet(path)
    with pytest.raises(RecordsError, match=r"column 't'.*got a column of timestamps"):
        load_records(path)


def test_a_step_past_int64_is_refused(tmp_path: Path, table: pd.DataFrame) -> None:
    bad = table.assign(step=table["step"].astype(np.uint64))
    bad.loc[bad.index[-1], "step"] = np.uint64(2**63 + 5)  # would turn negative as int64
    path = tmp_path / "r.parquet"
    bad.to_parquet(path)
    with pytest.raises(
        RecordsError, match=rf"column 'step', row {len(bad)}: expected a whole number below 2\*\*62"
    ):
        load_records(path)


def test_a_column_named_twice_in_a_csv_is_refused(tmp_path: Path, table: pd.DataFrame) -> None:
    path = tmp_path / "r.csv"
    text = table.to_csv(index=False)
    header, rest = text.split("\n", 1)
    path.write_text(header + ",x\n" + "\n".join(line + ",1.0" for line in rest.splitlines()) + "\n")
    with pytest.raises(RecordsError, match=r"column 'x'.*appears twice in the header"):
        load_records(path)  # pandas alone would have read it as x.1


def test_two_times_at_one_step_are_refused(tmp_path: Path, table: pd.DataFrame) -> None:
    bad = table.copy()
    row = bad.index[(bad["ship"] == "b") & (bad["step"] == 2)][0]
    bad.loc[row, "t"] = 2.5
    path = tmp_path / "r.csv"
    bad.to_csv(path, index=False)
    with pytest.raises(RecordsError, match=r"column 't'.*step 2 has two times, 2 s and 2.5 s"):
        load_records(path)


def test_a_header_of_millions_of_fields_is_refused_unread(tmp_path: Path) -> None:
    path = tmp_path / "wide.csv"
    path.write_text(",".join(["c"] * (HEADER_BYTES // 2 + 10)) + "\n")  # over a MiB, one line
    with pytest.raises(RecordsError, match=r"header line is longer than"):
        load_records(path)


def test_good_records_still_load_exactly(tmp_path: Path, table: pd.DataFrame) -> None:
    for name in ("r.csv", "r.parquet"):
        path = tmp_path / name
        shiplab.save_records(table, path)
        back = load_records(path)
        assert back["t"].tolist() == table["t"].tolist()
        assert back["step"].tolist() == table["step"].tolist()
