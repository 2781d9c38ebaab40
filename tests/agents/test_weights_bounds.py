"""Weights and their settings files are bounded before anything is read or allocated (issue 32):
no device, FIFO or oversized file reaches an agent's load, a sidecar cannot size a network to
gigabytes, and a scenario's weights are checked when it loads, located at the ship's field."""

from __future__ import annotations

import json
import os
import shutil
from pathlib import Path

import pytest

import shiplab
from shiplab.agents import make_agent
from shiplab.observation.config import MAX_LIDAR_BEAMS, MAX_TARGETS, EnvConfig
from shiplab.scenario.limits import WEIGHTS_BYTES, weights_problem

SHIPPED = Path(shiplab.__file__).parent / "data" / "agents"


def _fifo(tmp_path: Path) -> Path:
    path = tmp_path / "pipe"
    os.mkfifo(path)
    return path


@pytest.mark.parametrize("agent", ["colreg", "velocity_obstacle", "random"])
def test_a_device_or_fifo_never_reaches_an_agents_load(tmp_path: Path, agent: str) -> None:
    for path in (Path("/dev/zero"), _fifo(tmp_path) if agent == "colreg" else Path("/dev/null")):
        with pytest.raises(ValueError, match=r"not a regular file \(a device, FIFO or socket\)"):
            make_agent(agent, path)  # returns at once: nothing is opened


def test_an_oversized_weights_file_is_refused_from_its_size(tmp_path: Path) -> None:
    big = tmp_path / "big.json"
    with big.open("wb") as f:
        f.truncate(WEIGHTS_BYTES + 1)  # sparse: nothing written
    assert (
        weights_problem(big) == f"{WEIGHTS_BYTES + 1} bytes, more than the limit of {WEIGHTS_BYTES}"
    )
    with pytest.raises(ValueError, match="more than the limit"):
        make_agent("colreg", big)


def test_a_scenarios_weights_are_checked_when_it_loads(tmp_path: Path) -> None:
    fifo = _fifo(tmp_path)
    for weights, why in (("missing.json", "not found"), (str(fifo), "not a regular file")):
        path = tmp_path / "s.yaml"
        path.write_text(
            "scenarios:\n  s:\n    ships:\n"
            f"      - {{id: own, preset: lifeboat, position: [0, 0], agent: colreg, weights: {weights}}}\n"
        )
        with pytest.raises(shiplab.ScenarioError) as err:
            shiplab.load_scenario(path)
        text = str(err.value)
        assert f"{path}:" in text and "ship 'own', field 'weights'" in text and why in text, text


@pytest.mark.parametrize(
    ("field", "value"),
    [("lidar_beams", 10**8), ("n_targets", 10**8), ("lidar_beams", -1), ("n_targets", 2.5)],
)
def test_an_env_config_is_bounded_before_it_sizes_anything(field: str, value: object) -> None:
    with pytest.raises(ValueError, match=rf"{field} must be a whole number in \[0, "):
        EnvConfig(**{field: value})  # type: ignore[arg-type]
    assert EnvConfig(lidar_beams=MAX_LIDAR_BEAMS, n_targets=MAX_TARGETS).lidar_beams == 1440


def _shipped_copy(tmp_path: Path) -> tuple[Path, Path]:
    """A copy of a shipped SB3 agent's weights, and the shipped weights it came from."""
    shipped = sorted(SHIPPED.glob("*.zip"))
    assert shipped, f"the package ships its SB3 agents in {SHIPPED}"
    weights = tmp_path / "agent.zip"
    shutil.copy(shipped[0], weights)
    return weights, shipped[0]


def test_an_sb3_sidecar_that_asks_for_a_huge_observation_is_refused(tmp_path: Path) -> None:
    """A 1 kB settings file once made load() allocate 25.6 GB (lidar_beams: 1e8)."""
    weights, source = _shipped_copy(tmp_path)
    side = json.loads(source.with_name(source.stem + ".shiplab.json").read_text())
    side["config"]["lidar_beams"] = 10**8
    (tmp_path / "agent.shiplab.json").write_text(json.dumps(side))
    with pytest.raises(Exception, match="not a shiplab settings file"):
        make_agent("sb3", weights)


def test_an_oversized_sidecar_is_not_read(tmp_path: Path) -> None:
    weights, _ = _shipped_copy(tmp_path)
    with (tmp_path / "agent.shiplab.json").open("wb") as f:
        f.truncate(2**20 + 1)
    with pytest.raises(Exception, match="not a shiplab settings file"):
        make_agent("sb3", weights)
