"""Scenario files: load them with located errors, dump them back.

A scenario file is YAML (thesis 4.2) with a mandatory ``scenarios`` root of named scenarios and
the optional file-level roots ``map``, ``land`` and ``simulation`` that every scenario of the file
shares::

    scenarios:
      head_on:
        ships:
          - {id: own, preset: oil_tanker, position: [0, 0], heading_deg: 0, speed_kn: 12,
             destination: [7000, 0], autopilot: true}
          - {id: target, preset: oil_tanker, position: [7000, 30], heading_deg: 180}
    map: {image: null, scale: 0.1, size: [800, 600], offset: [0, 0]}
    land:
      - [[3000, 1000], [3200, 1000], [3200, 1300]]
    simulation: {dt_s: 1.0, max_steps: 3600, seed: 0}

A scenario is ``name: {ships: [...]}`` or, shorter, ``name: [...]`` (the list of ships).

Files are read with ``yaml.safe_load`` only, and nothing a file names is ever imported: ``agent``
must be a registered agent (:mod:`shiplab.agents`) or be in the caller's ``allowed_agents``;
``preset`` and ``model`` must be registered names too.

Every problem of a file is reported at once, in one :class:`ScenarioError` whose message has one
line per problem (also in ``.problems``), each naming the file and line, the scenario, the ship
(by id, or ``ship #n`` counted from 1 when it has none) and the field, and what was expected::

    fleet.yaml:7: scenario 'head_on', ship 'own', field 'mass_t': expected a number [t], got 'heavy'

Suspicious but usable input gives a :class:`ScenarioWarning`: an obstacle corner or a ship's
start position outside the map.  This is checked only when the file has a ``map`` root; without
one the scenario is open water without bounds.
"""

from __future__ import annotations

import difflib
import math
import os
import warnings
from collections.abc import Iterable, Mapping, Sequence
from pathlib import Path
from typing import Any

import yaml
from pydantic import BaseModel, ValidationError

from shiplab import presets
from shiplab.core.registry import AGENTS
from shiplab.scenario.errors import ScenarioError, ScenarioWarning
from shiplab.scenario.resolve import resolve_ship
from shiplab.scenario.schema import (
    MapSpec,
    OrderSpec,
    PaletteSpec,
    Scenario,
    SensorsSpec,
    ShipSpec,
    SimulationSpec,
)

__all__ = [
    "ROOT_KEYS",
    "dump_scenario",
    "dump_scenarios",
    "load_scenario",
    "load_scenarios",
    "parse_scenarios",
]

#: The roots a scenario file may have (``scenarios`` is mandatory).
ROOT_KEYS: tuple[str, ...] = ("scenarios", "map", "land", "simulation")

_SCENARIO_KEYS: tuple[str, ...] = ("ships",)
_BOOL_FIELDS = frozenset({"autopilot", "train"})
_TEXT_FIELDS = frozenset({"id", "preset", "model", "agent", "weights", "image"})
_POINT_FIELDS = frozenset({"position", "destination", "offset"})
_UNITS: tuple[tuple[str, str], ...] = (
    ("_per_s", "1/s"),
    ("_m2", "m^2"),
    ("_deg", "deg"),
    ("_kn", "kn"),
    ("_m", "m"),
    ("_t", "t"),
    ("_s", "s"),
)

PathLike = str | os.PathLike[str]
Path_ = tuple[Any, ...]


def _unit(field: str | None) -> str:
    """The unit a field's name carries (``mass_t`` -> ``t``), or ``""``."""
    if not field:
        return ""
    if field.startswith("rpm"):
        return "rev/min"
    for suffix, unit in _UNITS:
        if field.endswith(suffix):
            return unit
    if field in ("position", "destination", "waypoints", "offset"):
        return "m"
    return ""


def _short(value: Any, limit: int = 60) -> str:
    text = repr(value)
    return text if len(text) <= limit else text[: limit - 3] + "..."


def _suggest(key: Any, valid: Iterable[str]) -> str:
    """``"; did you mean 'x'?"`` for the closest valid key, else the list of valid keys."""
    valid = list(valid)
    close = difflib.get_close_matches(str(key), valid, n=1, cutoff=0.6)
    if close:
        return f"; did you mean {close[0]!r}?"
    return "; valid keys: " + ", ".join(valid)


def _field_text(rest: Sequence[Any]) -> str:
    """A field's location as text: ``('orders', 0, 'at_s')`` -> ``orders[0].at_s``."""
    out = ""
    for part in rest:
        if isinstance(part, int) and not isinstance(part, bool):
            out += f"[{part}]"
        else:
            out += f".{part}" if out else str(part)
    return out


