"""Frames per second of the notebook Player for 10 ships (issue 6 target: at least 20 frames/s).

Ten lifeboats cross a 2 km square on autopilot, with one land polygon.  Three numbers, each the
median of ``--repeat`` rounds of ``--frames`` frames, measured kernel side (no browser):

* ``map``: :meth:`MapView.render` alone: restore the blitted background, update the hull, wake,
  label and highlight artists, encode PNG;
* ``replay``: ``Player.seek_step(k)`` for consecutive k on a recorded trajectory: everything a
  slider change does (map, clock, panel with distances to ships and land, widget traits);
* ``live``: ``Player.tick()`` at 100x (4 steps of simulation per 40 ms tick) from a Scenario:
  stepping, recording and drawing.

The browser test (``tests/browser``) prints the frames/s the JupyterLab front end received while
playing; that one also includes the websocket and the browser's image decode.

Usage::

    python benchmarks/bench_widgets.py            # 300 frames x 3
    python benchmarks/bench_widgets.py --quick    # 60 frames x 1
"""

from __future__ import annotations

import argparse
import os
import statistics
import time
from collections.abc import Callable

import matplotlib

matplotlib.use("Agg")

import shiplab
from shiplab.replay import Timeline
from shiplab.widgets import Player
from shiplab.widgets.view import MapView

N_SHIPS = 10
TARGET_FPS = 20.0


def fleet(n: int = N_SHIPS) -> shiplab.Scenario:
    """``n`` lifeboats on autopilot crossing a 2 km square, and one island."""
    b = shiplab.ScenarioBuilder("fleet")
    for i in range(n):
        b = b.ship(
            f"s{i}",
            preset="lifeboat",
            position=(i * 200.0, 0.0),
            heading_deg=90,
            speed_kn=8,
            destination=(2000.0 - i * 200.0, 2000.0),
            autopilot=True,
        )
    b = b.land([(900.0, 900.0), (1100.0, 900.0), (1100.0, 1100.0), (900.0, 1100.0)])
    return b.simulation(max_steps=2000).build()


def rate(fn: Callable[[int], None], frames: int, repeat: int) -> float:
    """Median frames per second of ``fn(k)`` over ``repeat`` rounds of ``frames`` calls."""
    out = []
    for r in range(repeat):
        t0 = time.perf_counter()
        for k in range(frames):
            fn(r * frames + k)
        out.append(frames / (time.perf_counter() - t0))
    return statistics.median(out)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--frames", type=int, default=300)
    ap.add_argument("--repeat", type=int, default=3)
    args = ap.parse_args()
    frames, repeat = (60, 1) if args.quick else (args.frames, args.repeat)
    sc = fleet()
    traj = shiplab.simulate(sc, steps=frames * repeat + 10)
    tl = Timeline.from_source(traj)
    view = MapView(tl.static)
    view.fit(tl.frames)
    view.render(tl.frame(0), tl.window(0, 1), 0.0, 0)  # warm up

    def draw(k: int) -> None:
        view.render(tl.frame(k), tl.window(k - view.wake_steps, k + 1), tl.time(k), 0)

    replay = Player(traj)
    replay.seek_step(1)
    live = Player(sc)
    live.set_speed(100.0)
    live.play()
    results = {
        "map": rate(draw, frames, repeat),
        "replay": rate(lambda k: replay.seek_step(k), frames, repeat),
        "live": rate(lambda k: live.tick(), frames, repeat),
    }
    load = os.getloadavg()[0] if hasattr(os, "getloadavg") else float("nan")
    print(f"{N_SHIPS} ships, 640 x 480 px, load average {load:.1f} on {os.cpu_count()} cores")
    for name, fps in results.items():
        flag = "ok" if fps >= TARGET_FPS else "BELOW TARGET"
        print(f"  {name:7s} {fps:7.1f} frames/s  ({1000 / fps:5.1f} ms/frame)  {flag}")


if __name__ == "__main__":
    main()
