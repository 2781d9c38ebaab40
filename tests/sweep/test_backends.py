"""Every backend gives the same table: serial, local (loky), Ray (embedded) and Dask (a local
cluster); unreachable clusters are clear errors."""

from __future__ import annotations

import socket
from collections.abc import Iterator
from typing import Any

import pandas as pd
import pytest
import sweepfns

from shiplab import sweep
from shiplab.sweep.backends import check_reachable

PARAMS = sweep.grid(a=list(range(20)), b=[0.5, 1.5, 2.5])
KW: dict[str, Any] = {"seed": 11, "shared": {"scale": 2.0}, "progress": False}


def _same(out: pd.DataFrame, ref: pd.DataFrame) -> None:
    """Exact equality of everything but the timings."""
    pd.testing.assert_frame_equal(out.drop(columns="elapsed_s"), ref.drop(columns="elapsed_s"))


@pytest.fixture(scope="module")
def reference() -> dict[str, pd.DataFrame]:
    return {
        "draw": sweep.run(sweepfns.draw, PARAMS, backend="serial", **KW),
        "fail": sweep.run(
            sweepfns.fail_on_three, PARAMS, backend="serial", on_error="record", progress=False
        ),
    }


@pytest.fixture(scope="module")
def dask_client() -> Iterator[Any]:
    distributed = pytest.importorskip("distributed")
    with (
        distributed.LocalCluster(
            n_workers=2, threads_per_worker=1, dashboard_address=None
        ) as cluster,
        distributed.Client(cluster) as client,
    ):
        yield client


@pytest.mark.parametrize("backend", ["serial", "local", "ray", "dask"])
def test_every_backend_gives_the_same_table(
    backend: str, reference: dict[str, pd.DataFrame]
) -> None:
    if backend in ("ray", "dask"):
        pytest.importorskip(backend)
    out = sweep.run(sweepfns.draw, PARAMS, backend=backend, **KW)
    _same(out, reference["draw"])


def test_ray_embedded_is_started_locally_and_kept_for_the_next_sweep(
    reference: dict[str, pd.DataFrame],
) -> None:
    ray = pytest.importorskip("ray")
    out = sweep.run(sweepfns.draw, PARAMS, backend="ray", max_workers=1, chunksize=7, **KW)
    _same(out, reference["draw"])
    assert ray.is_initialized(), "the embedded Ray stays up for the next sweep"
    failed = sweep.run(
        sweepfns.fail_on_three, PARAMS, backend="ray", on_error="record", progress=False
    )
    _same(failed, reference["fail"])
    with pytest.raises(sweep.RowError, match=r"failed on row (9|10|11) \(a=3"):
        sweep.run(sweepfns.fail_on_three, PARAMS, backend="ray", progress=False)
    spots = sweep.run(sweepfns.where, sweep.grid(i=range(4)), backend="ray", progress=False)
    assert set(spots["node"]) == {ray.get_runtime_context().get_node_id()}


def test_the_embedded_ray_takes_no_one_without_its_token(
    reference: dict[str, pd.DataFrame],
) -> None:
    """Issue 32: Ray's servers listen on every interface, so the embedded Ray is started with
    token authentication; a driver without the token is turned away."""
    import os
    import subprocess
    import sys

    ray = pytest.importorskip("ray")
    sweep.run(sweepfns.draw, PARAMS, backend="ray", max_workers=1, **KW)  # started or kept
    assert os.environ.get("RAY_AUTH_MODE") == "token" and len(os.environ["RAY_AUTH_TOKEN"]) == 64
    address = ray.get_runtime_context().gcs_address
    env = {k: v for k, v in os.environ.items() if not k.startswith("RAY_AUTH")}
    probe = (
        f"import ray; ray.init(address={address!r}, logging_level='ERROR'); "
        "print('CONNECTED', ray.cluster_resources())"
    )
    out = subprocess.run(
        [sys.executable, "-c", probe], env=env, capture_output=True, text=True, timeout=180
    )
    assert out.returncode != 0 and "CONNECTED" not in out.stdout
    assert "token" in (out.stdout + out.stderr).lower()


def test_dask_on_a_client_records_errors_the_same(
    dask_client: Any, reference: dict[str, pd.DataFrame]
) -> None:
    out = sweep.run(
        sweepfns.fail_on_three,
        PARAMS,
        backend="dask",
        address=dask_client,
        on_error="record",
        progress=False,
    )
    _same(out, reference["fail"])
    assert dask_client.status == "running", "a caller's client is left open"
    spots = sweep.run(
        sweepfns.where, sweep.grid(i=range(8)), backend="dask", address=dask_client, chunksize=1
    )
    assert set(spots["node"]) <= set(dask_client.scheduler_info()["workers"])


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


@pytest.mark.parametrize(
    ("backend", "address"),
    [
        ("ray", "127.0.0.1:{port}"),
        ("ray", "ray://127.0.0.1:{port}"),
        ("dask", "tcp://127.0.0.1:{port}"),
    ],
)
def test_an_unreachable_address_is_named_in_a_cluster_error(backend: str, address: str) -> None:
    pytest.importorskip(backend)
    where = address.format(port=_free_port())
    with pytest.raises(sweep.ClusterError, match=f"cannot reach the cluster at '{where}'"):
        sweep.run(sweepfns.draw, PARAMS, backend=backend, address=where, progress=False)


def test_a_malformed_address_is_a_cluster_error() -> None:
    with pytest.raises(sweep.ClusterError, match="not of the form host:port"):
        check_reachable("localhost")


@pytest.mark.parametrize(("backend", "address"), [("ray", 6379), ("dask", 8786)])
def test_an_address_of_the_wrong_type_is_a_type_error(backend: str, address: Any) -> None:
    pytest.importorskip(backend)
    with pytest.raises(TypeError, match="address"):
        sweep.run(sweepfns.draw, PARAMS, backend=backend, address=address, progress=False)
