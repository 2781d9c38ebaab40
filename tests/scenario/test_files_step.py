"""Validation opens no file; the resolve step (shiplab.scenario.files) reads every file a scenario
names, each problem located at the key that named it."""

from __future__ import annotations

import sys
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import numpy as np
import pytest

import shiplab
from shiplab.scenario import ScenarioError, ShipSpec, load_scenario
from shiplab.scenario.files import read_files, start_on_track
from shiplab.scenario.limits import get_limits
from shiplab.scenario.schema import CurrentSpec, Scenario, ScenarioFile

_WATCH: list[list[str]] = []  # the paths opened while a watch is on (one list per watch)


def _audit(event: str, args: tuple[Any, ...]) -> None:
    if _WATCH and event in ("open", "os.listdir", "os.scandir"):
        _WATCH[-1].append(str(args[0]))


sys.addaudithook(_audit)  # a hook stays for the process; it records only inside `opened`


class _Opened:
    def __init__(self) -> None:
        self.paths: list[str] = []

    def under(self, folder: Path) -> list[str]:
        return [p for p in self.paths if p.startswith(str(folder))]


@pytest.fixture
def opened() -> Iterator[Any]:
    """``with opened() as seen:`` records every file the block opens (Python's audit events)."""
    from contextlib import contextmanager

    @contextmanager
    def watch() -> Iterator[_Opened]:
        seen = _Opened()
        _WATCH.append(seen.paths)
        try:
            yield seen
        finally:
            _WATCH.pop()

    return watch


def _files(folder: Path) -> dict[str, Any]:
    """A scenario file's data naming one file of each kind, all present in ``folder``."""
    from PIL import Image

    Image.new("RGB", (40, 30), (0, 0, 255)).save(folder / "map.png")
    np.savez(folder / "cur.npz", x_m=[0.0, 100.0], y_m=[0.0, 100.0],
             north_kn=[[0.5, 0.5], [0.5, 0.5]], east_kn=[[0.0, 0.0], [0.0, 0.0]])  # fmt: skip
    np.savez(folder / "depth.npz", x_m=[0.0, 100.0], y_m=[0.0, 100.0],
             depth_m=[[50.0, 50.0], [50.0, 50.0]])  # fmt: skip
    # a track: 20 m north in 10 s (2 m/s), from (10, 20), heading north
    (folder / "track.csv").write_text("t,x,y\n0,10,20\n10,30,20\n20,50,20\n")
    (folder / "land.geojson").write_text(
        '{"type": "Polygon", "coordinates": [[[300, 300], [300, 350], [350, 350], [300, 300]]]}'
    )
    return {
        "map": {"image": "map.png", "scale": 0.01},
        "land": [{"file": "land.geojson"}],
        "environment": {"current": {"file": "cur.npz"}, "depth_m": {"file": "depth.npz"}},
        "scenarios": {
            "s": {
                "ships": [
                    {"id": "own", "preset": "lifeboat", "position": [0, 0]},
                    {
                        "id": "rec",
                        "model": "track",
                        "track": {"file": "track.csv"},
                        "length_m": 10,
                        "width_m": 3,
                    },
                ]
            }
        },
    }


def _context(folder: Path) -> dict[str, Any]:
    return {"base_dir": folder, "limits": get_limits(None), "allowed_agents": frozenset()}


def test_validation_opens_no_file_and_the_resolve_step_reads_each(
    tmp_path: Path, opened: Any
) -> None:
    data = _files(tmp_path)
    # imported before watching: an import opens its files
    import shiplab.scenario.tracks
    import shiplab.world.build  # noqa: F401

    with opened() as seen:
        spec = ScenarioFile.model_validate(data, context=_context(tmp_path))
    assert seen.under(tmp_path) == []  # the shapes only
    rec = spec.scenarios["s"].ships[1]
    assert rec.position is None and rec.track is not None
    assert rec.track.file == str(tmp_path / "track.csv")  # made absolute, not read
    assert spec.map.size == (800, 600)  # the default until the image is read

    with opened() as seen:
        done = read_files(spec, get_limits(None))
    names = {Path(p).name for p in seen.under(tmp_path)}
    assert {"map.png", "cur.npz", "depth.npz", "track.csv", "land.geojson"} <= names
    assert done.map.size == (40, 30)  # the image's header
    rec = done.scenarios["s"].ships[1]
    assert rec.position == (10.0, 20.0) and rec.heading_deg == 0.0  # the track at t = 0
    assert rec.speed_kn == pytest.approx(2.0 * 3600.0 / 1852.0, rel=1e-9)  # 20 m in 10 s


