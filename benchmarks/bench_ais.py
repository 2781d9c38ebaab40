"""Scenarios from AIS: replay accuracy and speed, recorded tracks against the replay agent.

Builds the New York hour's scenario at ``T0`` (:func:`shiplab.ais.to_scenario`, every ship of
the shipped fixture, moored ones included: ``moving_kn=None``) twice, its other ships replayed
as ``model: track`` ships (``replay="track"``, the default) and driven by the ``ais_replay``
agent (``replay="agent"``), runs each for ``STEPS`` steps with :func:`shiplab.simulate`, and
prints per mode the wall time, the ship-steps per second and the distance of every ship at
``T0 + 300 s`` from its recorded position then (interpolated between its fixes; the issue's
target: every ship within 30 m), as max, median and the share within 30 m.

Usage: ``python benchmarks/bench_ais.py [STEPS]`` (default 300).
"""

from __future__ import annotations

import sys
import tempfile
import time

import numpy as np
import pandas as pd

import shiplab
from shiplab import ais
from shiplab.agents.ais_replay import load_tracks
from shiplab.core.layout import F

T0 = pd.Timestamp("2020-06-30T00:10:00Z")
AT_S = 300.0  # where the replay is compared with the record [s after T0]
TARGET_M = 30.0


def run(hour: pd.DataFrame, replay: str, steps: int, folder: str) -> dict[str, float]:
    """Wall time, rate and errors at ``AT_S`` of one replay mode."""
    sc = ais.to_scenario(
        hour, T0, duration_s=float(steps), moving_kn=None, tracks_dir=folder, replay=replay
    )
    shiplab.simulate(sc, steps=2)  # compile and warm up outside the timing
    t0 = time.perf_counter()
    traj = shiplab.simulate(sc, steps=steps)
    wall = time.perf_counter() - t0
    track_file = next(
        s.track.file if s.track is not None else s.weights for s in sc.ships if s.track or s.weights
    )
    tracks = load_tracks(str(track_file))
    k = int(np.searchsorted(traj.times, AT_S))
    errors = []
    for i, sid in enumerate(traj.params.ids):
        t, x, y = tracks[sid]
        if not t[0] <= AT_S <= t[-1]:
            continue  # no record at that time
        fx, fy = np.interp(AT_S, t, x), np.interp(AT_S, t, y)
        errors.append(float(np.hypot(traj.stack[k, F.X, i] - fx, traj.stack[k, F.Y, i] - fy)))
    err = np.array(errors)
    n_steps = len(traj.states) - 1
    return {
        "ships": float(len(sc.ships)),
        "wall_s": wall,
        "rate": len(sc.ships) * n_steps / wall,
        "compared": float(err.size),
        "max_m": float(err.max()),
        "median_m": float(np.median(err)),
        "within": float(np.mean(err <= TARGET_M)),
    }


def main(steps: int = 300) -> None:
    """Run both modes and print their figures and the speed-up."""
    hour = ais.read(ais.FIXTURE)
    with tempfile.TemporaryDirectory() as folder:
        rows = {mode: run(hour, mode, steps, folder) for mode in ("agent", "track")}
    print(f"New York hour at {T0:%H:%M} UTC, {steps} steps of 1 s; errors at t0 + {AT_S:g} s")
    print(f"{'replay':8}{'ships':>7}{'wall s':>9}{'ship-steps/s':>14}{'n':>5}"
          f"{'max m':>9}{'median m':>10}{'<= 30 m':>9}")  # fmt: skip
    for mode, r in rows.items():
        print(f"{mode:8}{r['ships']:7.0f}{r['wall_s']:9.2f}{r['rate']:14.0f}{r['compared']:5.0f}"
              f"{r['max_m']:9.2f}{r['median_m']:10.2f}{100 * r['within']:8.1f}%")  # fmt: skip
    print(f"speed-up track / agent: {rows['agent']['wall_s'] / rows['track']['wall_s']:.0f}x")


if __name__ == "__main__":
    main(int(sys.argv[1]) if len(sys.argv) > 1 else 300)
