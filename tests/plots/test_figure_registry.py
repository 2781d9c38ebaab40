"""Each trial result draws its standard figure from shiplab.plots (the one home of figures),
found through the FIGURES registry: the result's layer never imports the layer above it."""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

from shiplab.analysis import manoeuvres
from shiplab.core.registry import FIGURES, figure_of
from shiplab.plots import manoeuvres as drawings

RESULTS = {
    "TurningCircleResult": drawings.draw_turning_circle,
    "ZigzagResult": drawings.draw_zigzag,
    "CrashStopResult": drawings.draw_crash_stop,
    "SpiralResult": drawings.draw_spiral,
    "PullOutResult": drawings.draw_pull_out,
    "ManoeuvreSweep": drawings.draw_sweep,
    "TrialComparison": drawings.draw_comparison,
}


def test_every_trial_result_has_its_drawing_registered() -> None:
    for name, draw in RESULTS.items():
        assert hasattr(manoeuvres, name), name
        assert FIGURES.get(name) is draw


def test_an_unregistered_result_is_a_clear_error() -> None:
    class Unknown:
        pass

    with pytest.raises(LookupError, match="no figure is registered for Unknown"):
        figure_of(Unknown())


def test_a_subclass_draws_with_its_base_figure() -> None:
    class Mine(manoeuvres.TurningCircleResult):
        pass

    assert figure_of(Mine.__new__(Mine)) is drawings.draw_turning_circle


def test_no_drawing_is_left_in_the_analysis_layer() -> None:
    """The trial modules define no draw_* function and import nothing of shiplab.plots."""
    folder = Path(manoeuvres.__file__).parent
    for path in sorted(folder.glob("*.py")):
        tree = ast.parse(path.read_text(encoding="utf-8"))
        names = [n.name for n in ast.walk(tree) if isinstance(n, ast.FunctionDef)]
        assert not [n for n in names if n.startswith("draw_")], path
        for node in ast.walk(tree):
            if isinstance(node, ast.ImportFrom) and node.module:
                assert not node.module.startswith("shiplab.plots"), path
