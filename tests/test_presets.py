"""The shipped presets: loading, consistency with their pilot cards, and the fitted manoeuvres.

The fitted figures are measured here with a harness of their own (not the fitting script's);
test_fit_script_measures_like_the_tests checks that the two agree.
"""

from __future__ import annotations

import functools
import importlib.util
import math
import sys
from pathlib import Path
from typing import Any

import numpy as np
import pytest

import shiplab
from shiplab import presets
from shiplab.scenario.schema import Scenario, ShipSpec
from shiplab.units import CABLE_M, KNOT

SHIPS = ("oil_tanker", "lifeboat")
SHIP_FIELDS = (
    "length_m",
    "width_m",
    "mass_t",
    "speed_max_kn",
    "speed_min_kn",
    "rudder_max_deg",
    "rudder_area_m2",
    "rudder_coef",
    "rudder_hard_over_s",
    "prop_coef",
    "prop_diameter_m",
    "rpm_max",
    "rpm_min",
    "engine_reversal_s",
    "yaw_damping_per_s",
)
FIGURES = ("advance_m", "transfer_m", "tactical_diameter_m", "stop_time_s", "head_reach_m")

# Largest |simulated / card - 1| [%] of each fitted figure.  Measured with
# `python tools/fit_thesis_presets.py --check` on the shipped coefficients (oil tanker -5.9, +12.7,
# -10.3, -4.2, +4.2 %; lifeboat -6.5, +12.5, -8.7, +2.7, -3.3 %) plus 0.5 percentage points for
# floating-point and library-version noise.  The large turning errors are structural (the model
# has no sway; see the presets' notes), not loose fitting: test_fit_is_at_its_optimum checks that
# no other coefficients do better.
TOLERANCE_PCT: dict[str, dict[str, float]] = {
    "oil_tanker": {
        "advance_m": 6.4,
        "transfer_m": 13.3,
        "tactical_diameter_m": 10.8,
        "stop_time_s": 4.7,
        "head_reach_m": 4.7,
    },
    "lifeboat": {
        "advance_m": 7.0,
        "transfer_m": 13.0,
        "tactical_diameter_m": 9.3,
        "stop_time_s": 3.2,
        "head_reach_m": 3.8,
    },
}
# The oil tanker's 360 deg turn (wheelhouse poster 708.6 s, not fitted) takes 506.5 s (-28.5 %):
# a known gap of the model (too little speed loss in the turn), pinned at measured + 0.5 points.
TANKER_360_TIME_GAP_PCT = 29.0
# The shipped coefficients must be the optimum of the fit: a refit may lower the sum of squared
# relative errors by at most this fraction (the lifeboat's valley is flat; its fits from other
# starts differ by < 0.2 % in cost; rounding to 4 digits costs < 0.01 %).
OPTIMUM_COST_SLACK = 0.005
CARD_ROUNDING_M = 0.05  # the cards' metre values are their cable values rounded to 0.1 m
FIT_SCRIPT = Path(__file__).resolve().parents[1] / "tools" / "fit_thesis_presets.py"


def _wrap_pi(a: float) -> float:
    return (a + math.pi) % (2.0 * math.pi) - math.pi


def _first_crossing(level: float, rising: np.ndarray, values: np.ndarray) -> float:
    k = int(np.argmax(rising >= level))
    assert rising[k] >= level, "the run never reached the level"
    w = (level - rising[k - 1]) / (rising[k] - rising[k - 1])
    return float(values[k - 1] + w * (values[k] - values[k - 1]))


