"""Write the sample maps of ``scenarios/``: an archipelago image, a harbour GeoJSON, a scenario.

* ``scenarios/archipelago.png``: 800 x 600 px archipelago in the default palette
  (:func:`shiplab.world.raster.make_archipelago_image`) at 0.1 px/m: 8 km east-west by 6 km
  north-south.
* ``scenarios/harbour.geojson``: two breakwaters of a harbour on the map's west edge, positions
  ``[easting, northing]`` [m] as GIS tools write them.
* ``scenarios/archipelago.yaml``: ships on routes through the islands (each leg checked to keep
  ``CLEARANCE_M`` from land), with AIS, lidar and a camera, and a collision distance.

Usage::

    python tools/make_sample_maps.py            # rewrites the three files
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

import numpy as np
import shapely
import yaml
from PIL import Image

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from shiplab.world.build import build_world  # noqa: E402
from shiplab.world.raster import make_archipelago_image  # noqa: E402

SEED = 3
WIDTH, HEIGHT = 800, 600
SCALE = 0.1  # px per metre
CLEARANCE_M = 250.0
HARBOUR = [  # breakwaters [(x north, y east)] [m]
    [(2600, 150), (2600, 700), (2680, 700), (2680, 150)],
    [(3320, 150), (3320, 700), (3400, 700), (3400, 150)],
]


def _routes(
    land: object, n: int, rng: np.random.Generator
) -> list[tuple[tuple[float, float], tuple[float, float], tuple[float, float]]]:
    """``n`` two-leg routes (start, waypoint, destination) [m] clear of land by CLEARANCE_M."""
    height_m, width_m = HEIGHT / SCALE, WIDTH / SCALE
    clear = shapely.buffer(land, CLEARANCE_M)
    out: list[tuple[tuple[float, float], tuple[float, float], tuple[float, float]]] = []
    while len(out) < n:
        pts = rng.uniform([300, 1000], [height_m - 300, width_m - 300], size=(3, 2))
        line = shapely.LineString(pts)
        if line.length < 6000 or line.intersects(clear):
            continue
        a, b, c = (tuple(round(float(v), 1) for v in p) for p in pts)
        out.append((a, b, c))  # type: ignore[arg-type]
    return out


def main() -> int:
    folder = ROOT / "scenarios"
    img = make_archipelago_image(WIDTH, HEIGHT, seed=SEED)
    Image.fromarray(img).save(folder / "archipelago.png", optimize=True)
    features = [
        {
            "type": "Feature",
            "properties": {"name": f"breakwater {k + 1}"},
            "geometry": {
                "type": "Polygon",
                "coordinates": [[[y, x] for x, y in [*poly, poly[0]]]],
            },
        }
        for k, poly in enumerate(HARBOUR)
    ]
    (folder / "harbour.geojson").write_text(
        json.dumps({"type": "FeatureCollection", "features": features}, indent=1) + "\n"
    )
    from shiplab.scenario.schema import MapSpec

    world = build_world(
        MapSpec(image=str(folder / "archipelago.png"), scale=SCALE, size=(WIDTH, HEIGHT)),
        land=[],
        land_files=[str(folder / "harbour.geojson")],
    )
    assert world is not None
    rng = np.random.default_rng(SEED)
    (a0, a1, a2), (b0, b1, b2) = _routes(world.union, 2, rng)
    ships = [
        {
            "id": "tanker",
            "preset": "oil_tanker",
            "position": list(a0),
            "heading_deg": round(
                float(np.degrees(np.arctan2(a1[1] - a0[1], a1[0] - a0[0]))) % 360, 1
            ),
            "speed_kn": 10,
            "waypoints": [list(a1)],
            "destination": list(a2),
            "autopilot": True,
            "sensors": {"lidar": {"n_beams": 36, "range_m": 1500}, "camera": True},
        },
        {
            "id": "boat",
            "preset": "lifeboat",
            "position": list(b0),
            "heading_deg": round(
                float(np.degrees(np.arctan2(b1[1] - b0[1], b1[0] - b0[0]))) % 360, 1
            ),
            "speed_kn": 8,
            "waypoints": [list(b1)],
            "destination": list(b2),
            "autopilot": True,
            "agent": "colreg",  # avoids the tanker, which keeps to its autopilot
            "sensors": {"ais": {"range_m": 5000, "noise_position_m": 5.0}},
        },
    ]
    data = {
        "scenarios": {"archipelago": {"ships": ships}},
        "map": {"image": "archipelago.png", "scale": SCALE},
        "land": [{"file": "harbour.geojson"}],
        "simulation": {"dt_s": 1.0, "max_steps": 3600, "collision_distance_m": 10.0},
    }
    header = (
        "# An archipelago (map image in the default palette, 0.1 px/m: 8 km east-west, 6 km\n"
        "# north-south) with a harbour whose breakwaters come from a GeoJSON file.  Written by\n"
        "# tools/make_sample_maps.py: the routes keep 250 m from land.\n"
    )
    text = yaml.safe_dump(data, sort_keys=False, default_flow_style=None)
    (folder / "archipelago.yaml").write_text(header + text)
    print(f"wrote {folder / 'archipelago.png'}, harbour.geojson, archipelago.yaml: {world}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
