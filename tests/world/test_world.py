"""The world: land from obstacles, GeoJSON files and map images; exact distances; bad input."""

from __future__ import annotations

import json
import math
import pickle
import warnings
from pathlib import Path

import numpy as np
import pytest
import shapely
from PIL import Image

import shiplab
from shiplab.core.hull import hull_corners
from shiplab.scenario import ScenarioError, ScenarioWarning, load_scenario
from shiplab.sim.batch_world import world_of
from shiplab.world.build import build_world, load_geojson
from shiplab.world.world import World
from tests.helpers import hull_outline

ROOT = Path(__file__).resolve().parents[2]
EXACT_M = 1e-6  # exact geometry: only floating-point rounding of metre coordinates
SQUARE = [(0.0, 0.0), (0.0, 100.0), (100.0, 100.0), (100.0, 0.0)]  # 100 m island, x north, y east


def _hull(x: float, y: float, heading_deg: float, length: float = 30.0, width: float = 6.0):
    """``(1, 4, 2)`` corners of one hull (pivot a third of the length behind the bow), by hand."""
    return hull_outline(x, y, math.radians(heading_deg), length, width, length / 3)[None]


def test_hull_distance_to_a_square_island_by_hand() -> None:
    w = World.from_polygons([SQUARE])
    # hull lying east of the island, along y: its west edge is at y = 150 -> 50 m
    assert w.hull_distance(_hull(50, 153, 0))[0] == pytest.approx(50.0, abs=EXACT_M)
    # north of the island, heading north: the stern is 20 m behind the pivot at x = 170 -> 50 m
    assert w.hull_distance(_hull(170, 50, 0))[0] == pytest.approx(50.0, abs=EXACT_M)
    # off the north-east corner at 45 deg: corner-to-corner distance by Pythagoras
    d = w.hull_distance(_hull(200, 200, 0))[0]
    assert d == pytest.approx(math.hypot(200 - 20 - 100, 200 - 3 - 100), abs=EXACT_M)
    # a hull inside the island, and one crossing its edge
    assert w.hull_distance(_hull(50, 50, 0))[0] == 0.0
    assert w.hull_distance(_hull(105, 50, 0))[0] == 0.0


def test_hull_distance_range_and_no_land() -> None:
    w = World.from_polygons([SQUARE])
    h = _hull(50, 353, 0)  # 250 m east
    assert w.hull_distance(h, 300.0)[0] == pytest.approx(250.0, abs=EXACT_M)
    assert np.isnan(w.hull_distance(h, 200.0)[0])
    assert np.isnan(World.from_polygons([]).hull_distance(h)[0])


def test_compiled_distances_agree_with_shapely_on_many_hulls() -> None:
    from shiplab.world.raster import land_mask, make_archipelago_image, mask_to_polygons

    polys = mask_to_polygons(land_mask(make_archipelago_image(200, 150, seed=1)), scale=0.25)
    w = World.from_polygons(polys)
    rng = np.random.default_rng(0)
    n = 2000
    x, y = rng.uniform(-100, 700, n), rng.uniform(-100, 900, n)
    psi = rng.uniform(0, 2 * np.pi, n)
    length = rng.choice([16.0, 235.0], n)
    q = hull_corners(x, y, psi, length, length / 6, length / 3)
    got = w.hull_distance(q, 400.0)
    ref = shapely.distance(shapely.polygons(q), w.union)
    ref = np.where(ref <= 400.0, ref, np.nan)
    assert np.array_equal(np.isnan(got), np.isnan(ref))
    ok = ~np.isnan(ref)
    assert np.max(np.abs(got[ok] - ref[ok])) < EXACT_M
    assert (got == 0).sum() > 50 and (got > 0).sum() > 50  # both cases were exercised


