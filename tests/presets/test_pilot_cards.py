"""Pilot cards as data (issue 3, item 5): the thesis's appendix A cards read from the presets.

The calibrated presets against these cards are tested in tests/analysis/test_calibration.py.
"""

from __future__ import annotations

import pytest

from shiplab.presets import pilot_cards
from shiplab.presets.pilot_cards import PilotCard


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
