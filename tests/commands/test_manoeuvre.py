"""``shiplab manoeuvre TRIAL --ship NAME [--model M] [--out DIR]`` (issue 3, item 8)."""

from __future__ import annotations

from pathlib import Path

import pandas as pd
import pytest

from shiplab.commands.cli import main
from shiplab.commands.manoeuvre import TRIALS

FIRST_ROW = {  # a figure each trial's printed table must show
    "turning": "tactical_diameter",
    "zigzag": "first_overshoot_deg",
    "stop": "head_reach",
    "spiral": "yaw_rate_deg_s",
    "pullout": "residual_rate_deg_s",
    "imo": "zigzag_10_first_overshoot",
}


@pytest.mark.parametrize("trial", TRIALS)
def test_every_trial_prints_its_table_and_writes_its_plot(
    trial: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    code = main(["manoeuvre", trial, "--ship", "lifeboat", "--out", str(tmp_path)])
    out = capsys.readouterr().out
    assert code == 0
    assert f"{trial} trial of 'lifeboat'" in out and FIRST_ROW[trial] in out
    png, csv = tmp_path / f"{trial}_lifeboat.png", tmp_path / f"{trial}_lifeboat.csv"
    assert png.stat().st_size > 1000 and png.read_bytes()[:4] == b"\x89PNG"
    assert not pd.read_csv(csv).empty


def test_turning_options_reach_the_trial(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    args = ["manoeuvre", "turning", "--ship", "lifeboat", "--out", str(tmp_path)]
    assert main([*args, "--model", "thesis"]) == 0
    wide = pd.read_csv(tmp_path / "turning_lifeboat.csv", index_col=0)
    assert main([*args, "--rudder-deg", "15", "--side", "port", "--speed-kn", "10"]) == 0
    narrow = pd.read_csv(tmp_path / "turning_lifeboat.csv", index_col=0)
    assert narrow.loc["tactical_diameter", "value"] > wide.loc["tactical_diameter", "value"]
    capsys.readouterr()


@pytest.mark.parametrize(
    "argv",
    [
        ["manoeuvre", "turning", "--ship", "no_such_ship"],
        ["manoeuvre", "turning", "--ship", "lifeboat", "--model", "no_such_model"],
    ],
)
def test_bad_ship_or_model_exits_2(
    argv: list[str], tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    assert main([*argv, "--out", str(tmp_path)]) == 2
    assert "error" in capsys.readouterr().err


def test_unknown_trial_is_an_argparse_error(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["manoeuvre", "circle", "--ship", "lifeboat"]) == 2  # main returns argparse's 2
    err = capsys.readouterr().err
    assert "invalid choice: 'circle'" in err and len(err.strip().splitlines()) == 1
