"""Benchmark of the world: building it, land distances and collisions per step, the lidar.

Prints, in one run:

* world building (map image -> polygons -> World with its index) for 800 x 600 and
  8000 x 6000 pixel archipelago maps, split into the raster part
  (:func:`shiplab.world.raster.load_map_image`) and the World part (union, segments, grid,
  hierarchy);
* per-step cost of the exact land checks for 1, 10, 100 and 1 000 ships near a coastline of
  10 000 vertices (ships 0 to 500 m off a wavy coast, random headings, lifeboats and tankers):
  the collision test (touch or within 10 m), the distance to land up to 500 m, and both, against
  shapely's STRtree queries ship by ship (the same exact numbers);
* a 64-beam lidar for 10 ships;
* ``shiplab.step`` for 100 ships in open water and along that coast.

Targets (issue 4): the full check for 1 000 ships under 2 ms per step; the 8000 x 6000 map under
2 s.

Usage::

    python benchmarks/bench_world.py            # full run
    python benchmarks/bench_world.py --quick    # short timings, small map only
"""

from __future__ import annotations

import argparse
import math
import sys
import tempfile
import time
from collections.abc import Callable
from pathlib import Path

import numpy as np
import shapely

import shiplab
from shiplab.core.hull import hull_corners
from shiplab.core.state import C, F, ShipStatus
from shiplab.scenario.schema import MapSpec, Scenario, ShipSpec
from shiplab.sensors import lidar
from shiplab.world import land_kernels
from shiplab.world.build import build_world
from shiplab.world.world import PARALLEL_MIN_HULLS, World

COAST_VERTICES = 10_000
OFFSHORE_M = 500.0
THRESHOLD_M = 10.0
STEP_M = 8.0  # how far each ship moved in the step before the check [m]: 15.5 kn for 1 s
SIZES = (1, 10, 100, 1000)
TARGET_FULL_1000_MS = 2.0
TARGET_MAP_S = 2.0


def best_time(fn: Callable[[], object], min_time: float, repeats: int = 3) -> float:
    """Best seconds per call of ``fn`` over ``repeats`` runs of at least ``min_time`` s."""
    fn()
    best = math.inf
    for _ in range(repeats):
        n = 0
        t0 = time.perf_counter()
        while True:
            fn()
            n += 1
            el = time.perf_counter() - t0
            if el >= min_time:
                break
        best = min(best, el / n)
    return best


def coast(n_vertices: int = COAST_VERTICES) -> shapely.Polygon:
    """Land south of a wavy coastline along y (x north): 20 km of coast, ``n_vertices`` corners."""
    y = np.linspace(0.0, 20_000.0, n_vertices - 2)
    x = 300.0 * np.sin(y / 900.0) + 80.0 * np.sin(y / 97.0) + 15.0 * np.sin(y / 11.0)
    ring = np.column_stack([x, y])
    ring = np.vstack([ring, [[-3000.0, 20_000.0], [-3000.0, 0.0]]])
    return shapely.Polygon(ring)


def ships_near(poly: shapely.Polygon, n: int, rng: np.random.Generator) -> np.ndarray:
    """``(F.COUNT, n)`` states of ships 0..OFFSHORE_M off the coast (never on land)."""
    y = rng.uniform(500.0, 19_500.0, n)
    x_coast = 300.0 * np.sin(y / 900.0) + 80.0 * np.sin(y / 97.0) + 15.0 * np.sin(y / 11.0)
    d = np.zeros((F.COUNT, n))
    d[F.X] = x_coast + rng.uniform(130.0, 130.0 + OFFSHORE_M, n)
    d[F.Y] = y
    d[F.PSI] = rng.uniform(0.0, 2.0 * np.pi, n)
    return d


