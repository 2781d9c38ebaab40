"""Every file a command writes lies inside --out, whatever a scenario or suite is named (issue 32),
and --out is checked before any work."""

from __future__ import annotations

import os
from pathlib import Path

import pytest
import yaml

from shiplab.commands.cli import file_stem, main

SHIP = {"id": "a", "preset": "lifeboat", "position": [0, 0], "speed_kn": 5}


def _files_under(folder: Path) -> set[Path]:
    return {p for p in folder.rglob("*") if p.is_file()}


@pytest.mark.parametrize("name", ["../../escape", "/abs/dir", "..", ".hidden", "a/b/../c", "x\\y"])
def test_a_scenario_name_never_leads_out_of_out(tmp_path: Path, name: str) -> None:
    box = tmp_path / "box"  # everything the test may see written lies in here
    (box / "in").mkdir(parents=True)
    path = box / "in" / "s.yaml"
    path.write_text(yaml.safe_dump({"scenarios": {name: {"ships": [SHIP]}}}))
    out = box / "deep" / "er" / "out"
    before = _files_under(tmp_path)
    cwd = os.getcwd()
    os.chdir(box / "in")  # a relative escape would land beside the scenario
    try:
        code = main(["run", str(path), "--out", str(out), "--quiet", "--steps", "5", "--no-plot"])
    finally:
        os.chdir(cwd)
    assert code == 0
    new = _files_under(tmp_path) - before
    assert new, "the run wrote its records"
    outside = [p for p in new if not p.resolve().is_relative_to(out.resolve())]
    assert outside == []
    (folder,) = {p.parent for p in new}
    assert folder.parent == out and folder.name == file_stem(name)
    assert not Path("/abs/dir").exists()


def test_file_stem_keeps_ordinary_names_and_flattens_the_rest() -> None:
    assert file_stem("head_on") == "head_on"
    assert file_stem("crossing give-way 2") == "crossing give-way 2"
    for bad in ("../x", "/x", "x/..", "..", ".", "", "a\x00b", "C:\\x"):
        stem = file_stem(bad)
        assert stem and "/" not in stem and "\\" not in stem and "\x00" not in stem
        assert stem not in (".", "..") and not stem.startswith(".")


def test_evaluate_checks_out_before_its_episodes(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    folder = tmp_path / "taken"
    folder.mkdir()  # --out names a file; a folder is refused at once
    code = main(["evaluate", "keep_course", "--encounters", "2", "--out", str(folder), "--quiet"])
    assert code == 2
    err = capsys.readouterr().err
    assert "--out" in err and "is a folder" in err


def test_benchmark_checks_out_before_its_episodes(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    blocker = tmp_path / "file"
    blocker.write_text("not a folder")
    code = main(["benchmark", "--agents", "keep_course", "--out", str(blocker), "--quiet"])
    assert code == 2
    err = capsys.readouterr().err
    assert "--out" in err and "not a folder" in err
