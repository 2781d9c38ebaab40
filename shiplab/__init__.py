"""shiplab: simulate ships, train and compare autonomous-navigation agents, teach manoeuvring.

The core is functional: :func:`make_state` builds an immutable :class:`SimState` of all ships
(struct-of-arrays), :func:`step` advances it purely, :func:`simulate` runs a scenario to the end
and returns a :class:`Trajectory` whose records are a pandas DataFrame.

Frames and units: x north, y east [m]; headings clockwise from north; SI inside, degrees and
knots only in scenario files, records and user interfaces (and then the name says so).
"""

from shiplab import analysis, presets, sensors, world
from shiplab.controls import Controls
from shiplab.engine import make_state, step
from shiplab.evaluation import evaluate
from shiplab.models.fit import fit_nomoto
from shiplab.records import load_records, save_records
from shiplab.scenario import MapSpec, Scenario, ScenarioError, ScenarioWarning, ShipSpec
from shiplab.scenario.builder import ScenarioBuilder
from shiplab.scenario.io import (
    dump_scenario,
    dump_scenarios,
    load_scenario,
    load_scenarios,
    parse_scenarios,
)
from shiplab.simulate import Trajectory, simulate
from shiplab.state import ShipParams, ShipStatus, SimState

__version__ = "0.1.0"

__all__ = [
    "Controls",
    "MapSpec",
    "Scenario",
    "ScenarioBuilder",
    "ScenarioError",
    "ScenarioWarning",
    "ShipParams",
    "ShipSpec",
    "ShipStatus",
    "SimState",
    "Trajectory",
    "__version__",
    "analysis",
    "dump_scenario",
    "dump_scenarios",
    "evaluate",
    "fit_nomoto",
    "load_records",
    "load_scenario",
    "load_scenarios",
    "make_state",
    "parse_scenarios",
    "presets",
    "save_records",
    "sensors",
    "simulate",
    "step",
    "world",
]
