"""sweep.run on this machine: the result's shape, order, seeds, errors and bad inputs."""

from __future__ import annotations

import subprocess
import sys
import threading
from typing import Any, ClassVar

import numpy as np
import pandas as pd
import pytest
import sweepfns

from shiplab import sweep
from shiplab.sweep.backends import BACKENDS, Chunk
from shiplab.sweep.runner import MAX_CHUNK
from shiplab.sweep.worker import Outcome, run_chunk

PARAMS = sweep.grid(a=list(range(12)), b=[0.5, 1.5])


def test_one_row_per_params_row_in_a_fixed_column_order() -> None:
    params = pd.DataFrame({"a": [3, 1, 2], "tag": ["x", "y", "z"]}, index=[30, 10, 20])
    out = sweep.run(sweepfns.draw, params, backend="serial", progress=False)
    assert list(out.columns) == ["a", "tag", "x", "k", "label", "seed", "error", "elapsed_s"]
    assert out.index.tolist() == [30, 10, 20], "a DataFrame's index is kept"
    assert out["label"].tolist() == ["a3", "a1", "a2"]
    assert out["error"].isna().all() and (out["elapsed_s"] >= 0).all()
    assert out["seed"].dtype == np.int64


def test_the_row_is_a_dict_of_the_parameters_and_the_seed() -> None:
    out = sweep.run(_echo, [{"a": 1, "s": "x"}], backend="serial", progress=False, seed=3)
    assert out.loc[0, "keys"] == "a,s,seed"
    assert out.loc[0, "seed_seen"] == out.loc[0, "seed"]


def _echo(row: dict[str, Any]) -> dict[str, Any]:
    return {"keys": ",".join(sorted(row)), "seed_seen": row["seed"]}


def test_the_local_backend_keeps_input_order_whatever_finishes_first() -> None:
    out = sweep.run(
        sweepfns.where,
        sweep.grid(i=list(range(8))),
        backend="local",
        max_workers=2,
        chunksize=1,
        shared={"delay_s": 0.0},
        progress=False,
    )
    assert out["i"].tolist() == list(range(8))
    assert out["twice"].tolist() == [2 * i for i in range(8)]


@pytest.mark.parametrize(("max_workers", "chunksize"), [(1, 1), (2, 5), (2, "auto")])
def test_results_do_not_depend_on_workers_or_chunks(max_workers: int, chunksize: Any) -> None:
    ref = sweep.run(sweepfns.draw, PARAMS, backend="serial", seed=4, progress=False)
    out = sweep.run(
        sweepfns.draw,
        PARAMS,
        backend="local",
        max_workers=max_workers,
        chunksize=chunksize,
        seed=4,
        progress=False,
    )
    pd.testing.assert_frame_equal(out.drop(columns="elapsed_s"), ref.drop(columns="elapsed_s"))


def test_another_root_seed_draws_other_numbers() -> None:
    a = sweep.run(sweepfns.draw, PARAMS, backend="serial", seed=1, progress=False)
    b = sweep.run(sweepfns.draw, PARAMS, backend="serial", seed=2, progress=False)
    assert not (a["seed"] == b["seed"]).any() and not a["x"].equals(b["x"])


def test_shared_inputs_reach_every_call_on_every_backend_the_same() -> None:
    ref = sweep.run(sweepfns.draw, PARAMS, backend="serial", shared={"scale": 3.0}, progress=False)
    out = sweep.run(sweepfns.draw, PARAMS, backend="local", shared={"scale": 3.0}, progress=False)
    plain = sweep.run(sweepfns.draw, PARAMS, backend="serial", progress=False)
    assert np.allclose(ref["x"], 3.0 * plain["x"])
    pd.testing.assert_frame_equal(out.drop(columns="elapsed_s"), ref.drop(columns="elapsed_s"))


@pytest.mark.parametrize("backend", ["serial", "local"])
def test_on_error_record_fills_the_error_column(backend: str) -> None:
    out = sweep.run(
        sweepfns.fail_on_three, PARAMS, backend=backend, on_error="record", progress=False
    )
    bad = out["a"] == 3
    assert out.loc[bad, "error"].tolist() == ["ValueError: three is not allowed"] * 2
    assert out.loc[bad, "y"].isna().all()
    assert out.loc[~bad, "error"].isna().all()
    assert (out.loc[~bad, "y"] == 2.0 * out.loc[~bad, "a"]).all()


@pytest.mark.parametrize("backend", ["serial", "local"])
def test_on_error_raise_names_the_row_and_keeps_the_cause(backend: str) -> None:
    # rows 6 and 7 fail; in parallel either may be seen first
    with pytest.raises(sweep.RowError, match=r"fail_on_three failed on row [67] \(a=3, b=") as e:
        sweep.run(sweepfns.fail_on_three, PARAMS, backend=backend, chunksize=1, progress=False)
    assert e.value.index in (6, 7) and e.value.row["a"] == 3
    assert isinstance(e.value.__cause__, ValueError)
    assert "worker traceback" in str(e.value) and "fail_on_three" in str(e.value)


