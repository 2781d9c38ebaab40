"""The contact stage: collisions bow to bow, ship to land, within a threshold distance, inside one
step; ships of other scenarios never collide; events and dist_land."""

from __future__ import annotations

import math

import numpy as np
import pytest
import shapely
from shapely.geometry import Polygon

import shiplab
from shiplab import presets
from shiplab.core.hull import hull_polygons
from shiplab.core.state import C, F, ShipStatus, SimState
from shiplab.scenario.schema import ShipSpec
from tests.helpers import add_lifeboat as _boat
from tests.helpers import hull_outline
from tests.helpers import make_scenario as _scenario

EXACT_M = 1e-6
ISLAND = [(500.0, -100.0), (500.0, 100.0), (700.0, 100.0), (700.0, -100.0)]  # south edge x = 500


def test_ship_runs_onto_land_and_stops() -> None:
    sc = (
        _boat(shiplab.ScenarioBuilder("aground"), "a", position=(0, 0), speed_kn=8, heading_deg=0)
        .land(ISLAND)
        .build()
    )
    traj = shiplab.simulate(sc, steps=400)
    final = traj.final
    assert final.status.tolist() == [ShipStatus.COLLIDED]
    assert final.u[0] == 0.0 and final.n[0] == 0.0
    # it collided in the first step whose hull touches the island, not before
    k = int(np.argmax(traj.stack[:, F.STATUS, 0] == ShipStatus.COLLIDED))
    touching = [
        shapely.intersects(hull_polygons(traj[j])[0], shapely.Polygon(ISLAND)) for j in (k - 1, k)
    ]
    assert touching == [False, True]
    ev = traj.events
    assert ev["event"].tolist() == ["collided"]
    assert ev["with"].tolist() == ["land obstacle #1"] and ev["land"].tolist() == [
        "land obstacle #1"
    ]
    # a collided ship stays put
    later = shiplab.step(final)
    assert later.x[0] == final.x[0] and later.status[0] == ShipStatus.COLLIDED


def test_threshold_distance_to_land() -> None:
    def run(threshold: float) -> tuple[float, float]:
        b = _boat(shiplab.ScenarioBuilder("t"), "a", position=(0, 0), speed_kn=8, heading_deg=0)
        sc = b.land(ISLAND).simulation(collision_distance_m=threshold).build()
        traj = shiplab.simulate(sc, steps=400)
        k = int(np.argmax(traj.stack[:, F.STATUS, 0] == ShipStatus.COLLIDED))
        bow = 16.0 / 3.0
        return float(500.0 - (traj.stack[k, 0, 0] + bow)), float(
            500.0 - (traj.stack[k - 1, 0, 0] + bow)
        )

    # the ship stops where its bow first comes within the threshold of the island (it is put
    # back along its last step to that point), so the gap is the threshold itself
    gap_at, gap_before = run(50.0)
    assert gap_at == pytest.approx(50.0, abs=1e-6) and gap_before > 50.0
    gap_at, gap_before = run(0.0)
    assert gap_at == pytest.approx(0.0, abs=1e-6) and gap_before > 0.0


def test_bow_to_bow() -> None:
    b = shiplab.ScenarioBuilder("bow")
    b = _boat(b, "a", position=(0, 0), heading_deg=0, speed_kn=8)
    b = _boat(b, "b", position=(200, 0), heading_deg=180, speed_kn=8)
    traj = shiplab.simulate(b.build(), steps=200)
    assert traj.final.status.tolist() == [ShipStatus.COLLIDED] * 2
    ev = traj.events
    assert sorted(ev["ship"]) == ["a", "b"]
    assert dict(zip(ev["ship"], ev["with"], strict=True)) == {"a": "b", "b": "a"}
    assert set(ev["land"]) == {""}
    # they stopped at the first step their hulls overlap
    polys = hull_polygons(traj.final)
    assert shapely.intersects(polys[0], polys[1])


def test_threshold_between_ships() -> None:
    def first_gap(threshold: float) -> float:
        b = shiplab.ScenarioBuilder("pass").simulation(collision_distance_m=threshold)
        b = _boat(b, "a", position=(0, 0), heading_deg=0, speed_kn=8)
        b = _boat(b, "b", position=(400, 0), heading_deg=180, speed_kn=8)
        traj = shiplab.simulate(b.build(), steps=200)
        k = int(np.argmax(traj.stack[:, F.STATUS, 0] == ShipStatus.COLLIDED))
        p = hull_polygons(traj[k])
        q = hull_polygons(traj[k - 1])
        assert shapely.distance(q[0], q[1]) > threshold
        return float(shapely.distance(p[0], p[1]))

    # both boats are put back along their last step to where their hulls first came within
    # the threshold: the gap is the threshold itself
    assert first_gap(30.0) == pytest.approx(30.0, abs=1e-6)
    assert first_gap(5.0) == pytest.approx(5.0, abs=1e-6)


