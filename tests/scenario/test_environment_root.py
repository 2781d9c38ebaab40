"""The ``environment:`` root: the issue's YAML, the builder, located errors, grid files."""

from __future__ import annotations

import math
import textwrap
from pathlib import Path

import numpy as np
import pytest

import shiplab
from shiplab.core.layout import C
from shiplab.core.units import KNOT
from shiplab.physics.sea import E
from shiplab.scenario import ScenarioError, dump_scenario, load_scenario

SHIP = """
scenarios:
  s:
    ships:
      - {id: own, preset: lifeboat, position: [0, 0], speed_kn: 6}
"""

ISSUE_YAML = """
environment:
  current: {speed_kn: 2.0, direction_deg: 90}    # the direction the current sets TOWARDS
  wind: {speed_kn: 30, direction_deg: 270, gusts: {model: harris, seed: 7}}   # FROM
  waves: {height_m: 2.5, period_s: 8.0, direction_deg: 270}                  # FROM
  depth_m: 25.0
"""


def _file(tmp_path: Path, env: str, name: str = "sc.yaml") -> Path:
    p = tmp_path / name
    p.write_text(textwrap.dedent(SHIP) + textwrap.dedent(env))
    return p


def test_the_issue_yaml_compiles_to_si_rows(tmp_path: Path) -> None:
    """2 kn towards east; 30 kn FROM the west blows east; waves FROM the west; 25 m deep."""
    sc = load_scenario(_file(tmp_path, ISSUE_YAML))
    p = shiplab.make_state(sc).params
    assert p.table[C.ENV, 0] == 1.0
    assert p.table[C.DEPTH, 0] == 25.0
    assert p.env[E.CUR_N, 0] == 0.0 and p.env[E.CUR_E, 0] == pytest.approx(2.0 * KNOT)
    assert p.env[E.WIND_N, 0] == 0.0 and p.env[E.WIND_E, 0] == pytest.approx(30.0 * KNOT)
    assert p.env[E.WAVE_FROM, 0] == pytest.approx(math.radians(270.0))
    assert p.env[E.GUST, 0] >= 0
    built = (
        shiplab.ScenarioBuilder("s")
        .ship("own", preset="lifeboat", position=(0, 0), speed_kn=6)
        .environment(
            current={"speed_kn": 2.0, "direction_deg": 90},
            wind={"speed_kn": 30, "direction_deg": 270, "gusts": {"model": "harris", "seed": 7}},
            waves={"height_m": 2.5, "period_s": 8.0, "direction_deg": 270},
            depth_m=25.0,
        )
        .build()
    )
    assert built.environment == sc.environment


def test_round_trip_through_a_file(tmp_path: Path) -> None:
    sc = load_scenario(_file(tmp_path, ISSUE_YAML))
    out = dump_scenario(sc, tmp_path / "again.yaml")
    assert load_scenario(out).environment == sc.environment


def test_grid_files_round_trip_through_a_file(tmp_path: Path) -> None:
    """A current grid dumps as its file alone (issue 32: the dump once wrote the uniform
    current's defaults beside the file, which reload refused as 'not both')."""
    grid = {"x_m": [0.0, 100.0], "y_m": [0.0, 100.0]}
    np.savez(tmp_path / "c.npz", **grid, north_kn=[[1.0, 1.0], [1.0, 1.0]], east_kn=[[0.0] * 2] * 2)
    np.savez(tmp_path / "d.npz", **grid, depth_m=[[20.0, 20.0], [20.0, 20.0]])
    env = "environment: {current: {file: c.npz}, depth_m: {file: d.npz}, wind: {speed_kn: 10}}"
    sc = load_scenario(_file(tmp_path, env))
    out = dump_scenario(sc, tmp_path / "again.yaml")
    back = load_scenario(out)
    assert back.environment == sc.environment
    assert back.environment.current is not None and back.environment.current.file is not None
    assert "speed_kn" not in out.read_text().split("current:")[1].split("}")[0]


@pytest.mark.parametrize(
    ("env", "where", "what"),
    [
        ("environment: {current: {speed_kn: -1}}", "current.speed_kn", ">= 0"),
        ("environment: {wind: {speed_kn: 30, direction: 270}}", "wind.direction", "direction"),
        ("environment: {waves: {height_m: 45}}", "waves.height_m", "[0, 30]"),
        ("environment: {depth_m: -3}", "depth_m", ""),
        ("environment: {wind: {gusts: {model: kaimal}}}", "gusts.model", "harris"),
        ("environment: {curent: {speed_kn: 1}}", "curent", ""),
    ],
)
def test_bad_values_are_located(tmp_path: Path, env: str, where: str, what: str) -> None:
    with pytest.raises(ScenarioError) as exc:
        load_scenario(_file(tmp_path, env))
    text = str(exc.value)
    assert "environment" in text
    for part in where.split("."):
        assert part in text
    assert what in text


def test_a_current_is_uniform_or_a_file_not_both(tmp_path: Path) -> None:
    path = tmp_path / "c.npz"
    np.savez(
        path, x_m=[0.0, 1.0], y_m=[0.0, 1.0], north_kn=np.zeros((2, 2)), east_kn=np.ones((2, 2))
    )
    with pytest.raises(ScenarioError, match="not both"):
        load_scenario(_file(tmp_path, "environment: {current: {speed_kn: 1, file: c.npz}}"))


def test_grid_files_are_relative_to_the_scenario_and_checked(tmp_path: Path) -> None:
    sub = tmp_path / "sea"
    sub.mkdir()
    np.savez(
        sub / "depth.npz", x_m=[0.0, 100.0], y_m=[0.0, 100.0], depth_m=[[10.0, 20.0], [30.0, 40.0]]
    )
    sc = load_scenario(_file(sub, "environment: {depth_m: {file: depth.npz}}"))
    p = shiplab.make_state(sc).params
    assert p.table[C.DEPTH, 0] == 10.0  # the grid's depth at the start position (0, 0)
    # a depth grid is sampled at the ship's position each step (bilinear)
    sc2 = load_scenario(_file(sub, "environment: {depth_m: {file: depth.npz}}", "b.yaml"))
    moved = sc2.model_copy(
        update={"ships": (sc2.ships[0].model_copy(update={"position": (50.0, 50.0)}),)}
    )
    s = shiplab.make_state(moved)
    assert s.params.table[C.DEPTH, 0] == pytest.approx(25.0)  # (10 + 20 + 30 + 40) / 4
    cases = {
        "missing.npz": "not found",
        "bad.npz": "npz",
        "pickled.npz": "npz",
        "short.npz": "depth_m",
        "sea": "folder",
    }
    (tmp_path / "bad.npz").write_text("not an archive")
    np.savez(tmp_path / "pickled.npz", x_m=np.array([object()]), y_m=[0.0], depth_m=[[1.0]])
    np.savez(tmp_path / "short.npz", x_m=[0.0, 1.0], y_m=[0.0, 1.0])
    for name, why in cases.items():
        with pytest.raises(ScenarioError) as exc:
            load_scenario(_file(tmp_path, f"environment: {{depth_m: {{file: {name}}}}}"))
        text = str(exc.value)
        assert "depth_m" in text and why in text, text


def test_environment_belongs_at_the_file_level(tmp_path: Path) -> None:
    p = tmp_path / "x.yaml"
    p.write_text(
        "scenarios:\n  s:\n    ships: [{id: a, preset: lifeboat, position: [0, 0]}]\n"
        "    environment: {depth_m: 20}\n"
    )
    with pytest.raises(ScenarioError, match="file-level root"):
        load_scenario(p)
