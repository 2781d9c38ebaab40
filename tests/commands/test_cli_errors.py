"""The command line never shows a traceback (issue 17, finding 5).

Each bad run goes through a real ``python -m shiplab.commands.cli`` subprocess and must exit 2
with one ``shiplab: error:`` line naming the file or the option.
"""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
HEAD_ON = ROOT / "scenarios" / "head_on.yaml"
RUN_TIMEOUT_S = 120.0  # each bad run must end well before this (a refused 10^9 steps included)


def _cli(*argv: str | Path, cwd: Path = ROOT) -> subprocess.CompletedProcess[str]:
    env = {**os.environ, "SHIPLAB_QUICK": "1", "MPLBACKEND": "Agg"}
    env.pop("SHIPLAB_TRACEBACK", None)
    return subprocess.run(
        [sys.executable, "-m", "shiplab.commands.cli", *map(str, argv)],
        capture_output=True,
        text=True,
        timeout=RUN_TIMEOUT_S,
        cwd=cwd,
        env=env,
    )


def _fails_cleanly(res: subprocess.CompletedProcess[str], *named: str) -> str:
    assert res.returncode == 2, (res.returncode, res.stderr[-2000:])
    assert "Traceback" not in res.stderr, res.stderr[-2000:]
    assert res.stderr.startswith("shiplab: error:") or "\nshiplab: error:" in res.stderr
    for name in named:
        assert name in res.stderr, (name, res.stderr)
    return res.stderr


def _ship_file(folder: Path, extra: str) -> Path:
    path = folder / "extreme.yaml"
    path.write_text(
        "scenarios:\n  extreme:\n    ships:\n"
        "      - {id: own, preset: oil_tanker, position: [0, 0], heading_deg: 0, speed_kn: 10,\n"
        f"         destination: [5000, 0], autopilot: true, {extra}}}\n"
        "simulation: {dt_s: 1.0, max_steps: 50}\n"
    )
    return path


def _run(scenario: Path, out: Path, *more: str) -> subprocess.CompletedProcess[str]:
    return _cli("run", scenario, "--out", out, "--quiet", "--no-plot", "--steps", "20", *more)


def test_out_an_existing_file(tmp_path):
    out = tmp_path / "taken"
    out.write_text("not a folder")
    _fails_cleanly(_run(HEAD_ON, out), "--out", str(out))
    assert out.read_text() == "not a folder"


def test_out_a_read_only_folder(tmp_path):
    ro = tmp_path / "read_only"
    ro.mkdir()
    ro.chmod(0o555)
    try:
        if os.access(ro, os.W_OK):  # root writes anyway: /sys refuses even root
            ro = Path("/sys")
        _fails_cleanly(_run(HEAD_ON, ro / "out"), "--out", str(ro))
    finally:
        (tmp_path / "read_only").chmod(0o755)


def test_out_under_a_file(tmp_path):
    blocker = tmp_path / "file"
    blocker.write_text("x")
    _fails_cleanly(_run(HEAD_ON, blocker / "out"), "--out", str(blocker))


def test_an_unreadable_scenario(tmp_path):
    path = tmp_path / "secret.yaml"
    path.write_text(HEAD_ON.read_text())
    path.chmod(0)
    try:
        if os.access(path, os.R_OK):  # root reads anyway: a file whose read fails
            path = Path("/proc/self/mem")
        _fails_cleanly(_run(path, tmp_path / "out"), str(path))
    finally:
        (tmp_path / "secret.yaml").chmod(0o644)


def test_a_scenario_that_is_not_utf8(tmp_path):
    path = tmp_path / "binary.yaml"
    path.write_bytes(b"scenarios:\n  \xff\xfe: {}\n")
    _fails_cleanly(_run(path, tmp_path / "out"), "binary.yaml")


@pytest.mark.parametrize(
    "extra",
    ["mass_t: 1.0e+308", "length_m: 1.0e-300", "rpm_max: 1.0e+308"],
    ids=["huge_mass", "tiny_length", "huge_rpm"],
)
def test_extreme_values(tmp_path, extra):
    path = _ship_file(tmp_path, extra)
    _fails_cleanly(_run(path, tmp_path / "out"), "extreme.yaml")


def test_deep_nesting(tmp_path):
    path = tmp_path / "deep.yaml"
    path.write_text("scenarios: " + "[" * 20_000 + "]" * 20_000 + "\n")
    _fails_cleanly(_run(path, tmp_path / "out"), "deep.yaml")


def test_a_decompression_bomb_map_image(tmp_path):
    from PIL import Image

    side = 14_000  # 196 Mpx: over twice PIL's limit (DecompressionBombError)
    Image.new("1", (side, side)).save(tmp_path / "bomb.png")
    path = tmp_path / "bomb.yaml"
    path.write_text(
        "map: {image: bomb.png, scale: 1.0}\n"
        "scenarios:\n  bomb:\n    ships:\n"
        "      - {id: own, preset: oil_tanker, position: [10, 10], heading_deg: 0, speed_kn: 10}\n"
    )
    _fails_cleanly(_run(path, tmp_path / "out"), "bomb")


def test_a_billion_steps_is_refused_at_once(tmp_path):
    res = _cli("run", HEAD_ON, "--out", tmp_path / "out", "--quiet", "--steps", "1000000000")
    err = _fails_cleanly(res, "--steps 1000000000", "GiB")
    assert "memory" in err
    assert not (tmp_path / "out").exists()


def test_a_file_with_a_billion_max_steps_is_refused(tmp_path):
    path = tmp_path / "long.yaml"
    path.write_text(HEAD_ON.read_text().replace("max_steps: 1200", "max_steps: 1000000000"))
    res = _cli("run", path, "--out", tmp_path / "out", "--quiet")
    _fails_cleanly(res, "long.yaml", "max_steps", "GiB")


def test_manoeuvre_out_an_existing_file(tmp_path):
    out = tmp_path / "taken"
    out.write_text("x")
    res = _cli("manoeuvre", "turning", "--ship", "lifeboat", "--out", out)
    _fails_cleanly(res, "--out", str(out))


def test_train_out_an_existing_file(tmp_path):
    out = tmp_path / "taken"
    out.write_text("x")
    res = _cli("train", HEAD_ON, "--steps", "64", "--n-envs", "1", "--quiet", "--out", out)
    _fails_cleanly(res, "--out", str(out))


def test_view_export_into_a_file(tmp_path):
    blocker = tmp_path / "file"
    blocker.write_text("x")
    res = _cli("view", HEAD_ON, "--export", blocker / "run.html")
    _fails_cleanly(res, "--export", str(blocker))


@pytest.mark.parametrize(
    "error",
    [
        ZeroDivisionError("float division by zero"),
        OverflowError("math range error"),
        RecursionError("maximum recursion depth exceeded"),
        KeyError("x"),
    ],
    ids=["zero_division", "overflow", "recursion", "unexpected"],
)
def test_a_failing_run_is_one_located_line(tmp_path, capsys, monkeypatch, error):
    """Whatever the run raises past the loader's checks, the command names the file, exit 2."""
    from shiplab.commands.cli import main

    def boom(*args: object, **kwargs: object) -> None:
        raise error

    monkeypatch.setattr("shiplab.run.simulate", boom)
    code = main(["run", str(HEAD_ON), "--out", str(tmp_path), "--quiet", "--steps", "5"])
    err = capsys.readouterr().err
    assert code == 2
    assert err.startswith("shiplab: error:") and str(HEAD_ON) in err and type(error).__name__ in err
