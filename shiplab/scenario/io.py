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

Files are read once, by PyYAML's safe C loader, within bounds on their size, nesting, aliases,
texts, ships, image pixels and land files (:mod:`shiplab.scenario.limits`), and nothing a file
names is ever imported: ``agent`` must be a registered agent (:mod:`shiplab.agents`) or be in
the caller's ``allowed_agents``; ``preset`` and ``model`` must be registered names too.

The checks are the pydantic validators of :class:`~shiplab.scenario.schema.ScenarioFile` and the
models below it; :func:`~shiplab.scenario.errors.format_errors` turns their errors into text.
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
import os
import warnings
from collections.abc import Iterable, Mapping, Sequence
from pathlib import Path
from typing import Any

import yaml
from pydantic import ValidationError

from shiplab.scenario.errors import Locator, ScenarioError, ScenarioWarning, format_errors
from shiplab.scenario.files import read_files
from shiplab.scenario.limits import Limits, compose_bounded, get_limits, read_regular_file
from shiplab.scenario.schema import ROOT_KEYS, Scenario, ScenarioFile, clean_id

__all__ = [
    "ROOT_KEYS",
    "dump_scenario",
    "dump_scenarios",
    "load_scenario",
    "load_scenarios",
    "parse_scenarios",
]

PathLike = str | os.PathLike[str]
Path_ = tuple[Any, ...]


# --------------------------------------------------------------------------------------------
# Lines of the YAML nodes, and duplicate keys (which yaml.safe_load silently overwrites)
# --------------------------------------------------------------------------------------------


def _node_lines(
    root: yaml.Node | None,
) -> tuple[dict[Path_, int], list[tuple[Path_, int, int]]]:
    """Line (1-based) of every key and list item below ``root``, by path; and the duplicate keys.

    Paths run from the root; the duplicate keys come as ``(path, line, first_line)``.  ``root``
    is the node graph of :func:`~shiplab.scenario.limits.compose_bounded` (the file's one parse).
    """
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
# Parsing: the models validate, the formatter locates
# --------------------------------------------------------------------------------------------


def _ship_labels(data: Any) -> dict[tuple[str, int], str]:
    """``ship 'own'`` (or ``ship #n`` without a valid id) for each ship of the raw data."""
    labels: dict[tuple[str, int], str] = {}
    scenarios = data.get("scenarios") if isinstance(data, Mapping) else None
    if not isinstance(scenarios, Mapping):
        return labels
    for key, body in scenarios.items():
        ships = body.get("ships") if isinstance(body, Mapping) else body
        if not isinstance(ships, list | tuple):
            continue
        for i, raw in enumerate(ships):
            ident = clean_id(raw.get("id")) if isinstance(raw, Mapping) else None
            labels[(str(key), i)] = f"ship {ident!r}" if ident else f"ship #{i + 1}"
    return labels


