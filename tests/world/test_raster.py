"""Land polygons from map images (shiplab.world.raster, thesis 4.5.1 and 4.5.3)."""

from __future__ import annotations

import math

import numpy as np
import pytest
import shapely
from PIL import Image

from shiplab.world import (
    DEFAULT_PALETTE,
    LAKE_RGB,
    LAND_RGB,
    SAND_RGB,
    WATER_RGB,
    Palette,
    land_mask,
    load_map_image,
    make_archipelago_image,
    mask_to_polygons,
)

EPS = 1e-9


def pixel_union(mask: np.ndarray, scale: float, offset: tuple[float, float]) -> shapely.Geometry:
    """Reference: the union of the land pixel squares, built from the documented orientation."""
    h = mask.shape[0]
    r, c = np.nonzero(mask)
    x0, y0 = offset
    boxes = shapely.box(
        x0 + (h - 1 - r) / scale, y0 + c / scale, x0 + (h - r) / scale, y0 + (c + 1) / scale
    )
    return shapely.union_all(boxes)


def assert_exact(mask: np.ndarray, scale: float, offset: tuple[float, float]) -> list:
    polys = mask_to_polygons(mask, scale, offset)
    assert all(isinstance(p, shapely.Polygon) and p.is_valid for p in polys)
    assert all(p.exterior.is_ccw and not any(r.is_ccw for r in p.interiors) for p in polys)
    area = sum(p.area for p in polys)
    assert area == pytest.approx(mask.sum() / scale**2, rel=EPS, abs=EPS)
    ref = pixel_union(mask, scale, offset)
    union = shapely.union_all(polys)
    assert union.area == pytest.approx(area, rel=EPS, abs=EPS)  # no two polygons overlap
    assert union.symmetric_difference(ref).area == pytest.approx(0.0, abs=EPS)
    if polys:
        assert shapely.hausdorff_distance(union.boundary, ref.boundary) < 1e-6
    return polys


def test_rectangle_exact_area_outline_and_position() -> None:
    mask = np.zeros((12, 15), dtype=bool)
    mask[2:7, 3:11] = True  # rows 2..6, columns 3..10
    scale, (x0, y0) = 2.0, (100.0, -50.0)
    [poly] = assert_exact(mask, scale, (x0, y0))
    assert poly.area == 40 / 4.0
    # north edge = row 2's top; south edge = row 6's bottom; west = column 3; east = column 10.
    true = shapely.box(
        x0 + (12 - 7) / scale, y0 + 3 / scale, x0 + (12 - 2) / scale, y0 + 11 / scale
    )
    assert poly.bounds == pytest.approx(true.bounds)
    assert poly.symmetric_difference(true).area == pytest.approx(0.0, abs=EPS)
    assert shapely.hausdorff_distance(poly.exterior, true.exterior) < 1e-9
    assert len(poly.exterior.coords) == 5  # four corners + closing point: no midpoints left
    assert not poly.interiors


def test_l_shape_exact() -> None:
    mask = np.zeros((8, 8), dtype=bool)
    mask[1:7, 1:3] = True  # vertical bar, columns 1..2
    mask[5:7, 3:6] = True  # foot to the east, rows 5..6
    [poly] = assert_exact(mask, 1.0, (0.0, 0.0))
    assert poly.area == mask.sum() == 18
    # In metres (x north, y east) with H = 8: rows 1..6 span x 1..7, row 5..6 span x 1..3.
    true = shapely.Polygon([(1, 1), (7, 1), (7, 3), (3, 3), (3, 6), (1, 6)])
    assert poly.symmetric_difference(true).area == pytest.approx(0.0, abs=EPS)
    assert shapely.hausdorff_distance(poly.exterior, true.exterior) < 1e-9
    assert len(poly.exterior.coords) == 7  # six corners


def test_disc_area_and_outline() -> None:
    radius_px, n = 40.0, 100
    rows, cols = np.mgrid[0:n, 0:n] + 0.5
    mask = np.hypot(rows - 50, cols - 50) < radius_px
    scale, offset = 0.5, (1000.0, 2000.0)  # one pixel is 2 m
    [poly] = assert_exact(mask, scale, offset)
    assert poly.area == pytest.approx(mask.sum() / scale**2, rel=1e-12)
    radius_m = radius_px / scale
    assert poly.area == pytest.approx(math.pi * radius_m**2, rel=0.01)
    # The pixelised disc lies within half a pixel diagonal of the true circle.
    centre = (offset[0] + (n - 50) / scale, offset[1] + 50 / scale)
    circle = shapely.Point(centre).buffer(radius_m, quad_segs=256)
    hd = shapely.hausdorff_distance(poly.exterior, circle.exterior, densify=0.1)
    assert hd <= math.sqrt(0.5) / scale + 1e-6