def test_ships_passing_clear_do_not_collide_and_land_far_is_ignored() -> None:
    b = shiplab.ScenarioBuilder("clear").land([(5000, 5000), (5000, 5100), (5100, 5100)])
    b = _boat(b, "a", position=(0, 0), heading_deg=0, speed_kn=8)
    b = _boat(b, "b", position=(400, 30), heading_deg=180, speed_kn=8)
    traj = shiplab.simulate(b.build(), steps=150)
    assert traj.final.status.tolist() == [ShipStatus.SAILING] * 2


def test_dist_land_records_are_exact() -> None:
    b = shiplab.ScenarioBuilder("d").land(ISLAND).simulation(land_range_m=300.0)
    b = _boat(b, "a", position=(0, 0), heading_deg=0, speed_kn=8)
    traj = shiplab.simulate(b.build(), steps=200)
    df = traj.to_dataframe()
    polys = shapely.polygons(
        np.stack([shiplab.core.hull.state_hull_corners(s)[0] for s in traj.states])
    )
    ref = shapely.distance(polys, shapely.Polygon(ISLAND))
    ref = np.where(ref <= 300.0, ref, np.nan)
    got = df["dist_land"].to_numpy()
    assert np.array_equal(np.isnan(got), np.isnan(ref))
    ok = ~np.isnan(ref)
    assert np.max(np.abs(got[ok] - ref[ok])) < EXACT_M
    assert set(df.loc[ok, "closest_land"]) == {"land obstacle #1"}
    assert set(df.loc[~ok, "closest_land"]) == {""}


def test_open_water_records_have_no_land() -> None:
    b = _boat(shiplab.ScenarioBuilder("o"), "a", position=(0, 0), speed_kn=5)
    df = shiplab.simulate(b.build(), steps=5).to_dataframe()
    assert df["dist_land"].isna().all() and (df["closest_land"] == "").all()


def test_land_check_is_pure_and_deterministic() -> None:
    b = _boat(shiplab.ScenarioBuilder("p"), "a", position=(493, 0), speed_kn=8).land(ISLAND)
    s0 = shiplab.make_state(b.build())
    before = s0.data.copy()
    s1 = shiplab.step(s0)
    s2 = shiplab.step(s0)
    assert np.array_equal(s0.data, before, equal_nan=True)
    assert np.array_equal(s1.data, s2.data, equal_nan=True)
    assert s1.status[0] == ShipStatus.COLLIDED


@pytest.mark.parametrize("heading_deg", [0.0, 37.0, 90.0, 200.0])
def test_hull_inside_land_collides(heading_deg: float) -> None:
    b = _boat(shiplab.ScenarioBuilder("in"), "a", position=(600, 0), heading_deg=heading_deg)
    s1 = shiplab.step(shiplab.make_state(b.land(ISLAND).build()))
    assert s1.status[0] == ShipStatus.COLLIDED


