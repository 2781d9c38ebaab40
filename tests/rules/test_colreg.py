"""CPA/TCPA and the COLREG sectors (conventions of shared/reference/colreg.md)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from shiplab.rules.colreg import ColregSectors, Encounter, classify
from shiplab.rules.cpa import cpa_tcpa, pairwise_cpa, velocity_over_ground

CPA_TOL_M = 1e-9  # closed-form CPA against hand arithmetic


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
