"""Scenarios: the data model, YAML loading and dumping, and the Python builder."""

from shiplab.scenario.builder import ScenarioBuilder
from shiplab.scenario.errors import ScenarioError, ScenarioWarning
from shiplab.scenario.io import (
    dump_scenario,
    dump_scenarios,
    load_scenario,
    load_scenarios,
    parse_scenarios,
)
from shiplab.scenario.schema import MapSpec, Scenario, ShipSpec, SimulationSpec

__all__ = [
    "MapSpec",
    "Scenario",
    "ScenarioBuilder",
    "ScenarioError",
    "ScenarioWarning",
    "ShipSpec",
    "SimulationSpec",
    "dump_scenario",
    "dump_scenarios",
    "load_scenario",
    "load_scenarios",
    "parse_scenarios",
]