def test_ray_distance_against_shapely() -> None:
    w = World.from_polygons([SQUARE, [(300, 300), (300, 400), (380, 350)]])
    rng = np.random.default_rng(1)
    n, k = 300, 16
    x, y = rng.uniform(-200, 500, n), rng.uniform(-200, 600, n)
    ang = rng.uniform(0, 2 * np.pi, (n, k))
    got = w.ray_distance(x, y, ang, 500.0)
    ends = np.stack([x[:, None] + 500 * np.cos(ang), y[:, None] + 500 * np.sin(ang)], -1)
    starts = np.broadcast_to(np.stack([x, y], -1)[:, None], ends.shape)
    lines = shapely.linestrings(np.stack([starts, ends], -2).reshape(-1, 2, 2))
    hit = shapely.intersection(lines, w.union.boundary)
    origin = shapely.points(starts.reshape(-1, 2))
    ref = np.where(shapely.is_empty(hit), np.nan, shapely.distance(origin, hit)).reshape(n, k)
    assert np.array_equal(np.isnan(got), np.isnan(ref))
    ok = ~np.isnan(ref)
    assert np.max(np.abs(got[ok] - ref[ok])) < EXACT_M


def test_world_is_immutable_and_pickles() -> None:
    w = World.from_polygons([SQUARE], ["rock"])
    with pytest.raises(AttributeError):
        w.names = ("x",)  # type: ignore[misc]
    assert not w.segs.flags.writeable and not w.lower_bound.flags.writeable
    w2 = pickle.loads(pickle.dumps(w))
    assert w2.names == ("rock",) and np.array_equal(w2.segs, w.segs)
    h = _hull(50, 153, 0)
    assert w2.hull_distance(h)[0] == w.hull_distance(h)[0]


def test_nearest_land_is_named() -> None:
    w = World.from_polygons([SQUARE, [(0, 1000), (0, 1100), (100, 1100), (100, 1000)]], ["a", "b"])
    dist, owner = w.hull_nearest(np.concatenate([_hull(50, 153, 0), _hull(50, 950, 0)]))
    assert [w.names[i] for i in owner] == ["a", "b"]
    assert dist.tolist() == pytest.approx([50.0, 47.0])


# --------------------------------------------------------------------------------------------
# All land sources in one world, through the scenario file
# --------------------------------------------------------------------------------------------


def _geojson(path: Path, polys: list[list[tuple[float, float]]]) -> Path:
    feats = [
        {
            "type": "Feature",
            "properties": {},
            "geometry": {"type": "Polygon", "coordinates": [[[y, x] for x, y in [*p, p[0]]]]},
        }
        for p in polys
    ]
    path.write_text(json.dumps({"type": "FeatureCollection", "features": feats}))
    return path


def _map_png(path: Path, width: int = 40, height: int = 30) -> Path:
    from shiplab.world.raster import LAND_RGB, WATER_RGB

    img = np.empty((height, width, 3), dtype=np.uint8)
    img[:] = WATER_RGB
    img[5:15, 10:30] = LAND_RGB  # 10 rows x 20 columns of land
    Image.fromarray(img).save(path)
    return path


def test_one_world_of_image_obstacles_and_geojson(tmp_path: Path) -> None:
    _map_png(tmp_path / "map.png")
    _geojson(tmp_path / "pier.geojson", [[(20, 350), (20, 370), (80, 370), (80, 350)]])
    (tmp_path / "s.yaml").write_text(
        "scenarios:\n  s:\n    - {id: a, preset: lifeboat, position: [20, 20]}\n"
        "map: {image: map.png, scale: 0.1}\n"
        "land:\n  - [[100, 100], [100, 150], [150, 150]]\n  - {file: pier.geojson}\n"
    )
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # everything lies inside the map
        sc = load_scenario(tmp_path / "s.yaml")
    assert Path(sc.map.image or "").is_absolute() and sc.map.size == (40, 30)
    assert sc.land_files == (str(tmp_path / "pier.geojson"),)
    state = shiplab.make_state(sc)
    w = world_of(state.params)
    assert w is not None
    assert w.names == ("map land #1", "land obstacle #1", "pier.geojson #1")
    # the image's land: rows 5..15 of 30 from the top (north), columns 10..30, 10 m pixels
    assert w.polygons[0].area == pytest.approx(10 * 20 * 100.0)
    assert w.polygons[0].bounds == pytest.approx((150.0, 100.0, 250.0, 300.0))
    assert w.polygons[2].area == pytest.approx(60 * 20)
    # the world is built once: a second make_state shares it
    assert world_of(shiplab.make_state(sc).params) is w
    # dump/load round trip is equal (absolute paths)
    shiplab.dump_scenario(sc, tmp_path / "copy.yaml")
    assert load_scenario(tmp_path / "copy.yaml") == sc


