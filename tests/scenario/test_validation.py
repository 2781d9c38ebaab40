"""Scenario validation: ids, ships resolved once, and the one error formatter."""

from __future__ import annotations

import copy
import pickle
from pathlib import Path
from typing import Any

import pytest
from pydantic import ValidationError

import shiplab
from shiplab.scenario import ScenarioBuilder, ScenarioError, ShipSpec, load_scenario
from shiplab.scenario import resolve as resolve_module
from shiplab.scenario.errors import Locator, format_errors
from shiplab.scenario.schema import ID_MAX, ScenarioFile, clean_id


def boat(ship_id: Any, name: str = "x") -> ScenarioBuilder:
    return ScenarioBuilder(name).ship(ship_id, preset="lifeboat", position=(0, 0))


# --------------------------------------------------------------------------------------------
# Ids
# --------------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("given", "expected"),
    [
        ("own", "own"),
        ("tanker", "tanker"),
        (7, "7"),
        (" own ", "own"),
        ("ship 1", "ship 1"),
        ("a.b:c-d_e", "a.b:c-d_e"),
        ("x#v", "x#v"),  # the evaluation's variation names
        ("café", "café"),
        ("s" * ID_MAX, "s" * ID_MAX),
    ],
)
def test_ids_in_use_are_accepted_and_normalised(given: object, expected: str) -> None:
    assert boat(given).build().ships[0].id == expected
    assert boat("a", name=str(given)).build().name == expected
    assert clean_id(given) == expected


@pytest.mark.parametrize(
    ("given", "why"),
    [
        ("<b>", "'<', '>'"),
        ("a&b", "'&'"),
        ('a"b', "'\"'"),
        ("a'b", '"\'"'),
        ("a\x00b", r"'\x00'"),
        ("a\nb", r"'\n'"),
        ("a\u202eb", r"'\u202e'"),  # a bidi override: a format character
    ],
)
def test_ids_with_markup_or_control_characters_are_refused(given: str, why: str) -> None:
    with pytest.raises(ScenarioError) as exc:
        boat(given).build()
    (line,) = exc.value.problems
    # the ship is named by its index: the bad id is only shown quoted, in the message
    assert line.startswith("<builder>: scenario 'x', ship #1, field 'id': a name may not hold")
    assert why in line
    assert clean_id(given) is None


def test_too_long_ids_and_names_are_refused() -> None:
    with pytest.raises(ScenarioError, match=f"field 'id': a name has at most {ID_MAX} characters"):
        boat("s" * (ID_MAX + 1)).build()
    with pytest.raises(ScenarioError, match=f"a name has at most {ID_MAX} characters, got 65"):
        boat("a", name="n" * (ID_MAX + 1)).build()


def test_a_bad_scenario_name_in_a_file_is_located(tmp_path: Path) -> None:
    path = tmp_path / "f.yaml"
    path.write_text(
        "scenarios:\n  ok: [{id: a, preset: lifeboat, position: [0, 0]}]\n"
        "  '<x>': [{id: a, preset: lifeboat, position: [0, 0]}]\n"
    )
    with pytest.raises(ScenarioError) as exc:
        load_scenario(path)
    (line,) = exc.value.problems
    assert line.startswith(f"{path}:3: scenario '<x>': a name may not hold")


def test_scenario_and_ship_models_check_ids_too() -> None:
    with pytest.raises(ValidationError, match="a name may not hold"):
        ShipSpec(id="<script>", preset="lifeboat", position=(0, 0))
    ship = ShipSpec(id=" a ", preset="lifeboat", position=(0, 0))
    assert ship.id == "a"
    with pytest.raises(ValidationError, match="a name may not hold"):
        shiplab.Scenario(name="a&b", ships=(ship,))


def test_duplicate_ids_compare_normalised() -> None:
    b = boat("own").ship(" own", preset="lifeboat", position=(10, 0))
    with pytest.raises(ScenarioError, match="ship 'own', field 'id': duplicate ship id 'own'"):
        b.build()


# --------------------------------------------------------------------------------------------
# Ships are resolved once
# --------------------------------------------------------------------------------------------