def _warnings(
    spec: ScenarioFile, data: Mapping[str, Any], where: Locator
) -> list[tuple[str | None, str]]:
    """Suspicious but usable input, as ``(scenario or None, located text)``.

    That is a map size that the image overrides, and (with a ``map`` root) land or a ship's start
    outside the map.
    """
    out: list[tuple[str | None, str]] = []
    raw_map = data.get("map")
    if spec.map.image is not None and isinstance(raw_map, Mapping) and "size" in raw_map:
        given = [int(v) for v in raw_map["size"]]
        if tuple(given) != spec.map.size:
            out.append(
                (
                    None,
                    f"{where.where(('map', 'size'))}: size {given} differs from the image's "
                    f"{list(spec.map.size)} pixels; the image's is used",
                )
            )
    if "map" not in spec.model_fields_set or spec.map.model_fields_set <= {"origin"}:
        return out  # open water without bounds (an origin alone places it, it bounds nothing)
    x0, x1, y0, y1 = spec.map.extent_m
    extent = f"(x {x0:g}..{x1:g} m, y {y0:g}..{y1:g} m)"
    if spec.land_files:
        from shiplab.world.build import build_world

        world = build_world(spec.map, spec.polygons, spec.land_files)  # cached: built to check
        for k, f in zip(spec.items(str), spec.land_files, strict=True):
            stem = Path(f).name
            for j, name in enumerate(world.names if world is not None else ()):
                bx0, by0, bx1, by1 = world.polygons[j].bounds  # type: ignore[union-attr]
                if name.startswith(f"{stem} #") and (bx0 < x0 or bx1 > x1 or by0 < y0 or by1 > y1):
                    text = f"polygon {name} reaches outside the map {extent}"
                    out.append((None, f"{where.where(('land', k))}: {text}"))
    for name, body in spec.scenarios.items():
        for i, ship in enumerate(body.ships):
            x, y = ship.resolved["position"]  # a track ship's from its track
            if not (x0 <= x <= x1 and y0 <= y <= y1):
                text = f"the ship starts at [{x:g}, {y:g}], outside the map {extent}"
                out.append(
                    (name, f"{where.where(('scenarios', name, 'ships', i, 'position'))}: {text}")
                )
    for k, item in enumerate(spec.land):
        if not isinstance(item, tuple):  # a file or a coast
            continue
        outside = [c for c, (x, y) in enumerate(item) if not (x0 <= x <= x1 and y0 <= y <= y1)]
        if outside:
            corners = ", ".join(f"#{c + 1} {list(item[c])}" for c in outside)
            text = f"corner(s) {corners} outside the map {extent}"
            out.append((None, f"{where.where(('land', k))}: {text}"))
    return out


def _parse(
    data: Any,
    source: str,
    allowed_agents: Iterable[str],
    lines: Mapping[Path_, int] | None = None,
    duplicates: Iterable[tuple[Path_, int, int]] = (),
    base_dir: Path | None = None,
    limits: Limits | None = None,
) -> tuple[dict[str, Scenario], list[tuple[str | None, str]]]:
    """The scenarios of a file's data and its warnings ``(scenario or None, text)``.

    Raises:
        ScenarioError: every problem of the data, located.
    """
    allowed = [allowed_agents] if isinstance(allowed_agents, str) else list(allowed_agents)
    where = Locator(source, lines, _ship_labels(data))
    found: list[tuple[int | None, str]] = []
    spec = None
    try:
        bounds = get_limits(limits)
        spec = ScenarioFile.model_validate(
            data,
            context={"allowed_agents": frozenset(allowed), "base_dir": base_dir, "limits": bounds},
        )  # the shapes: no file is opened
        spec = read_files(spec, bounds)  # the resolve step's reads, located alike
    except ValidationError as exc:
        found += format_errors(exc, ScenarioFile, where)
    for path, line, first in duplicates:
        message = f"duplicate key {str(path[-1])!r} (first at line {first}); a key may appear once"
        found.append((line, f"{where.where(path, line)}: {message}"))
    if found or spec is None:
        raise where.error(found)
    return spec.to_scenarios(), _warnings(spec, data, where)


def _read(
    path: PathLike, limits: Limits
) -> tuple[Any, str, dict[Path_, int], list[tuple[Path_, int, int]]]:
    """``(data, source, lines, duplicate keys)`` of a scenario file, read within ``limits``."""
    source = os.fspath(path)
    try:
        raw = read_regular_file(source, "scenario file", limits.file_bytes)
        text = raw.decode("utf-8")
    except FileNotFoundError:
        raise ScenarioError(f"{source}: no such scenario file", source=source) from None
    except UnicodeDecodeError as exc:
        raise ScenarioError(
            f"{source}: cannot read the file: not UTF-8 text ({exc.reason})", source=source
        ) from None
    except ValueError as exc:
        raise ScenarioError(str(exc), source=source) from None
    except OSError as exc:
        raise ScenarioError(
            f"{source}: cannot read the file: {exc.strerror or exc}", source=source
        ) from None
    try:
        data, root = compose_bounded(text, source, limits)
        lines, duplicates = _node_lines(root)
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
    source_or_data: PathLike | Mapping[str, Any],
    allowed_agents: Iterable[str],
    limits: Limits | Mapping[str, int] | None = None,
) -> tuple[dict[str, Scenario], list[tuple[str | None, str]], str]:
    bounds = get_limits(limits)
    if isinstance(source_or_data, Mapping):
        scenarios, found = _parse(source_or_data, "<data>", allowed_agents, limits=bounds)
        return scenarios, found, "<data>"
    data, source, lines, duplicates = _read(source_or_data, bounds)
    base_dir = Path(os.path.abspath(source)).parent
    scenarios, found = _parse(data, source, allowed_agents, lines, duplicates, base_dir, bounds)
    return scenarios, found, source


