"""The sweep tests' setup: worker-importable test functions, and the real clusters' runs.

``sweepfns`` (this folder) is put on ``sys.path`` and ``PYTHONPATH``, so the worker processes of
every backend import it the way they would import a user's module.

The cluster runs (``cluster_driver.py ray|dask``, each in its own loopback-only network
namespace) take a while, so both start together in the background at the end of collection
when any cluster test is selected, and overlap the other tests.
"""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
from pathlib import Path
from typing import Any

import pytest

HERE = Path(__file__).resolve().parent
CLUSTER_KINDS = ("ray", "dask")
CLUSTER_TIMEOUT_S = 300.0

sys.path.insert(0, str(HERE))
os.environ["PYTHONPATH"] = os.pathsep.join(
    p for p in (str(HERE), os.environ.get("PYTHONPATH", "")) if p
)

_RUNS: dict[str, subprocess.Popen[str]] = {}
_RESULTS: dict[str, dict[str, Any]] = {}


def can_unshare() -> str | None:
    """Why a private network namespace cannot be made here, or None if it can."""
    if shutil.which("unshare") is None or shutil.which("ip") is None:
        return "needs unshare and ip (util-linux, iproute2)"
    probe = subprocess.run(
        ["unshare", "-n", "ip", "link", "set", "lo", "up"], capture_output=True, text=True
    )
    if probe.returncode:
        return f"cannot make a network namespace: {probe.stderr.strip()}"
    return None


def _launch() -> None:
    if _RUNS or can_unshare():
        return
    for kind in CLUSTER_KINDS:
        _RUNS[kind] = subprocess.Popen(
            ["unshare", "-n", sys.executable, str(HERE / "cluster_driver.py"), kind],
            stdout=subprocess.PIPE,
            stderr=subprocess.PIPE,
            text=True,
        )


def pytest_collection_modifyitems(config: pytest.Config, items: list[pytest.Item]) -> None:
    """Cluster tests last, so the in-process tests run while the clusters do."""
    items.sort(key=lambda item: item.get_closest_marker("cluster") is not None)


def pytest_collection_finish(session: pytest.Session) -> None:
    """Start the cluster runs at once when cluster tests are selected.

    They run in the background while the other tests do (which wait on conditions, never on
    the clock), so their minute or two of start-up is not waited for at the end.
    """
    if any(i.get_closest_marker("cluster") for i in session.items):
        _launch()


def cluster_run(kind: str) -> dict[str, Any]:
    """The JSON report of the ``kind`` cluster run (started now if not yet)."""
    if kind in _RESULTS:
        return _RESULTS[kind]
    why = can_unshare()
    if why:
        pytest.skip(why)
    _launch()
    proc = _RUNS[kind]
    try:
        stdout, stderr = proc.communicate(timeout=CLUSTER_TIMEOUT_S)
    except subprocess.TimeoutExpired:
        proc.kill()
        stdout, stderr = proc.communicate()
        pytest.fail(
            f"the {kind} cluster run took over {CLUSTER_TIMEOUT_S:.0f} s:\n{stderr[-4000:]}"
        )
    lines = [ln for ln in stdout.splitlines() if ln.startswith("RESULT ")]
    if proc.returncode or not lines:
        pytest.fail(f"the {kind} cluster run failed ({proc.returncode}):\n{stderr[-4000:]}")
    report = json.loads(lines[-1].removeprefix("RESULT "))
    if "failure" in report:
        logs = "\n".join(f"--- {k}\n{v}" for k, v in report.get("logs", {}).items())
        pytest.fail(f"the {kind} cluster run failed: {report['failure']}\n{logs}\n{stderr[-3000:]}")
    report["stderr"] = stderr
    _RESULTS[kind] = report
    return report


def pytest_sessionfinish(session: pytest.Session) -> None:
    """Never leave a cluster run behind (each tears its own cluster down)."""
    for proc in _RUNS.values():
        if proc.poll() is None:
            proc.terminate()
            try:
                proc.communicate(timeout=60)
            except subprocess.TimeoutExpired:
                proc.kill()


@pytest.fixture(params=CLUSTER_KINDS, scope="session")
def cluster(request: pytest.FixtureRequest) -> dict[str, Any]:
    """The report of a real two-node cluster run, Ray's and then Dask's."""
    pytest.importorskip("ray" if request.param == "ray" else "distributed")
    return cluster_run(request.param)
