"""``Trajectory.to_dataframe`` is built once; ``summary()`` reuses it (issue 17, finding 7)."""

from __future__ import annotations

import pandas as pd

import shiplab
import shiplab.run.trajectory as trajectory_module


def _traj() -> shiplab.Trajectory:
    sc = shiplab.load_scenario("scenarios/head_on.yaml")
    return shiplab.simulate(sc, steps=30)


def test_records_are_built_once_for_to_dataframe_summary_and_save(monkeypatch, tmp_path):
    calls: list[int] = []
    build = trajectory_module.records_frame

    def counting(*args: object, **kwargs: object) -> pd.DataFrame:
        calls.append(1)
        return build(*args, **kwargs)  # type: ignore[arg-type]

    monkeypatch.setattr(trajectory_module, "records_frame", counting)
    traj = _traj()
    first = traj.to_dataframe()
    traj.summary()
    second = traj.to_dataframe()
    traj.save(tmp_path / "records.csv")
    assert len(calls) == 1
    pd.testing.assert_frame_equal(first, second)


def test_a_caller_changing_its_frame_changes_nothing_else():
    traj = _traj()
    summary = traj.summary()
    df = traj.to_dataframe()
    df["x"] = 0.0
    df.loc[:, "ship"] = "changed"
    df.iloc[:10, df.columns.get_loc("t")] = -1.0
    fresh = traj.to_dataframe()
    assert (fresh["x"] != 0.0).any() and "changed" not in set(fresh["ship"])
    assert (fresh["t"] >= 0.0).all()
    assert len(fresh) == 31 * traj.params.n_ships
    pd.testing.assert_frame_equal(traj.summary(), summary)
