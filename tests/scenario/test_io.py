"""Scenario files: loading, located errors, warnings and the dump/load round trip."""

from __future__ import annotations

import sys
import textwrap
import warnings
from pathlib import Path

import pytest
import yaml
from hypothesis import given, settings
from hypothesis import strategies as st

from shiplab.scenario import (
    Scenario,
    ScenarioError,
    ScenarioWarning,
    dump_scenario,
    dump_scenarios,
    load_scenario,
    load_scenarios,
    parse_scenarios,
)

DATA = Path(__file__).resolve().parents[1] / "data"

# Every physics field of the lifeboat, for ships without a preset.
BOAT = (
    "length_m: 16, width_m: 5.34, mass_t: 36, speed_max_kn: 18, speed_min_kn: -8.8, "
    "rudder_area_m2: 0.4, rudder_coef: 3000.0, rudder_hard_over_s: 9.8, prop_coef: 500.0, "
    "prop_diameter_m: 0.95, rpm_max: 1049.7, rpm_min: -1050"
)


def write(tmp_path: Path, text: str, name: str = "fleet.yaml") -> Path:
    path = tmp_path / name
    path.write_text(textwrap.dedent(text), encoding="utf-8")
    return path


def one_ship(tmp_path: Path, fields: str, *, ship_id: str = "own", extra: str = "") -> Path:
    """A file with scenario 'trial' of a lifeboat 'other' (line 4) and ship ``ship_id`` (line 5),
    then the roots ``extra`` (from line 6)."""
    text = textwrap.dedent(
        f"""\
        scenarios:
          trial:
            ships:
              - {{id: other, preset: lifeboat, position: [500, 500]}}
              - {{id: {ship_id}, position: [0, 0], {fields}}}
        """
    )
    return write(tmp_path, text + extra)


def problem(exc: pytest.ExceptionInfo[ScenarioError], *parts: str) -> str:
    """The one problem line that contains all ``parts`` (fails if none does)."""
    lines = [p for p in exc.value.problems if all(part in p for part in parts)]
    assert lines, f"no problem with {parts} in:\n{exc.value}"
    return lines[0]


def assert_located(line: str, path: Path, field: str, ship: str = "'own'") -> None:
    assert f"{path}:" in line
    assert "scenario 'trial'" in line
    assert f"ship {ship}" in line
    assert f"field '{field}'" in line


# --------------------------------------------------------------------------------------------
# Loading
# --------------------------------------------------------------------------------------------


def test_load_first_named_and_all_in_file_order() -> None:
    path = DATA / "fleet.yaml"
    assert load_scenario(path).name == "tanker_alone"
    boat = load_scenario(str(path), "boat_alone")  # str paths too; a bare list of ships
    assert boat.ship("boat").mass_t == 36.0
    assert boat.ship("boat").position == (100.0, 50.0)
    assert list(load_scenarios(path)) == ["tanker_alone", "boat_alone"]


def test_file_level_roots_apply_to_every_scenario() -> None:
    scenarios = load_scenarios(DATA / "fleet.yaml")
    for sc in scenarios.values():
        assert sc.simulation.dt_s == 0.5 and sc.simulation.seed == 11
        assert len(sc.land) == 2 and sc.land[0][1] == (600.0, 500.0)
    a, b = scenarios.values()
    assert a.land == b.land and a.map == b.map


def test_mapping_input_and_parse_scenarios_agree() -> None:
    data = yaml.safe_load((DATA / "head_on.yaml").read_text())
    from_file = load_scenario(DATA / "head_on.yaml")
    assert load_scenario(data) == from_file
    assert parse_scenarios(data, source="x.yaml")["head_on"] == from_file


def test_unknown_scenario_name_lists_the_available_ones() -> None:
    with pytest.raises(ScenarioError) as exc:
        load_scenario(DATA / "fleet.yaml", "boat_alnoe")
    message = str(exc.value)
    assert "fleet.yaml" in message and "'boat_alnoe'" in message
    assert "'tanker_alone', 'boat_alone'" in message and "did you mean 'boat_alone'" in message


def test_the_shipped_example_scenarios_load_and_round_trip() -> None:
    folder = Path(__file__).resolve().parents[2] / "scenarios"
    files = sorted(folder.glob("*.yaml"))
    assert files, "the repository ships example scenarios in scenarios/"
    for path in files:
        scenarios = load_scenarios(path)
        assert scenarios
        for sc in scenarios.values():
            assert parse_scenarios(sc.to_dict())[sc.name] == sc


