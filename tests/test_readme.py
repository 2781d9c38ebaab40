"""The README's quick tour runs as written (so the README stays true)."""

from __future__ import annotations

import re
from pathlib import Path

README = Path(__file__).resolve().parents[1] / "README.md"


def test_quick_tour_runs(tmp_path, monkeypatch):
    text = README.read_text(encoding="utf-8")
    block = re.search(r"## Quick tour\s+```python\n(.*?)```", text, re.S)
    assert block is not None, "README has a Quick tour python block"
    monkeypatch.chdir(tmp_path)
    namespace: dict[str, object] = {}
    exec(compile(block.group(1), "README.md", "exec"), namespace)
    traj = namespace["traj"]
    assert (tmp_path / "records.parquet").is_file()
    assert len(traj) > 100  # type: ignore[arg-type]
    assert namespace["state"].t == 2.0  # type: ignore[attr-defined]
