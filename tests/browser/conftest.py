"""Real-browser fixtures: JupyterLab on 127.0.0.1 and Debian's headless Chromium via Playwright.

Recipes from /work/shared/ecosystem.md (flags, settings overrides, ``?reset``).  Nothing here
skips: a missing Chromium or a JupyterLab that does not start fails the tests.

The notebooks and scenario files are copied into a temporary root, so running the notebook in the
browser can never write outputs into the tracked files; autosave is off as well.
Screenshots go to ``$SHIPLAB_ARTEFACTS/browser`` (default: the pytest temporary directory's
``artefacts/browser``).
"""

from __future__ import annotations

import json
import os
import shutil
import socket
import subprocess
import sys
import time
import urllib.request
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest

ROOT = Path(__file__).resolve().parents[2]
CHROMIUM = os.environ.get("CHROMIUM", "/usr/bin/chromium")
CHROMIUM_ARGS = [  # ../shared/ecosystem.md; never --disable-software-rasterizer (no WebGL then)
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--disable-quic",
    "--no-first-run",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--disable-dev-shm-usage",
    "--enable-unsafe-swiftshader",
]
LAB_START_S = 60.0
SETTINGS = {
    "@jupyterlab/apputils-extension:notification": {"fetchNews": "false", "checkForUpdates": False},
    "@jupyterlab/docmanager-extension:plugin": {"autosave": False},
}


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


def lab_command(port: int, root: Path) -> list[str]:
    """JupyterLab on 127.0.0.1:``port`` without a token, serving ``root`` (tests and benchmarks)."""
    return [
        sys.executable,
        "-m",
        "jupyterlab",
        "--no-browser",
        "--allow-root",
        "--ip=127.0.0.1",
        f"--port={port}",
        "--IdentityProvider.token=",
        "--ServerApp.password=",
        f"--ServerApp.root_dir={root}",
        "--LabApp.expose_app_in_browser=True",
        "--LabApp.news_url=None",
        "--LabApp.check_for_updates_class=jupyterlab.NeverCheckForUpdate",
    ]


@pytest.fixture(scope="session")
def artefacts(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """Folder for screenshots."""
    base = os.environ.get("SHIPLAB_ARTEFACTS")
    out = (Path(base) if base else tmp_path_factory.getbasetemp() / "artefacts") / "browser"
    out.mkdir(parents=True, exist_ok=True)
    return out


@pytest.fixture(scope="module")
def lab_url(tmp_path_factory: pytest.TempPathFactory) -> Iterator[str]:
    """A JupyterLab server (no token) over a copy of ``notebooks/`` and ``scenarios/``."""
    root = tmp_path_factory.mktemp("lab-root")
    shutil.copytree(ROOT / "notebooks", root / "notebooks")
    shutil.copytree(ROOT / "scenarios", root / "scenarios")
    settings = tmp_path_factory.mktemp("lab-settings")
    (settings / "overrides.json").write_text(json.dumps(SETTINGS))
    for plugin, values in SETTINGS.items():  # user settings too: the news toast reads these
        ext, name = plugin.split(":")
        path = settings / ext / f"{name}.jupyterlab-settings"
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(json.dumps(values))
    port = _free_port()
    env = {
        **os.environ,
        "SHIPLAB_QUICK": "1",
        "JUPYTERLAB_SETTINGS_DIR": str(settings),
        "JUPYTERLAB_WORKSPACES_DIR": str(tmp_path_factory.mktemp("lab-ws")),
        "JUPYTER_RUNTIME_DIR": str(tmp_path_factory.mktemp("lab-runtime")),
        "IPYTHONDIR": str(tmp_path_factory.mktemp("ipython")),
    }
    env.pop("MPLBACKEND", None)  # the kernel's inline backend
    cmd = lab_command(port, root)
    log = (root / "lab.log").open("wb")
    proc = subprocess.Popen(cmd, env=env, stdout=log, stderr=subprocess.STDOUT)
    url = f"http://127.0.0.1:{port}"
    deadline = time.monotonic() + LAB_START_S
    try:
        while True:
            try:
                urllib.request.urlopen(url + "/api/status", timeout=1)
                break
            except Exception:
                if proc.poll() is not None or time.monotonic() > deadline:
                    log.flush()
                    text = (root / "lab.log").read_text(errors="replace")[-3000:]
                    pytest.fail(f"JupyterLab did not start (exit {proc.poll()}):\n{text}")
                time.sleep(0.2)
        yield url
    finally:
        proc.terminate()
        try:
            proc.wait(timeout=20)
        except subprocess.TimeoutExpired:
            proc.kill()
        log.close()


@pytest.fixture(scope="session")
def chromium() -> tuple[str, list[str]]:
    """Debian's Chromium and the flags it runs headless with: ``(executable, args)``."""
    if not Path(CHROMIUM).exists():
        pytest.fail(f"Chromium not found at {CHROMIUM} (apt-get install chromium)")
    return CHROMIUM, list(CHROMIUM_ARGS)


@pytest.fixture(scope="module")
def browser() -> Iterator[Any]:
    """Headless Debian Chromium, driven by Playwright (``playwright.sync_api``).

    Module scope: a sync Playwright keeps an asyncio loop running while it is open, and another
    test file's own ``sync_playwright()`` refuses to start inside it."""
    if not Path(CHROMIUM).exists():
        pytest.fail(f"Chromium not found at {CHROMIUM} (apt-get install chromium)")
    from playwright.sync_api import sync_playwright

    with sync_playwright() as p:
        try:
            b = p.chromium.launch(executable_path=CHROMIUM, args=CHROMIUM_ARGS)
        except Exception as e:
            pytest.fail(f"Chromium did not start: {e}")
        yield b
        b.close()