# --------------------------------------------------------------------------------------------
# File-level errors
# --------------------------------------------------------------------------------------------


def test_missing_file(tmp_path: Path) -> None:
    with pytest.raises(ScenarioError, match="no such scenario file") as exc:
        load_scenario(tmp_path / "nope.yaml")
    assert "nope.yaml" in str(exc.value)


def test_folder_and_non_utf8_file_are_unreadable(tmp_path: Path) -> None:
    with pytest.raises(ScenarioError, match="is a folder"):
        load_scenario(tmp_path)
    path = tmp_path / "latin1.yaml"
    path.write_bytes(b"scenarios: {caf\xe9: []}\n")
    with pytest.raises(ScenarioError, match=r"latin1\.yaml: cannot read the file: not UTF-8"):
        load_scenario(path)


def test_yaml_syntax_error_has_the_line(tmp_path: Path) -> None:
    path = write(
        tmp_path,
        """\
        scenarios:
          trial:
            ships:
              - {id: own, position: [0, 0}
        """,
    )
    with pytest.raises(ScenarioError, match=r"fleet\.yaml:4: YAML syntax error at line 4"):
        load_scenario(path)


def test_python_tags_are_refused(tmp_path: Path) -> None:
    path = write(tmp_path, "scenarios: !!python/object/apply:os.system ['echo hacked']\n")
    with pytest.raises(ScenarioError, match="YAML syntax error"):
        load_scenario(path)


@pytest.mark.parametrize(
    ("text", "expected"),
    [
        ("", "the file is empty"),
        ("- a\n- b\n", "expected a mapping of roots"),
        ("map: {scale: 0.1}\n", "missing the mandatory 'scenarios' root"),
        ("scenarios: {}\n", "expected a mapping of scenario names"),
    ],
)
def test_bad_top_level(tmp_path: Path, text: str, expected: str) -> None:
    path = write(tmp_path, text)
    with pytest.raises(ScenarioError, match=expected) as exc:
        load_scenario(path)
    assert str(path) in str(exc.value)


def test_unknown_root_key_suggests_the_closest(tmp_path: Path) -> None:
    path = one_ship(tmp_path, "preset: lifeboat", extra="lands: []\n")
    with pytest.raises(ScenarioError) as exc:
        load_scenario(path)
    line = problem(exc, "unknown root key 'lands'")
    assert line.startswith(f"{path}:6:") and "did you mean 'land'?" in line


def test_scenario_level_map_is_refused_as_file_level(tmp_path: Path) -> None:
    path = write(
        tmp_path,
        """\
        scenarios:
          trial:
            ships: [{id: own, preset: lifeboat, position: [0, 0]}]
            map: {scale: 0.2}
            shps: []
        """,
    )
    with pytest.raises(ScenarioError) as exc:
        load_scenario(path)
    assert "file-level root" in problem(exc, "scenario 'trial'", "field 'map'")
    assert "did you mean 'ships'" in problem(exc, "scenario 'trial'", "field 'shps'")


def test_scenario_without_ships(tmp_path: Path) -> None:
    path = write(tmp_path, "scenarios:\n  trial: {ships: []}\n")
    with pytest.raises(
        ScenarioError, match="scenario 'trial', field 'ships': expected a non-empty"
    ):
        load_scenario(path)


# --------------------------------------------------------------------------------------------
# Ship errors: each names file, scenario, ship and field
# --------------------------------------------------------------------------------------------


def test_duplicate_ship_ids(tmp_path: Path) -> None:
    path = one_ship(tmp_path, "preset: lifeboat", ship_id="other")
    with pytest.raises(ScenarioError) as exc:
        load_scenario(path)
    line = problem(exc, "duplicate ship id")
    assert_located(line, path, "id", ship="'other'")
    assert "ship #2" in line and "ship #1" in line


def test_missing_id_names_the_ship_by_index(tmp_path: Path) -> None:
    path = write(
        tmp_path,
        """\
        scenarios:
          trial:
            ships:
              - {id: own, preset: lifeboat, position: [0, 0]}
              - {preset: lifeboat, position: [10, 10]}
        """,
    )
    with pytest.raises(ScenarioError) as exc:
        load_scenario(path)
    line = problem(exc, "missing mandatory field")
    assert_located(line, path, "id", ship="#2")
    assert line.startswith(f"{path}:5:")


def test_missing_position(tmp_path: Path) -> None:
    path = write(tmp_path, "scenarios:\n  trial:\n    - {id: own, preset: lifeboat}\n")
    with pytest.raises(ScenarioError) as exc:
        load_scenario(path)
    assert_located(problem(exc, "missing mandatory field"), path, "position")


