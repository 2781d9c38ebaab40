"""Pilot cards as data, and the calibrated presets against them (issue 3, items 5 and 6).

The card values are those of the thesis's appendix A (deep water), read from the presets' data
files; the simulated figures come from the standard trials (shiplab.analysis.manoeuvres, midship point).
"""

from __future__ import annotations

import functools
import math

import pandas as pd
import pytest

from shiplab.analysis import calibration
from shiplab.analysis.calibration import FreeCoefficient
from shiplab.presets import pilot_cards
from shiplab.presets.pilot_cards import PilotCard

SHIPS = ("oil_tanker", "lifeboat")
# Issue 3, item 6: every turning-circle figure, the crash stop's time and head reach and the
# steady speed of every ahead order within 3 % of the card, astern orders within 5 %.
TOL_PCT = {"turning": 3.0, "stopping": 3.0, "telegraph ahead": 3.0, "telegraph astern": 5.0}
# Not required by the issue (checks only): the tanker's wheelhouse poster gives 708.6 s and 9 kn
# (the speed may read 10 kn) for 360 deg; the calibrated model gives +8.6 % and +10.0 %, pinned
# here at the measured gap plus 1.5 points.
CHECK_GAP_PCT = {"turn_360_time_s": 10.1, "turn_360_speed_kn": 11.5}
FIGURES = (
    "advance_m",
    "transfer_m",
    "tactical_diameter_m",
    "stop_time_s",
    "head_reach_m",
)


@functools.cache
def _table(name: str) -> pd.DataFrame:
    return calibration.card_comparison(name, pilot_cards.load(name))


def test_load_reads_the_appendix_a_cards() -> None:
    tanker = pilot_cards.load("oil_tanker")
    assert isinstance(tanker, PilotCard) and tanker.propeller_type == "CPP"
    assert (tanker.turning.advance_m, tanker.turning.transfer_m) == (844.5, 501.9)
    assert tanker.turning.tactical_diameter_m == 1213.1 and tanker.turning.rudder_deg == 35.0
    assert tanker.stopping["FAH_to_FAS"].time_s == 355.6
    assert tanker.stopping["FAH_to_FAS"].head_reach_m == 1192.7
    assert len(tanker.telegraph) == 9 and tanker.telegraph[4].pitch_ratio == 0.37
    # a CPP's astern orders: positive shaft rpm, negative pitch -> negative revolutions here
    assert tanker.telegraph[5].rpm == 40.0 and tanker.telegraph[5].signed_rpm == -40.0
    boat = pilot_cards.load("lifeboat")
    assert boat.propeller_type == "FPP" and boat.turning.final_time_s is None
    assert [o.astern for o in boat.telegraph] == [False] * 4 + [True] * 4
    assert set(boat.stopping) == {"FAH_to_FAS", "HAH_to_HAS", "SAH_to_SAS"}
    assert {"oil_tanker", "lifeboat"} <= set(pilot_cards.names())


def test_a_preset_without_a_card_is_a_key_error() -> None:
    no_card = [n for n in ("kvlcc2_l7", "mariner_nomoto") if n not in pilot_cards.names()]
    assert no_card, "expected a preset without a pilot card"
    with pytest.raises(KeyError, match="no pilot card"):
        pilot_cards.load(no_card[0])


def test_telegraph_params_are_signed_rpm_and_speed() -> None:
    params = pilot_cards.load("oil_tanker").telegraph_params()
    assert params["telegraph_rpm_0"] == 103.7 and params["telegraph_speed_kn_0"] == 15.6
    assert params["telegraph_rpm_8"] == -88.2 and params["telegraph_speed_kn_8"] == -6.2


@pytest.mark.parametrize("name", SHIPS)
def test_comparison_table_has_every_figure(name: str) -> None:
    df = _table(name)
    card = pilot_cards.load(name)
    assert list(df.columns) == ["group", "card", "simulated", "error_pct", "unit"]
    assert set(FIGURES) <= set(df.index)
    assert (df["group"].str.startswith("telegraph")).sum() == len(card.telegraph)
    assert df.loc["advance_m", "card"] == card.turning.advance_m
    row = df.loc["head_reach_m"]
    assert row.error_pct == pytest.approx(100 * (row.simulated / row.card - 1))


@pytest.mark.parametrize("name", SHIPS)
@pytest.mark.parametrize("figure", FIGURES)
def test_calibrated_turning_and_stopping_within_3_pct(name: str, figure: str) -> None:
    row = _table(name).loc[figure]
    assert abs(row.error_pct) <= TOL_PCT[row.group], (figure, row.simulated, row.card)


@pytest.mark.parametrize("name", SHIPS)
def test_calibrated_telegraph_speeds(name: str) -> None:
    df = _table(name)
    tel = df[df["group"].str.startswith("telegraph")]
    for order, row in tel.iterrows():
        assert abs(row.error_pct) <= TOL_PCT[row.group], (order, row.simulated, row.card)
        assert math.copysign(1.0, row.simulated) == math.copysign(1.0, row.card)


def test_tanker_360_deg_checks_within_the_documented_gap() -> None:
    df = _table("oil_tanker")
    for figure, gap in CHECK_GAP_PCT.items():
        assert df.loc[figure, "group"] == "turning (check)"
        assert abs(df.loc[figure, "error_pct"]) <= gap, figure


def test_calibrate_recovers_a_perturbed_coefficient() -> None:
    """A one-coefficient fit from 30 % off returns to the shipped (calibrated) value."""
    from shiplab import presets

    card = pilot_cards.load("lifeboat")
    shipped = presets.load("lifeboat").ship["rudder_coef"]
    free = [FreeCoefficient("rudder_coef", 10.0, 1e5, log=True)]
    fit = calibration.calibrate(
        {"preset": "lifeboat", "rudder_coef": 1.3 * shipped}, card, free=free
    )
    assert fit.coefficients["rudder_coef"] == pytest.approx(shipped, rel=0.02)
    assert fit.ship["rudder_coef"] == fit.coefficients["rudder_coef"]
    assert fit.ship["model_params"]["telegraph_rpm_0"] == 1049.7
    assert fit.n_evaluations > 1 and fit.cost < 1e-3
    assert set(FIGURES) <= set(fit.table.index)
    assert fit.table.loc["advance_m", "error_pct"] == pytest.approx(
        _table("lifeboat").loc["advance_m", "error_pct"], abs=1.0
    )


def test_calibrate_needs_free_coefficients_for_other_models() -> None:
    with pytest.raises(ValueError, match="free coefficients"):
        calibration.calibrate("mariner_nomoto", pilot_cards.load("lifeboat"))
