"""The first-run notice: a step that has to compile kernels says so on stderr, once.

Compiling the real step kernel takes 20 s to minutes, so these tests compile a one-line numba
function of their own (written to a fresh folder, so numba's disk cache starts empty there) and
check the cache test and the notice on it; the wiring into ``step`` is checked with the cache
test forced to "not cached".
"""

from __future__ import annotations

import importlib.util
import subprocess
import sys
import textwrap
from pathlib import Path
from types import ModuleType

import pytest

import shiplab
from shiplab.sim import engine
from tests.helpers import one_ship

KERNEL_SOURCE = textwrap.dedent(
    """
    from numba import njit

    @njit(cache=True)
    def add_one(x):
        return x + 1.0
    """
)


def _load(path: Path, name: str) -> ModuleType:
    spec = importlib.util.spec_from_file_location(name, path)
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_notice_only_when_compiling(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    source = tmp_path / "tiny_kernel.py"
    source.write_text(KERNEL_SOURCE)
    kernel = _load(source, "tiny_kernel_a").add_one
    assert not engine._cached(kernel)  # nothing compiled, nothing on disk (fresh folder)

    paths = set(engine._checked_paths)
    try:
        with engine.compile_notice("tiny", (kernel,)):
            assert kernel(1.0) == 2.0
        err = capsys.readouterr().err
        assert engine.COMPILE_NOTICE in err
        assert "compiling done in" in err
        assert engine._cached(kernel)  # compiled in this process now

        with engine.compile_notice("tiny", (kernel,)):  # the same path again: silent
            kernel(2.0)
        assert capsys.readouterr().err == ""
    finally:
        engine._checked_paths.clear()
        engine._checked_paths.update(paths)

    # another process finds the kernel in numba's disk cache: no notice there
    code = (
        "import sys, importlib.util; sys.path.insert(0, sys.argv[1]);"
        "from shiplab.sim import engine; import tiny_kernel as m;"
        "print(engine._cached(m.add_one))"
    )
    out = subprocess.run(
        [sys.executable, "-c", code, str(tmp_path)], capture_output=True, text=True, check=True
    )
    assert out.stdout.strip() == "True", out.stderr


def test_first_step_of_a_path_announces(
    monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    monkeypatch.setattr(engine, "_checked_paths", set())
    monkeypatch.setattr(engine, "_cached", lambda kernel: False)  # as with an empty cache
    state = one_ship("lifeboat", speed_kn=5.0)
    s1 = shiplab.step(state)
    err = capsys.readouterr().err
    assert err.count(engine.COMPILE_NOTICE) == 1 and "compiling done in" in err
    shiplab.step(s1)
    shiplab.step(one_ship("lifeboat", speed_kn=6.0))  # new params, same kind of step
    assert capsys.readouterr().err == ""
    assert engine._checked_paths == {"fused"}