@functools.cache
def _manoeuvres(name: str) -> dict[str, float]:
    """Turning circle (35 deg starboard) and crash stop (full astern) from full ahead, 1 s steps."""
    speed = presets.load(name).ship["speed_max_kn"]
    spec: dict[str, Any] = {"preset": name, "position": (0.0, 0.0), "speed_kn": speed}
    state = shiplab.make_state(
        [
            Scenario(name="turn", ships=[ShipSpec(id="turn", **spec)]),
            Scenario(name="stop", ships=[ShipSpec(id="stop", **spec)]),
        ]
    )
    state = shiplab.step(
        state, shiplab.Controls(rudder=[math.radians(35.0), np.nan], engine=[np.nan, -1.0])
    )
    rows = [(0.0, 0.0, 0.0, 0.0, 0.0, speed * KNOT)]  # t, turned, x, y (turn), x, u (stop)
    turned, psi = 0.0, 0.0
    while turned < math.pi or rows[-1][5] > 0.0:
        turned += _wrap_pi(float(state.psi[0]) - psi)
        psi = float(state.psi[0])
        rows.append((state.t, turned, state.x[0], state.y[0], state.x[1], state.u[1]))
        assert state.t < 10_000, "manoeuvre did not finish"
        state = shiplab.step(state)
    t, h, x, y, xs, us = (np.array(c, dtype=float) for c in zip(*rows, strict=True))
    return {
        "advance_m": _first_crossing(0.5 * math.pi, h, x),
        "transfer_m": _first_crossing(0.5 * math.pi, h, y),
        "tactical_diameter_m": _first_crossing(math.pi, h, y),
        "stop_time_s": _first_crossing(0.0, -us, t),
        "head_reach_m": _first_crossing(0.0, -us, xs),
    }


def _card_figures(name: str) -> dict[str, float]:
    card = presets.load(name).pilot_card
    tc, stop = card["turning_circle"], card["stopping"]["FAH_to_FAS"]
    return {
        "advance_m": tc["advance_m"],
        "transfer_m": tc["transfer_m"],
        "tactical_diameter_m": tc["tactical_diameter_m"],
        "stop_time_s": stop["time_s"],
        "head_reach_m": stop["head_reach_m"],
    }


def _fit_script() -> Any:
    spec = importlib.util.spec_from_file_location("fit_thesis_presets", FIT_SCRIPT)
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module  # dataclasses need the module registered
    spec.loader.exec_module(module)
    return module


def test_names_lists_both_presets() -> None:
    assert {"oil_tanker", "lifeboat"} <= set(presets.names())
    assert presets.names() == sorted(presets.names())


def test_unknown_preset_is_a_key_error() -> None:
    with pytest.raises(KeyError, match="unknown preset"):
        presets.load("no_such_ship")


@pytest.mark.parametrize("name", SHIPS)
def test_load_returns_every_ship_field(name: str) -> None:
    p = presets.load(name)
    assert p.name == name
    assert p.description and p.notes
    assert set(SHIP_FIELDS) <= set(p.ship)
    for key in SHIP_FIELDS:
        assert isinstance(p.ship[key], float) and math.isfinite(p.ship[key]), key
    assert p.ship["speed_min_kn"] < 0 < p.ship["speed_max_kn"]
    assert p.ship["rpm_min"] < 0 < p.ship["rpm_max"]
    p.ship["length_m"] = -1.0  # load() hands out a copy
    assert presets.load(name).ship["length_m"] > 0


@pytest.mark.parametrize("name", SHIPS)
def test_ship_fields_agree_with_the_pilot_card(name: str) -> None:
    p = presets.load(name)
    ship, card = p.ship, p.pilot_card
    full_ahead, full_astern = card["telegraph"][0], card["telegraph"][-1]
    assert ship["length_m"] == card["length_overall_m"]
    assert ship["width_m"] == card["breadth_m"]
    assert ship["mass_t"] == card["displacement_t"]
    assert ship["speed_max_kn"] == full_ahead["speed_kn"]
    assert ship["rpm_max"] == full_ahead["rpm"]
    assert ship["speed_min_kn"] == full_astern["speed_kn"]
    assert ship["rpm_min"] == -abs(full_astern["rpm"])
    assert ship["rudder_max_deg"] == card["steering"]["rudder_max_deg"]
    assert ship["rudder_hard_over_s"] == card["steering"]["hard_over_to_hard_over_s"]
    assert ship["engine_reversal_s"] == card["main_engine"]["emergency_FAH_to_FAS_s"]
    for row in card["telegraph"]:
        assert set(row) == {"order", "speed_kn", "power_kw", "rpm", "pitch_ratio"}


