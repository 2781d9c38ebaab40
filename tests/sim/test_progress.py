"""``simulate(progress=True)``: the bar's rate is that of the steps, not of the first step's
compiling (which shows its own "kernel k of n" line, :mod:`shiplab.sim.engine`)."""

from __future__ import annotations

import time
from typing import Any

import pytest

import shiplab
import shiplab.run.loop as run_module


def test_the_rate_starts_after_the_first_step(monkeypatch: pytest.MonkeyPatch) -> None:
    import tqdm.auto

    bars: list[Any] = []

    class Recorded(tqdm.auto.tqdm):  # type: ignore[misc, name-defined]
        def __init__(self, *args: Any, **kwargs: Any) -> None:
            super().__init__(*args, **kwargs)
            bars.append(self)

    monkeypatch.setattr(tqdm.auto, "tqdm", Recorded)
    real_step = run_module.step
    first_done: list[float] = []

    def slow_first(state: Any, controls: Any = None) -> Any:
        if not first_done:
            time.sleep(1.0)  # as a first step that compiles
            out = real_step(state, controls)
            first_done.append(time.time())
            return out
        return real_step(state, controls)

    monkeypatch.setattr(run_module, "step", slow_first)
    sc = shiplab.ScenarioBuilder("p").ship("a", preset="lifeboat", position=(0, 0), speed_kn=8)
    traj = shiplab.simulate(sc.build(), steps=50, progress=True)
    assert len(traj) == 51
    (bar,) = bars
    assert bar.start_t >= first_done[0]  # the clock starts once the first step is done
    assert bar.n == 50 and bar.total == 50
    assert bar.format_dict["initial"] == 1  # tqdm's rate: (n - initial) / time since start_t