def sailing_fleet(
    poly: shapely.Polygon, n: int, rng: np.random.Generator
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """A fleet as the step sees it: ``(state after the step, table, state before)``, every hull
    clear of land by more than the threshold before the step (a hull that touched would have
    stopped already) and moved STEP_M along its heading since (some now hit the coast)."""
    keep_d, keep_tb = [], []
    while sum(a.shape[1] for a in keep_d) < n:
        d = ships_near(poly, 2 * n, rng)
        tb = table_for(2 * n, rng)
        d[F.X] -= STEP_M * np.cos(d[F.PSI])  # the poses before the step
        d[F.Y] -= STEP_M * np.sin(d[F.PSI])
        q = hull_corners(d[F.X], d[F.Y], d[F.PSI], tb[C.LENGTH], tb[C.WIDTH], tb[C.BOW])
        clear = shapely.distance(shapely.polygons(q), poly) > THRESHOLD_M
        keep_d.append(d[:, clear])
        keep_tb.append(tb[:, clear])
    prev = np.ascontiguousarray(np.concatenate(keep_d, axis=1)[:, :n])
    tb = np.ascontiguousarray(np.concatenate(keep_tb, axis=1)[:, :n])
    d0 = prev.copy()
    d0[F.X] += STEP_M * np.cos(prev[F.PSI])
    d0[F.Y] += STEP_M * np.sin(prev[F.PSI])
    return d0, tb, prev


def table_for(n: int, rng: np.random.Generator) -> np.ndarray:
    tb = np.zeros((C.COUNT, n))
    length = rng.choice([16.0, 235.0], n)
    tb[C.LENGTH] = length
    tb[C.WIDTH] = length / 6.0
    tb[C.BOW] = length / 3.0
    return tb


def bench_maps(sizes: list[tuple[int, int]], min_time: float) -> None:
    from PIL import Image

    from shiplab.world.raster import (
        DEFAULT_PALETTE,
        land_mask,
        load_map_image,
        make_archipelago_image,
    )

    t0 = time.perf_counter()
    World.from_polygons([[(0, 0), (0, 10), (10, 10)]])  # loads the compiled kernels once
    blank = np.full((2048, 1024, 3), DEFAULT_PALETTE.water[0], dtype=np.uint8)
    blank.setflags(write=False)  # as images read by Pillow
    land_mask(blank)  # the one-pass colour classification of large maps
    print(
        f"\nloading the compiled world kernels (once per process): {time.perf_counter() - t0:.3f} s"
    )
    print("world building from a map image (archipelago, default palette, 1 px = 1 m)")
    print(f"{'pixels':>12} | {'raster s':>9} {'World s':>8} {'total s':>8} | polygons segments")
    with tempfile.TemporaryDirectory() as tmp:
        for w, h in sizes:
            path = Path(tmp) / f"map_{w}x{h}.png"
            Image.fromarray(make_archipelago_image(w, h, seed=1)).save(path)
            spec = MapSpec(image=str(path), scale=1.0, size=(w, h))
            t0 = time.perf_counter()
            polys = load_map_image(path, 1.0)
            t1 = time.perf_counter()
            world = World.from_polygons(polys, [f"map land #{k + 1}" for k in range(len(polys))])
            t2 = time.perf_counter()
            total = t2 - t0
            print(
                f"{w:>5} x {h:<5} | {t1 - t0:>9.3f} {t2 - t1:>8.3f} {total:>8.3f} | "
                f"{len(polys):>8} {len(world.segs):>9}"
            )
            if w * h >= 8000 * 6000:
                ok = total < TARGET_MAP_S
                print(
                    f"target 8000 x 6000 map < {TARGET_MAP_S:g} s: {total:.2f} s -> {'MET' if ok else 'MISSED'}"
                )
            del spec
    _ = min_time


def bench_checks(min_time: float) -> None:
    rng = np.random.default_rng(0)
    poly = coast()
    t0 = time.perf_counter()
    world = World.from_polygons([poly], ["coast"])
    t_build = time.perf_counter() - t0
    print(
        f"\nland checks near a coastline of {len(shapely.get_coordinates(poly)) - 1} vertices "
        f"(World built in {t_build * 1e3:.0f} ms; {len(world.segs)} segments); ships 130..630 m "
        f"off the coast line, threshold {THRESHOLD_M:g} m, range {OFFSHORE_M:g} m; each hull clear "
        f"of land before the step and {STEP_M:g} m on since (hits: ships that touch in this step)"
    )
    print(
        "columns: collision = the step's check alone (touch or within the threshold); distance = "
        "World.hull_distance from the hulls' corners;\n"
        "full = World.check, both in one pass over the hulls from the state (all cores from "
        f"{PARALLEL_MIN_HULLS} ships); 1 core = the same kernel on one core;\n"
        "shapely = STRtree.query_nearest ship by ship (the thesis's way, with exact distances)"
    )
    print(
        f"{'ships':>6} {'hits':>4} | {'collision':>10} {'distance':>10} | {'full':>9} {'per ship':>9} "
        f"{'1 core':>9} | {'shapely':>10} {'per ship':>9} | speed-up"
    )
    grid = world.kernel_land
    results = {}
    for n in SIZES:
        d0, tb, prev = sailing_fleet(poly, n, rng)
        index = np.arange(n, dtype=np.int64)
        thr = np.full(n, THRESHOLD_M)
        limit = np.full(n, OFFSHORE_M)

        def collide(
            d0: np.ndarray = d0, tb: np.ndarray = tb, index: np.ndarray = index,
            thr: np.ndarray = thr, prev: np.ndarray = prev,
        ) -> None:  # fmt: skip
            world.check(d0.copy(), tb, index, thr, prev=prev)

        def corners(d0: np.ndarray = d0, tb: np.ndarray = tb) -> np.ndarray:
            return hull_corners(d0[F.X], d0[F.Y], d0[F.PSI], tb[C.LENGTH], tb[C.WIDTH], tb[C.BOW])

        def distance() -> None:
            world.hull_distance(corners(), OFFSHORE_M)

        def full(
            d0: np.ndarray = d0, tb: np.ndarray = tb, index: np.ndarray = index,
            thr: np.ndarray = thr, prev: np.ndarray = prev,
        ) -> tuple[np.ndarray, np.ndarray]:  # fmt: skip
            d = d0.copy()
            return d, world.check(d, tb, index, thr, OFFSHORE_M, prev=prev)[0]

        def full_one_core(
            d0: np.ndarray = d0, tb: np.ndarray = tb, index: np.ndarray = index,
            thr: np.ndarray = thr, limit: np.ndarray = limit, prev: np.ndarray = prev,
        ) -> None:  # fmt: skip
            land_kernels.land_check(d0.copy(), prev, tb, index, thr, limit, grid)

        polys_ref = shapely.polygons(corners())

        def shapely_full() -> None:
            hulls = shapely.polygons(corners())
            for hp in hulls:  # ship by ship, as the thesis's simulator queried its rtree
                world.tree.query_nearest(hp, max_distance=OFFSHORE_M, return_distance=True)

        # the compiled answers are shapely's: distances to 1e-6 m, collisions the same ships
        # (the end hull, or the convex hull of the old and new corners, within the threshold);
        # ships stopped by the swept test stand where they first touched, within the threshold
        ref = shapely.distance(polys_ref, poly)
        old = hull_corners(
            prev[F.X], prev[F.Y], prev[F.PSI], tb[C.LENGTH], tb[C.WIDTH], tb[C.BOW]
        )  # fmt: skip
        swept = shapely.convex_hull(shapely.multipoints(np.concatenate([corners(), old], 1)))
        ref_hit = (ref <= THRESHOLD_M) | (shapely.distance(swept, poly) <= THRESHOLD_M)
        d_after, got = full()
        moved = np.any(d_after[[F.X, F.Y]] != d0[[F.X, F.Y]], axis=0)
        ref_in = np.where(ref <= OFFSHORE_M, ref, np.nan)
        ok = np.array_equal(np.isnan(got[~moved]), np.isnan(ref_in[~moved]))
        ok = ok and bool(np.nanmax(np.abs(got - ref_in)[~moved], initial=0.0) < 1e-6)
        ok = ok and bool(np.all(got[moved] <= THRESHOLD_M))
        ok = ok and np.array_equal(d_after[F.STATUS] == ShipStatus.COLLIDED, ref_hit)
        ok = ok and np.allclose(
            world.hull_distance(corners(), OFFSHORE_M)[~moved], got[~moved], equal_nan=True
        )
        if not ok:
            raise RuntimeError("compiled land checks differ from shapely's")
        tc = best_time(collide, min_time)
        td = best_time(distance, min_time)
        tf = best_time(full, min_time)
        t1 = best_time(full_one_core, min_time)
        ts = best_time(shapely_full, min_time, repeats=1 if n >= 1000 else 3)
        results[n] = tf
        hits = int(np.count_nonzero(d_after[F.STATUS] == ShipStatus.COLLIDED))
        print(
            f"{n:>6} {hits:>4} | {tc * 1e3:>8.3f}ms {td * 1e3:>8.3f}ms | {tf * 1e3:>7.3f}ms "
            f"{tf / n * 1e6:>7.2f}us {t1 * 1e3:>7.3f}ms | {ts * 1e3:>8.2f}ms {ts / n * 1e6:>7.2f}us"
            f" | {ts / tf:>6.0f}x"
        )
    v = results[1000] * 1e3
    print(
        f"target full check for 1000 ships < {TARGET_FULL_1000_MS:g} ms/step: {v:.3f} ms -> "
        f"{'MET' if v < TARGET_FULL_1000_MS else 'MISSED'}"
    )

    # 64-beam lidar for 10 ships along the coast, and whole steps
    n = 10
    d0 = ships_near(poly, n, rng)
    ships = [
        ShipSpec(
            id=f"s{k}", preset="lifeboat", position=(float(d0[F.X, k]), float(d0[F.Y, k])),
            heading_deg=float(np.degrees(d0[F.PSI, k])), speed_kn=5.0,
            sensors={"lidar": {"n_beams": 64, "range_m": 1000.0}},  # type: ignore[arg-type]
        )
        for k in range(n)
    ]  # fmt: skip
    sc = Scenario(name="lidar", ships=ships)
    state = shiplab.make_state(sc, world=world)
    t_l = best_time(lambda: lidar(state), min_time)
    print(f"\n64-beam lidar (1000 m) for 10 ships along the coast: {t_l * 1e3:.3f} ms per reading")

    for label, w in (("open water", None), ("along the coast", world)):
        d0 = ships_near(poly, 100, rng)
        ships = [
            ShipSpec(
                id=f"s{k}", preset="lifeboat", position=(float(d0[F.X, k]), float(d0[F.Y, k])),
                heading_deg=float(np.degrees(d0[F.PSI, k])), speed_kn=5.0,
            )
            for k in range(100)
        ]  # fmt: skip
        st = shiplab.make_state(Scenario(name="fleet", ships=ships), world=w)
        holder = [st]

        def advance(holder: list = holder) -> None:
            holder[0] = shiplab.step(holder[0])

        t_s = best_time(advance, min_time)
        print(f"shiplab.step, 100 lifeboats, {label}: {t_s * 1e6:.1f} us per step")


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--quick", action="store_true", help="short timings and the small map only")
    args = ap.parse_args(argv)
    min_time = 0.05 if args.quick else 0.3
    print(f"shiplab {shiplab.__version__}, numpy {np.__version__}, shapely {shapely.__version__}, "
          f"python {sys.version.split()[0]}")  # fmt: skip
    sizes = [(800, 600)] if args.quick else [(800, 600), (8000, 6000)]
    bench_maps(sizes, min_time)
    bench_checks(min_time)
    _ = build_world
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