def test_missing_physics_without_preset(tmp_path: Path) -> None:
    path = one_ship(tmp_path, "heading_deg: 10, length_m: 20")
    with pytest.raises(ScenarioError) as exc:
        load_scenario(path)
    line = problem(exc, "missing mandatory field")
    assert_located(line, path, "width_m")
    assert "mass_t" in line and "preset" in line and "length_m," not in line


def test_wrong_type(tmp_path: Path) -> None:
    path = one_ship(tmp_path, "preset: lifeboat, mass_t: heavy")
    with pytest.raises(ScenarioError) as exc:
        load_scenario(path)
    line = problem(exc, "expected a number [t]")
    assert_located(line, path, "mass_t")
    assert "'heavy'" in line and line.startswith(f"{path}:5:")


def test_boolean_is_not_a_number(tmp_path: Path) -> None:
    path = one_ship(tmp_path, "preset: lifeboat, speed_kn: true")
    with pytest.raises(ScenarioError) as exc:
        load_scenario(path)
    assert_located(problem(exc, "expected a number [kn], got True"), path, "speed_kn")


def test_point_needs_two_coordinates(tmp_path: Path) -> None:
    path = one_ship(tmp_path, "preset: lifeboat, destination: [1, 2, 3]")
    with pytest.raises(ScenarioError) as exc:
        load_scenario(path)
    assert_located(problem(exc, "expected a point [x, y] in metres"), path, "destination")


@pytest.mark.parametrize("field", ["mass_t", "length_m"])
def test_negative_size(tmp_path: Path, field: str) -> None:
    path = one_ship(tmp_path, f"preset: lifeboat, {field}: -5")
    with pytest.raises(ScenarioError) as exc:
        load_scenario(path)
    assert_located(problem(exc, "expected a value > 0", "got -5"), path, field)


def test_speed_min_above_speed_max(tmp_path: Path) -> None:
    path = one_ship(tmp_path, "preset: lifeboat, speed_max_kn: 10, speed_min_kn: 12")
    with pytest.raises(ScenarioError) as exc:
        load_scenario(path)
    assert_located(problem(exc, "expected a value <= 0", "negative"), path, "speed_min_kn")


def test_rpm_min_above_rpm_max(tmp_path: Path) -> None:
    path = one_ship(tmp_path, "preset: lifeboat, rpm_max: 100, rpm_min: 200")
    with pytest.raises(ScenarioError) as exc:
        load_scenario(path)
    assert_located(problem(exc, "expected a value <= 0 [rev/min]"), path, "rpm_min")


def test_start_speed_beyond_the_limit(tmp_path: Path) -> None:
    path = one_ship(tmp_path, "preset: lifeboat, speed_kn: 30")
    with pytest.raises(ScenarioError) as exc:
        load_scenario(path)
    assert_located(problem(exc, "start speed 30.0 kn is outside"), path, "speed_kn")


def test_autopilot_needs_a_destination(tmp_path: Path) -> None:
    path = one_ship(tmp_path, "preset: lifeboat, autopilot: true")
    with pytest.raises(ScenarioError) as exc:
        load_scenario(path)
    assert_located(problem(exc, "no destination"), path, "destination")


def test_non_finite_numbers(tmp_path: Path) -> None:
    path = one_ship(tmp_path, "preset: lifeboat, heading_deg: .nan, mass_t: .inf")
    with pytest.raises(ScenarioError) as exc:
        load_scenario(path)
    assert_located(problem(exc, "finite", "nan"), path, "heading_deg")
    assert_located(problem(exc, "finite", "inf"), path, "mass_t")


def test_unknown_key_suggests_the_closest(tmp_path: Path) -> None:
    path = one_ship(tmp_path, "preset: lifeboat, lenght_m: 20")
    with pytest.raises(ScenarioError) as exc:
        load_scenario(path)
    line = problem(exc, "unknown key")
    assert_located(line, path, "lenght_m")
    assert "did you mean 'length_m'?" in line


def test_unknown_key_in_an_order(tmp_path: Path) -> None:
    path = one_ship(tmp_path, "preset: lifeboat, orders: [{at_s: 0, ruder_deg: 35}]")
    with pytest.raises(ScenarioError) as exc:
        load_scenario(path)
    line = problem(exc, "unknown key")
    assert_located(line, path, "orders[0].ruder_deg")
    assert "did you mean 'rudder_deg'?" in line


