"""Scenarios: the data model, YAML loading and dumping, and the Python builder."""

from shiplab.scenario.errors import ScenarioError, ScenarioWarning
from shiplab.scenario.schema import MapSpec, Scenario, ShipSpec, SimulationSpec

__all__ = ["MapSpec", "Scenario", "ScenarioError", "ScenarioWarning", "ShipSpec", "SimulationSpec"]