def _explain(err: Mapping[str, Any], field: str | None, valid: Iterable[str]) -> str:
    """A pydantic error as ``expected ..., got ...``, with the unit from the field's name."""
    kind = err["type"]
    value = err.get("input")
    ctx = err.get("ctx") or {}
    unit = _unit(field)
    in_unit = f" [{unit}]" if unit else ""
    got = f", got {_short(value)}"
    if kind == "missing":
        return "missing mandatory field"
    if kind == "extra_forbidden":
        return "unknown key" + _suggest(field, valid)
    if kind in ("float_parsing", "float_type"):
        return f"expected a number{in_unit}{got}"
    if kind in ("int_parsing", "int_type", "int_from_float"):
        return f"expected a whole number{in_unit}{got}"
    if kind == "finite_number":
        return f"expected a finite number{in_unit}{got}"
    if kind in ("bool_parsing", "bool_type"):
        return f"expected true or false{got}"
    if kind in ("string_type", "string_too_short"):
        return f"expected a non-empty text{got}"
    if kind in ("dict_type", "model_type", "model_attributes_type"):
        return f"expected a mapping of keys to values{got}"
    bounds = {"gt": ">", "ge": ">=", "lt": "<", "le": "<="}
    for key, sign in bounds.items():
        if kind.startswith(("greater_than", "less_than")) and key in ctx:
            hint = ""
            if key == "le" and ctx[key] == 0 and field in ("speed_min_kn", "rpm_min"):
                hint = " (an astern limit is written as a negative number)"
            return f"expected a value {sign} {ctx[key]:g}{in_unit}{got}{hint}"
    if field in _POINT_FIELDS and kind in ("tuple_type", "too_short", "too_long", "list_type"):
        return f"expected a point [x, y] in metres{got}"
    if kind in ("tuple_type", "list_type", "too_short", "too_long"):
        return f"expected a list: {err['msg']}{got}"
    if kind == "value_error":
        return str(err["msg"]).removeprefix("Value error, ")
    return f"{err['msg']}{got}"


def _model_fields(model: type[BaseModel]) -> tuple[str, ...]:
    return tuple(model.model_fields)


def _sensor_keys(loc: Sequence[Any]) -> tuple[str, ...]:
    """Valid keys at a location under a ship's ``sensors`` (for suggestions)."""
    if len(loc) >= 3 and loc[1] in SensorsSpec.model_fields:
        ann = SensorsSpec.model_fields[str(loc[1])].annotation
        if isinstance(ann, type) and issubclass(ann, BaseModel):
            return _model_fields(ann)
    return _model_fields(SensorsSpec)


def _stray_bools(raw: Mapping[str, Any], bool_fields: frozenset[str]) -> list[tuple[str, str]]:
    """Fields given ``true``/``false`` where a number is due (pydantic would read them as 1/0)."""
    out = []
    for key, value in raw.items():
        if isinstance(value, bool) and key not in bool_fields and key not in _TEXT_FIELDS:
            out.append((key, f"expected a number{_in_unit(key)}, got {value!r}"))
    return out


def _in_unit(field: str) -> str:
    unit = _unit(field)
    return f" [{unit}]" if unit else ""


# --------------------------------------------------------------------------------------------
# Lines of the YAML nodes, and duplicate keys (which yaml.safe_load silently overwrites)
# --------------------------------------------------------------------------------------------


def _node_lines(text: str) -> tuple[dict[Path_, int], list[tuple[Path_, int, int]]]:
    """Line (1-based) of every key and list item of ``text``, by its path from the root; and the
    duplicate keys as ``(path, line, first_line)``.

    Composition only builds the node graph; no Python object is constructed from it.
    """
    root = yaml.compose(text, Loader=yaml.SafeLoader)
    lines: dict[Path_, int] = {}
    duplicates: list[tuple[Path_, int, int]] = []
    seen: set[int] = set()
    stack: list[tuple[yaml.Node, Path_]] = [(root, ())] if root is not None else []
    while stack:
        node, path = stack.pop()
        if id(node) in seen:  # an alias: walked once (keeps "billion laughs" files cheap)
            continue
        seen.add(id(node))
        if isinstance(node, yaml.MappingNode):
            first: dict[str, int] = {}
            for key_node, value_node in node.value:
                if not isinstance(key_node, yaml.ScalarNode) or key_node.tag.endswith(":merge"):
                    continue
                key = key_node.value
                line = key_node.start_mark.line + 1
                if key in first:
                    duplicates.append(((*path, key), line, first[key]))
                    continue
                first[key] = line
                lines[(*path, key)] = line
                stack.append((value_node, (*path, key)))
        elif isinstance(node, yaml.SequenceNode):
            for k, item in enumerate(node.value):
                lines[(*path, k)] = item.start_mark.line + 1
                stack.append((item, (*path, k)))
    return lines, duplicates


# --------------------------------------------------------------------------------------------
# Parsing
# --------------------------------------------------------------------------------------------