def test_builder_map_land_and_land_file(tmp_path: Path) -> None:
    png = _map_png(tmp_path / "m.png")
    gj = _geojson(tmp_path / "g.geojson", [[(20, 350), (20, 370), (80, 370)]])
    sc = (
        shiplab.ScenarioBuilder("b")
        .ship("a", preset="lifeboat", position=(20, 20))
        .map(image=png, scale=0.1, offset=(0, 0), palette={"tolerance": 10})
        .land([(100, 100), (100, 150), (150, 150)])
        .land_file(gj)
        .build()
    )
    assert sc.map.palette is not None and sc.map.palette.tolerance == 10
    assert len(sc.land) == 1 and sc.land_files == (str(gj),)
    assert world_of(shiplab.make_state(sc).params).n_land == 3  # type: ignore[union-attr]


def test_geojson_positions_are_easting_northing(tmp_path: Path) -> None:
    path = tmp_path / "p.geojson"
    path.write_text(
        json.dumps(
            {"type": "Polygon", "coordinates": [[[0, 1000], [10, 1000], [10, 1020], [0, 1000]]]}
        )
    )
    (poly,) = load_geojson(path)
    assert poly.bounds == (1000.0, 0.0, 1020.0, 10.0)  # x north from northing, y east from easting


def test_custom_palette(tmp_path: Path) -> None:
    img = np.zeros((10, 10, 3), dtype=np.uint8)
    img[:] = (255, 255, 255)  # white sea
    img[2:4, 2:4] = (255, 0, 0)  # red land
    Image.fromarray(img).save(tmp_path / "red.png")
    data = {
        "scenarios": {"s": [{"id": "a", "preset": "lifeboat", "position": [0, 0]}]},
        "map": {
            "image": str(tmp_path / "red.png"),
            "scale": 1.0,
            "palette": {"land": [[255, 0, 0]], "water": [[255, 255, 255]]},
        },
    }
    sc = shiplab.parse_scenarios(data)["s"]
    w = world_of(shiplab.make_state(sc).params)
    assert w is not None and w.polygons[0].area == pytest.approx(4.0)


# --------------------------------------------------------------------------------------------
# Bad input: each names the file and the item
# --------------------------------------------------------------------------------------------


def _scenario_file(tmp_path: Path, extra: str) -> Path:
    path = tmp_path / "bad.yaml"
    path.write_text(
        "scenarios:\n  s:\n    - {id: a, preset: lifeboat, position: [20, 20]}\n" + extra
    )
    return path


def test_missing_image(tmp_path: Path) -> None:
    path = _scenario_file(tmp_path, "map: {image: nowhere.png}\n")
    with pytest.raises(ScenarioError) as exc:
        load_scenario(path)
    msg = str(exc.value)
    assert msg.startswith(f"{path}:4: map root, field 'image'") and "nowhere.png" in msg
    assert "not found" in msg


def test_unreadable_image(tmp_path: Path) -> None:
    (tmp_path / "junk.png").write_bytes(b"this is not a picture")
    path = _scenario_file(tmp_path, "map: {image: junk.png}\n")
    with pytest.raises(
        ScenarioError, match=r"map root, field 'image': cannot read map image .*junk\.png"
    ):
        load_scenario(path)


def test_image_colours_matching_no_palette_entry(tmp_path: Path) -> None:
    img = np.zeros((8, 8, 3), dtype=np.uint8)
    img[:] = (0, 105, 148)
    img[0, 0] = (255, 0, 255)  # magenta: neither land nor water
    Image.fromarray(img).save(tmp_path / "odd.png")
    path = _scenario_file(tmp_path, "map: {image: odd.png}\n")
    with pytest.raises(ScenarioError) as exc:
        load_scenario(path)
    msg = str(exc.value)
    assert "map root, field 'image'" in msg and "odd.png" in msg
    assert "match no palette colour" in msg and "(255, 0, 255)" in msg


def test_polygon_with_fewer_than_three_corners(tmp_path: Path) -> None:
    path = _scenario_file(tmp_path, "land:\n  - [[0, 0], [10, 0]]\n")
    with pytest.raises(ScenarioError, match=r"bad\.yaml:5: land obstacle #1: .*at least 3"):
        load_scenario(path)


