"""Encounter analysis (CPA/TCPA, COLREG sectors) and the rule-based COLREG agent (issue 5a)."""

from __future__ import annotations

import math

import numpy as np
import pytest

import shiplab
from shiplab.agents import ColregAgent
from shiplab.agents.loop import AgentLoop
from shiplab.analysis import (
    ColregSectors,
    Encounter,
    classify,
    cpa_tcpa,
    encounters,
    episode_metrics,
    pairwise_cpa,
    relative_bearing,
    velocity_over_ground,
)
from shiplab.training.evaluation import random_encounters, standard_scenarios

CPA_TOL_M = 1e-9  # closed-form CPA against hand arithmetic
ALTERATION_DEG = 5.0  # a heading change above this counts as an alteration
RANDOM_PASS_RATE = 0.95  # issue 5: >= 95 % of randomised two-ship encounters


# --- CPA / TCPA ------------------------------------------------------------------------------
def test_cpa_of_crossing_ships_by_hand() -> None:
    # own at the origin going north at 5 m/s; target 1000 m east going west at 5 m/s, 400 m
    # north: relative velocity (-5, -5), relative position (400, 1000).
    # tcpa = -(p.w)/|w|^2 = (2000 + 5000) / 50 = 140 s; miss vector (400-700, 1000-700) = (-300, 300)
    p = np.array([400.0, 1000.0])
    w = np.array([-5.0, -5.0])
    dcpa, tcpa = cpa_tcpa(p, w)
    assert float(tcpa) == pytest.approx(140.0, abs=CPA_TOL_M)
    assert float(dcpa) == pytest.approx(math.hypot(300.0, 300.0), abs=CPA_TOL_M)


def test_cpa_opening_and_parallel() -> None:
    dcpa, tcpa = cpa_tcpa(
        np.array([[1000.0, 0.0], [0.0, 200.0]]), np.array([[10.0, 0.0], [0.0, 0.0]])
    )
    assert tcpa[0] == pytest.approx(-100.0)  # opening: the CPA is behind
    assert dcpa[0] == pytest.approx(0.0, abs=CPA_TOL_M)
    assert tcpa[1] == 0.0 and dcpa[1] == pytest.approx(200.0)  # same velocity: distance stays


def test_pairwise_cpa_is_antisymmetric_in_time_and_symmetric_in_distance() -> None:
    rng = np.random.default_rng(3)
    pos = rng.uniform(-5000, 5000, (5, 2))
    vel = rng.uniform(-8, 8, (5, 2))
    dist, dcpa, tcpa = pairwise_cpa(pos, vel)
    assert np.allclose(dist, dist.T) and np.allclose(dcpa, dcpa.T) and np.allclose(tcpa, tcpa.T)
    assert np.allclose(np.diag(dist), 0.0)
    d01, t01 = cpa_tcpa(pos[1] - pos[0], vel[1] - vel[0])
    assert dcpa[0, 1] == pytest.approx(float(d01)) and tcpa[0, 1] == pytest.approx(float(t01))


def test_velocity_over_ground_frames() -> None:
    # heading east (90 deg) with 2 m/s surge and 1 m/s sway to starboard: east 2, south 1
    v = velocity_over_ground(math.pi / 2, 2.0, 1.0)
    assert v == pytest.approx([-1.0, 2.0])


# --- classification (sector conventions of shared/reference/colreg.md) -----------------------
@pytest.mark.parametrize(
    ("beta_deg", "alpha_deg", "expected"),
    [
        (3.0, -3.0, Encounter.HEAD_ON),  # DNV: |beta| <= 5 and |alpha| <= 5
        (-4.9, 4.9, Encounter.HEAD_ON),
        (30.0, -60.0, Encounter.CROSSING_GIVE_WAY),  # target on our starboard bow
        (100.0, -20.0, Encounter.CROSSING_GIVE_WAY),  # forward of 22.5 deg abaft the beam
        (-30.0, 60.0, Encounter.CROSSING_STAND_ON),  # target on our port side
        (10.0, 170.0, Encounter.OVERTAKING),  # we are in its sternlight sector (> 112.5)
        (-170.0, 10.0, Encounter.OVERTAKEN),  # it is in our sternlight sector
        (120.0, -120.0, Encounter.NONE),  # both abaft the other's beam: opening, no situation
    ],
)
def test_classify_sectors(beta_deg: float, alpha_deg: float, expected: Encounter) -> None:
    got = classify(np.radians(beta_deg), np.radians(alpha_deg))
    assert Encounter(int(got)) == expected


