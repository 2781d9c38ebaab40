"""Frames the notebook player draws per second in real Chromium (issue 12).

JupyterLab (no token, 127.0.0.1) runs a generated notebook with a live :class:`Player` of 10 and
of 200 ships at 100x; the benchmark presses play and counts the widget's own draw calls (the
canvas's ``data-draws``) over a few seconds, and the step shown (``data-index``) against the
steps 100x asks for in that time (simulated time keeping up: 1.0), and the animation frames the
same browser gives any callback meanwhile (the ceiling on a loaded machine).  It also prints the
kernel-to-browser frame bytes per frame for 200 ships (float32 fields, counted by the widget).

Run: ``.venv/bin/python benchmarks/bench_player.py [--seconds 5]``.  Last wave's player (a PNG
per frame over the comm) drew 9-14 frames/s at 10x-100x live; the targets are 60 (10 ships) and
30 (200 ships) at 100x.
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time
import urllib.request
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from tests.browser.conftest import CHROMIUM, CHROMIUM_ARGS, _free_port, lab_command  # noqa: E402

CELL = """import math, shiplab
from shiplab.widgets import Player
b = shiplab.ScenarioBuilder('fleet').simulation(max_steps=20000)
n = {n}
cols = math.ceil(math.sqrt(n))
for i in range(n):
    r, c = divmod(i, cols)
    b = b.ship(f's{{i}}', preset='lifeboat', position=(r * 300.0, c * 300.0), heading_deg=0,
               speed_kn=8, destination=(r * 300.0 + 50000.0, c * 300.0), autopilot=True)
sc = b.build()
shiplab.simulate(sc, steps=5)
player = Player(sc, speed=100.0)
player"""
STATS = "print(player.canvas.n_sent_bytes, player.canvas.n_sent_frames, player.index)"


def _notebook(path: Path, n: int) -> None:
    cells = [
        {"cell_type": "code", "metadata": {}, "outputs": [], "execution_count": None, "source": s}
        for s in (CELL.format(n=n), STATS)
    ]
    meta = {"kernelspec": {"display_name": "Python 3", "language": "python", "name": "python3"}}
    path.write_text(
        json.dumps({"cells": cells, "metadata": meta, "nbformat": 4, "nbformat_minor": 5})
    )


def _measure(page, url: str, name: str, seconds: float) -> dict[str, float]:
    page.goto(f"{url}/lab/tree/{name}?reset")
    page.wait_for_function(
        "() => { const w = window.jupyterapp && window.jupyterapp.shell.currentWidget;"
        " const k = w && w.sessionContext && w.sessionContext.session &&"
        " w.sessionContext.session.kernel; return !!k && k.status === 'idle'; }",
        timeout=120_000,
    )
    page.evaluate("() => window.jupyterapp.commands.execute('notebook:run-cell')")
    canvas = page.locator("canvas.shiplab-map").first
    canvas.wait_for(timeout=180_000)
    page.wait_for_function(
        "() => window.jupyterapp.shell.currentWidget.sessionContext.session.kernel.status === 'idle'",
        timeout=120_000,
    )
    page.wait_for_timeout(500)
    # the gaps between drawn frames, timed in the page: a MutationObserver sees every change of
    # the canvas's data-draws (set once per draw, inside the draw's animation frame)
    page.evaluate(
        "(c) => { window.__drawTimes = []; new MutationObserver(() =>"
        " window.__drawTimes.push(performance.now())).observe(c,"
        " { attributes: true, attributeFilter: ['data-draws'] }); }",
        canvas.element_handle(),
    )
    page.locator(".shiplab-play").click()
    page.wait_for_function(
        "(c) => Number(c.dataset.index) > 0", arg=canvas.element_handle(), timeout=60_000
    )
    d0, k0, t0 = (
        int(canvas.get_attribute("data-draws")),
        int(canvas.get_attribute("data-index")),
        time.monotonic(),
    )
    page.wait_for_timeout(seconds * 1000)
    d1, k1, t1 = (
        int(canvas.get_attribute("data-draws")),
        int(canvas.get_attribute("data-index")),
        time.monotonic(),
    )
    gaps = page.evaluate(
        "() => { const t = window.__drawTimes; const g = [];"
        " for (let i = 1; i < t.length; i++) g.push(t[i] - t[i - 1]);"
        " g.sort((a, b) => a - b); const q = (f) => g.length ? g[Math.floor(f * (g.length - 1))] : NaN;"
        " return { median: q(0.5), p95: q(0.95), max: g.length ? g[g.length - 1] : NaN }; }"
    )
    page.locator(".shiplab-play").click()
    wall = t1 - t0
    # the ceiling: animation frames this browser gives any page now, over the same time
    raf = page.evaluate(
        "(ms) => new Promise(r => { let n = 0; const t0 = performance.now();"
        " const f = (t) => { n++; if (t - t0 < ms) requestAnimationFrame(f); else r(n / (t - t0) * 1000); };"
        " requestAnimationFrame(f); })",
        seconds * 1000,
    )
    return {
        "fps": (d1 - d0) / wall,
        "keeping_up": (k1 - k0) / (100.0 * wall),
        "raf": float(raf),
        "gap_median_ms": float(gaps["median"]),
        "gap_p95_ms": float(gaps["p95"]),
        "gap_max_ms": float(gaps["max"]),
    }


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--seconds", type=float, default=5.0)
    ap.add_argument("--ships", type=int, nargs="*", default=[10, 200])
    args = ap.parse_args()
    root = Path(tempfile.mkdtemp(prefix="bench-player-"))
    for n in args.ships:
        _notebook(root / f"fleet_{n}.ipynb", n)
    port = _free_port()
    env = {**os.environ, "JUPYTER_RUNTIME_DIR": str(root / "runtime")}
    env.pop("MPLBACKEND", None)
    cmd = lab_command(port, root)
    proc = subprocess.Popen(cmd, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    url = f"http://127.0.0.1:{port}"
    try:
        deadline = time.monotonic() + 120
        while True:
            try:
                urllib.request.urlopen(url + "/api/status", timeout=1)
                break
            except Exception:
                if time.monotonic() > deadline:
                    raise SystemExit("JupyterLab did not start") from None
                time.sleep(0.3)
        from playwright.sync_api import sync_playwright

        with sync_playwright() as p:
            b = p.chromium.launch(executable_path=CHROMIUM, args=CHROMIUM_ARGS)
            page = b.new_page(viewport={"width": 1400, "height": 1000})
            print(
                f"{'ships':>6} {'frames drawn/s':>15} {'rAF ceiling/s':>14} {'sim time kept':>14}"
                f" {'bytes/frame':>12} {'frame gap ms: median':>21} {'p95':>6} {'max':>6}"
            )
            for n in args.ships:
                r = _measure(page, url, f"fleet_{n}.ipynb", args.seconds)
                print(
                    f"{n:>6} {r['fps']:>15.1f} {r['raf']:>14.1f} {r['keeping_up']:>14.2f}"
                    f" {24 * n:>12d} {r['gap_median_ms']:>21.1f} {r['gap_p95_ms']:>6.1f}"
                    f" {r['gap_max_ms']:>6.1f}"
                )
            b.close()
        print(
            "targets: 60 frames/s at 10 ships, 30 at 200 ships, 100x live; last wave 9-14 frames/s"
        )
    finally:
        proc.terminate()
        proc.wait(20)
        shutil.rmtree(root, ignore_errors=True)


if __name__ == "__main__":
    main()
