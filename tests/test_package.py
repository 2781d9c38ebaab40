"""The package's public face: light import, the contract names, presets as data."""

from __future__ import annotations

import subprocess
import sys

import shiplab


def test_import_does_not_pull_heavy_optional_stacks():
    code = "import sys, shiplab; print(sorted(m for m in ('torch', 'ipywidgets', 'viser', 'gymnasium', 'stable_baselines3') if m in sys.modules))"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "[]"


def test_public_names_of_the_contract_exist():
    for name in [
        "load_scenario",
        "dump_scenario",
        "ScenarioBuilder",
        "make_state",
        "step",
        "Controls",
        "simulate",
        "Trajectory",
        "SimState",
    ]:
        assert hasattr(shiplab, name), name
    assert {"oil_tanker", "lifeboat"} <= set(shiplab.presets.names())
    b = shiplab.ScenarioBuilder("x")
    for method in ("ship", "land", "map", "build"):
        assert callable(getattr(b, method))


def test_presets_ship_inside_the_package_as_data_files():
    from importlib import resources

    data = resources.files("shiplab.presets") / "data"
    assert (data / "oil_tanker.yaml").is_file()
    assert (data / "lifeboat.yaml").is_file()
    card = shiplab.presets.load("oil_tanker").pilot_card
    assert card, "the tanker preset keeps its pilot-card figures beside the ship fields"


def test_repository_encounters_are_real_copies_of_the_package_data():
    """The four thesis encounters are package data (``shiplab/envs/scenarios``, what the
    environments load when installed); ``scenarios/`` holds plain copies (not links, which a
    ``cp -r`` or a zip download turns into dangling files), so ``shiplab run
    scenarios/head_on.yaml`` works from any copy of a checkout; this test keeps them identical."""
    from pathlib import Path

    root = Path(__file__).resolve().parents[1]
    packaged = sorted((root / "shiplab" / "envs" / "scenarios").glob("*.yaml"))
    assert [p.name for p in packaged] == [
        "crossing_left.yaml", "crossing_right.yaml", "head_on.yaml", "overtaking.yaml",
    ]  # fmt: skip
    for p in packaged:
        assert p.is_file() and not p.is_symlink(), p.name  # the canonical copy
        copy = root / "scenarios" / p.name
        assert copy.is_file() and not copy.is_symlink(), p.name
        assert copy.read_bytes() == p.read_bytes(), f"scenarios/{p.name} drifted from the package's"