def test_ships_are_resolved_once_at_validation_not_in_make_state(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    calls: list[str] = []
    real = resolve_module.resolve_ship

    def counting(ship: ShipSpec, **kw: object) -> dict[str, object]:
        calls.append(ship.id)
        return real(ship, **kw)  # type: ignore[arg-type]

    monkeypatch.setattr(resolve_module, "resolve_ship", counting)
    sc = (
        ScenarioBuilder("two")
        .ship("a", preset="lifeboat", position=(0, 0), speed_kn=5)
        .ship("b", preset="oil_tanker", position=(0, 900))
        .build()
    )
    assert calls == ["a", "b"]
    state = shiplab.make_state(sc)
    shiplab.make_state([sc, sc])
    assert calls == ["a", "b"]  # the compiler reads ShipSpec.resolved
    assert state.n_ships == 2


def test_resolved_fields_are_resolve_ship_and_read_only() -> None:
    ship = boat("a").build().ships[0]
    assert dict(ship.resolved) == real_resolve(ship)
    assert ship.resolved["length_m"] == shiplab.presets.load("lifeboat").ship["length_m"]
    with pytest.raises(TypeError):
        ship.resolved["length_m"] = 1.0  # type: ignore[index]


def real_resolve(ship: ShipSpec) -> dict[str, object]:
    return resolve_module.resolve_ship(ship)


def test_model_copy_with_an_update_resolves_again() -> None:
    ship = boat("a").build().ships[0]
    faster = ship.model_copy(update={"speed_kn": 10.0})
    assert faster.resolved["speed_kn"] == 10.0 and ship.resolved["speed_kn"] == 0.0
    assert faster == ShipSpec(id="a", preset="lifeboat", position=(0, 0), speed_kn=10.0)
    with pytest.raises(ScenarioError, match=r"start speed 99\.0 kn is outside"):
        ship.model_copy(update={"speed_kn": 99.0})


def test_resolved_ships_survive_pickle_and_deepcopy() -> None:
    sc = boat("a").build()
    for other in (pickle.loads(pickle.dumps(sc, protocol=4)), copy.deepcopy(sc)):
        assert other == sc
        assert dict(other.ships[0].resolved) == dict(sc.ships[0].resolved)


def test_a_ship_that_cannot_be_resolved_is_not_a_ship() -> None:
    with pytest.raises(ValidationError) as exc:
        ShipSpec(id="a", position=(0, 0), length_m=10)
    (err,) = exc.value.errors()
    assert err["loc"] == ("width_m",) and "missing mandatory fields width_m" in err["msg"]


# --------------------------------------------------------------------------------------------
# The formatter
# --------------------------------------------------------------------------------------------


def test_one_formatter_locates_every_error_of_the_file_model() -> None:
    data = {
        "scenarios": {
            "s": [
                {"id": "a", "preset": "lifeboat", "position": [0, 0], "sensors": {"lidr": {}}},
                {"id": "a", "preset": "lifebot", "position": [0, 0]},
            ]
        },
        "simulaton": {},
    }
    with pytest.raises(ValidationError) as exc:
        ScenarioFile.model_validate(data)
    lines = {("scenarios", "s", 0): 3, ("scenarios", "s", 1): 4, ("simulaton",): 9}
    where = Locator("f.yaml", lines, {("s", 0): "ship 'a'", ("s", 1): "ship 'a'"})
    found = format_errors(exc.value, ScenarioFile, where)
    assert [line for line, _ in found] == [3, 4, 4, 9]
    texts = [text for _, text in found]
    assert texts[0] == (
        "f.yaml:3: scenario 's', ship 'a', field 'sensors.lidr': unknown key; did you mean 'lidar'?"
    )
    assert texts[1].startswith("f.yaml:4: scenario 's', ship 'a', field 'id': duplicate ship id")
    assert texts[2].startswith(
        "f.yaml:4: scenario 's', ship 'a', field 'preset': unknown preset 'lifebot'; "
        "did you mean 'lifeboat'?"
    )
    assert texts[3] == "f.yaml:9: unknown root key 'simulaton'; did you mean 'simulation'?"


def test_land_errors_are_reported_with_ship_errors(tmp_path: Path) -> None:
    path = tmp_path / "f.yaml"
    path.write_text(
        "scenarios:\n  s:\n    - {id: a, preset: lifeboat, position: [0, 0], mass_t: -1}\n"
        "land:\n  - [[0, 0], [1, 1]]\n  - {file: 3}\n"
    )
    with pytest.raises(ScenarioError) as exc:
        load_scenario(path)
    problems = exc.value.problems
    assert len(problems) == 3
    assert problems[0].startswith(f"{path}:3: scenario 's', ship 'a', field 'mass_t'")
    assert problems[1].startswith(f"{path}:5: land obstacle #1: an obstacle needs at least 3")
    assert problems[2] == f"{path}:6: land obstacle #2, field 'file': expected a file path, got 3"