def _pair(a_prev: tuple, a_end: tuple, b_pose: tuple) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``(prev, d, table)`` of two 30 m x 6 m hulls (pivot 10 m behind the bow): ship 0 moves
    from pose ``a_prev`` to ``a_end`` ``(x, y, heading_deg)`` in one step, ship 1 lies still at
    ``b_pose``; both sailing."""
    tb = np.zeros((C.COUNT, 2))
    tb[C.LENGTH], tb[C.WIDTH], tb[C.BOW] = 30.0, 6.0, 10.0
    prev = np.zeros((F.COUNT, 2))
    for k, pose in ((0, a_prev), (1, b_pose)):
        prev[F.X, k], prev[F.Y, k], prev[F.PSI, k] = pose[0], pose[1], math.radians(pose[2])
    d = prev.copy()
    d[F.X, 0], d[F.Y, 0], d[F.PSI, 0] = a_end[0], a_end[1], math.radians(a_end[2])
    return prev, d, tb


def _end_step(prev: np.ndarray, d: np.ndarray, tb: np.ndarray) -> np.ndarray:
    from shiplab.physics.contact import end_step

    out = d.copy()
    end_step(out, tb, np.zeros((2, 1, 2)), prev)
    return out


def test_a_hull_cannot_pass_through_another_in_one_step() -> None:
    # ship 1 heads east: hull x in [-3, 3], y in [-20, 10]. Ship 0 heads east too at x = 4
    # (hull x in [1, 7]: 2 m into ship 1's) and jumps from y = -45 (hull y in [-65, -35]) to
    # y = 45 (y in [25, 55]) in one step
    prev, d, tb = _pair((4.0, -45.0, 90.0), (4.0, 45.0, 90.0), (0.0, 0.0, 90.0))
    end = _end_step(prev, d, tb)
    assert end[F.STATUS].tolist() == [ShipStatus.COLLIDED] * 2  # neither end pose overlaps
    # first contact: ship 0's bow (10 m ahead of its pivot) meets ship 1's stern at y = -20
    assert end[F.Y, 0] == pytest.approx(-30.0, abs=1e-6)
    assert end[F.X, 0] == 4.0 and end[F.Y, 1] == 0.0  # the still ship stays where it was
    assert end[F.U].tolist() == [0.0, 0.0]
    # the same hulls 0.5 m apart (x in [3.5, 9.5]) pass clear
    prev, d, tb = _pair((6.5, -45.0, 90.0), (6.5, 45.0, 90.0), (0.0, 0.0, 90.0))
    assert _end_step(prev, d, tb)[F.STATUS].tolist() == [ShipStatus.SAILING] * 2


def test_a_corner_clipped_within_a_step_is_a_collision() -> None:
    # ship 1 heads east: hull x in [-3, 3], y in [-20, 10]. Ship 0 heads north, its bow-
    # starboard corner at (xA + 10, yA + 3), and moves (+2, -2) m in the step: the corner goes
    # from (-4, -18.8) to (-2, -20.8), inside ship 1's stern-port corner (-3, -20) while
    # 0.5 <= t <= 0.6 of the step (0.1 m deep), outside it at both ends
    prev, d, tb = _pair((-14.0, -21.8, 0.0), (-12.0, -23.8, 0.0), (0.0, 0.0, 90.0))
    polys = [hull_polygons_of(prev), hull_polygons_of(d)]
    assert all(not shapely.intersects(p[0], p[1]) for p in polys)  # clear at both ends
    end = _end_step(prev, d, tb)
    assert end[F.STATUS].tolist() == [ShipStatus.COLLIDED] * 2
    # first contact at t = 0.5: x of the corner reaches -3 there (y = -19.8 is inside)
    assert end[F.X, 0] == pytest.approx(-13.0, abs=1e-6)
    assert end[F.Y, 0] == pytest.approx(-22.8, abs=1e-6)
    # 0.3 m further west the corner misses (its path stays outside): no collision
    prev, d, tb = _pair((-14.3, -21.8, 0.0), (-12.3, -23.8, 0.0), (0.0, 0.0, 90.0))
    assert _end_step(prev, d, tb)[F.STATUS].tolist() == [ShipStatus.SAILING] * 2


def hull_polygons_of(d: np.ndarray) -> np.ndarray:
    from shiplab.core.hull import hull_corners

    q = hull_corners(
        d[F.X], d[F.Y], d[F.PSI], np.full(2, 30.0), np.full(2, 6.0), np.full(2, 10.0)
    )  # fmt: skip
    return shapely.polygons(q)


def test_fast_boats_crossing_in_long_steps_collide() -> None:
    # two lifeboats on crossing courses meet at the origin; with 30 s steps (~90 m a step) both
    # end poses of the step in which they cross are clear of each other
    b = shiplab.ScenarioBuilder("cross").simulation(dt_s=30.0)
    b = _boat(b, "a", position=(-300, 0), heading_deg=0, speed_kn=6)
    b = _boat(b, "b", position=(0, -300), heading_deg=90, speed_kn=6)
    traj = shiplab.simulate(b.build(), steps=10)
    assert traj.final.status.tolist() == [ShipStatus.COLLIDED] * 2
    polys = hull_polygons(traj.final)
    assert shapely.distance(polys[0], polys[1]) == pytest.approx(0.0, abs=1e-6)  # touching
    ev = traj.events
    assert dict(zip(ev["ship"], ev["with"], strict=True)) == {"a": "b", "b": "a"}


def test_a_near_miss_within_the_threshold_inside_one_step_collides() -> None:
    # the corner-clip geometry of the test above moved 0.5 m west: ship 0's hull spans x in
    # [-34.5 + 2t, -4.5 + 2t], y in [-24.8 - 2t, -18.8 - 2t] at time t of the step, so ship 1's
    # stern-port corner (-3, -20) is 1.5 - 2t away while t <= 0.6, then hypot(1.5 - 2t,
    # 2t - 1.2): the gap closes to 0.5 m at t = 0.5 and is smallest, 0.15 sqrt(2) = 0.212 m,
    # at t = 0.675; it never touches
    prev, d, tb = _pair((-14.5, -21.8, 0.0), (-12.5, -23.8, 0.0), (0.0, 0.0, 90.0))
    assert _end_step(prev, d, tb)[F.STATUS].tolist() == [ShipStatus.SAILING] * 2
    tb[C.COLLISION_DISTANCE] = 0.5  # within 0.5 m counts: both end poses are farther
    assert all(shapely.distance(*hull_polygons_of(x)) > 0.5 for x in (prev, d))
    end = _end_step(prev, d, tb)
    assert end[F.STATUS].tolist() == [ShipStatus.COLLIDED] * 2
    gap = shapely.distance(*hull_polygons_of(end))
    assert gap == pytest.approx(0.5, abs=1e-6)  # put back to where the gap first closed to 0.5
    assert end[F.X, 0] == pytest.approx(-13.5, abs=1e-6)  # at t = 0.5
    tb[C.COLLISION_DISTANCE] = 0.2  # the path never comes that close (0.212 m)
    assert _end_step(prev, d, tb)[F.STATUS].tolist() == [ShipStatus.SAILING] * 2


# --- ship to ship in one step: scenarios, hull edges, a brute-force check ----------------------
def test_overlapping_ships_of_different_scenarios_never_collide():
    ships = [ShipSpec(id="a", preset="lifeboat", position=(0, 0), speed_kn=5)]
    tanker = [ShipSpec(id="t", preset="oil_tanker", position=(0, 0), speed_kn=5)]
    s = shiplab.make_state(
        [_scenario("one", ships), _scenario("two", ships), _scenario("3", tanker)]
    )
    for _ in range(20):
        s = shiplab.step(s, None)
    assert s.status.tolist() == [ShipStatus.SAILING] * 3
    assert np.all(s.u > 0)


def test_overlapping_ships_of_one_scenario_collide_and_stop():
    sc_same = _scenario(
        "same",
        [
            ShipSpec(id="a", preset="lifeboat", position=(0, 0), speed_kn=5),
            ShipSpec(id="b", preset="lifeboat", position=(3, 1), heading_deg=90, speed_kn=5),
        ],
    )
    sc_other = _scenario(
        "other", [ShipSpec(id="c", preset="lifeboat", position=(0, 0), speed_kn=5)]
    )
    s = shiplab.make_state([sc_same, sc_other])
    s = shiplab.step(s, None)
    assert s.status.tolist() == [ShipStatus.COLLIDED, ShipStatus.COLLIDED, ShipStatus.SAILING]
    assert s.u.tolist()[:2] == [0.0, 0.0]
    assert s.r.tolist()[:2] == [0.0, 0.0]
    assert s.n.tolist()[:2] == [0.0, 0.0]
    frozen = s.data[[F.X, F.Y, F.PSI], :2].copy()
    for _ in range(5):
        s = shiplab.step(s, shiplab.Controls.from_degrees(rudder_deg=30, engine=1.0))
    np.testing.assert_array_equal(s.data[[F.X, F.Y, F.PSI], :2], frozen)
    assert s.status.tolist()[:2] == [ShipStatus.COLLIDED] * 2
    assert s.u[2] > 0


@pytest.mark.parametrize("gap", [0.05, -0.05])
def test_collision_at_the_hull_edge(gap):
    """Two lifeboats abreast on parallel courses: apart by their breadth +/- a few cm."""
    width = float(presets.load("lifeboat").ship["width_m"])
    ships = [
        ShipSpec(id="a", preset="lifeboat", position=(0, 0), speed_kn=6),
        ShipSpec(id="b", preset="lifeboat", position=(0, width + gap), speed_kn=6),
    ]
    s = shiplab.make_state(_scenario("t", ships))
    for _ in range(3):
        s = shiplab.step(s, None)
    expected = ShipStatus.SAILING if gap > 0 else ShipStatus.COLLIDED
    assert s.status.tolist() == [expected, expected]


def _hull(s: SimState, i: int) -> Polygon:
    tb = s.params.table
    return Polygon(
        hull_outline(s.x[i], s.y[i], s.psi[i], tb[C.LENGTH, i], tb[C.WIDTH, i], tb[C.BOW, i])
    )


def test_collisions_match_a_brute_force_hull_check():
    rng = np.random.default_rng(7)
    scenarios = []
    for k in range(3):
        ships = [
            ShipSpec(
                id=f"s{j}",
                preset="lifeboat",
                position=tuple(rng.uniform(0, 150, 2)),
                heading_deg=float(rng.uniform(0, 360)),
                speed_kn=float(rng.uniform(0, 8)),
            )
            for j in range(25)
        ]
        scenarios.append(_scenario(f"sc{k}", ships))
    s1 = shiplab.step(shiplab.make_state(scenarios), None)
    hulls = [_hull(s1, i) for i in range(s1.n_ships)]
    expected = np.zeros(s1.n_ships, dtype=bool)
    for i in range(s1.n_ships):
        for j in range(i + 1, s1.n_ships):
            if s1.scenario[i] == s1.scenario[j] and hulls[i].intersects(hulls[j]):
                expected[i] = expected[j] = True
    assert 0 < expected.sum() < s1.n_ships  # the check is not vacuous
    np.testing.assert_array_equal(s1.status == ShipStatus.COLLIDED, expected)