def test_self_crossing_polygon(tmp_path: Path) -> None:
    path = _scenario_file(
        tmp_path,
        "land:\n  - [[0, 0], [100, 0], [100, 50]]\n  - [[0, 0], [100, 100], [100, 0], [0, 100]]\n",
    )
    with pytest.raises(ScenarioError) as exc:
        load_scenario(path)
    (line,) = exc.value.problems
    assert line.startswith(f"{path}:6: land obstacle #2: the polygon crosses itself")
    assert "50 50" in line  # where the edges meet


def test_self_crossing_polygon_in_geojson(tmp_path: Path) -> None:
    _geojson(tmp_path / "bow.geojson", [SQUARE, [(0, 0), (100, 100), (100, 0), (0, 100)]])
    path = _scenario_file(tmp_path, "land:\n  - {file: bow.geojson}\n")
    with pytest.raises(ScenarioError) as exc:
        load_scenario(path)
    msg = str(exc.value)
    assert msg.startswith(f"{path}:5: land obstacle #1, field 'file'")
    assert "bow.geojson, feature #2: the polygon crosses itself" in msg


def test_missing_and_bad_geojson(tmp_path: Path) -> None:
    (tmp_path / "bad.geojson").write_text("{not json")
    path = _scenario_file(tmp_path, "land:\n  - {file: none.geojson}\n")
    with pytest.raises(
        ScenarioError,
        match=r"land obstacle #1, field 'file': GeoJSON file .*none\.geojson not found",
    ):
        load_scenario(path)
    path = _scenario_file(tmp_path, "land:\n  - {file: bad.geojson}\n")
    with pytest.raises(ScenarioError, match=r"bad\.geojson is not JSON"):
        load_scenario(path)
    path = _scenario_file(tmp_path, "land:\n  - {path: x.geojson}\n")
    with pytest.raises(ScenarioError, match=r"land obstacle #1: unknown key 'path'"):
        load_scenario(path)


def test_obstacles_outside_the_map_warn(tmp_path: Path) -> None:
    _geojson(tmp_path / "far.geojson", [[(90000, 0), (90000, 10), (90010, 10)]])
    path = _scenario_file(
        tmp_path,
        "map: {size: [100, 100]}\nland:\n  - [[10, 10], [20, 10], [20, 20]]\n"
        "  - [[900, 900], [2000, 900], [900, 950]]\n  - {file: far.geojson}\n",
    )
    with pytest.warns(ScenarioWarning) as record:
        load_scenario(path)
    messages = sorted(str(w.message) for w in record)
    assert len(messages) == 2
    assert (
        messages[0].startswith(f"{path}:7: land obstacle #2:") and "outside the map" in messages[0]
    )
    assert (
        messages[1].startswith(f"{path}:8: land obstacle #3:") and "far.geojson #1" in messages[1]
    )


def test_zero_area_obstacle_is_accepted() -> None:
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        w = build_world(land=[[(0, 0), (10, 10), (20, 20)]])
    assert w is not None and w.hull_distance(_hull(10, 30, 0))[0] > 0


def _fleet_near_land(n: int, seed: int = 3) -> tuple[World, np.ndarray, np.ndarray]:
    """An archipelago world and ``(F.COUNT, n)`` / ``(C.COUNT, n)`` arrays of hulls on, near and
    far from its land, lifeboats and tankers, all sailing."""
    from shiplab.core.state import C, F
    from shiplab.world.raster import land_mask, make_archipelago_image, mask_to_polygons

    polys = mask_to_polygons(land_mask(make_archipelago_image(200, 150, seed=1)), scale=0.25)
    w = World.from_polygons(polys)
    rng = np.random.default_rng(seed)
    d = np.zeros((F.COUNT, n))
    d[F.X], d[F.Y] = rng.uniform(-100, 700, n), rng.uniform(-100, 900, n)
    d[F.PSI] = rng.uniform(0, 2 * np.pi, n)
    tb = np.zeros((C.COUNT, n))
    tb[C.LENGTH] = rng.choice([16.0, 235.0], n)
    tb[C.WIDTH] = tb[C.LENGTH] / 6
    tb[C.BOW] = tb[C.LENGTH] / 3
    return w, d, tb