class _Parser:
    """Validates one file's data, collecting every problem with its location."""

    def __init__(
        self,
        data: Any,
        source: str,
        allowed_agents: Iterable[str],
        lines: Mapping[Path_, int] | None = None,
        base_dir: Path | None = None,
    ) -> None:
        self.data = data
        self.source = source
        self.base_dir = base_dir if base_dir is not None else Path.cwd()
        self.land_files: tuple[str, ...] = ()
        self.land_file_items: tuple[int, ...] = ()
        self.land_polygon_items: tuple[int, ...] = ()
        self.allowed = (
            frozenset([allowed_agents])
            if isinstance(allowed_agents, str)
            else frozenset(allowed_agents)
        )
        self.lines = dict(lines or {})
        self.problems: list[tuple[int, int, str]] = []  # (line, order, text)
        self.warnings: list[tuple[str | None, str]] = []  # (scenario or None, text)
        self.ship_labels: dict[tuple[str, int], str] = {}

    # -- locations -------------------------------------------------------------------------

    def line(self, path: Path_) -> int | None:
        """Line of ``path`` in the file (or of its nearest parent that the file has)."""
        key = tuple(p if isinstance(p, int) and not isinstance(p, bool) else str(p) for p in path)
        keys = [key]
        if len(key) >= 4 and key[0] == "scenarios" and key[2] == "ships":
            keys.append(key[:2] + key[3:])  # a scenario written as a bare list of ships
        best, best_n = None, 0
        for k in keys:
            for n in range(len(k), best_n, -1):
                if k[:n] in self.lines:
                    best, best_n = self.lines[k[:n]], n
                    break
        return best

    def where(self, path: Path_, line: int | None = None) -> str:
        """``file:line: scenario 'a', ship 'b', field 'c'`` for a path into the file's data."""
        line = self.line(path) if line is None else line
        head = f"{self.source}:{line}" if line is not None else self.source
        parts: list[str] = []
        rest: Sequence[Any] = ()
        if path and path[0] == "scenarios" and len(path) >= 2:
            parts.append(f"scenario {str(path[1])!r}")
            rest = path[2:]
            if len(rest) >= 2 and rest[0] == "ships" and isinstance(rest[1], int):
                parts.append(self.ship_labels.get((str(path[1]), rest[1]), f"ship #{rest[1] + 1}"))
                rest = rest[2:]
        elif path and path[0] == "land":
            if len(path) >= 2 and isinstance(path[1], int):
                parts.append(f"land obstacle #{path[1] + 1}")
                if len(path) >= 3 and isinstance(path[2], int):
                    parts.append(f"corner #{path[2] + 1}")
                elif len(path) >= 3:
                    parts.append(f"field {str(path[2])!r}")
            else:
                parts.append("land root")
        elif path and path[0] in ("map", "simulation"):
            parts.append(f"{path[0]} root")
            rest = path[1:]
        if rest:
            parts.append(f"field {_field_text(rest)!r}")
        return f"{head}: {', '.join(parts)}" if parts else head

    def problem(self, path: Path_, message: str, *, line: int | None = None) -> None:
        line = self.line(path) if line is None else line
        self.problems.append(
            (line or 0, len(self.problems), f"{self.where(path, line)}: {message}")
        )

    def raw_problem(self, line: int | None, text: str) -> None:
        self.problems.append((line or 0, len(self.problems), text))

    def warn(self, scenario: str | None, path: Path_, message: str) -> None:
        self.warnings.append((scenario, f"{self.where(path)}: {message}"))

    def validation(self, prefix: Path_, exc: ValidationError, valid: Iterable[str]) -> None:
        """Translate pydantic's error locations (``('ships', 1, 'mass_t')``) into located lines."""
        valid = tuple(valid)
        for err in exc.errors(include_url=False):
            loc = tuple(err["loc"])
            if not loc and "destination" in str(err.get("msg", "")):
                loc = ("destination",)
            names = [p for p in loc if isinstance(p, str)]
            field = names[-1] if names else None  # the innermost key: its name carries the unit
            keys = valid
            if len(loc) == 3 and loc[0] == "orders":
                keys = _model_fields(OrderSpec)
            elif loc and loc[0] == "sensors":
                keys = _sensor_keys(loc)
            elif loc and loc[0] == "palette":
                keys = _model_fields(PaletteSpec)
            self.problem((*prefix, *loc), _explain(err, field, keys))

    # -- the file ---------------------------------------------------------------------------

    def run(self) -> dict[str, Scenario]:
        data = self.data
        if data is None:
            self.problem((), "the file is empty; expected a mapping with a 'scenarios' root")
            return {}
        if not isinstance(data, Mapping):
            self.problem(
                (),
                f"expected a mapping of roots ({', '.join(ROOT_KEYS)}) at the top level, "
                f"got {type(data).__name__}",
            )
            return {}
        for key in data:
            if key not in ROOT_KEYS:
                self.problem(
                    (str(key),),
                    f"unknown root key {str(key)!r}" + _suggest(key, ROOT_KEYS),
                )
        map_spec = self.section("map", MapSpec)
        if map_spec is not None and map_spec.image is not None:
            map_spec = self.map_image(map_spec)
        simulation = self.section("simulation", SimulationSpec)
        land = self.land(data.get("land"))
        if map_spec is not None and land is not None:
            self.check_world(map_spec, land)
        scenarios = self.scenarios(data, map_spec, land, simulation)
        if map_spec is not None and land is not None and "map" in data:
            self.check_land_extent(map_spec, land)
        return scenarios

    def map_image(self, map_spec: MapSpec) -> MapSpec | None:
        """The map root with its image path made absolute and its size read from the image."""
        assert map_spec.image is not None
        path = Path(os.path.expanduser(map_spec.image))
        if not path.is_absolute():
            path = self.base_dir / path
        path = Path(os.path.normpath(path))
        try:
            from PIL import Image, UnidentifiedImageError

            with Image.open(path) as im:
                size = (int(im.size[0]), int(im.size[1]))
        except FileNotFoundError:
            self.problem(("map", "image"), f"map image {str(path)!r} not found")
            return None
        except (UnidentifiedImageError, OSError, ValueError) as exc:
            self.problem(("map", "image"), f"cannot read map image {str(path)!r}: {exc}")
            return None
        raw = self.data.get("map") or {}
        if "size" in raw and tuple(map_spec.size) != size:
            self.warn(
                None,
                ("map", "size"),
                f"size {list(map_spec.size)} differs from the image's {list(size)} pixels; "
                "the image's is used",
            )
        return map_spec.model_copy(update={"image": str(path), "size": size})

    def check_world(
        self, map_spec: MapSpec, land: tuple[tuple[tuple[float, float], ...], ...]
    ) -> None:
        """Build the land once (it is cached for ``make_state``) so that bad images, palettes,
        polygons and GeoJSON files are reported now, located."""
        if map_spec.image is None and not self.land_files:
            return
        from shiplab.world.build import LandError, build_world

        try:
            world = build_world(map_spec, land, self.land_files)
        except LandError as exc:
            item = exc.item
            if item and item[0] == "land_files":
                item = ("land", self.land_file_items[item[1]], "file")
            elif item and item[0] == "land":
                item = ("land", self.land_polygon_items[item[1]])
            self.problem(item, exc.message)
            return
        if world is None or "map" not in self.data:
            return
        x0, x1, y0, y1 = map_spec.extent_m
        for k, f in zip(self.land_file_items, self.land_files, strict=True):
            stem = Path(f).name
            for j, name in enumerate(world.names):
                if not name.startswith(f"{stem} #"):
                    continue
                bx0, by0, bx1, by1 = world.polygons[j].bounds
                if bx0 < x0 or bx1 > x1 or by0 < y0 or by1 > y1:
                    self.warn(
                        None,
                        ("land", k),
                        f"polygon {name} reaches outside the map "
                        f"(x {x0:g}..{x1:g} m, y {y0:g}..{y1:g} m)",
                    )

    def section(self, root: str, model: type[BaseModel]) -> Any:
        raw = self.data.get(root)
        if raw is None:
            return model()
        if not isinstance(raw, Mapping):
            self.problem((root,), f"expected a mapping of {root} settings, got {_short(raw)}")
            return None
        bad = _stray_bools(raw, frozenset())
        for key, message in bad:
            self.problem((root, key), message)
        try:
            spec = model.model_validate(dict(raw))
        except ValidationError as exc:
            self.validation((root,), exc, _model_fields(model))
            return None
        return None if bad else spec

    def land(self, raw: Any) -> tuple[tuple[tuple[float, float], ...], ...] | None:
        if raw is None:
            return ()
        if not isinstance(raw, list):
            self.problem(("land",), f"expected a list of obstacle polygons, got {_short(raw)}")
            return None
        from shiplab.world.build import check_polygon

        ok = True
        polygons = []
        files: list[str] = []
        file_items: list[int] = []
        polygon_items: list[int] = []
        for k, poly in enumerate(raw):
            if isinstance(poly, Mapping):
                path = self.land_file(k, poly)
                if path is None:
                    ok = False
                else:
                    files.append(path)
                    file_items.append(k)
                continue
            if not isinstance(poly, list):
                self.problem(
                    ("land", k),
                    "expected a list of corners [[x, y], ...] [m] or {file: path.geojson}, "
                    f"got {_short(poly)}",
                )
                ok = False
                continue
            corners = []
            for c, corner in enumerate(poly):
                point = _point(corner)
                if point is None:
                    self.problem(
                        ("land", k, c),
                        f"expected a corner [x, y] of finite numbers [m], got {_short(corner)}",
                    )
                    ok = False
                else:
                    corners.append(point)
            distinct = len(set(corners))
            if len(corners) == len(poly) and distinct < 3:
                self.problem(
                    ("land", k),
                    f"an obstacle needs at least 3 distinct corners, got {distinct}: "
                    f"{_short(poly)}",
                )
                ok = False
            elif len(corners) == len(poly):
                why = check_polygon(corners)
                if why is not None:
                    self.problem(("land", k), why)
                    ok = False
            polygons.append(tuple(corners))
            polygon_items.append(k)
        self.land_files = tuple(files)
        self.land_file_items = tuple(file_items)
        self.land_polygon_items = tuple(polygon_items)
        return tuple(polygons) if ok else None

    def land_file(self, k: int, item: Mapping[str, Any]) -> str | None:
        """The absolute path of a ``{file: path.geojson}`` land item, or None (reported)."""
        extra = [key for key in item if key != "file"]
        if extra:
            self.problem(
                ("land", k),
                f"unknown key {str(extra[0])!r} in a land file item; expected {{file: path.geojson}}",
            )
            return None
        value = item.get("file")
        if not isinstance(value, str) or not value:
            self.problem(("land", k, "file"), f"expected a file path, got {_short(value)}")
            return None
        path = Path(os.path.expanduser(value))
        if not path.is_absolute():
            path = self.base_dir / path
        return os.path.normpath(path)

    def check_land_extent(
        self, map_spec: MapSpec, land: tuple[tuple[tuple[float, float], ...], ...]
    ) -> None:
        x0, x1, y0, y1 = map_spec.extent_m
        for k, poly in enumerate(land):
            outside = [c for c, (x, y) in enumerate(poly) if not (x0 <= x <= x1 and y0 <= y <= y1)]
            if outside:
                corners = ", ".join(f"#{c + 1} {list(poly[c])}" for c in outside)
                self.warn(
                    None,
                    ("land", k),
                    f"corner(s) {corners} outside the map (x {x0:g}..{x1:g} m, y {y0:g}..{y1:g} m)",
                )

    def scenarios(
        self,
        data: Mapping[str, Any],
        map_spec: MapSpec | None,
        land: tuple[tuple[tuple[float, float], ...], ...] | None,
        simulation: SimulationSpec | None,
    ) -> dict[str, Scenario]:
        if "scenarios" not in data:
            self.problem((), "missing the mandatory 'scenarios' root (named scenarios with ships)")
            return {}
        raw = data["scenarios"]
        if not isinstance(raw, Mapping) or not raw:
            self.problem(
                ("scenarios",),
                f"expected a mapping of scenario names to scenarios, got {_short(raw)}",
            )
            return {}
        out: dict[str, Scenario] = {}
        bounded = "map" in data and map_spec is not None
        for key, body in raw.items():
            name = str(key)
            ships = self.ships(name, body, map_spec if bounded else None)
            if ships is None or map_spec is None or land is None or simulation is None:
                continue
            try:
                out[name] = Scenario(
                    name=name,
                    ships=ships,
                    map=map_spec,
                    land=land,
                    land_files=self.land_files,
                    simulation=simulation,
                )
            except ValidationError as exc:  # e.g. an empty name
                self.validation(("scenarios", name), exc, _model_fields(Scenario))
        return out

    def ships(self, name: str, body: Any, map_spec: MapSpec | None) -> tuple[ShipSpec, ...] | None:
        prefix: Path_ = ("scenarios", name)
        if isinstance(body, list):
            raw_ships: Any = body
            ships_path: Path_ = prefix
        elif isinstance(body, Mapping):
            for key in body:
                if key in _SCENARIO_KEYS:
                    continue
                if key in ROOT_KEYS:
                    message = (
                        f"{key!r} is a file-level root shared by all scenarios; "
                        "move it to the top level of the file"
                    )
                else:
                    message = "unknown key" + _suggest(key, _SCENARIO_KEYS)
                self.problem((*prefix, str(key)), message)
            if "ships" not in body:
                self.problem((*prefix, "ships"), "missing mandatory field (the list of ships)")
                return None
            raw_ships = body["ships"]
            ships_path = (*prefix, "ships")
        else:
            self.problem(prefix, f"expected a mapping with a 'ships' list, got {_short(body)}")
            return None
        if not isinstance(raw_ships, list) or not raw_ships:
            self.problem(ships_path, f"expected a non-empty list of ships, got {_short(raw_ships)}")
            return None
        # Ship labels first, so that every message names the ship by its id.
        for i, raw in enumerate(raw_ships):
            ident = raw.get("id") if isinstance(raw, Mapping) else None
            if isinstance(ident, int) and not isinstance(ident, bool):
                ident = str(ident)
            label = f"ship {ident!r}" if isinstance(ident, str) and ident else f"ship #{i + 1}"
            self.ship_labels[(name, i)] = label
        specs: list[ShipSpec] = []
        ok = True
        first_seen: dict[str, int] = {}
        for i, raw in enumerate(raw_ships):
            path: Path_ = (*prefix, "ships", i)
            ident = raw.get("id") if isinstance(raw, Mapping) else None
            if isinstance(ident, int) and not isinstance(ident, bool):
                ident = str(ident)
            if isinstance(ident, str) and ident:
                if ident in first_seen:
                    self.problem(
                        (*path, "id"),
                        f"duplicate ship id {ident!r} (ship #{i + 1}; ship "
                        f"#{first_seen[ident] + 1} has it already); ids must be unique "
                        "within a scenario",
                    )
                    ok = False
                else:
                    first_seen[ident] = i
            spec = self.ship(name, path, raw, map_spec)
            if spec is None:
                ok = False
            else:
                specs.append(spec)
        return tuple(specs) if ok else None

    def ship(self, name: str, path: Path_, raw: Any, map_spec: MapSpec | None) -> ShipSpec | None:
        if not isinstance(raw, Mapping):
            self.problem(path, f"expected a mapping of ship fields, got {_short(raw)}")
            return None
        raw = dict(raw)
        ident = raw.get("id")
        if isinstance(ident, int) and not isinstance(ident, bool):
            raw["id"] = str(ident)  # ``id: 7`` names the ship "7"
        bad = _stray_bools(raw, _BOOL_FIELDS)
        if isinstance(raw.get("model_params"), Mapping):
            bad += [
                (f"model_params.{k}", f"expected a number, got {v!r}")
                for k, v in raw["model_params"].items()
                if isinstance(v, bool)
            ]
        for key, message in bad:
            self.problem((*path, *key.split(".")), message)
        # Names are checked on the raw data, so that they show even when other fields are wrong.
        ok = not bad
        preset = raw.get("preset")
        if isinstance(preset, str) and preset not in presets.names():
            # checked before resolve_ship, so that a preset name never reaches the file system
            close = difflib.get_close_matches(preset, presets.names(), n=1)
            hint = f"; did you mean {close[0]!r}?" if close else ""
            self.problem(
                (*path, "preset"),
                f"unknown preset {preset!r}{hint} (available: {', '.join(presets.names())})",
            )
            ok = False
        agent = raw.get("agent")
        if isinstance(agent, str) and agent and not self.agent_known(agent):
            known = sorted(set(AGENTS.names()) | self.allowed)
            self.problem(
                (*path, "agent"),
                f"unknown agent {agent!r}; expected a registered agent ({', '.join(known)}) "
                "or a name passed in allowed_agents (nothing named in a file is imported)",
            )
            ok = False
        try:
            spec = ShipSpec.model_validate(raw)
        except ValidationError as exc:
            self.validation(path, exc, _model_fields(ShipSpec))
            return None
        if not ok:
            return None
        line = self.line(path)
        try:
            resolve_ship(
                spec, source=f"{self.source}:{line}" if line else self.source, scenario=name
            )
        except ScenarioError as exc:
            for text in exc.problems:
                self.raw_problem(line, text)
            ok = False
        if map_spec is not None:
            x0, x1, y0, y1 = map_spec.extent_m
            x, y = spec.position
            if not (x0 <= x <= x1 and y0 <= y <= y1):
                self.warn(
                    name,
                    (*path, "position"),
                    f"the ship starts at [{x:g}, {y:g}], outside the map "
                    f"(x {x0:g}..{x1:g} m, y {y0:g}..{y1:g} m)",
                )
        return spec if ok else None

    def agent_known(self, agent: str) -> bool:
        return AGENTS.is_registered(agent) or agent in self.allowed

    def error(self) -> ScenarioError | None:
        if not self.problems:
            return None
        lines = [text for _, _, text in sorted(self.problems)]
        if len(lines) == 1:
            message = lines[0]
        else:
            message = f"{len(lines)} problems in {self.source}:\n" + "\n".join(lines)
        return ScenarioError(message, source=self.source, problems=lines)


