"""Bounded inputs (issue 17, findings 3 and 4): each hostile file ends in a located ScenarioError."""

from __future__ import annotations

import os
import time
from pathlib import Path

import numpy as np
import pytest

from shiplab.scenario import ScenarioError, load_scenarios, parse_scenarios
from shiplab.scenario.limits import RANGES, YAML_LOADER, Limits, get_limits

SHIP = "{id: a, preset: lifeboat, position: [0, 0]}"


def _file(tmp_path: Path, text: str, name: str = "s.yaml") -> Path:
    path = tmp_path / name
    path.write_text(text)
    return path


def _refused(path: Path | str, *needles: str, **kw: object) -> str:
    start = time.perf_counter()
    with pytest.raises(ScenarioError) as info:
        load_scenarios(path, **kw)  # type: ignore[arg-type]
    assert time.perf_counter() - start < 10.0
    text = str(info.value)
    assert str(path) in text, text
    for needle in needles:
        assert needle in text, text
    return text


def test_the_c_loader_is_used():
    import yaml

    assert YAML_LOADER is getattr(yaml, "CSafeLoader", yaml.SafeLoader)


def test_billion_laughs_is_refused_quickly(tmp_path):
    lines = ['a0: &a0 ["lol","lol","lol","lol","lol","lol","lol","lol","lol"]']
    for k in range(1, 10):
        lines.append(f"a{k}: &a{k} [" + ",".join([f"*a{k - 1}"] * 9) + "]")
    text = "\n".join(lines) + f"\nscenarios: {{s: [{SHIP}]}}\nx: *a9\n"
    _refused(_file(tmp_path, text), "aliases expanded", "limit: nodes")


def test_too_many_aliases_are_refused(tmp_path):
    text = "a: &x 1\nb: [" + ",".join(["*x"] * 50) + "]\n"
    _refused(_file(tmp_path, text), "more than 10 aliases", limits={"aliases": 10})


def test_deep_nesting_is_refused(tmp_path):
    _refused(_file(tmp_path, "[" * 20_000), ":1:", "nesting")  # libyaml's own limit (1000)
    _refused(_file(tmp_path, "[" * 100 + "]" * 100), ":1:", "nested more than 64 levels")
    _refused(_file(tmp_path, "a:\n" + "".join(" " * k + "- \n" for k in range(1, 100))), "nested")


def test_a_recursive_alias_is_refused(tmp_path):
    _refused(_file(tmp_path, "a: &x [*x]\n"), "names no complete anchor")


def test_long_texts_and_large_files_are_refused(tmp_path):
    text = f"scenarios: {{s: [{{id: a, preset: {'x' * 5000}, position: [0, 0]}}]}}\n"
    _refused(_file(tmp_path, text), ":1:", "5000 characters", "text_chars")
    big = _file(tmp_path, "# " + "x" * 2000 + "\n", "big.yaml")
    _refused(big, "more than the limit of 1000", limits=Limits(file_bytes=1000))


@pytest.mark.skipif(not os.path.exists("/dev/zero"), reason="needs /dev/zero")
def test_devices_fifos_and_folders_are_not_read(tmp_path):
    _refused("/dev/zero", "not a regular file")
    fifo = tmp_path / "pipe.yaml"
    os.mkfifo(fifo)
    _refused(fifo, "not a regular file")
    _refused(tmp_path, "is a folder")
    land = f"scenarios: {{s: [{SHIP}]}}\nland: [{{file: /dev/zero}}]\n"
    _refused(_file(tmp_path, land), "land obstacle #1", "not a regular file")
    image = f"scenarios: {{s: [{SHIP}]}}\nmap: {{image: /dev/zero}}\n"
    _refused(_file(tmp_path, image), "field 'image'", "not a regular file")


def test_deep_geojson_is_refused(tmp_path):
    (tmp_path / "deep.geojson").write_text("[" * 100_000)
    text = f"scenarios: {{s: [{SHIP}]}}\nland: [{{file: deep.geojson}}]\n"
    _refused(_file(tmp_path, text), "land")


def test_a_decompression_bomb_image_is_refused_from_its_header(tmp_path):
    from PIL import Image

    Image.new("1", (12_000, 12_000)).save(tmp_path / "bomb.png")  # small file, 144 Mpx
    text = f"scenarios: {{s: [{SHIP}]}}\nmap: {{image: bomb.png}}\n"
    _refused(_file(tmp_path, text), "field 'image'", "12000 x 12000 pixels", "image_pixels")


def test_a_grid_that_expands_too_far_is_refused_before_it_is_read(tmp_path):
    """Issue 32: a 3.3 MB .npz once expanded to 3.2 GB (MemoryError). The zip directory's sizes
    are checked before anything is decompressed: 5 M float64 zeros are 40 MB, the cap is
    8 * MAX_POINTS + 4096 = 32 004 096 bytes."""
    from shiplab.scenario.grids import MAX_ARRAY_BYTES, read_grid

    assert MAX_ARRAY_BYTES == 8 * 4_000_000 + 4096
    np.savez_compressed(tmp_path / "bomb.npz", x_m=np.zeros(5_000_000), y_m=[0.0, 1.0])
    assert (tmp_path / "bomb.npz").stat().st_size < 1_000_000  # small on disk
    with pytest.raises(ValueError, match=r"array 'x_m.npy' expands to 40000128 bytes"):
        read_grid(str(tmp_path / "bomb.npz"), "depth")
    text = f"scenarios: {{s: [{SHIP}]}}\nenvironment: {{depth_m: {{file: bomb.npz}}}}\n"
    _refused(_file(tmp_path, text), "depth_m.file", "expands to")