def test_land_check_measures_and_marks_collisions_in_one_pass() -> None:
    from shiplab.core.state import C, F, ShipStatus

    w, d, tb = _fleet_near_land(600)
    q = hull_corners(d[F.X], d[F.Y], d[F.PSI], tb[C.LENGTH], tb[C.WIDTH], tb[C.BOW])
    ref = shapely.distance(shapely.polygons(q), w.union)
    d[F.STATUS, :50] = ShipStatus.ARRIVED  # out of play: measured, never marked
    d[F.U] = 3.0
    thr = np.full(600, 5.0)
    got, owner = w.check(d, tb, np.arange(600), thr, 300.0)
    ref_in = np.where(ref <= 300.0, ref, np.nan)
    assert np.array_equal(np.isnan(got), np.isnan(ref_in))
    assert np.nanmax(np.abs(got - ref_in)) < EXACT_M
    assert np.all((owner >= 0) == ~np.isnan(got))
    hit = (ref <= 5.0) & (np.arange(600) >= 50)
    assert hit.sum() > 20 and (~hit).sum() > 20
    assert np.array_equal(d[F.STATUS] == ShipStatus.COLLIDED, hit)
    assert np.all(d[F.U, hit] == 0.0) and np.all(d[F.U, ~hit] == 3.0)  # collided ships stop
    # collisions only (the step's call): no distances, the same ships marked
    d2 = d.copy()
    d2[F.STATUS, 50:] = ShipStatus.SAILING
    got2, _ = w.check(d2, tb, np.arange(600), thr)
    assert np.isnan(got2).all()
    assert np.array_equal(d2[F.STATUS] == ShipStatus.COLLIDED, hit)


def test_parallel_land_kernels_are_bit_identical_to_serial() -> None:
    from shiplab.core.state import C, F, ShipStatus
    from shiplab.world import land_kernels

    w, d, tb = _fleet_near_land(1000, seed=4)
    q = np.ascontiguousarray(
        hull_corners(d[F.X], d[F.Y], d[F.PSI], tb[C.LENGTH], tb[C.WIDTH], tb[C.BOW])
    )
    limit = np.full(1000, 250.0)
    a = land_kernels.hull_land_distance(q, limit, w.kernel_land)
    b = land_kernels.hull_land_distance_parallel(q, limit, w.kernel_land)
    assert np.array_equal(a[0], b[0]) and np.array_equal(a[1], b[1])
    index = np.arange(1000, dtype=np.int64)
    thr = np.full(1000, 2.0)
    prev = d.copy()  # 12 m back along the heading: the swept test runs too
    prev[F.X] -= 12.0 * np.cos(d[F.PSI])
    prev[F.Y] -= 12.0 * np.sin(d[F.PSI])
    d1, d2 = d.copy(), d.copy()
    c = land_kernels.land_check(d1, prev, tb, index, thr, limit, w.kernel_land)
    e = land_kernels.land_check_parallel(d2, prev, tb, index, thr, limit, w.kernel_land)
    assert np.array_equal(c[0], e[0]) and np.array_equal(c[1], e[1])
    assert np.array_equal(d1, d2, equal_nan=True)
    # the fused check measures what the distance query does, but for the ships that it put
    # back along their path to where they first touched land
    moved = np.any(d1[[F.X, F.Y, F.PSI]] != d[[F.X, F.Y, F.PSI]], axis=0)
    assert moved.sum() > 0 and np.all(d1[F.STATUS, moved] == ShipStatus.COLLIDED)
    assert np.array_equal(c[0][~moved], a[0][~moved])
    assert np.all(c[0][moved] <= 2.0)  # within the 2 m threshold, where they stopped