def _point(value: Any) -> tuple[float, float] | None:
    """``[x, y]`` of two finite numbers as floats, else None."""
    if not isinstance(value, list | tuple) or len(value) != 2:
        return None
    out = []
    for v in value:
        if isinstance(v, bool) or not isinstance(v, int | float) or not math.isfinite(v):
            return None
        out.append(float(v))
    return out[0], out[1]


def _parse(
    data: Any,
    source: str,
    allowed_agents: Iterable[str],
    lines: Mapping[Path_, int] | None = None,
    duplicates: Iterable[tuple[Path_, int, int]] = (),
    base_dir: Path | None = None,
) -> tuple[dict[str, Scenario], list[tuple[str | None, str]]]:
    parser = _Parser(data, source, allowed_agents, lines, base_dir)
    scenarios = parser.run()
    for path, line, first in duplicates:
        parser.problem(
            path,
            f"duplicate key {str(path[-1])!r} (first at line {first}); a key may appear once",
            line=line,
        )
    error = parser.error()
    if error is not None:
        raise error
    return scenarios, parser.warnings


def _read(path: PathLike) -> tuple[Any, str, dict[Path_, int], list[tuple[Path_, int, int]]]:
    """``(data, source, lines, duplicate keys)`` of a scenario file."""
    source = os.fspath(path)
    p = Path(source)
    try:
        text = p.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise ScenarioError(f"{source}: no such scenario file", source=source) from None
    except IsADirectoryError:
        raise ScenarioError(f"{source}: is a folder, not a scenario file", source=source) from None
    except UnicodeDecodeError as exc:
        raise ScenarioError(
            f"{source}: cannot read the file: not UTF-8 text ({exc.reason})", source=source
        ) from None
    except OSError as exc:
        raise ScenarioError(
            f"{source}: cannot read the file: {exc.strerror or exc}", source=source
        ) from None
    try:
        data = yaml.safe_load(text)
        lines, duplicates = _node_lines(text)
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None) or getattr(exc, "context_mark", None)
        problem = getattr(exc, "problem", None) or str(exc)
        context = getattr(exc, "context", None)
        if mark is not None:
            line, column = mark.line + 1, mark.column + 1
            where = f"{source}:{line}: YAML syntax error at line {line}, column {column}"
        else:
            where = f"{source}: YAML syntax error"
        message = f"{where}: {problem}" + (f" ({context})" if context else "")
        raise ScenarioError(message, source=source) from None
    return data, source, lines, duplicates


