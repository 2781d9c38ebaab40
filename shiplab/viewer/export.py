"""Static export: a replay as one self-contained HTML file, to share a run.

The file holds viser's client and the recorded scene messages, and plays in a browser without
Python.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from shiplab.viewer.quiet import quiet_viser
from shiplab.viewer.scene import SceneView

__all__ = ["export_html"]


def export_html(
    source: Any,
    path: str | Path,
    *,
    scenario: Any = None,
    duration_s: float = 30.0,
    max_frames: int = 300,
    dark_mode: bool = False,
    agents: Any = None,
) -> Path:
    """Write a replay of ``source`` to ``path`` as a standalone HTML file.

    Args:
        source: what :func:`shiplab.viewer.serve` takes; a scenario is simulated to its end first
            (its ``simulation.max_steps``), with its ships' agents.
        path: the ``.html`` file to write.
        scenario: as for :func:`~shiplab.viewer.serve`.
        duration_s: wall-clock length of the recorded playback [s].
        max_frames: record at most this many frames, evenly spread over the run.
        dark_mode: viser's dark colour scheme.
        agents: the allowed agents of a scenario's ``agent:`` fields (as for ``serve``).

    Returns:
        The path written.

    Examples:
        >>> import tempfile, shiplab, shiplab.viewer
        >>> sc = shiplab.ScenarioBuilder("e").ship("a", preset="lifeboat", position=(0, 0),
        ...      speed_kn=8).build()
        >>> traj = shiplab.simulate(sc, steps=20)
        >>> out = shiplab.viewer.export_html(traj, tempfile.mkdtemp() + "/run.html", max_frames=5)
        >>> "__VISER_EMBED_DATA__" in out.read_text()
        True
    """
    import viser

    from shiplab.viewer.server import free_port, resolve_source

    timeline, title = resolve_source(source, scenario, agents)
    if timeline.live:
        timeline.extend_to(timeline.max_steps)
    n = len(timeline)
    frames = np.unique(np.linspace(0, n - 1, min(max_frames, n)).round().astype(np.int64))
    with quiet_viser():
        server = viser.ViserServer(host="127.0.0.1", port=free_port(), label=title, verbose=False)
    try:
        view = SceneView(server, timeline.static, timeline)
        view.show(0)
        rec = server.get_scene_serializer()
        sleep = duration_s / max(len(frames), 1)
        for k in frames:
            with server.atomic():
                view.show(int(k))
            rec.insert_sleep(sleep)
        html = rec.as_html(dark_mode=dark_mode)
    finally:
        with quiet_viser():
            server.stop()
    out = Path(path)
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(html, encoding="utf-8")
    return out