def test_pixel_position_with_scale_and_offset() -> None:
    h, w = 6, 9
    r, c = 1, 7
    mask = np.zeros((h, w), dtype=bool)
    mask[r, c] = True
    scale, (x0, y0) = 4.0, (-30.0, 12.5)
    [poly] = mask_to_polygons(mask, scale, (x0, y0))
    cx, cy = poly.centroid.x, poly.centroid.y
    assert cx == pytest.approx(x0 + (h - 1 - r + 0.5) / scale)
    assert cy == pytest.approx(y0 + (c + 0.5) / scale)
    assert poly.area == pytest.approx(1 / scale**2)
    # Row 0 is the north edge, column 0 the west edge: the NW pixel sits at the top-left corner.
    mask[:] = False
    mask[0, 0] = True
    [nw] = mask_to_polygons(mask, scale, (x0, y0))
    assert nw.bounds == pytest.approx((x0 + (h - 1) / scale, y0, x0 + h / scale, y0 + 1 / scale))


def test_island_with_lake_keeps_hole() -> None:
    mask = np.zeros((20, 20), dtype=bool)
    mask[3:17, 4:16] = True
    mask[7:11, 8:12] = False  # a 4 x 4 lake
    [poly] = assert_exact(mask, 1.0, (0.0, 0.0))
    assert len(poly.interiors) == 1
    assert shapely.Polygon(poly.interiors[0]).area == 16
    assert poly.area == 14 * 12 - 16
    lake_centre = shapely.Point(20 - 9, 10)  # row 9 -> x = 20 - 9 - 0.5 + 0.5, column 10
    assert not poly.contains(lake_centre)
    assert poly.contains(shapely.Point(20 - 4, 5))


def test_full_and_empty_masks() -> None:
    assert mask_to_polygons(np.zeros((5, 7), dtype=bool), 1.0, (0.0, 0.0)) == []
    [poly] = assert_exact(np.ones((5, 7), dtype=bool), 0.1, (10.0, 20.0))
    assert poly.bounds == pytest.approx((10.0, 20.0, 60.0, 90.0))


def test_corner_touching_pixels_are_separate_valid_polygons() -> None:
    mask = np.array([[1, 0], [0, 1]], dtype=bool)
    polys = assert_exact(mask, 1.0, (0.0, 0.0))
    assert len(polys) == 2
    assert polys[0].touches(polys[1])
    # A ring around water that reaches the sea only through a corner.
    bay = np.array(
        [[1, 1, 1, 0], [1, 0, 1, 0], [1, 1, 0, 0], [0, 0, 0, 0]],
        dtype=bool,
    )
    [poly] = assert_exact(bay, 1.0, (0.0, 0.0))
    assert len(poly.interiors) == 1  # the closed-off water pixel is a hole touching the shell
    assert shapely.Polygon(poly.interiors[0]).area == 1.0
    # Two lake pixels meeting at a corner inside land: holes touching at that point.
    lake = np.ones((4, 4), dtype=bool)
    lake[1, 1] = lake[2, 2] = False
    [poly] = assert_exact(lake, 1.0, (0.0, 0.0))
    assert len(poly.interiors) == 2


def test_island_in_lake_in_island() -> None:
    mask = np.zeros((15, 15), dtype=bool)
    mask[1:14, 1:14] = True
    mask[3:12, 3:12] = False  # lake
    mask[5:10, 5:10] = True  # island in the lake
    mask[7, 7] = False  # pond on that island
    polys = assert_exact(mask, 1.0, (0.0, 0.0))
    assert sorted((p.area, len(p.interiors)) for p in polys) == [(24.0, 1), (169.0 - 81.0, 1)]


@pytest.mark.parametrize("seed", range(8))
def test_random_masks_are_exact(seed: int) -> None:
    rng = np.random.default_rng(seed)
    mask = rng.random((25, 31)) < rng.uniform(0.2, 0.8)
    assert_exact(mask, float(rng.uniform(0.1, 3.0)), (float(rng.normal()), float(rng.normal())))


def test_mask_to_polygons_rejects_bad_input() -> None:
    with pytest.raises(ValueError, match="2-D"):
        mask_to_polygons(np.zeros((2, 2, 2), dtype=bool), 1.0, (0.0, 0.0))
    with pytest.raises(ValueError, match="scale"):
        mask_to_polygons(np.ones((2, 2), dtype=bool), 0.0, (0.0, 0.0))


def test_land_mask_default_palette() -> None:
    img = np.array([[WATER_RGB, LAND_RGB, SAND_RGB], [LAKE_RGB, (0, 0, 255), (120, 120, 120)]])
    img = img.astype(np.uint8)
    expected = np.array([[False, True, True], [False, False, True]])
    np.testing.assert_array_equal(land_mask(img), expected)
    rgba = np.concatenate([img, np.full((2, 3, 1), 255, np.uint8)], axis=2)
    np.testing.assert_array_equal(land_mask(rgba), expected)
    np.testing.assert_array_equal(land_mask(img / 255.0), expected)  # imread-style floats
    near = img.astype(np.int16) + 10  # within the tolerance of the reference colours
    np.testing.assert_array_equal(land_mask(near.clip(0, 255).astype(np.uint8)), expected)


