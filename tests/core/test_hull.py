"""Hull outlines: true length and width, pivot point one third of the length behind the bow."""

from __future__ import annotations

import math

import numpy as np
import pytest

import shiplab
from shiplab.core.hull import hull_polygons, state_hull_corners
from shiplab.scenario.schema import Scenario, ShipSpec


def _state(heading_deg: float) -> shiplab.SimState:
    ships = (
        ShipSpec(id="t", preset="oil_tanker", position=(100.0, 200.0), heading_deg=heading_deg),
        ShipSpec(id="b", preset="lifeboat", position=(-50.0, 0.0), heading_deg=heading_deg),
    )
    return shiplab.make_state(Scenario(name="g", ships=ships))


@pytest.mark.parametrize("heading_deg", [0.0, 37.0, 90.0, 213.0])
def test_hull_has_the_ships_length_width_and_area(heading_deg):
    polys = hull_polygons(_state(heading_deg))
    for poly, (length, width) in zip(polys, [(235.0, 42.0), (16.0, 5.34)], strict=True):
        assert poly.is_valid
        assert poly.area == pytest.approx(length * width, rel=1e-12)
        assert poly.length == pytest.approx(2 * (length + width), rel=1e-12)


def test_pivot_point_is_a_third_of_the_length_behind_the_bow():
    # heading 090 (east): bow corners lie L/3 east of the pivot, stern corners 2L/3 west
    c = state_hull_corners(_state(90.0))[0]
    x0, y0, length, width = 100.0, 200.0, 235.0, 42.0
    bow_y = c[:2, 1]
    stern_y = c[2:, 1]
    assert np.allclose(bow_y, y0 + length / 3)
    assert np.allclose(stern_y, y0 - 2 * length / 3)
    # bow-port corner is to the north of the centre line when heading east
    assert c[0, 0] == pytest.approx(x0 + width / 2)
    assert c[1, 0] == pytest.approx(x0 - width / 2)


def test_corners_rotate_with_the_heading():
    c0 = state_hull_corners(_state(0.0))[1] - np.array([-50.0, 0.0])
    c1 = state_hull_corners(_state(30.0))[1] - np.array([-50.0, 0.0])
    a = math.radians(30.0)
    rot = np.array([[math.cos(a), -math.sin(a)], [math.sin(a), math.cos(a)]])  # x north, y east
    assert np.allclose(c1, c0 @ rot.T)