@pytest.mark.parametrize(
    ("remove", "where"),
    [
        ("map.png", "map root, field 'image': map image"),
        ("cur.npz", "environment root, field 'current.file': current grid file"),
        ("depth.npz", "environment root, field 'depth_m.file': depth grid file"),
        ("track.csv", "scenario 's', ship 'rec', field 'track.file': track file"),
        ("land.geojson", "land"),
    ],
)
def test_a_missing_file_is_located_at_the_key_that_names_it(
    tmp_path: Path, remove: str, where: str
) -> None:
    import yaml

    data = _files(tmp_path)
    (tmp_path / remove).unlink()
    path = tmp_path / "s.yaml"
    path.write_text(yaml.safe_dump(data))
    with pytest.raises(ScenarioError) as exc:
        load_scenario(path)
    text = str(exc.value)
    assert f"{path}:" in text and where in text and remove in text, text


def test_every_file_loads_and_sails(tmp_path: Path) -> None:
    import yaml

    path = tmp_path / "s.yaml"
    path.write_text(yaml.safe_dump(_files(tmp_path)))
    sc = load_scenario(path)
    s = shiplab.make_state(sc)
    assert (s.x[1], s.y[1]) == (10.0, 20.0)


def test_a_track_ship_made_in_python_starts_on_its_track(tmp_path: Path) -> None:
    (tmp_path / "t.csv").write_text("t,x,y\n0,100,-50\n10,100,-30\n")  # 2 m/s east
    ship = ShipSpec(
        id="rec", model="track", track={"file": str(tmp_path / "t.csv")}, length_m=10, width_m=3
    )
    assert ship.position is None  # validating it read nothing
    assert ship.resolved["position"] == (100.0, -50.0)
    assert ship.resolved["heading_deg"] == pytest.approx(90.0)
    placed = start_on_track(ship)
    assert placed.position == (100.0, -50.0) and placed.heading_deg == pytest.approx(90.0)
    s = shiplab.make_state(Scenario(name="p", ships=(ship,)))
    assert (s.x[0], s.y[0]) == (100.0, -50.0)


def test_a_track_start_that_disagrees_is_located(tmp_path: Path) -> None:
    (tmp_path / "t.csv").write_text("t,x,y\n0,100,-50\n10,100,-30\n")
    ship = ShipSpec(id="rec", model="track", track={"file": str(tmp_path / "t.csv")},
                    position=(0, 0), length_m=10, width_m=3)  # fmt: skip
    with pytest.raises(ScenarioError, match=r"field 'position': a track ship starts on its track"):
        ship.resolved  # noqa: B018


def test_a_python_scenario_with_a_missing_grid_names_the_field(tmp_path: Path) -> None:
    sc = shiplab.ScenarioBuilder("g").ship("a", preset="lifeboat", position=(0, 0)).build()
    bad = sc.model_copy(
        update={
            "environment": sc.environment.model_copy(
                update={"current": CurrentSpec(file=str(tmp_path / "none.npz"))}
            )
        }
    )
    with pytest.raises(
        ScenarioError, match=r"field 'current.file': current grid file .* not found"
    ):
        shiplab.make_state(bad)


def test_a_ship_without_a_position_or_track_is_still_told_so() -> None:
    with pytest.raises(Exception, match="position"):
        ShipSpec(id="a", preset="lifeboat")
