"""The set-ups issue 18 names, as benchmark rows (regressions of the baseline agents)."""

from __future__ import annotations

import pytest

from shiplab import ScenarioBuilder, benchmark, presets
from shiplab.benchmark.runner import _evaluate
from shiplab.core.units import KNOT
from shiplab.scenario.schema import Scenario

NM = 1852.0


def _overtaking_dead_ahead(preset: str) -> Scenario:
    """The own ship at 80 % of top speed, a ship 1.8 NM dead ahead on its course at 70 % of it."""
    v = 0.8 * float(presets.load(preset).ship["speed_max_kn"])
    d = 1.8 * NM
    return (
        ScenarioBuilder(f"overtake_{preset}")
        .ship("own", preset=preset, position=(0.0, 0.0), heading_deg=0.0, speed_kn=v,
              destination=(4 * d, 0.0), autopilot=True)
        .ship("t1", preset=preset, position=(d, 0.0), heading_deg=0.0, speed_kn=0.7 * v,
              target_speed_kn=0.7 * v, destination=(8 * d, 0.0), autopilot=True)
        .simulation(dt_s=1.0, max_steps=int(12 * d / (v * KNOT)))
        .build()
    )  # fmt: skip


@pytest.mark.parametrize("preset", ["oil_tanker", "kvlcc2"])
def test_colreg_overtakes_dead_ahead_with_two_lengths(preset: str) -> None:
    """Issue 18 reported a 36 m pass for the KVLCC2 here (over 800 m for the tanker)."""
    suite = benchmark.suites()["overtaking"]
    row = _evaluate({"colreg": "colreg"}, [_overtaking_dead_ahead(preset)], suite, False).iloc[0]
    assert not row["collided_own"] and row["arrived"]
    assert row["min_gap_lengths"] >= benchmark.PASS_LENGTHS
