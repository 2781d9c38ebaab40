"""Every preset stays finite at every end of the sea's documented ranges (issue 32: waves of
30 m at a period of 1 s, inside the ranges, once made the lifeboat's state NaN at step 45).
Waves steeper than the breaking limit (H <= g T^2 / (14 pi), Michell 1893) are refused."""

from __future__ import annotations

import math

import numpy as np
import pytest

import shiplab
from shiplab.core.layout import F
from shiplab.scenario import ScenarioError, parse_scenarios
from shiplab.scenario.limits import RANGES
from shiplab.scenario.schema import max_wave_height

KN_MAX = RANGES["speed_kn"][1]
H_MAX, (T_MIN, T_MAX) = RANGES["height_m"][1], RANGES["period_s"]
DEPTH_MIN = RANGES["depth_m"][0]


def _t_for(height: float) -> float:
    """The shortest period of waves of ``height`` (hand calculation of the breaking limit)."""
    return math.sqrt(height * 7.0 * 2.0 * math.pi / 9.81) * (1 + 1e-9)


ENDS = {
    "current at its top speed": {"current": {"speed_kn": KN_MAX, "direction_deg": 90}},
    "wind at its top speed, gusting": {
        "wind": {"speed_kn": KN_MAX, "direction_deg": 270, "gusts": {"model": "davenport"}}
    },
    "the highest waves at their shortest period": {
        "waves": {"height_m": H_MAX, "period_s": _t_for(H_MAX), "direction_deg": 270}
    },
    "the highest waves at the longest period": {
        "waves": {"height_m": H_MAX, "period_s": T_MAX, "direction_deg": 90}
    },
    "the shortest period at its highest waves": {
        "waves": {"height_m": max_wave_height(T_MIN), "period_s": T_MIN, "direction_deg": 0}
    },
    "the shallowest water": {"depth_m": DEPTH_MIN},
    "everything at once": {
        "current": {"speed_kn": KN_MAX},
        "wind": {"speed_kn": KN_MAX, "direction_deg": 180},
        "waves": {"height_m": H_MAX, "period_s": _t_for(H_MAX)},
        "depth_m": RANGES["depth_m"][1],
    },
}


def test_the_breaking_limit_by_hand() -> None:
    assert _t_for(30.0) == pytest.approx(11.6, abs=0.05)  # sqrt(30 * 14 pi / 9.81)
    assert max_wave_height(1.0) == pytest.approx(9.81 / (14 * math.pi))  # 0.223 m
    with pytest.raises(ScenarioError, match=r"field 'waves.height_m': waves of 30 m at a period"):
        parse_scenarios(
            {
                "scenarios": {
                    "s": {"ships": [{"id": "a", "preset": "lifeboat", "position": [0, 0]}]}
                },
                "environment": {"waves": {"height_m": 30, "period_s": 1}},
            }
        )


@pytest.mark.parametrize("preset", shiplab.presets.names())
def test_every_preset_stays_finite_at_every_range_end(preset: str) -> None:
    u_max = float(shiplab.presets.load(preset).ship["speed_max_kn"])
    ship = {"id": "a", "preset": preset, "position": [0, 0], "speed_kn": min(5.0, 0.8 * u_max)}
    ship["orders"] = [{"at_s": 30, "rudder_deg": 20}]
    for name, env in ENDS.items():
        sc = parse_scenarios({"scenarios": {"s": {"ships": [ship]}}, "environment": env})["s"]
        s = shiplab.make_state(sc)
        for _ in range(300):
            s = shiplab.step(s, None)  # raises NonFiniteStateError naming the ship if it breaks
        motion = s.data[[F.X, F.Y, F.PSI, F.U, F.V, F.R]]  # order rows may be NaN: no order
        assert np.isfinite(motion).all(), (preset, name)