def test_a_step_cannot_carry_a_hull_over_land() -> None:
    from shiplab.core.state import C, F, ShipStatus

    # a 2 m rock at the origin; a 30 m x 6 m hull heading north jumps from 40 m south of it to
    # 40 m north in one step: neither end pose touches it, the swept area does
    w = World.from_polygons([[(-1, -1), (-1, 1), (1, 1), (1, -1)]])
    tb = np.zeros((C.COUNT, 3))
    tb[C.LENGTH], tb[C.WIDTH], tb[C.BOW] = 30.0, 6.0, 10.0
    prev = np.zeros((F.COUNT, 3))
    prev[F.X] = -50.0  # bows 10 m ahead of the pivot: hulls from x = -70 to -40
    prev[F.Y] = [0.0, 5.0, 5.5]  # hulls 6 m wide: over the rock, 1 m and 1.5 m beside it
    d = prev.copy()
    d[F.X] = 60.0  # hulls from x = 40 to 70
    index = np.arange(3)
    # one step: the first hull swept over the rock, the second passed 5 - 3 - 1 = 1 m from it
    got, _ = w.check(d.copy(), tb, index, np.zeros(3), 100.0)
    # by hand: 40 m from the hulls' sterns to the rock's north face, and 0, 1, 1.5 m aside
    assert np.allclose(
        got, [39.0, math.hypot(39.0, 1.0), math.hypot(39.0, 1.5)], rtol=0, atol=EXACT_M
    )
    d1 = d.copy()
    w.check(d1, tb, index, np.zeros(3), prev=prev)
    assert d1[F.STATUS].tolist() == [ShipStatus.COLLIDED, ShipStatus.SAILING, ShipStatus.SAILING]
    # within a 1.2 m threshold the second (1 m off) collides too, the third (1.5 m) does not
    d2 = d.copy()
    w.check(d2, tb, index, np.full(3, 1.2), prev=prev)
    assert d2[F.STATUS].tolist() == [ShipStatus.COLLIDED, ShipStatus.COLLIDED, ShipStatus.SAILING]
    # without the old poses only the end poses count: nobody touched
    d3 = d.copy()
    w.check(d3, tb, index, np.full(3, 1.2))
    assert (d3[F.STATUS] == ShipStatus.SAILING).all()


def test_long_steps_do_not_jump_a_pier() -> None:
    from shiplab.core.state import C

    # a lifeboat at full speed with 30 s steps covers ~90 m a step, far more than its length,
    # toward a 1 m wide pier across its track; it must stop at the pier, not pass it
    sc = (
        shiplab.ScenarioBuilder("pier")
        .simulation(dt_s=30.0)
        .ship("boat", preset="lifeboat", position=(0, 0), heading_deg=0, speed_kn=6)
        .land([(200, -100), (200, 100), (201, 100), (201, -100)])
        .build()
    )
    traj = shiplab.simulate(sc, steps=12)
    final = traj.final
    assert final.status[0] == shiplab.ShipStatus.COLLIDED
    # it stopped where its bow met the pier's south face (x = 200 m), not beyond the pier
    bow = float(final.params.table[C.BOW, 0])
    assert final.x[0] + bow == pytest.approx(200.0, abs=EXACT_M)
    assert final.psi[0] == 0.0 and final.y[0] == 0.0
    ev = traj.events
    assert list(ev["event"]) == ["collided"] and list(ev["land"]) == ["land obstacle #1"]
    assert traj.to_dataframe()["dist_land"].iloc[-1] == pytest.approx(0.0, abs=EXACT_M)


@pytest.mark.parametrize("copy", ["pickle", "deepcopy"])
def test_state_with_land_stays_read_only_after_a_copy(copy: str) -> None:
    """Issue 17, finding 7: the environment's arrays of a pickled state with land stay read-only.

    On 8c114cd ``params.world.scenario`` and ``params.world.land_range`` came back writeable.
    """
    import copy as copy_mod

    import shiplab

    sc = (
        shiplab.ScenarioBuilder("isle")
        .ship("a", preset="lifeboat", position=(0, 0))
        .land([(100, -50), (100, 50), (200, 50), (200, -50)])
        .build()
    )
    s = shiplab.make_state(sc)
    s2 = pickle.loads(pickle.dumps(s)) if copy == "pickle" else copy_mod.deepcopy(s)
    env = s2.params.world
    for arr in (env.scenario, env.land_range):
        assert not arr.flags.writeable
        with pytest.raises(ValueError):
            arr[0] = 1
    assert env.active and env.world_of(0).n_land == 1
    assert np.array_equal(env.scenario, s.params.world.scenario)
    assert np.array_equal(env.land_range, s.params.world.land_range)
