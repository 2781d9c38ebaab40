"""One definition of each distance (issue 12): hull-to-hull and hull-to-land gaps in the records,
the summary, the player's panel and the viewer's readout."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
import shapely

import shiplab
from shiplab.analysis.records import hull_gaps
from shiplab.core.hull import state_hull_corners
from shiplab.core.layout import F
from shiplab.replay import Timeline
from shiplab.replay.readout import ship_readout

ROOT = Path(__file__).resolve().parents[2]


def test_hull_gaps_by_hand() -> None:
    # two 10 m x 2 m boxes side by side, 5 m apart (edge to edge), and crossed ones that overlap
    box = np.array([[0.0, -1.0], [0.0, 1.0], [10.0, 1.0], [10.0, -1.0]])
    beside, ahead, crossed = np.array([0.0, 7.0]), np.array([3.0, 4.0]), np.array([4.0, -4.0])
    assert hull_gaps(box, box + beside).item() == pytest.approx(5.0, rel=1e-12)
    assert hull_gaps(box, box + ahead).item() == pytest.approx(2.0, rel=1e-12)
    assert hull_gaps(box, box[:, ::-1] + crossed).item() == 0.0


def test_head_on_collision_has_no_gap() -> None:
    traj = shiplab.simulate(shiplab.load_scenario(ROOT / "scenarios" / "head_on.yaml"))
    summary = traj.summary().set_index("ship")
    threshold = traj.scenarios[0].simulation.collision_distance_m
    for ship in ("own", "target"):
        row = summary.loc[ship]
        assert row["collided"]
        assert row["min_gap_ship_m"] <= threshold + 1e-9  # the hulls touched
        assert row["min_dist_ship_m"] > 100.0  # pivot points stay a ship length apart
        assert row["min_gap_ship_t"] == row["min_dist_ship_t"]
    df = traj.to_dataframe()
    k = 100
    s = traj[k]
    c = state_hull_corners(s)
    rows = df[df["step"] == k].set_index("ship")
    gap = shapely.distance(shapely.Polygon(c[0]), shapely.Polygon(c[1]))
    assert rows.loc["own", "gap_closest_ship"] == pytest.approx(gap, rel=1e-12)
    centre = math.hypot(s.x[1] - s.x[0], s.y[1] - s.y[0])
    assert rows.loc["own", "dist_closest_ship"] == pytest.approx(centre, rel=1e-12)


def test_aground_ship_has_no_land_gap_in_panel_viewer_and_records() -> None:
    # a 16 m lifeboat: its bow (L/3 = 5.3 m ahead of the pivot point) is on the land that starts
    # 5 m ahead of the pivot point
    sc = (
        shiplab.ScenarioBuilder("aground")
        .ship("tug", preset="lifeboat", position=(0, 0), heading_deg=0, speed_kn=0)
        .land([(5, -50), (60, -50), (60, 50), (5, 50)])
        .build()
    )
    tl = Timeline.from_source(sc)
    frame = tl.frame(0)
    _, _, gap_land = tl.static.gaps(frame, 0)
    hull = shapely.Polygon(state_hull_corners(tl.state(0))[0])
    land = shapely.Polygon([(5, -50), (60, -50), (60, 50), (5, 50)])
    assert gap_land == pytest.approx(hull.distance(land), abs=1e-12)
    r = ship_readout(tl.static, frame, 0.0, 0, land=tl.static.land_geometry)
    assert r.dist_land_m == pytest.approx(gap_land, abs=1e-12)
    assert frame[F.X, 0] + tl.static.bow[0] > 5.0  # the bow is on the land: no gap
    assert r.dist_land_m == 0.0
    df = shiplab.simulate(sc, steps=1).to_dataframe()
    assert df["dist_land"].iloc[0] == pytest.approx(0.0, abs=1e-9)
    assert shiplab.simulate(sc, steps=1).summary()["min_gap_land_m"].iloc[0] == 0.0