def test_duplicate_yaml_key(tmp_path: Path) -> None:
    path = write(
        tmp_path,
        """\
        scenarios:
          trial:
            ships:
              - id: own
                preset: lifeboat
                position: [0, 0]
                speed_kn: 5
                speed_kn: 7
        """,
    )
    with pytest.raises(ScenarioError) as exc:
        load_scenario(path)
    line = problem(exc, "duplicate key 'speed_kn'")
    assert_located(line, path, "speed_kn")
    assert line.startswith(f"{path}:8:") and "first at line 7" in line


def test_unknown_preset(tmp_path: Path) -> None:
    path = one_ship(tmp_path, "preset: life_boat")
    with pytest.raises(ScenarioError) as exc:
        load_scenario(path)
    line = problem(exc, "unknown preset 'life_boat'")
    assert_located(line, path, "preset")
    assert "did you mean 'lifeboat'?" in line


def test_preset_names_are_not_paths(tmp_path: Path) -> None:
    (tmp_path / "evil.yaml").write_text("ship: {length_m: 1}\n")
    path = one_ship(tmp_path, f"preset: {str(tmp_path / 'evil')!r}")
    with pytest.raises(ScenarioError) as exc:
        load_scenario(path)
    assert_located(problem(exc, "unknown preset"), path, "preset")


def test_unknown_model(tmp_path: Path) -> None:
    path = one_ship(tmp_path, "preset: lifeboat, model: warp_drive")
    with pytest.raises(ScenarioError) as exc:
        load_scenario(path)
    assert_located(problem(exc, "unknown dynamics model 'warp_drive'"), path, "model")


def test_unknown_agent_is_an_error_and_never_imported(tmp_path: Path) -> None:
    module = "shiplab_probe_agent_module"
    path = one_ship(tmp_path, f"preset: lifeboat, agent: {module}")
    with pytest.raises(ScenarioError) as exc:
        load_scenario(path)
    line = problem(exc, "unknown agent")
    assert_located(line, path, "agent")
    assert "allowed_agents" in line
    assert module not in sys.modules
    with pytest.raises(ScenarioError):
        load_scenario(path, allowed_agents=["other_agent"])
    assert module not in sys.modules


def test_allowed_and_registered_agents(tmp_path: Path) -> None:
    path = one_ship(tmp_path, "preset: lifeboat, agent: my_agent")
    assert load_scenario(path, allowed_agents=["my_agent"]).ship("own").agent == "my_agent"
    assert load_scenario(path, allowed_agents="my_agent").ship("own").agent == "my_agent"
    path = one_ship(tmp_path, "preset: lifeboat, agent: keep_course")
    assert load_scenario(path).ship("own").agent == "keep_course"


def test_all_problems_at_once_one_per_line(tmp_path: Path) -> None:
    path = write(
        tmp_path,
        """\
        scenarios:
          trial:
            ships:
              - {id: own, preset: lifeboat, position: [0, 0], mass_t: heavy}
              - {id: two, preset: nope, position: [0, 0]}
          second:
            - {id: three, position: [0, 0], speed_kn: 1}
        map: {scale: 0}
        land:
          - [[0, 0], [10, 0]]
        """,
    )
    with pytest.raises(ScenarioError) as exc:
        load_scenario(path, "trial")
    problems = exc.value.problems
    assert len(problems) == 5, problems
    assert str(exc.value).splitlines()[1:] == problems
    assert str(exc.value).startswith(f"5 problems in {path}")
    lines = [int(p.split(":")[1]) for p in problems]
    assert lines == sorted(lines) == [4, 5, 7, 8, 10]
    assert "scenario 'second', ship 'three', field 'length_m'" in problems[2]
    assert "map root, field 'scale'" in problems[3]


# --------------------------------------------------------------------------------------------
# Obstacles
# --------------------------------------------------------------------------------------------


def test_obstacle_with_fewer_than_three_corners(tmp_path: Path) -> None:
    path = one_ship(
        tmp_path,
        "preset: lifeboat",
        extra="land:\n  - [[0, 0], [1, 1], [2, 2]]\n  - [[0, 0], [5, 5]]\n",
    )
    with pytest.raises(ScenarioError) as exc:
        load_scenario(path)
    line = problem(exc, "at least 3")
    assert line.startswith(f"{path}:8: land obstacle #2:")
    assert len(exc.value.problems) == 1