def test_what_fn_returns_is_checked() -> None:
    out = sweep.run(sweepfns.not_a_mapping, PARAMS, backend="serial", on_error="record")
    assert out["error"].str.startswith("TypeError: fn must return a mapping").all()
    clash = sweep.run(lambda row: {"a": 1}, PARAMS, backend="serial", on_error="record")
    assert clash["error"].str.contains("metric 'a' has the name of a parameter").all()
    vector = sweep.run(lambda row: {"v": [1, 2]}, PARAMS, backend="serial", on_error="record")
    assert vector["error"].str.contains("must be a scalar").all()


def test_an_unpicklable_fn_is_refused_up_front_by_name() -> None:
    lock = threading.Lock()

    def holds_a_lock(row: dict[str, Any]) -> dict[str, Any]:
        return {"locked": lock.locked()}

    with pytest.raises(TypeError, match=r"fn .*holds_a_lock cannot be pickled .*'local'"):
        sweep.run(holds_a_lock, PARAMS, backend="local", progress=False)
    # the serial backend sends nothing anywhere: it just runs
    assert sweep.run(holds_a_lock, PARAMS, backend="serial", progress=False)["locked"].any() is (
        np.False_
    )
    with pytest.raises(TypeError, match="shared input 'lock' cannot be pickled"):
        sweep.run(sweepfns.draw, PARAMS, backend="local", shared={"lock": lock}, progress=False)


@pytest.mark.parametrize(
    ("kwargs", "error", "match"),
    [
        ({"backend": "spark"}, ValueError, r"unknown sweep backend 'spark'.*'dask'"),
        ({"on_error": "ignore"}, ValueError, "on_error"),
        ({"chunksize": 0}, ValueError, "chunksize"),
        ({"max_workers": 0}, ValueError, "max_workers"),
        ({"shared": [1]}, TypeError, "shared"),
        ({"backend": "local", "address": "127.0.0.1:6379"}, ValueError, "takes no address"),
        ({"backend": "serial", "address": "127.0.0.1:6379"}, ValueError, "takes no address"),
    ],
)
def test_bad_arguments_are_clear_errors(kwargs: dict[str, Any], error: type, match: str) -> None:
    with pytest.raises(error, match=match):
        sweep.run(sweepfns.draw, PARAMS, **{"progress": False, **kwargs})


def test_fn_must_be_callable() -> None:
    with pytest.raises(TypeError, match="callable"):
        sweep.run("draw", PARAMS)  # type: ignore[arg-type]


def test_no_rows_give_an_empty_table_without_starting_workers() -> None:
    out = sweep.run(sweepfns.draw, sweep.grid(a=[]), backend="ray", progress=False)
    assert len(out) == 0 and list(out.columns) == ["a", "seed", "error", "elapsed_s"]


def test_the_progress_bar_counts_rows(capsys: pytest.CaptureFixture[str]) -> None:
    sweep.run(sweepfns.draw, PARAMS, backend="serial", progress=True)
    err = capsys.readouterr().err
    assert "/24" in err and "row/s" in err


class _Deferred:
    """A fake backend that runs chunks only when waited on, counting what is in flight."""

    name = "deferred"
    max_chunks = 0
    max_rows = 0
    sizes: ClassVar[list[int]] = []

    def __init__(self, fn: Any, shared: Any, address: Any, max_workers: Any, stop: bool) -> None:
        self.n_workers = 2
        self.fn = fn
        self.in_flight: list[Chunk] = []
        type(self).sizes = []

    def submit(self, rows: Chunk) -> Any:
        self.in_flight.append(rows)
        cls = type(self)
        cls.sizes.append(len(rows))
        cls.max_chunks = max(cls.max_chunks, len(self.in_flight))
        cls.max_rows = max(cls.max_rows, sum(len(c) for c in self.in_flight))
        return rows

    def wait(self, handles: list[Any], timeout: float) -> list[Any]:
        return handles[:1]

    def result(self, handle: Any) -> list[Outcome]:
        self.in_flight = [c for c in self.in_flight if c is not handle]
        return run_chunk(self.fn, handle, {}, False)

    def close(self, pending: list[Any]) -> None:
        """Nothing to release."""


def _tiny(row: dict[str, Any]) -> dict[str, Any]:
    return {"y": row["i"] + 1}


def test_a_100000_row_sweep_keeps_a_bounded_amount_in_flight(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    monkeypatch.setitem(BACKENDS, "deferred", _Deferred)  # type: ignore[arg-type]
    n = 100_000
    out = sweep.run(_tiny, sweep.grid(i=range(n)), backend="deferred", progress=False)
    assert len(out) == n and (out["y"] == out["i"] + 1).all()
    assert _Deferred.max_chunks <= 2 * 2, "at most two chunks per worker outstanding"
    assert _Deferred.sizes[:2] == [2, 2], "one small timing chunk per worker first"
    assert max(_Deferred.sizes) > 100, "fast rows are batched into bigger chunks"
    assert _Deferred.max_rows <= 4 * MAX_CHUNK < n / 4, "the driver holds a few chunks at most"


def test_import_shiplab_and_the_local_backend_load_neither_ray_nor_dask() -> None:
    code = (
        "import sys, shiplab, sweepfns\n"
        "from shiplab import sweep\n"
        "out = sweep.run(sweepfns.draw, sweep.grid(a=range(6)), backend='local', progress=False)\n"
        "assert len(out) == 6\n"
        "print(sorted(m for m in ('ray', 'dask', 'distributed') if m in sys.modules))\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip().splitlines()[-1] == "[]"
