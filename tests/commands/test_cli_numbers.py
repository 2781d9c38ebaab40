"""The command line refuses every bad number and port with one line and exit status 2, before any
work (issue 32: NaN rudder angles, negative speeds and counts, port 99999, a NaN grid value)."""

from __future__ import annotations

import shlex

import pytest

from shiplab.commands.cli import main

BAD = [
    ("manoeuvre turning --ship lifeboat --rudder-deg nan", "--rudder-deg"),
    ("manoeuvre turning --ship lifeboat --rudder-deg 1e9", "--rudder-deg"),
    ("manoeuvre stop --ship lifeboat --speed-kn -5", "--speed-kn"),
    ("manoeuvre zigzag --ship lifeboat --dt 0", "--dt"),
    ("manoeuvre zigzag --ship lifeboat --dt inf", "--dt"),
    ("view scenarios/head_on.yaml --port 99999", "--port"),
    ("view scenarios/head_on.yaml --port 0", "--port"),
    ("view scenarios/head_on.yaml --seconds -1", "--seconds"),
    ("evaluate keep_course --encounters -1", "--encounters"),
    ("evaluate keep_course --episodes 0", "--episodes"),
    ("evaluate keep_course --seed -3", "--seed"),
    ("run scenarios/head_on.yaml --steps 0", "--steps"),
    ("demo --steps -1", "--steps"),
    ("train --steps -5", "--steps"),
    ("train --steps 10 --n-envs 0", "--n-envs"),
    ("train --steps 10 --dt nan", "--dt"),
    ("benchmark --n 0", "--n"),
    ("sweep turning --ship lifeboat --grid speed_kn=1 --max-workers 0", "--max-workers"),
    ("sweep turning --ship lifeboat --grid speed_kn=nan --quiet", "nan"),
    ("sweep turning --ship lifeboat --grid speed_kn=1,inf --quiet", "inf"),
]


def _exit(argv: list[str]) -> int:
    return main(argv)  # argparse's refusals come back as 2, like every other failure


@pytest.mark.parametrize(("command", "option"), BAD)
def test_a_bad_number_is_refused_on_one_line(
    command: str, option: str, capsys: pytest.CaptureFixture[str]
) -> None:
    assert _exit(shlex.split(command)) == 2
    captured = capsys.readouterr()
    lines = captured.err.strip().splitlines()
    assert len(lines) == 1, captured.err  # one line, no usage block, no traceback
    assert "error:" in lines[0] and option in lines[0], lines[0]
    assert captured.out == ""  # refused before any work printed anything


def test_good_numbers_still_parse() -> None:
    from shiplab.commands.args import count, finite, port, seed

    assert finite(-90.0, 90.0)("-35") == -35.0
    assert finite(0.0, lo_open=True)("1e-3") == 1e-3
    assert count()("7") == 7 and count(0)("0") == 0
    assert port("65535") == 65535 and seed("0") == 0
