"""The README's two set-up commands, in order, in a fresh copy of the repository.

What a new user does: command 1 (``pip install .`` and the demo), then command 2 (the test
command, here its install step: ``scripts/test.sh --install-only``, the same ``pip install -e``
from the lock file that ``scripts/test.sh`` runs before the suite).  Then the editable install
must work from any folder: the CLI, the modules the non-editable install had, the notebooks'
imports.  (A numba cache written inside ``site-packages`` by command 1 used to leave
``__pycache__``-only folders there that shadowed the editable install: ``No module named
'shiplab.core.registry'``.)

Slow (two installs, a cold compile): marked ``slow``, run by CI.
"""

from __future__ import annotations

import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
README = ROOT / "README.md"

pytestmark = pytest.mark.slow


def _setup_commands() -> list[str]:
    """The README's two ``bash`` blocks under "Set up", in order."""
    text = README.read_text(encoding="utf-8")
    section = text.split("## Set up", 1)[1].split("\n## ", 1)[0]
    blocks = re.findall(r"```bash\n(.*?)```", section, re.S)
    assert len(blocks) == 2, "README's Set up holds two bash commands (main job, tests)"
    return [b.strip() for b in blocks]


def _copy_checkout(dest: Path) -> None:
    """The files git knows of (tracked and not ignored), as a fresh clone would hold them."""
    files = subprocess.run(
        ["git", "ls-files", "-z", "--cached", "--others", "--exclude-standard"],
        cwd=ROOT,
        capture_output=True,
        check=True,
    ).stdout.split(b"\0")
    for name in files:
        if not name:
            continue
        src = ROOT / os.fsdecode(name)
        if not src.is_file():
            continue  # deleted in the working tree
        target = dest / os.fsdecode(name)
        target.parent.mkdir(parents=True, exist_ok=True)
        shutil.copy2(src, target)


def test_readme_commands_in_order_in_a_fresh_clone(tmp_path: Path) -> None:
    if shutil.which("git") is None:
        pytest.skip("needs git to list the checkout's files")
    main_job, test_command = _setup_commands()
    assert test_command == "bash scripts/test.sh"
    clone = tmp_path / "clone"
    _copy_checkout(clone)
    env = {k: v for k, v in os.environ.items() if k not in ("NUMBA_CACHE_DIR", "SHIPLAB_VENV")}
    env.pop("VIRTUAL_ENV", None)
    env["PATH"] = os.pathsep.join(
        p for p in env.get("PATH", "").split(os.pathsep) if not p.startswith(sys.prefix)
    )
    # pip's downloads from the suite's own install (PIP_CACHE_DIR): the point is the order of the
    # commands, not the network; every other cache is a new user's, empty: a cold compile
    pip_cache = subprocess.run(
        [sys.executable, "-m", "pip", "cache", "dir"], capture_output=True, text=True
    ).stdout.strip()
    if pip_cache:
        env["PIP_CACHE_DIR"] = pip_cache
    env["XDG_CACHE_HOME"] = str(tmp_path / "cache")
    env["PIP_DISABLE_PIP_VERSION_CHECK"] = "1"

    def run(cmd: str, cwd: Path = clone) -> subprocess.CompletedProcess[str]:
        out = subprocess.run(
            ["bash", "-c", cmd], cwd=cwd, env=env, capture_output=True, text=True, timeout=1500
        )
        assert out.returncode == 0, f"{cmd!r} failed:\n{out.stdout[-3000:]}\n{out.stderr[-3000:]}"
        return out

    run(main_job)  # command 1, verbatim
    assert list(clone.glob("shiplab-out/*/records.parquet")), "the demo wrote its records"
    assert list(clone.glob("shiplab-out/*/trajectory.png")), "and its plot"
    site = next((clone / ".venv" / "lib").glob("python3*/site-packages"))
    cache = tmp_path / "cache" / "shiplab" / "numba"
    assert list(cache.rglob("*.nbi")), "the demo's kernels were cached in the user cache folder"
    assert not list(site.rglob("shiplab/**/*.nbi")), "no kernel cache inside site-packages"

    run(test_command.replace("scripts/test.sh", "scripts/test.sh --install-only"))  # command 2
    assert not (site / "shiplab").exists(), "the editable install replaced the copied package"

    away = tmp_path / "elsewhere"  # not the repository root: nothing shadows the install
    away.mkdir()
    py = clone / ".venv" / "bin" / "python"
    probe = run(
        f"{py} -c 'import shiplab, shiplab.core.registry, shiplab.envs, shiplab.widgets; "
        "print(shiplab.__file__)'",
        cwd=away,
    )
    assert Path(probe.stdout.strip()).resolve() == (clone / "shiplab" / "__init__.py").resolve()
    run(f"{clone / '.venv' / 'bin' / 'shiplab'} demo --quiet --out {away / 'out'}", cwd=away)
    assert list(away.glob("out/*/records.parquet"))
