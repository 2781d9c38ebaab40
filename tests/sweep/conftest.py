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
import signal
import subprocess
import sys
import time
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

_RUNS: dict[str, subprocess.Popen[bytes]] = {}
_RESULTS: dict[str, dict[str, Any]] = {}


_DIR: list[Path] = []


def _run_dir() -> Path:
    """The folder the cluster runs write to, shared by the workers of one ``pytest -n`` run.

    Under pytest-xdist every worker collects every test, so the first worker to claim this
    folder launches the runs and the others read the same files.  It lies in pytest's base
    temporary folder (each worker's is a subfolder of the run's), which pytest prunes."""
    if not _DIR:
        raise RuntimeError("the cluster folder is set at collection")
    return _DIR[0]


def _set_run_dir(config: pytest.Config) -> None:
    if not _DIR:
        base = config._tmp_path_factory.getbasetemp()  # type: ignore[attr-defined]
        shared = base.parent if os.environ.get("PYTEST_XDIST_WORKER") else base
        _DIR.append(shared / "shiplab-clusters")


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
    """Start both cluster runs, once per test run (whichever worker claims the folder)."""
    if _RUNS or can_unshare():
        return
    runs = _run_dir()
    try:
        runs.mkdir()  # atomic: one worker wins
    except FileExistsError:
        return
    for kind in CLUSTER_KINDS:
        # the exit status lands in a file when the run ends, so any worker can wait on it
        script = (
            f'"$1" "$2" {kind} > "$3/{kind}.out" 2> "$3/{kind}.err"; '
            f'echo $? > "$3/{kind}.rc.tmp"; mv "$3/{kind}.rc.tmp" "$3/{kind}.rc"'
        )
        _RUNS[kind] = subprocess.Popen(
            [
                "unshare",
                "-n",
                "sh",
                "-c",
                script,
                "sh",
                sys.executable,
                str(HERE / "cluster_driver.py"),
                str(runs),
            ],
            start_new_session=True,
        )


def pytest_collection_modifyitems(config: pytest.Config, items: list[pytest.Item]) -> None:
    """Cluster tests last, so the in-process tests run while the clusters do."""
    items.sort(key=lambda item: item.get_closest_marker("cluster") is not None)


def pytest_collection_finish(session: pytest.Session) -> None:
    """Start the cluster runs at once when cluster tests are selected.

    They run in the background while the other tests do (which wait on conditions, never on
    the clock), so their minute or two of start-up is not waited for at the end.
    """
    _set_run_dir(session.config)
    if any(i.get_closest_marker("cluster") for i in session.items):
        _launch()


def _wait(kind: str, deadline: float) -> int | None:
    """The exit status of the ``kind`` run once it ends, or None past ``deadline``."""
    rc = _run_dir() / f"{kind}.rc"
    while not rc.exists():
        if time.monotonic() > deadline:
            return None
        time.sleep(0.5)
    return int(rc.read_text().strip() or "1")


def cluster_run(kind: str) -> dict[str, Any]:
    """The JSON report of the ``kind`` cluster run (started now if not yet)."""
    if kind in _RESULTS:
        return _RESULTS[kind]
    why = can_unshare()
    if why:
        pytest.skip(why)
    _launch()
    runs = _run_dir()
    code = _wait(kind, time.monotonic() + CLUSTER_TIMEOUT_S)
    stderr = (
        (runs / f"{kind}.err").read_text(errors="replace")
        if (runs / f"{kind}.err").exists()
        else ""
    )
    if code is None:
        _stop()
        pytest.fail(
            f"the {kind} cluster run took over {CLUSTER_TIMEOUT_S:.0f} s:\n{stderr[-4000:]}"
        )
    stdout = (runs / f"{kind}.out").read_text(errors="replace")
    lines = [ln for ln in stdout.splitlines() if ln.startswith("RESULT ")]
    if code or not lines:
        pytest.fail(f"the {kind} cluster run failed ({code}):\n{stderr[-4000:]}")
    report = json.loads(lines[-1].removeprefix("RESULT "))
    if "failure" in report:
        logs = "\n".join(f"--- {k}\n{v}" for k, v in report.get("logs", {}).items())
        pytest.fail(f"the {kind} cluster run failed: {report['failure']}\n{logs}\n{stderr[-3000:]}")
    report["stderr"] = stderr
    _RESULTS[kind] = report
    return report


def _stop() -> None:
    for proc in _RUNS.values():
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGTERM)
            try:
                proc.wait(timeout=60)
            except subprocess.TimeoutExpired:
                os.killpg(proc.pid, signal.SIGKILL)
                proc.wait()


def pytest_sessionfinish(session: pytest.Session) -> None:
    """Never leave a cluster run behind (each tears its own cluster down).

    The worker that launched the runs lets them finish first (within their time limit): under
    pytest-xdist another worker may be waiting on them."""
    if not _RUNS:
        return
    if not os.environ.get("PYTEST_XDIST_WORKER"):  # no other worker can be waiting
        _stop()
        return
    deadline = time.monotonic() + CLUSTER_TIMEOUT_S
    for kind in _RUNS:
        _wait(kind, deadline)
    _stop()


@pytest.fixture(params=CLUSTER_KINDS, scope="session")
def cluster(request: pytest.FixtureRequest) -> dict[str, Any]:
    """The report of a real two-node cluster run, Ray's and then Dask's."""
    pytest.importorskip("ray" if request.param == "ray" else "distributed")
    return cluster_run(request.param)