# --------------------------------------------------------------------------------------------
# Public functions
# --------------------------------------------------------------------------------------------


def parse_scenarios(
    data: Mapping[str, Any] | Any,
    source: str = "<data>",
    allowed_agents: Iterable[str] = (),
    *,
    limits: Limits | Mapping[str, int] | None = None,
) -> dict[str, Scenario]:
    """Validate already parsed scenario-file data (what ``yaml.safe_load`` gives).

    Every ship is resolved (preset and defaults applied, limits checked) so that all errors show
    now, not when the simulation starts.

    Args:
        data: the file's content: a mapping with the ``scenarios`` root and optional ``map``,
            ``land`` and ``simulation`` roots.
        source: name of the data's origin in messages (a file name, ``"<builder>"``...).
        allowed_agents: agent names accepted in ``agent:`` besides the registered ones.
        limits: bounds on ship counts, image pixels and land files
            (:class:`~shiplab.scenario.limits.Limits` or a mapping of some of its fields);
            default the module's, with the ``SHIPLAB_LIMITS`` overrides.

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
    scenarios, found = _parse(data, source, allowed_agents, limits=get_limits(limits))
    _emit((text for _, text in found), stacklevel=2)
    return scenarios


def load_scenarios(
    path: PathLike | Mapping[str, Any],
    *,
    allowed_agents: Iterable[str] = (),
    limits: Limits | Mapping[str, int] | None = None,
) -> dict[str, Scenario]:
    """All scenarios of a scenario file, by name in file order.

    Args:
        path: the YAML file (``str`` or ``Path``), or already parsed data (a mapping).
        allowed_agents: agent names accepted in ``agent:`` besides the registered ones (nothing
            a file names is ever imported).
        limits: bounds on the file's size, nesting, aliases, texts, ships, image pixels and
            land files (:class:`~shiplab.scenario.limits.Limits`, or a mapping of some of its
            fields); default the module's, with the ``SHIPLAB_LIMITS`` overrides.

    Returns:
        The scenarios by name; each carries the file's map, land and simulation roots.

    Raises:
        ScenarioError: the file is missing or unreadable, is not valid YAML, or has problems; the
            message lists all of them, one per line, each with file, line, scenario, ship, field.

    Warns:
        ScenarioWarning: an obstacle corner or a ship's start outside the map (with a map root).
    """
    scenarios, found, _ = _parse_any(path, allowed_agents, limits)
    _emit((text for _, text in found), stacklevel=2)
    return scenarios


def load_scenario(
    path: PathLike | Mapping[str, Any],
    name: str | None = None,
    *,
    allowed_agents: Iterable[str] = (),
    limits: Limits | Mapping[str, int] | None = None,
) -> Scenario:
    """One scenario of a scenario file: the one called ``name``, or the first in the file.

    The whole file is checked, so a problem in another scenario of the file is an error too.

    Args:
        path: the YAML file (``str`` or ``Path``), or already parsed data (a mapping).
        name: the scenario's name under the ``scenarios`` root; None takes the first one.
        allowed_agents: agent names accepted in ``agent:`` besides the registered ones (nothing
            a file names is ever imported).
        limits: bounds of the reading, as in :func:`load_scenarios`.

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
    scenarios, found, source = _parse_any(path, allowed_agents, limits)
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
        for part in ("map", "land", "land_files", "coasts", "simulation", "environment"):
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