def test_sternlight_limit_is_112_5_deg() -> None:
    # Rule 13(b): coming up from more than 22.5 deg abaft the beam (beta > 112.5 deg)
    just_abaft = classify(np.radians(-112.6), np.radians(10.0))
    just_forward = classify(np.radians(-112.4), np.radians(10.0))
    assert Encounter(int(just_abaft)) == Encounter.OVERTAKEN
    assert Encounter(int(just_forward)) == Encounter.CROSSING_STAND_ON


def test_sectors_are_configurable() -> None:
    beta, alpha = np.radians(5.5), np.radians(-5.5)
    assert Encounter(int(classify(beta, alpha))) == Encounter.CROSSING_GIVE_WAY  # DNV 5 deg
    teaching = ColregSectors.teaching()  # 6 deg head-on cone
    assert Encounter(int(classify(beta, alpha, teaching))) == Encounter.HEAD_ON
    wide = ColregSectors(head_on_deg=22.5)
    assert Encounter(int(classify(np.radians(20.0), np.radians(-20.0), wide))) == Encounter.HEAD_ON


def test_classify_is_vectorised_and_mirror_consistent() -> None:
    rng = np.random.default_rng(11)
    beta = rng.uniform(-math.pi, math.pi, (50, 4))
    alpha = rng.uniform(-math.pi, math.pi, (50, 4))
    own = classify(beta, alpha)
    other = classify(alpha, beta)  # the same pair seen from the target
    assert own.shape == (50, 4)
    dual = {
        Encounter.HEAD_ON: Encounter.HEAD_ON,
        Encounter.CROSSING_GIVE_WAY: Encounter.CROSSING_STAND_ON,
        Encounter.CROSSING_STAND_ON: Encounter.CROSSING_GIVE_WAY,
        Encounter.OVERTAKING: Encounter.OVERTAKEN,
        Encounter.OVERTAKEN: Encounter.OVERTAKING,
    }
    for a, b in zip(own.ravel(), other.ravel(), strict=True):
        if Encounter(int(a)) in dual:
            assert Encounter(int(b)) == dual[Encounter(int(a))]


# --- encounter table and record columns ------------------------------------------------------
def test_encounter_table_and_records_of_the_thesis_files() -> None:
    expected = {
        "head_on": "head_on",
        "overtaking": "overtaking",
        "crossing_left": "crossing_stand_on",
        "crossing_right": "crossing_give_way",
    }
    for sc in standard_scenarios():
        traj = shiplab.simulate(sc, steps=5)
        table = encounters(traj)
        first = table[(table["step"] == 0) & (table["ship"] == "own")].iloc[0]
        assert first["encounter"] == expected[sc.name]
        rec = traj.to_dataframe()
        row = rec[(rec["step"] == 0) & (rec["ship"] == "own")].iloc[0]
        assert row["encounter_closest"] == expected[sc.name]
        assert row["cpa_closest_m"] == pytest.approx(first["cpa_m"])
        assert row["tcpa_closest_s"] == pytest.approx(first["tcpa_s"])
    # head-on by hand: 7000 m apart, closing at 2 x 12 kn; 30 m offset
    sc = standard_scenarios()[0]
    t0 = encounters(shiplab.simulate(sc, steps=1)).iloc[0]
    closing = 2 * 12 * 1852 / 3600
    assert t0["tcpa_s"] == pytest.approx(7000 / closing, rel=1e-9)
    assert t0["cpa_m"] == pytest.approx(30.0, abs=1e-6)


def test_record_columns_round_trip_csv(tmp_path) -> None:  # type: ignore[no-untyped-def]
    traj = shiplab.simulate(standard_scenarios()[3], steps=3)
    df = traj.to_dataframe()
    back = shiplab.load_records(traj.save(tmp_path / "r.csv"))
    assert back["encounter_closest"].tolist() == df["encounter_closest"].tolist()
    assert np.allclose(back["cpa_closest_m"], df["cpa_closest_m"])


# --- the COLREG agent -------------------------------------------------------------------------
def _run(scenarios: list, agent: ColregAgent) -> shiplab.Trajectory:  # type: ignore[type-arg]
    steps = 2 * max(s.simulation.max_steps for s in scenarios)
    return shiplab.simulate(
        scenarios, steps=steps, agents=AgentLoop(scenarios, overrides={"own": agent})
    )


