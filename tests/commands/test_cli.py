"""The command line on every file of scenarios/, the demo, and bad input (exit code 2)."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pandas as pd
import pytest

import shiplab
from shiplab.commands.cli import main

ROOT = Path(__file__).resolve().parents[2]
SCENARIO_FILES = sorted((ROOT / "scenarios").glob("*.yaml"))
CASES = [(f, name) for f in SCENARIO_FILES for name in shiplab.load_scenarios(f)]


def test_every_thesis_set_up_has_a_file():
    names = {name for _, name in CASES}
    for expected in [
        "turning_circle_tanker",
        "turning_circle_lifeboat",
        "stopping_tanker",
        "stopping_lifeboat",
        "zigzag_tanker",
        "zigzag_lifeboat",
        "overtaking",
        "head_on",
        "crossing_left",
        "crossing_right",
    ]:
        assert expected in names


@pytest.mark.parametrize(("path", "name"), CASES, ids=[n for _, n in CASES])
def test_cli_runs_every_scenario(tmp_path, capsys, path, name):
    code = main(
        ["run", str(path), "--scenario", name, "--out", str(tmp_path), "--quiet", "--steps", "300"]
    )
    assert code == 0
    out = capsys.readouterr().out
    assert f"scenario {name!r}" in out
    folder = tmp_path / name
    df = pd.read_parquet(folder / "records.parquet")
    assert df["t"].max() <= 300.0
    assert (folder / "trajectory.png").stat().st_size > 10_000
    summary = pd.read_csv(folder / "summary.csv")
    assert set(summary["ship"]) == set(df["ship"])


def test_cli_csv_records(tmp_path):
    path = ROOT / "scenarios" / "stopping.yaml"
    code = main(
        ["run", str(path), "--out", str(tmp_path), "--quiet", "--format", "csv", "--no-plot"]
    )
    assert code == 0
    df = shiplab.load_records(tmp_path / "stopping_tanker" / "records.csv")
    # full astern from full ahead: the ship stops and gathers sternway within the run
    assert df["speed_kn"].min() < 0.0


def test_bad_input_exits_2_with_a_located_message(tmp_path, capsys):
    bad = tmp_path / "bad.yaml"
    bad.write_text(
        "scenarios:\n  s:\n    ships:\n      - id: a\n        preset: lifeboat\n        position: [0, 0]\n        mass_t: -5\n"
    )
    assert main(["run", str(bad), "--out", str(tmp_path), "--quiet"]) == 2
    err = capsys.readouterr().err
    assert "bad.yaml" in err and "'a'" in err and "mass_t" in err
    assert main(["run", str(tmp_path / "missing.yaml"), "--out", str(tmp_path)]) == 2
    assert (
        main(
            [
                "run",
                str(ROOT / "scenarios" / "head_on.yaml"),
                "--scenario",
                "nope",
                "--out",
                str(tmp_path),
            ]
        )
        == 2
    )


def test_demo_writes_records_and_plot_from_a_subprocess(tmp_path):
    proc = subprocess.run(
        [
            sys.executable,
            "-m",
            "shiplab",
            "demo",
            "--out",
            str(tmp_path),
            "--quiet",
            "--steps",
            "200",
        ],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert proc.returncode == 0, proc.stderr
    folder = tmp_path / "demo_crossing"
    assert (folder / "records.parquet").is_file()
    assert (folder / "trajectory.png").is_file()
    assert "tanker" in proc.stdout
