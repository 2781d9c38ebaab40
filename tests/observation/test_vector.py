"""The observation vector (shiplab.observation.vector) against hand-computed geometry."""

from __future__ import annotations

import math

import shiplab
from shiplab.core.layout import C
from shiplab.core.units import KNOT
from shiplab.observation.config import EnvConfig
from shiplab.observation.vector import obs_size, observation_names, observe

FLOAT32 = 1e-6  # observation entries are float32


def test_observation_layout_against_hand_geometry():
    # own ship north at 5 m/s; target 1000 m north and 1000 m east, heading west at 5 m/s:
    # relative velocity (-5, -5) m/s, TCPA = 2000 m^2/s / 50 m^2/s^2 = 200 s, CPA = 0
    sc = (
        shiplab.ScenarioBuilder("t")
        .ship(
            "own",
            preset="oil_tanker",
            position=(0, 0),
            heading_deg=0,
            speed_kn=5 / KNOT,
            destination=(3000, 0),
        )
        .ship("tgt", preset="oil_tanker", position=(1000, 1000), heading_deg=270, speed_kn=5 / KNOT)
        .build()
    )
    cfg = EnvConfig()
    obs = observe(shiplab.make_state(sc), 0, cfg)
    names = observation_names(cfg)
    o = dict(zip(names, obs.tolist(), strict=True))
    r = cfg.ais_range_m
    assert o["cos_psi"] == 1.0 and o["sin_psi"] == 0.0
    assert math.isclose(o["goal_dist"], 3000 / cfg.goal_range_m, abs_tol=FLOAT32)
    assert o["goal_cos"] == 1.0
    assert o["target0_present"] == 1.0
    assert math.isclose(o["target0_ahead"], 1000 / r, abs_tol=FLOAT32)
    assert math.isclose(o["target0_starboard"], 1000 / r, abs_tol=FLOAT32)
    assert math.isclose(o["target0_dist"], math.sqrt(2) * 1000 / r, abs_tol=FLOAT32)
    u_max = shiplab.make_state(sc).params.table[C.U_MAX, 0]
    assert math.isclose(o["target0_vel_ahead"], -5 / (2 * u_max), abs_tol=FLOAT32)
    assert math.isclose(o["target0_vel_starboard"], -5 / (2 * u_max), abs_tol=FLOAT32)
    assert math.isclose(o["target0_course_sin"], -1.0, abs_tol=FLOAT32)
    assert math.isclose(o["target0_cpa"], 0.0, abs_tol=FLOAT32)
    assert math.isclose(o["target0_tcpa"], 200 / cfg.tcpa_scale_s, abs_tol=FLOAT32)
    assert o["target1_present"] == 0.0 and o["target2_present"] == 0.0
    assert len(obs) == obs_size(cfg) == len(names)