def test_land_mask_large_image_uses_same_classification() -> None:
    img = make_archipelago_image(1500, 1400, seed=2)  # above the lookup-table threshold
    small = make_archipelago_image(1500, 1400, seed=2)[:200]
    big = land_mask(img)
    np.testing.assert_array_equal(big[:200], land_mask(small))
    assert big.any() and not big.all()


def test_land_mask_unknown_colour_raises() -> None:
    img = np.zeros((3, 4, 3), dtype=np.uint8)
    img[:] = WATER_RGB
    img[1, 1:3] = (255, 0, 255)  # magenta: neither land nor water
    with pytest.raises(ValueError, match=r"2 pixel\(s\).*RGB \(255, 0, 255\)"):
        land_mask(img)
    with pytest.raises(ValueError, match="shape"):
        land_mask(np.zeros((3, 4), dtype=np.uint8))


def test_palette_is_configurable() -> None:
    pal = Palette(land=((255, 0, 0),), water=((255, 255, 255),), tolerance=0.0)
    img = np.array([[(255, 0, 0), (255, 255, 255)]], dtype=np.uint8)
    np.testing.assert_array_equal(land_mask(img, pal), [[True, False]])
    with pytest.raises(ValueError, match="match no palette"):
        land_mask(np.array([[(254, 0, 0)]], dtype=np.uint8), pal)
    with pytest.raises(ValueError):
        Palette(land=())
    with pytest.raises(ValueError):
        Palette(water=((0, 0, 256),))
    with pytest.raises(ValueError):
        Palette(tolerance=-1.0)
    with pytest.raises(AttributeError):
        DEFAULT_PALETTE.tolerance = 3.0  # type: ignore[misc]


def test_load_map_image_round_trip(tmp_path) -> None:  # type: ignore[no-untyped-def]
    img = make_archipelago_image(160, 120, seed=1)
    path = tmp_path / "map.png"
    Image.fromarray(img).save(path)
    polys = load_map_image(path, scale=0.1, offset=(5.0, 6.0))
    expected = mask_to_polygons(land_mask(img), 0.1, (5.0, 6.0))
    assert len(polys) == len(expected) > 0
    assert shapely.union_all(polys).equals(shapely.union_all(expected))
    assert sum(p.area for p in polys) == pytest.approx(land_mask(img).sum() / 0.01)
    # RGBA and palette-mode PNGs read the same.
    Image.fromarray(img).convert("RGBA").save(tmp_path / "rgba.png")
    Image.fromarray(img).convert("P", palette=Image.Palette.ADAPTIVE, colors=8).save(
        tmp_path / "pal.png"
    )
    for name in ("rgba.png", "pal.png"):
        other = load_map_image(tmp_path / name, scale=0.1, offset=(5.0, 6.0))
        assert shapely.union_all(other).equals(shapely.union_all(expected))


def test_load_map_image_errors_name_the_file(tmp_path) -> None:  # type: ignore[no-untyped-def]
    missing = tmp_path / "nowhere.png"
    with pytest.raises(FileNotFoundError, match=r"nowhere\.png"):
        load_map_image(missing)
    junk = tmp_path / "junk.png"
    junk.write_bytes(b"not a png at all")
    with pytest.raises(ValueError, match=r"junk\.png"):
        load_map_image(junk)
    bad = np.zeros((4, 4, 3), dtype=np.uint8)  # black: no palette colour
    Image.fromarray(bad).save(tmp_path / "black.png")
    with pytest.raises(ValueError, match=r"black\.png.*16 pixel\(s\)"):
        load_map_image(tmp_path / "black.png")


def test_archipelago_is_deterministic() -> None:
    a = make_archipelago_image(seed=4)
    assert a.shape == (600, 800, 3) and a.dtype == np.uint8
    np.testing.assert_array_equal(a, make_archipelago_image(seed=4))
    assert not np.array_equal(a, make_archipelago_image(seed=5))
    codes = np.unique(
        a[..., 0].astype(np.int64) << 16 | a[..., 1].astype(np.int64) << 8 | a[..., 2]
    )
    colours = {(int(c >> 16), int(c >> 8 & 255), int(c & 255)) for c in codes}
    assert colours <= {WATER_RGB, LAKE_RGB, LAND_RGB, SAND_RGB}
    mask = land_mask(a)
    assert 0.02 < mask.mean() < 0.6
    polys = mask_to_polygons(mask, 0.1, (0.0, 0.0))
    assert len(polys) >= 2
    assert any(p.interiors for p in polys)  # at least one island keeps its lake
