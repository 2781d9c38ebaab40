"""The lat/lon graticule and the replay ships, as the views receive them.

The places of the lines are checked against the ellipsoid by hand (WGS84 radii of curvature),
not against the projection code that made them.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

import shiplab
from shiplab.replay import Timeline
from shiplab.replay.graticule import MIN_SPACING_PX, graticule, pick_level
from shiplab.replay.static import is_replay_ship
from shiplab.scenario.schema import ShipSpec
from tests.helpers import on_the_earth

A_M = 6378137.0  # WGS84 semi-major axis
E2 = 0.00669437999014  # WGS84 first eccentricity squared
LAT0, LON0 = 40.7, -74.0  # New York Harbor: 40°42'N 074°00'W


def _radii(lat_deg: float) -> tuple[float, float]:
    """Meridional (M) and prime-vertical (N) radii of curvature [m] at ``lat_deg``."""
    w = 1.0 - E2 * math.sin(math.radians(lat_deg)) ** 2
    return A_M * (1.0 - E2) / w**1.5, A_M / math.sqrt(w)


def _level(levels: list, step_min: float) -> dict:
    return next(lv for lv in levels if lv["step_min"] == step_min)


def test_graticule_lines_lie_where_the_ellipsoid_puts_them():
    levels = graticule((LAT0, LON0), (-3000.0, 3000.0, -3000.0, 3000.0))
    one = _level(levels, 1.0)
    lat = {line["label"]: np.asarray(line["points"]) for line in one["lat"]}
    lon = {line["label"]: np.asarray(line["points"]) for line in one["lon"]}
    assert list(lat) == ["40°41'N", "40°42'N", "40°43'N"]  # 3 km each way: 1.6' of latitude
    assert list(lon) == ["074°02'W", "074°01'W", "074°00'W", "073°59'W", "073°58'W"]
    m_radius, n_radius = _radii(LAT0)
    arc_1min = m_radius * math.radians(1.0 / 60.0)  # one minute of latitude, about 1851 m
    # on the central meridian (y = 0) the parallels stand at the meridian arc from the origin
    for label, minutes in (("40°41'N", -1), ("40°42'N", 0), ("40°43'N", 1)):
        p = lat[label]
        x_at_0 = float(np.interp(0.0, p[:, 1], p[:, 0]))
        assert x_at_0 == pytest.approx(minutes * arc_1min, abs=0.5)
    # on the origin's parallel (x = 0) a meridian 1' west stands N cos(lat) dlon west
    p = lon["074°01'W"]
    y_at_0 = float(np.interp(0.0, p[:, 0], p[:, 1]))  # points run south to north
    assert y_at_0 == pytest.approx(
        -n_radius * math.cos(math.radians(LAT0)) * math.radians(1 / 60), abs=0.5
    )
    assert one["spacing_m"][0] == pytest.approx(arc_1min, rel=2e-3)  # 1852 m nominal


def test_zoom_picks_the_step_whose_lines_stand_clear():
    levels = graticule((LAT0, LON0), (-20000.0, 20000.0, -20000.0, 20000.0))
    for m_per_px in (1.0, 5.0, 20.0):
        lv = pick_level(levels, m_per_px)
        assert lv is not None and min(lv["spacing_m"]) / m_per_px >= MIN_SPACING_PX
        finer = [x for x in levels if x["step_min"] < lv["step_min"]]
        assert all(min(x["spacing_m"]) / m_per_px < MIN_SPACING_PX for x in finer)
    # 40 km across: 0.2' (370 m) would take 108 parallels, over MAX_LINES (80), so 0.5' is
    # the finest offered and 1 m/px takes it; 20 m/px: 2' meridians (2.8 km, 140 px) stand clear
    # where 1' (1.4 km, 70 px) would not
    assert [lv["step_min"] for lv in levels][-1] == 0.5
    assert pick_level(levels, 1.0)["step_min"] == 0.5
    assert pick_level(levels, 20.0)["step_min"] == 2.0
    assert graticule(None, (0.0, 1.0, 0.0, 1.0)) == []


def test_player_scene_carries_graticule_and_replay_flags():
    sc = (
        shiplab.ScenarioBuilder("ny")
        .ship("own", preset="lifeboat", position=(0, 0), speed_kn=6)
        .build()
    )
    geo = on_the_earth(sc, LAT0, LON0, replay_at=(500.0, 500.0))
    static = Timeline.from_source(shiplab.simulate(geo, steps=3)).static
    assert static.origin == (LAT0, LON0)
    assert static.replay.tolist() == [False, True]
    from shiplab.widgets import Player

    scene = Player(shiplab.simulate(geo, steps=3)).canvas.scene
    assert scene["replay"] == [False, True]
    labels = [line["label"] for lv in scene["graticule"] for line in lv["lat"]]
    assert "40°42'N" in labels  # the origin's own parallel
    plain = Player(shiplab.simulate(sc, steps=3)).canvas.scene
    assert plain["graticule"] == [] and plain["replay"] == [False]


def test_replay_ship_is_decided_by_agent_or_model():
    base = {"id": "a", "preset": "lifeboat", "position": (0.0, 0.0)}
    assert is_replay_ship(ShipSpec(**base, agent="ais_replay"))
    assert not is_replay_ship(ShipSpec(**base))
    assert is_replay_ship(ShipSpec.model_construct(**base, agent=None, model="track"))
