"""The calibrated presets against their pilot cards (issue 3, item 6), and the calibration.

The card values are those of the thesis's appendix A (deep water), read from the presets' data
files; the simulated figures come from the standard trials (shiplab.analysis.manoeuvres, midship
point).
"""

from __future__ import annotations

import functools
import math

import pandas as pd
import pytest

from shiplab.analysis import calibration
from shiplab.analysis.calibration import FreeCoefficient
from shiplab.presets import pilot_cards
from tests.reference.published import THESIS_LIFEBOAT, THESIS_TANKER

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


CARDS = {"oil_tanker": THESIS_TANKER, "lifeboat": THESIS_LIFEBOAT}  # appendix A.1, A.2


@functools.cache
def _table(name: str) -> pd.DataFrame:
    return calibration.card_comparison(name, pilot_cards.load(name))


@pytest.mark.parametrize("name", SHIPS)
def test_comparison_table_has_every_figure(name: str) -> None:
    df = _table(name)
    card = pilot_cards.load(name)
    assert list(df.columns) == ["group", "card", "simulated", "error_pct", "unit"]
    assert set(FIGURES) <= set(df.index)
    assert (df["group"].str.startswith("telegraph")).sum() == len(card.telegraph)
    for fig in ("advance_m", "transfer_m", "tactical_diameter_m"):
        assert df.loc[fig, "card"] == CARDS[name][fig], fig  # the thesis's card, transcribed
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