def _emit(messages: Iterable[str], stacklevel: int) -> None:
    for message in messages:
        warnings.warn(message, ScenarioWarning, stacklevel=stacklevel + 1)


def _parse_any(
    source_or_data: PathLike | Mapping[str, Any], allowed_agents: Iterable[str]
) -> tuple[dict[str, Scenario], list[tuple[str | None, str]], str]:
    if isinstance(source_or_data, Mapping):
        scenarios, found = _parse(source_or_data, "<data>", allowed_agents)
        return scenarios, found, "<data>"
    data, source, lines, duplicates = _read(source_or_data)
    base_dir = Path(os.path.abspath(source)).parent
    scenarios, found = _parse(data, source, allowed_agents, lines, duplicates, base_dir)
    return scenarios, found, source


# --------------------------------------------------------------------------------------------
# Public functions
# --------------------------------------------------------------------------------------------


def parse_scenarios(
    data: Mapping[str, Any] | Any,
    source: str = "<data>",
    allowed_agents: Iterable[str] = (),
) -> dict[str, Scenario]:
    """Validate already parsed scenario-file data (what ``yaml.safe_load`` gives).

    Every ship is resolved (preset and defaults applied, limits checked) so that all errors show
    now, not when the simulation starts.

    Args:
        data: the file's content: a mapping with the ``scenarios`` root and optional ``map``,
            ``land`` and ``simulation`` roots.
        source: name of the data's origin in messages (a file name, ``"<builder>"``...).
        allowed_agents: agent names accepted in ``agent:`` besides the registered ones.

    Returns:
        The scenarios by name, in file order; each carries the file's map, land and simulation.

    Raises:
        ScenarioError: all problems of the data, one per line (also in ``.problems``).

    Warns:
        ScenarioWarning: an obstacle corner or a ship's start outside the map (with a map root).

    Examples:
        >>> from shiplab.scenario import ScenarioError, parse_scenarios
        >>> ship = {"id": "a", "preset": "lifeboat", "position": [0, 0], "mass_t": "heavy"}
        >>> try:
        ...     parse_scenarios({"scenarios": {"s": {"ships": [ship]}}})
        ... except ScenarioError as err:
        ...     print(err)
        <data>: scenario 's', ship 'a', field 'mass_t': expected a number [t], got 'heavy'
    """
    scenarios, found = _parse(data, source, allowed_agents)
    _emit((text for _, text in found), stacklevel=2)
    return scenarios


