r"""The ``ais_replay`` agent: a ship that sails its recorded AIS track.

The track is a table (``weights:`` file, CSV) of ``ship, t, x, y``: the ship id, the time from
the scenario's start [s] and the position [m] (x north, y east) of each recorded fix, as
:func:`shiplab.ais.to_scenario` writes it.  Between fixes the track is interpolated linearly in
time (within one track segment; fixes of a ship further apart than ``gap_s`` are not bridged).

:func:`shiplab.ais.to_scenario` uses it with ``replay="agent"``: for ships that should react
(made into agents of another kind later, or compared with their record).  Its default replays
ships exactly instead, as ``model: track`` ships (:mod:`shiplab.physics.models.track`: the fixes
interpolated inside the compiled step, no agent loop in Python).

Each step the agent steers for the track's point ``lookahead_s`` ahead: the heading set-point is
the bearing to that point and the speed set-point the speed that reaches it in ``lookahead_s``
(pure pursuit in time), so the ship's own dynamics and autopilot close the distance to its
recorded position.  A ship whose point lies behind its beam within three lengths (it
overshot, the track stops, or it leaves a berth astern) backs towards it, stern first, rather
than circling round it.  Before its
first fix and after its last a ship holds the first/last
position's point (it waits, or stops there).  A ship without a track gets no order.

Examples:
    >>> import tempfile, os
    >>> from shiplab import agents
    >>> path = os.path.join(tempfile.mkdtemp(), "track.csv")
    >>> _ = open(path, "w").write("ship,t,x,y\na,0,0,0\na,100,500,0\n")
    >>> agent = agents.make_agent("ais_replay", weights=path)
    >>> [round(float(v), 1) for v in agent.position("a", 50.0)]
    [250.0, 0.0]
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from shiplab.agents.protocol import Action, AgentObservation, StateAgent
from shiplab.core.layout import C, F

__all__ = ["AisReplay", "load_tracks"]

Track = tuple[np.ndarray, np.ndarray, np.ndarray]


def load_tracks(path: str | Path) -> dict[str, Track]:
    """The tracks of a track file: ship id -> ``(t [s], x [m], y [m])``, sorted by time.

    Raises:
        ValueError: a file without the columns ``ship, t, x, y``, naming the file.
    """
    import pandas as pd

    df = pd.read_csv(path, dtype={"ship": str})
    missing = [c for c in ("ship", "t", "x", "y") if c not in df.columns]
    if missing:
        raise ValueError(f"{path}: not an AIS track file, missing column(s) {', '.join(missing)}")
    out: dict[str, Track] = {}
    for ship, g in df.sort_values(["ship", "t"], kind="stable").groupby("ship", sort=False):
        out[str(ship)] = (
            g["t"].to_numpy(np.float64),
            g["x"].to_numpy(np.float64),
            g["y"].to_numpy(np.float64),
        )
    return out


@dataclass(frozen=True, kw_only=True, eq=False)
class AisReplay(StateAgent[Any]):
    """Sails each ship along its recorded track (see the module).

    Attributes:
        tracks: ship id -> ``(t [s], x [m], y [m])`` of its fixes; read from the ``weights:``
            file by :meth:`load`.
        lookahead_s: how far ahead on the track the ship steers for [s].
        gap_s: fixes further apart than this are not joined [s] (the ship holds its last one).
    """

    name: str = "ais_replay"
    observes: str = "state"
    tracks: dict[str, Track] = field(default_factory=dict)
    lookahead_s: float = 15.0
    gap_s: float = 600.0

    def load(self, path: str | Path) -> AisReplay:
        """This agent with the tracks of the file ``path`` (``ship, t, x, y``)."""
        return AisReplay(tracks=load_tracks(path), lookahead_s=self.lookahead_s, gap_s=self.gap_s)

    def __str__(self) -> str:
        return self.name

    def position(self, ship: str, t: float) -> tuple[float, float]:
        """The recorded position ``(x, y)`` [m] of ``ship`` at time ``t`` [s], interpolated.

        Raises:
            KeyError: a ship without a track.
        """
        ts, xs, ys = self.tracks[ship]
        k = int(np.searchsorted(ts, t, side="right"))
        if k == 0:
            return float(xs[0]), float(ys[0])
        if k == len(ts):
            return float(xs[-1]), float(ys[-1])
        t0, t1 = ts[k - 1], ts[k]
        if t1 - t0 > self.gap_s:
            return float(xs[k - 1]), float(ys[k - 1])
        w = (t - t0) / (t1 - t0)
        return float(xs[k - 1] + w * (xs[k] - xs[k - 1])), float(
            ys[k - 1] + w * (ys[k] - ys[k - 1])
        )

    def decide(self, observation: AgentObservation, memory: Any) -> tuple[Action | None, Any]:
        """Heading and speed set-points toward the track's point ``lookahead_s`` ahead."""
        s, i = observation.state, observation.index
        ship = s.params.ids[i]
        if ship not in self.tracks:
            return None, memory
        tx, ty = self.position(ship, float(s.t) + self.lookahead_s)
        dx, dy = tx - float(s.data[F.X, i]), ty - float(s.data[F.Y, i])
        dist = math.hypot(dx, dy)
        bearing = math.atan2(dy, dx)
        ahead = math.cos(bearing - float(s.data[F.PSI, i])) > 0.0
        if dist < 1.0:
            return Action(speed=0.0), memory
        if not ahead and dist < 3.0 * float(s.params.table[C.LENGTH, i]) + 50.0:
            # overshot, at a stop, or leaving a berth astern: back towards the point, stern first,
            # instead of circling round it
            back = (bearing + math.pi) % (2 * math.pi)
            return Action(heading=back, speed=-dist / self.lookahead_s), memory
        return Action(heading=bearing % (2 * math.pi), speed=dist / self.lookahead_s), memory