def _first_alteration_deg(traj: shiplab.Trajectory, i: int) -> float:
    psi = np.degrees(np.unwrap(traj.stack[:, 2, i]))
    change = psi - psi[0]
    big = np.nonzero(np.abs(change) > ALTERATION_DEG)[0]
    return float(change[big[0]]) if big.size else 0.0


@pytest.fixture(scope="module")
def thesis_runs() -> tuple[list, shiplab.Trajectory, ColregAgent]:  # type: ignore[type-arg]
    agent = ColregAgent()
    scs = standard_scenarios()
    return scs, _run(scs, agent), agent


def test_colreg_agent_clears_the_four_thesis_encounters(thesis_runs) -> None:  # type: ignore[no-untyped-def]
    scs, traj, agent = thesis_runs
    p = traj.params
    for sc in scs:
        i, j = p.index_of("own", sc.name), p.index_of("target", sc.name)
        m = episode_metrics(traj.stack, traj.times, p, i)
        safe = agent.safe_lengths * max(p.length[i], p.length[j])  # 2 x 235 m
        assert not m["collision"], sc.name
        assert m["min_distance_m"] > safe, (sc.name, m["min_distance_m"])
        assert m["success"], sc.name  # and it reaches its destination
        assert m["colreg_violations"] == 0, sc.name


def test_colreg_agent_turns_to_starboard(thesis_runs) -> None:  # type: ignore[no-untyped-def]
    _, traj, _ = thesis_runs
    p = traj.params
    for name in ("head_on", "crossing_right", "overtaking"):  # Rule 14, Rule 15 give-way, 13
        alt = _first_alteration_deg(traj, p.index_of("own", name))
        assert alt > 0.0, (name, alt)


def test_colreg_agent_stands_on_then_acts_to_starboard(thesis_runs) -> None:  # type: ignore[no-untyped-def]
    _, traj, _ = thesis_runs
    p = traj.params
    i = p.index_of("own", "crossing_left")
    psi = np.degrees(np.unwrap(traj.stack[:, 2, i]))
    moved = np.nonzero(np.abs(psi - psi[0]) > ALTERATION_DEG)[0]
    # Rule 17(a)(i): course kept for the first minutes (t_cpa was 567 s, the agent waits until
    # it is below 12 L/u = 457 s); Rule 17(c): then never to port for a ship on the port side
    assert traj.times[moved[0]] > 100.0
    assert _first_alteration_deg(traj, i) > 0.0


def test_colreg_agent_on_randomised_encounters() -> None:
    scs = random_encounters(40, seed=5, preset="lifeboat")
    agent = ColregAgent()
    traj = _run(scs, agent)
    p = traj.params
    passed = 0
    for sc in scs:
        i, j = p.index_of("own", sc.name), p.index_of("target", sc.name)
        m = episode_metrics(traj.stack, traj.times, p, i)
        safe = agent.safe_lengths * max(p.length[i], p.length[j])
        passed += int((not m["collision"]) and m["min_distance_m"] > safe)
        rel = traj.stack[0, 0:2, j] - traj.stack[0, 0:2, i]
        beta = relative_bearing(rel, traj.stack[0, 2, i])
        alpha = relative_bearing(-rel, traj.stack[0, 2, j])
        kind = Encounter(int(classify(beta, alpha)))
        if kind in (Encounter.HEAD_ON, Encounter.CROSSING_GIVE_WAY):
            alt = _first_alteration_deg(traj, i)
            assert alt >= 0.0, (sc.name, kind, alt)  # never to port first
    assert passed / len(scs) >= RANDOM_PASS_RATE, passed


def test_colreg_agent_is_pure_and_keeps_memory_in_state() -> None:
    sc = standard_scenarios()[0]
    s = shiplab.make_state(sc)
    for _ in range(3):
        s = shiplab.step(s, None)
    agent = ColregAgent()
    from shiplab.agents import AgentObservation, ColregMemory

    obs = AgentObservation(state=s, index=0)
    a1, m1 = agent.predict(obs)
    a2, m2 = agent.predict(obs)
    assert a1 == a2 and m1 == m2 and isinstance(m1, ColregMemory)
    assert m1.roles and Encounter(m1.roles[0][1]) == Encounter.HEAD_ON
    assert a1 is not None and a1.heading is not None
    # alteration to starboard of the 0 deg route heading
    assert 0.0 < math.degrees(a1.heading) < 90.0