def load_scenarios(
    path: PathLike | Mapping[str, Any], *, allowed_agents: Iterable[str] = ()
) -> dict[str, Scenario]:
    """All scenarios of a scenario file, by name in file order.

    Args:
        path: the YAML file (``str`` or ``Path``), or already parsed data (a mapping).
        allowed_agents: agent names accepted in ``agent:`` besides the registered ones (nothing
            a file names is ever imported).

    Returns:
        The scenarios by name; each carries the file's map, land and simulation roots.

    Raises:
        ScenarioError: the file is missing or unreadable, is not valid YAML, or has problems; the
            message lists all of them, one per line, each with file, line, scenario, ship, field.

    Warns:
        ScenarioWarning: an obstacle corner or a ship's start outside the map (with a map root).
    """
    scenarios, found, _ = _parse_any(path, allowed_agents)
    _emit((text for _, text in found), stacklevel=2)
    return scenarios


def load_scenario(
    path: PathLike | Mapping[str, Any],
    name: str | None = None,
    *,
    allowed_agents: Iterable[str] = (),
) -> Scenario:
    """One scenario of a scenario file: the one called ``name``, or the first in the file.

    The whole file is checked, so a problem in another scenario of the file is an error too.

    Args:
        path: the YAML file (``str`` or ``Path``), or already parsed data (a mapping).
        name: the scenario's name under the ``scenarios`` root; None takes the first one.
        allowed_agents: agent names accepted in ``agent:`` besides the registered ones (nothing
            a file names is ever imported).

    Returns:
        The scenario, with the file's map, land and simulation roots.

    Raises:
        ScenarioError: no scenario is called ``name`` (the message lists the available ones), or
            the file is missing, unreadable, not valid YAML or has problems (all of them listed,
            one per line, each with file, line, scenario, ship and field).

    Warns:
        ScenarioWarning: an obstacle corner or a ship's start outside the map (with a map root).

    Examples:
        >>> import tempfile
        >>> from pathlib import Path
        >>> from shiplab.scenario import load_scenario
        >>> text = '''
        ... scenarios:
        ...   head_on:
        ...     ships:
        ...       - {id: own, preset: oil_tanker, position: [0, 0], speed_kn: 12,
        ...          destination: [7000, 0], autopilot: true}
        ...       - {id: target, preset: oil_tanker, position: [7000, 30], heading_deg: 180}
        ... simulation: {dt_s: 0.5}
        ... '''
        >>> with tempfile.TemporaryDirectory() as tmp:
        ...     path = Path(tmp) / "fleet.yaml"
        ...     _ = path.write_text(text)
        ...     sc = load_scenario(path)
        >>> sc.name, [s.id for s in sc.ships], sc.ship("target").heading_deg, sc.simulation.dt_s
        ('head_on', ['own', 'target'], 180.0, 0.5)
        >>> data = {"scenarios": {"a": [{"id": "x", "preset": "lifeboat", "position": [0, 0]}]}}
        >>> load_scenario(data, "b")
        Traceback (most recent call last):
        ...
        shiplab.scenario.errors.ScenarioError: <data>: no scenario named 'b'; available: 'a'
    """
    scenarios, found, source = _parse_any(path, allowed_agents)
    if name is None:
        chosen = next(iter(scenarios))
    elif name in scenarios:
        chosen = name
    else:
        close = difflib.get_close_matches(str(name), list(scenarios), n=1)
        hint = f"; did you mean {close[0]!r}?" if close else ""
        available = ", ".join(repr(n) for n in scenarios)
        raise ScenarioError(
            f"{source}: no scenario named {name!r}{hint}; available: {available}", source=source
        )
    _emit((text for scen, text in found if scen is None or scen == chosen), stacklevel=2)
    return scenarios[chosen]