def test_obstacle_corner_must_be_a_point(tmp_path: Path) -> None:
    path = one_ship(tmp_path, "preset: lifeboat", extra="land:\n  - [[0, 0], [1, 1], [two, 2]]\n")
    with pytest.raises(ScenarioError, match=r"land obstacle #1, corner #3: expected a corner"):
        load_scenario(path)


def test_obstacle_outside_the_map_warns(tmp_path: Path) -> None:
    extra = (
        "map: {size: [100, 100]}\n"
        "land:\n"
        "  - [[10, 10], [20, 10], [20, 20]]\n"
        "  - [[900, 900], [2000, 900], [900, 950]]\n"
    )
    path = one_ship(tmp_path, "preset: lifeboat", extra=extra)
    with pytest.warns(ScenarioWarning) as record:
        sc = load_scenario(path)
    assert len(sc.land) == 2
    messages = [str(w.message) for w in record]
    assert len(messages) == 1
    assert messages[0].startswith(f"{path}:9: land obstacle #2:")
    assert "#2 [2000.0, 900.0]" in messages[0] and "outside the map" in messages[0]
    assert record[0].filename == __file__


def test_ship_starting_outside_the_map_warns(tmp_path: Path) -> None:
    path = one_ship(tmp_path, "preset: lifeboat", extra="map: {size: [40, 40]}\n")
    with pytest.warns(ScenarioWarning, match="outside the map") as record:
        load_scenario(path)
    (message,) = [str(w.message) for w in record]
    assert_located(message, path, "position", ship="'other'")


def test_no_map_root_means_open_water(tmp_path: Path) -> None:
    extra = "land:\n  - [[-9000, 0], [-9100, 0], [-9100, 100]]\n"
    path = one_ship(tmp_path, "preset: lifeboat", extra=extra)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        sc = load_scenario(path)
    assert sc.land[0][0] == (-9000.0, 0.0)


# --------------------------------------------------------------------------------------------
# Dumping
# --------------------------------------------------------------------------------------------


@pytest.mark.parametrize("name", ["head_on.yaml", "fleet.yaml"])
def test_dump_load_round_trip(tmp_path: Path, name: str) -> None:
    for sc in load_scenarios(DATA / name).values():
        out = dump_scenario(sc, tmp_path / "out.yaml")
        text = out.read_text()
        assert "!!" not in text
        assert load_scenario(out) == sc
        assert yaml.safe_load(text) == sc.to_dict()


def test_dump_scenarios_shares_the_roots(tmp_path: Path) -> None:
    scenarios = load_scenarios(DATA / "fleet.yaml")
    out = dump_scenarios(scenarios, tmp_path / "both.yaml")
    assert load_scenarios(out) == scenarios
    assert yaml.safe_load(out.read_text())["simulation"] == {
        "dt_s": 0.5,
        "max_steps": 100,
        "seed": 11,
    }


def test_dump_scenarios_refuses_different_roots(tmp_path: Path) -> None:
    a = load_scenario(DATA / "fleet.yaml")
    b = load_scenario(DATA / "head_on.yaml")
    with pytest.raises(ValueError, match="different land roots"):
        dump_scenarios([a, b], tmp_path / "x.yaml")
    with pytest.raises(ValueError, match="two scenarios are called"):
        dump_scenarios([a, a], tmp_path / "x.yaml")


finite = st.floats(allow_nan=False, allow_infinity=False, width=64)


@settings(max_examples=40, deadline=None)
@given(
    x=finite.filter(lambda v: abs(v) <= 1e7),
    y=finite.filter(lambda v: abs(v) <= 1e7),
    heading=st.floats(-720, 720),
    speed=st.floats(-8.8, 18),
    mass=st.floats(1e-3, 1e7),
    dt=st.floats(1e-3, 10),
    seed=st.integers(-(2**62), 2**62),
    steps=st.integers(1, 10**7),
)
def test_round_trip_property(
    tmp_path_factory: pytest.TempPathFactory,
    x: float,
    y: float,
    heading: float,
    speed: float,
    mass: float,
    dt: float,
    seed: int,
    steps: int,
) -> None:
    sc = Scenario.model_validate(
        {
            "name": "prop",
            "ships": [
                {
                    "id": "boat",
                    "preset": "lifeboat",
                    "position": (x, y),
                    "heading_deg": heading,
                    "speed_kn": speed,
                    "mass_t": mass,
                }
            ],
            "simulation": {"dt_s": dt, "max_steps": steps, "seed": seed},
        }
    )
    path = dump_scenario(sc, tmp_path_factory.mktemp("prop") / "p.yaml")
    assert load_scenario(path) == sc