@pytest.mark.parametrize("name", SHIPS)
def test_card_metres_are_its_cables(name: str) -> None:
    card = presets.load(name).pilot_card
    assert card["cable_m"] == CABLE_M
    tc = card["turning_circle"]
    for fig in ("advance", "transfer", "tactical_diameter"):
        assert abs(tc[f"{fig}_m"] - tc[f"{fig}_cbl"] * CABLE_M) <= CARD_ROUNDING_M, fig
    for row in ("FAH_to_FAS", "HAH_to_HAS", "SAH_to_SAS"):
        stop = card["stopping"][row]
        assert stop["time_s"] > 0
        assert abs(stop["head_reach_m"] - stop["head_reach_cbl"] * CABLE_M) <= CARD_ROUNDING_M, row


@pytest.mark.parametrize("name", presets.names())
def test_every_preset_builds_a_state_at_steady_full_ahead(name: str) -> None:
    ship = presets.load(name).ship
    sc = Scenario(
        name="t",
        ships=[ShipSpec(id="a", preset=name, position=(0, 0), speed_kn=ship["speed_max_kn"])],
    )
    s0 = shiplab.make_state(sc)
    assert s0.n_ships == 1
    assert s0.u[0] == pytest.approx(ship["speed_max_kn"] * KNOT)
    assert s0.n[0] == pytest.approx(ship["rpm_max"] / 60.0)
    s = s0
    for _ in range(60):
        s = shiplab.step(s)
    # the derived drag holds full ahead at the card's speed, straight on
    assert s.u[0] == pytest.approx(ship["speed_max_kn"] * KNOT, rel=1e-9)
    assert s.x[0] == pytest.approx(60.0 * ship["speed_max_kn"] * KNOT, rel=1e-9)
    assert s.y[0] == 0.0


@pytest.mark.parametrize("name", SHIPS)
@pytest.mark.parametrize("figure", FIGURES)
def test_fitted_preset_reproduces_the_card(name: str, figure: str) -> None:
    sim, card = _manoeuvres(name)[figure], _card_figures(name)[figure]
    error_pct = 100.0 * (sim / card - 1.0)
    assert abs(error_pct) <= TOLERANCE_PCT[name][figure], f"{figure}: {sim:.1f} vs card {card}"


@pytest.fixture(scope="module")
def fit_script() -> Any:
    return _fit_script()


@pytest.mark.parametrize("name", SHIPS)
def test_fit_script_measures_like_the_tests(name: str, fit_script: Any) -> None:
    theirs = fit_script.measure(name)
    for figure, ours in _manoeuvres(name).items():
        assert theirs[figure] == pytest.approx(ours, rel=1e-9), figure


def test_tanker_360_turn_gap_is_as_documented(fit_script: Any) -> None:
    card = presets.load("oil_tanker").pilot_card["turning_circle"]["final_time_s"]
    sim = fit_script.measure("oil_tanker")["turn_360_time_s"]
    assert sim < card  # the model turns too fast (it keeps too much speed)
    assert abs(100.0 * (sim / card - 1.0)) <= TANKER_360_TIME_GAP_PCT


@pytest.mark.parametrize("name", SHIPS)
def test_fit_is_at_its_optimum(name: str, fit_script: Any) -> None:
    card = _card_figures(name)
    errors = np.array([_manoeuvres(name)[k] / card[k] - 1.0 for k in FIGURES])
    refit = fit_script.fit(name)
    refit_errors = np.array([refit.simulated[k] / card[k] - 1.0 for k in FIGURES])
    shipped, best = float(np.sum(errors**2)), float(np.sum(refit_errors**2))
    assert shipped <= best * (1.0 + OPTIMUM_COST_SLACK), (refit.coefficients, shipped, best)