def _file_data(scenarios: Sequence[Scenario]) -> dict[str, Any]:
    if not scenarios:
        raise ValueError("no scenario to dump")
    first = scenarios[0]
    out = first.to_dict()
    names = {first.name}
    for sc in scenarios[1:]:
        for part in ("map", "land", "land_files", "simulation"):
            if getattr(sc, part) != getattr(first, part):
                raise ValueError(
                    f"scenarios {first.name!r} and {sc.name!r} have different {part} roots; the "
                    "scenarios of one file share map, land and simulation"
                )
        if sc.name in names:
            raise ValueError(f"two scenarios are called {sc.name!r}")
        names.add(sc.name)
        out["scenarios"].update(sc.to_dict()["scenarios"])
    return out


def _write(data: dict[str, Any], path: PathLike) -> Path:
    p = Path(os.fspath(path))
    text = yaml.safe_dump(data, sort_keys=False, default_flow_style=None, allow_unicode=True)
    p.write_text(text, encoding="utf-8")
    return p


def dump_scenario(scenario: Scenario, path: PathLike) -> Path:
    """Write ``scenario`` as a scenario file (YAML; only fields that differ from the defaults).

    Loading the file again gives an equal scenario (a custom ``agent`` needs the same
    ``allowed_agents`` then).

    Args:
        scenario: the scenario.
        path: the file to write (replaced if it exists).

    Returns:
        The path written.
    """
    return _write(_file_data([scenario]), path)


def dump_scenarios(scenarios: Mapping[str, Scenario] | Iterable[Scenario], path: PathLike) -> Path:
    """Write several scenarios into one file (they must share map, land and simulation).

    Args:
        scenarios: the scenarios, or a mapping whose values are the scenarios (as
            :func:`load_scenarios` returns); each is written under its own ``name``.
        path: the file to write (replaced if it exists).

    Returns:
        The path written.

    Raises:
        ValueError: no scenarios, two with the same name, or different map, land or simulation.
    """
    items = list(scenarios.values()) if isinstance(scenarios, Mapping) else list(scenarios)
    return _write(_file_data(items), path)
