"""The params table: grid, accepted inputs, the rows' seeds."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from shiplab.sweep import grid
from shiplab.sweep.table import as_table, row_seeds


def test_grid_is_the_cartesian_product_first_axis_slowest() -> None:
    g = grid(speed_kn=[5, 10], rudder_deg=np.array([-35, 0, 35]), depth_m=20.0)
    assert list(g.columns) == ["speed_kn", "rudder_deg", "depth_m"]
    assert len(g) == 6
    assert g["speed_kn"].tolist() == [5, 5, 5, 10, 10, 10]
    assert g["rudder_deg"].tolist() == [-35, 0, 35, -35, 0, 35]
    assert (g["depth_m"] == 20.0).all()


def test_grid_with_an_empty_axis_has_no_rows() -> None:
    g = grid(a=[], b=[1, 2])
    assert len(g) == 0 and list(g.columns) == ["a", "b"]


@pytest.mark.parametrize("name", ["error", "elapsed_s"])
def test_reserved_column_names_are_refused(name: str) -> None:
    with pytest.raises(ValueError, match=name):
        grid(**{name: [1]})
    with pytest.raises(ValueError, match=name):
        as_table([{name: 1}])


def test_lists_of_mappings_and_dataframes_are_accepted() -> None:
    t = as_table([{"a": 1, "b": "x"}, {"a": 2}])
    assert t["a"].tolist() == [1, 2] and t["b"].isna().tolist() == [False, True]
    df = pd.DataFrame({"a": [3, 4]}, index=[10, 20])
    assert as_table(df) is df


@pytest.mark.parametrize("bad", [42, "abc", [1, 2], {"a": [1]}])
def test_other_params_are_a_type_error(bad: object) -> None:
    with pytest.raises(TypeError, match="params"):
        as_table(bad)


def test_seeds_are_spawned_per_row_from_the_root_seed() -> None:
    t = pd.DataFrame({"a": range(1000)})
    s = row_seeds(t, 5)
    assert s.dtype == np.int64 and (s >= 0).all() and len(set(s.tolist())) == 1000
    child = np.random.SeedSequence(5).spawn(1000)[123]
    assert s[123] == int(child.generate_state(1, np.uint64)[0] >> np.uint64(1))
    assert (row_seeds(t.iloc[:10], 5) == s[:10]).all(), "a row's seed depends on its position"
    assert not (row_seeds(t, 6) == s).any()


def test_an_own_seed_column_is_used_as_is() -> None:
    t = pd.DataFrame({"a": [1, 2], "seed": [7, 9]})
    assert row_seeds(t, 0).tolist() == [7, 9]
    with pytest.raises(TypeError, match="seed"):
        row_seeds(pd.DataFrame({"seed": [0.5]}), 0)
