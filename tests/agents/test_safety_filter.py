"""The predictive safety filter (issue 18 item 4): unsafe heading orders replaced, safe ones kept."""

from __future__ import annotations

import numpy as np
import pytest

import shiplab
from shiplab import agents
from shiplab.agents import SafetyFilter
from shiplab.agents.loop import AgentLoop
from shiplab.analysis.metrics import min_hull_gap

LIFEBOAT_L = 16.0  # the lifeboat preset's length [m] (checked below)


def _head_on(offset_m: float = 0.0) -> shiplab.Scenario:
    """Two lifeboats on reciprocal courses 1 km apart, the target ``offset_m`` to starboard."""
    return (
        shiplab.ScenarioBuilder("head_on_lifeboats")
        .ship("own", preset="lifeboat", position=(0, 0), heading_deg=0, speed_kn=6)
        .ship("target", preset="lifeboat", position=(1000, offset_m), heading_deg=180, speed_kn=6)
        .simulation(dt_s=1.0, max_steps=400)
        .build()
    )


def _run(sc: shiplab.Scenario, agent: object) -> shiplab.Trajectory:
    return shiplab.simulate(sc, agents=AgentLoop([sc], overrides={"own": agent}))


def test_the_filter_turns_a_keep_course_ship_clear_of_a_head_on_collision() -> None:
    sc = _head_on()
    plain = _run(sc, agents.make("keep_course"))
    i = plain.params.index_of("own", sc.name)
    assert plain.params.length[i] == LIFEBOAT_L
    # on one line at 6 kn each the bows meet after 1000 m / (2 x 3.09 m/s), about 162 s
    assert min_hull_gap(plain.stack, plain.params, i) == 0.0
    f = SafetyFilter("keep_course")
    safe = _run(sc, f)
    gap = min_hull_gap(safe.stack, safe.params, i)
    assert gap >= 1.0 * LIFEBOAT_L, gap  # the benchmark's one-length target
    assert 0 < f.overrides <= f.checks
    # it turned the ship away: to starboard on this tie (a head-on pass, Rule 14's side)
    psi = np.unwrap(safe.stack[:, 2, i])
    assert psi.max() > np.radians(5.0) and psi.min() > -np.radians(1.0)


def test_a_safe_order_passes_unchanged() -> None:
    # the target 2 km to starboard never comes near: the filter checks and changes nothing
    sc = _head_on(offset_m=2000.0)
    plain = _run(sc, agents.make("keep_course"))
    f = SafetyFilter("keep_course")
    filtered = _run(sc, f)
    assert f.checks > 10 and f.overrides == 0
    np.testing.assert_array_equal(plain.stack, filtered.stack)


def test_bad_settings_name_the_field() -> None:
    with pytest.raises(ValueError, match="'safe_lengths'"):
        SafetyFilter("keep_course", safe_lengths=0.0)
    with pytest.raises(ValueError, match="'agent' names no registered agent"):
        SafetyFilter("no_such_agent")
    with pytest.raises(ValueError, match="'agent' must be"):
        SafetyFilter(42)


def test_the_shipped_filtered_agent_is_registered() -> None:
    agent = agents.make("ppo_multiship_safe")
    assert agents.agent_name(agent) == "ppo_multiship_safe"
    # the filter tries the learned agent's own discrete heading changes
    np.testing.assert_allclose(
        np.degrees(agent.changes), agent.agent.config.heading_changes_deg, atol=1e-12
    )
    assert agent.interval_s == agent.agent.hold_s == 10.0
