"""Where the compiled kernels are cached: the user's cache folder, never inside the package.

Each case imports shiplab in a fresh interpreter (numba fixes a kernel's cache folder when the
kernel is defined, so the environment must be set before the import).
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

import shiplab

PROBE = r"""
import json, os
import shiplab
from numba.core import config
from shiplab.physics.contact import end_step
print(json.dumps({
    "env": os.environ.get("NUMBA_CACHE_DIR"),
    "config": config.CACHE_DIR,
    "kernel": end_step._cache._cache_path,
    "package": os.path.dirname(shiplab.__file__),
}))
"""


def _probe(env: dict[str, str]) -> dict[str, str]:
    clean = {k: v for k, v in os.environ.items() if k not in ("NUMBA_CACHE_DIR", "SHIPLAB_CACHE")}
    clean.update(env)
    out = subprocess.run(
        [sys.executable, "-c", PROBE], env=clean, capture_output=True, text=True, check=True
    )
    return dict(json.loads(out.stdout.strip().splitlines()[-1]))


def _inside(path: str, folder: str | Path) -> bool:
    return Path(path).resolve().is_relative_to(Path(folder).resolve())


def test_numba_cache_dir_is_honoured(tmp_path: Path) -> None:
    got = _probe({"NUMBA_CACHE_DIR": str(tmp_path / "mine")})
    assert got["env"] == got["config"] == str(tmp_path / "mine")
    assert _inside(got["kernel"], tmp_path / "mine")
    assert not _inside(got["kernel"], got["package"])


def test_xdg_cache_home_is_the_default_root(tmp_path: Path) -> None:
    if sys.platform != "linux":
        pytest.skip("XDG_CACHE_HOME is the Linux convention (platformdirs)")
    got = _probe({"XDG_CACHE_HOME": str(tmp_path / "xdg")})
    assert got["config"] == str(tmp_path / "xdg" / "shiplab" / "numba")
    assert got["env"] == got["config"]  # handed on to worker processes
    assert _inside(got["kernel"], tmp_path / "xdg" / "shiplab" / "numba")


def test_without_variables_the_user_cache_folder(tmp_path: Path) -> None:
    home = tmp_path / "home"
    got = _probe({"HOME": str(home), "XDG_CACHE_HOME": ""})
    if sys.platform == "linux":  # platformdirs' default: ~/.cache/<app>
        assert got["config"] == str(home / ".cache" / "shiplab" / "numba")
    assert _inside(got["kernel"], home)
    assert not _inside(got["kernel"], got["package"])


def test_shiplab_cache_moves_every_cache(tmp_path: Path) -> None:
    got = _probe({"SHIPLAB_CACHE": str(tmp_path / "all")})
    assert got["config"] == str(tmp_path / "all" / "numba")


def test_an_unwritable_root_falls_back_to_a_temporary_folder(tmp_path: Path) -> None:
    if os.geteuid() == 0:
        blocker = tmp_path / "file"  # root writes anywhere: a file where the folder should be
        blocker.write_text("not a folder")
        root = blocker / "sub"
    else:
        root = tmp_path / "ro"
        root.mkdir()
        root.chmod(0o500)
    got = _probe({"SHIPLAB_CACHE": str(root)})
    assert not _inside(got["config"], root)
    assert "shiplab-numba-" in got["config"]


def test_compiling_writes_nothing_into_the_package(tmp_path: Path) -> None:
    """A step with a fresh cache writes its index files under the cache folder only."""
    before = {p for p in Path(shiplab.__file__).parent.rglob("*.nbi")}
    code = (
        "import shiplab\n"
        "from shiplab.physics.contact import _freeze_stopped\n"
        "from shiplab.core.layout import F\n"
        "import numpy as np\n"
        "_freeze_stopped(np.zeros((int(F.COUNT), 1)))\n"
    )
    env = {k: v for k, v in os.environ.items() if k != "NUMBA_CACHE_DIR"}
    env["NUMBA_CACHE_DIR"] = str(tmp_path / "nc")
    subprocess.run([sys.executable, "-c", code], env=env, check=True, capture_output=True)
    assert list((tmp_path / "nc").rglob("*.nbi")), "the kernel was cached in the cache folder"
    assert {p for p in Path(shiplab.__file__).parent.rglob("*.nbi")} == before
