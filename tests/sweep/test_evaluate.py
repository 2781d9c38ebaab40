"""shiplab.evaluate through the sweep: the same table on every backend, and as one batch gives."""

from __future__ import annotations

import pandas as pd
import pytest

from shiplab.agents.loop import AgentLoop
from shiplab.run import simulate
from shiplab.training import evaluation
from shiplab.training.evaluation import agent_ship, evaluate, random_encounters

AGENTS = ["keep_course", "colreg"]
SCENARIOS = random_encounters(4, seed=5, preset="lifeboat")


@pytest.fixture(scope="module")
def serial() -> pd.DataFrame:
    return evaluate(AGENTS, SCENARIOS, episodes=2, seed=3)


def _as_one_batch(agents: list[str], episodes: int, seed: int) -> pd.DataFrame:
    """The table the way evaluate() ran before the sweep: every episode of an agent in one batch."""
    runs = evaluation._episode_runs(SCENARIOS, episodes, seed, None)
    rows = []
    for label in agents:
        for group in evaluation._by_dt(runs):
            items = [runs[k].scenario for k in group]
            over = {(sc.name, agent_ship(sc)): label for sc in items}
            traj = simulate(items, agents=AgentLoop(items, overrides=over))
            rows += [evaluation._episode_row(label, runs[k], traj, None, None) for k in group]
    return evaluation._episode_table(rows)


def test_serial_gives_the_batch_table(serial: pd.DataFrame) -> None:
    pd.testing.assert_frame_equal(serial, _as_one_batch(AGENTS, 2, 3))
    assert list(serial.columns[:5]) == ["agent", "scenario", "episode", "variant", "ship"]


@pytest.mark.parametrize("backend", ["local", "ray", "dask"])
def test_every_backend_gives_the_same_table(backend: str, serial: pd.DataFrame) -> None:
    if backend in ("ray", "dask"):
        pytest.importorskip({"ray": "ray", "dask": "distributed"}[backend])
    out = evaluate(AGENTS, SCENARIOS, episodes=2, seed=3, backend=backend, max_workers=2)
    pd.testing.assert_frame_equal(out, serial)


def test_trajectories_need_the_serial_backend() -> None:
    with pytest.raises(ValueError, match="backend='serial'"):
        evaluate(AGENTS, SCENARIOS[:1], backend="local", trajectories={})


def test_trajectories_are_filled_on_serial() -> None:
    runs: dict = {}
    df = evaluate(["colreg"], SCENARIOS[:2], trajectories=runs)
    assert sorted(runs) == sorted(("colreg", v) for v in df["variant"])
