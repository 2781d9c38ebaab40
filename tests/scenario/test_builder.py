"""ScenarioBuilder: the same scenarios and the same errors as scenario files."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from shiplab.scenario import (
    ScenarioBuilder,
    ScenarioError,
    ScenarioWarning,
    dump_scenario,
    load_scenario,
    parse_scenarios,
)

DATA = Path(__file__).resolve().parents[1] / "data"


def head_on() -> ScenarioBuilder:
    """The scenario of tests/data/head_on.yaml."""
    return (
        ScenarioBuilder("head_on")
        .ship(
            "own",
            preset="oil_tanker",
            position=(1000, 2000),
            heading_deg=0,
            speed_kn=12,
            destination=(5000, 2000),
            waypoints=[(3000, 2100)],
            autopilot=True,
            agent="keep_course",
        )
        .ship(
            "target",
            "oil_tanker",
            position=[5000, 2050],
            heading_deg=180,
            speed_kn=10,
            destination=[1000, 2050],
            autopilot=True,
        )
        .map(image=None, scale=0.1, size=(800, 600), offset=(0, 0))
        .land([(3000, 4000), (3400, 4000), (3400, 4600), (3000, 4600)])
        .simulation(dt_s=1.0, max_steps=1200, seed=3)
    )


def test_builder_equals_the_yaml_file() -> None:
    assert head_on().build() == load_scenario(DATA / "head_on.yaml")


def test_every_method_returns_the_builder() -> None:
    b = ScenarioBuilder("x")
    assert b.ship("a", preset="lifeboat", position=(0, 0)) is b
    assert b.land([(10, 10), (20, 10), (20, 20)]) is b
    assert b.map(scale=0.2) is b
    assert b.simulation(seed=1) is b


def test_build_twice_gives_equal_scenarios() -> None:
    b = head_on()
    first = b.build()
    assert b.build() == first
    assert b.build() is not first


def test_builder_dump_load_round_trip(tmp_path: Path) -> None:
    sc = head_on().build()
    path = dump_scenario(sc, tmp_path / "head_on.yaml")
    assert load_scenario(path) == sc


def test_to_dict_parses_like_a_file() -> None:
    b = head_on()
    assert parse_scenarios(b.to_dict())["head_on"] == b.build()


def test_later_changes_to_passed_lists_do_not_leak() -> None:
    waypoints = [[100.0, 100.0]]
    corners = [[10, 10], [20, 10], [20, 20]]
    b = ScenarioBuilder("x").ship("a", preset="lifeboat", position=(0, 0), waypoints=waypoints)
    b.land(corners)
    waypoints.append([200.0, 200.0])
    corners[0][0] = 999
    sc = b.build()
    assert sc.ship("a").waypoints == ((100.0, 100.0),)
    assert sc.land[0][0] == (10.0, 10.0)


def test_numpy_values_are_accepted() -> None:
    sc = (
        ScenarioBuilder("np")
        .ship("a", preset="lifeboat", position=np.array([1.0, 2.0]), heading_deg=np.float64(30))
        .land(np.array([[0, 0], [10, 0], [10, 10]]))
        .build()
    )
    assert sc.ship("a").position == (1.0, 2.0)
    assert sc.ship("a").heading_deg == 30.0
    assert sc.land[0][2] == (10.0, 10.0)


def test_map_and_simulation_calls_update() -> None:
    sc = (
        ScenarioBuilder("x")
        .ship("a", preset="lifeboat", position=(0, 0))
        .map(scale=0.2)
        .map(size=(100, 50))
        .simulation(dt_s=0.5)
        .simulation(seed=9)
        .build()
    )
    assert (sc.map.scale, sc.map.size) == (0.2, (100, 50))
    assert (sc.simulation.dt_s, sc.simulation.seed, sc.simulation.max_steps) == (0.5, 9, 3600)


def test_same_errors_as_a_file_located_at_builder(tmp_path: Path) -> None:
    b = (
        ScenarioBuilder("trial")
        .ship("own", preset="lifeboat", position=(0, 0), mass_t="heavy", lenght_m=3)
        .ship("own", preset="nope", position=(0, 0))
    )
    with pytest.raises(ScenarioError) as from_builder:
        b.build()
    problems = from_builder.value.problems
    assert len(problems) == 4
    assert problems[0].startswith(
        "<builder>: scenario 'trial', ship 'own', field 'mass_t': expected a number [t]"
    )
    assert "did you mean 'length_m'" in problems[1]
    path = tmp_path / "trial.yaml"
    path.write_text(
        "scenarios:\n  trial:\n    ships:\n"
        "      - {id: own, preset: lifeboat, position: [0, 0], mass_t: heavy, lenght_m: 3}\n"
        "      - {id: own, preset: nope, position: [0, 0]}\n"
    )
    with pytest.raises(ScenarioError) as from_file:
        load_scenario(path)
    # the same problems, only the location head differs
    strip = [p.split(": ", 1)[1] for p in from_file.value.problems]
    assert strip == [p.split(": ", 1)[1] for p in problems]


def test_missing_physics_and_no_ships() -> None:
    with pytest.raises(ScenarioError, match=r"<builder>: scenario 'x', ship 'a', field 'length_m'"):
        ScenarioBuilder("x").ship("a", position=(0, 0)).build()
    with pytest.raises(ScenarioError, match="expected a non-empty list of ships"):
        ScenarioBuilder("x").build()


def test_numeric_ids_are_names() -> None:
    sc = ScenarioBuilder("x").ship(7, preset="lifeboat", position=(0, 0)).build()  # type: ignore[arg-type]
    assert sc.ships[0].id == "7"


def test_id_goes_in_ship_id() -> None:
    with pytest.raises(TypeError, match="ship_id"):
        ScenarioBuilder("x").ship("a", id="b", position=(0, 0))


def test_agents_are_checked_with_the_allow_list() -> None:
    b = ScenarioBuilder("x").ship("a", preset="lifeboat", position=(0, 0), agent="mine")
    with pytest.raises(ScenarioError, match="field 'agent': unknown agent 'mine'"):
        b.build()
    assert b.build(allowed_agents=["mine"]).ship("a").agent == "mine"


def test_builder_warns_outside_the_map() -> None:
    b = (
        ScenarioBuilder("x")
        .ship("a", preset="lifeboat", position=(-10, 0))
        .map(size=(100, 100))
        .land([(0, 0), (10, 0), (5000, 0)])
    )
    with pytest.warns(ScenarioWarning) as record:
        b.build()
    assert all(w.filename == __file__ for w in record)
    messages = sorted(str(w.message) for w in record)
    assert messages[0].startswith("<builder>: land obstacle #1: corner(s) #3")
    assert messages[1].startswith("<builder>: scenario 'x', ship 'a', field 'position'")
