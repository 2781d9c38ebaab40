"""``shiplab run`` budgets memory from a measured cost per ship-step (issue 32: it budgeted 400 B
where a run takes about 2 kB, so runs five times too big passed its check)."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

from shiplab.commands.cli import BYTES_PER_SHIP_STEP

PROBE = r"""
import contextlib, io, pathlib, sys, tempfile
from shiplab.commands.cli import run_scenario_file
steps = int(sys.argv[2])
with tempfile.TemporaryDirectory() as d, contextlib.redirect_stdout(io.StringIO()):
    run_scenario_file(pathlib.Path(sys.argv[1]), None, steps, pathlib.Path(d), plot=False,
                      progress=False)
# the peak of this process's own memory: /proc's VmHWM (ru_maxrss would keep the forking
# parent's peak across exec, and a large pytest worker would hide the run)
hwm = [line for line in open("/proc/self/status") if line.startswith("VmHWM:")][0]
print(int(hwm.split()[1]) * 1024)
"""


def _peak(path: Path, steps: int) -> int:
    out = subprocess.run(
        [sys.executable, "-c", PROBE, str(path), str(steps)],
        capture_output=True, text=True, check=True, timeout=600,
    )  # fmt: skip
    return int(out.stdout.strip().splitlines()[-1])


def test_the_budget_covers_what_a_run_takes(tmp_path: Path) -> None:
    n = 10
    ships = "\n".join(
        f"      - {{id: s{k}, preset: lifeboat, position: [0, {300 * k}], speed_kn: 5}}"
        for k in range(n)
    )
    path = tmp_path / "ten.yaml"
    path.write_text(f"scenarios:\n  ten:\n    ships:\n{ships}\nsimulation: {{max_steps: 100000}}\n")
    _peak(path, 5)  # fills the compile cache: a cold compile's peak would hide the records'
    small, large = 1_000, 11_000
    per = (_peak(path, large) - _peak(path, small)) / (n * (large - small))
    assert 300 < per <= BYTES_PER_SHIP_STEP, per  # the peak's growth per ship-step [bytes]
