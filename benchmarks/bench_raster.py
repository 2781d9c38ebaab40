"""Benchmark of land polygons from a large map image (``shiplab.world.raster``).

An 8000 x 6000 pixel archipelago (``make_archipelago_image(8000, 6000)``, the thesis's default
800 x 600 map at ten times the resolution) is classified by colour (:func:`land_mask`) and turned
into exact land polygons (:func:`mask_to_polygons`).  The headline figure is mask -> polygons
(target: under 2 s); colour classification is timed separately.  Each stage is run ``--repeat``
times and the best time is printed.  The result is checked: the polygons' total area must equal
the land pixel count / scale**2.

Usage::

    python benchmarks/bench_raster.py                 # 8000 x 6000 px
    python benchmarks/bench_raster.py --quick         # 800 x 600 px
"""

from __future__ import annotations

import argparse
import time

import numpy as np
import shapely

from shiplab.world import land_mask, make_archipelago_image, mask_to_polygons
from shiplab.world.raster import DEFAULT_PALETTE, _land_mask_counting

SCALE = 1.0  # pixels per metre: one pixel is one metre (thesis 4.5.1)


def _best(fn, repeat: int):  # type: ignore[no-untyped-def]
    best, out = float("inf"), None
    for _ in range(repeat):
        t = time.perf_counter()
        out = fn()
        best = min(best, time.perf_counter() - t)
    return best, out


def main() -> None:
    """Run the benchmark and print the timings [s]."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="800 x 600 px instead of 8000 x 6000")
    ap.add_argument("--repeat", type=int, default=3, help="runs per stage (best is printed)")
    ap.add_argument("--seed", type=int, default=0)
    args = ap.parse_args()
    width, height = (800, 600) if args.quick else (8000, 6000)

    t = time.perf_counter()
    image = make_archipelago_image(width, height, seed=args.seed)
    print(f"map {width} x {height} px drawn in {time.perf_counter() - t:.2f} s")

    land_mask(image[:2048, :1024])  # loads the compiled kernel once
    t_mask, mask = _best(lambda: land_mask(image), args.repeat)
    t_ref, ref = _best(lambda: _land_mask_counting(image, DEFAULT_PALETTE), args.repeat)
    assert np.array_equal(mask, ref)
    print(
        f"land_mask (colour classification): {t_mask:.3f} s, land {mask.mean():.1%}; "
        f"counting the distinct colours (previous method, same result) {t_ref:.3f} s: "
        f"{t_ref / t_mask:.1f}x"
    )

    t_poly, polys = _best(lambda: mask_to_polygons(mask, SCALE, (0.0, 0.0)), args.repeat)
    n_vertices = int(shapely.get_num_coordinates(np.asarray(polys)).sum())
    n_holes = sum(len(p.interiors) for p in polys)
    area = float(sum(p.area for p in polys))
    expected = float(mask.sum()) / SCALE**2
    assert abs(area - expected) <= 1e-9 * max(1.0, expected), (area, expected)
    print(
        f"mask_to_polygons: {t_poly:.3f} s -> {len(polys)} polygons, {n_holes} holes, "
        f"{n_vertices} vertices; area {area:.0f} m2 = pixel count (exact)"
    )
    print(f"RESULT mask->polygons {width}x{height}: {t_poly:.3f} s (target < 2 s)")


if __name__ == "__main__":
    main()