def test_a_decompression_bomb_is_refused_by_load_map_image(tmp_path):
    from PIL import Image

    from shiplab.world.raster import load_map_image

    Image.new("1", (3000, 3000)).save(tmp_path / "big.png")
    with pytest.raises(ValueError, match=r"big\.png.*3000 x 3000 pixels"):
        load_map_image(tmp_path / "big.png", max_pixels=1_000_000)


def test_ship_counts_are_bounded():
    ships = [{"id": f"s{k}", "preset": "lifeboat", "position": [0, 10 * k]} for k in range(30)]
    with pytest.raises(ScenarioError, match="30 ships, more than the limit of 20 per scenario"):
        parse_scenarios({"scenarios": {"s": ships}}, limits={"ships_per_scenario": 20})
    data = {"scenarios": {"a": ships[:15], "b": ships[15:]}}
    with pytest.raises(ScenarioError, match="30 ships in the file, more than the limit of 25"):
        parse_scenarios(data, limits={"ships_per_file": 25})


def test_limits_come_from_the_environment(monkeypatch):
    monkeypatch.setenv("SHIPLAB_LIMITS", "depth=7, unchecked_ranges=1")
    assert get_limits().depth == 7 and get_limits().unchecked_ranges
    monkeypatch.setenv("SHIPLAB_LIMITS", "nope=1")
    with pytest.raises(ValueError, match="unknown limit 'nope'"):
        get_limits()


@pytest.mark.parametrize(
    ("field", "value"),
    [
        ("mass_t", 1e308),
        ("length_m", 1e-300),
        ("rpm_max", 1e308),
        ("rudder_area_m2", 1e15),
        ("position", [1e200, 0]),
        ("speed_kn", 1e6),
    ],
)
def test_physical_values_out_of_range_are_refused(field, value):
    ship = {"id": "a", "preset": "lifeboat", "position": [0, 0], field: value}
    with pytest.raises(ScenarioError, match=f"ship 'a', field '{field}': expected a value in"):
        parse_scenarios({"scenarios": {"s": [ship]}})


def test_simulation_and_land_out_of_range_are_refused():
    ship = {"id": "a", "preset": "lifeboat", "position": [0, 0]}
    with pytest.raises(ScenarioError, match="simulation root, field 'dt_s': expected a value in"):
        parse_scenarios({"scenarios": {"s": [ship]}, "simulation": {"dt_s": 1e300}})
    land = [[[0, 0], [1e200, 0], [0, 1e200]]]
    with pytest.raises(ScenarioError, match="land obstacle #1, corner #2: expected a value in"):
        parse_scenarios({"scenarios": {"s": [ship]}, "land": land})


def test_ranges_can_be_overridden_for_research():
    ship = {"id": "a", "preset": "lifeboat", "position": [0, 0], "mass_t": 5e7}
    data = {"scenarios": {"s": [ship]}}
    with pytest.raises(ScenarioError):
        parse_scenarios(data)
    assert parse_scenarios(data, limits={"ranges": {"mass_t": (1.0, 1e8)}})["s"].ships[0].mass_t
    assert parse_scenarios(data, limits=Limits(unchecked_ranges=True))


def test_every_range_is_ordered_and_finite():
    for name, (lo, hi) in RANGES.items():
        assert np.isfinite([lo, hi]).all() and lo < hi, name


def test_shipped_scenarios_and_presets_are_within_the_ranges():
    from shiplab import presets

    for name in presets.names():
        parse_scenarios({"scenarios": {"s": [{"id": "a", "preset": name, "position": [0, 0]}]}})
    for path in sorted(Path(__file__).parents[2].glob("scenarios/**/*.yaml")):
        load_scenarios(path)


@pytest.mark.parametrize(
    ("where", "text"),
    [
        ("land obstacle #1, corner #1", "land: [[[BIG, 0], [0, 1], [1, 1]]]"),
        ("field 'depth_m'", "environment: {depth_m: BIG}"),
        ("field 'position[0]'", None),
    ],
)
def test_a_number_too_large_for_a_float_is_a_located_error(tmp_path, where, text):
    """Issue 32: a land corner of 400 digits once raised OverflowError."""
    big = "9" * 400
    ship = SHIP if text is not None else SHIP.replace("[0, 0]", f"[{big}, 0]")
    body = f"scenarios: {{s: [{ship}]}}\n" + (text.replace("BIG", big) + "\n" if text else "")
    _refused(_file(tmp_path, body), where)


def test_route_points_per_ship_are_bounded_before_they_are_validated():
    """Issue 32: 650 000 waypoints (6.4 MB, every other limit kept) once took 30 s and 1.5 GB."""
    ship = {"id": "a", "preset": "lifeboat", "position": [0, 0]}
    ship["waypoints"] = [[float(k), 0.0] for k in range(650_000)]
    start = time.perf_counter()
    with pytest.raises(
        ScenarioError, match=r"field 'waypoints': 650000 waypoints, more than the limit of 10000"
    ):
        parse_scenarios({"scenarios": {"s": {"ships": [ship]}}})
    assert time.perf_counter() - start < 5.0
    ship["waypoints"] = ship["waypoints"][:20_000]
    (sc,) = parse_scenarios(
        {"scenarios": {"s": {"ships": [ship]}}}, limits={"points_per_ship": 20_000}
    ).values()
    assert len(sc.ships[0].waypoints) == 20_000
