"""The batch's static world: each scenario's land, land range, seed and sensors.

One of three things a simulator may call its environment, each named apart: the sea around
each ship (current, wind, waves: :mod:`shiplab.physics.sea`), this static world of a batch, and
the reinforcement-learning environments (:mod:`shiplab.envs`).

``make_state`` builds one :class:`BatchWorld` and puts it in ``ShipParams.world``; ``step``
reads from it the land each ship can hit (the collision distance is the static table's row
``C.COLLISION_DISTANCE``), and the sensors (:mod:`shiplab.sensors`) and records read their
settings from it.  Like the state it is built once and never changes.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np

from shiplab.core.layout import C
from shiplab.physics.models import track
from shiplab.world import land_kernels
from shiplab.world.world import PARALLEL_MIN_HULLS, World

if TYPE_CHECKING:
    from shiplab.sensors.params import SensorParams

__all__ = ["BatchWorld", "world_of"]


@dataclass(frozen=True, eq=False)
class BatchWorld:
    """Static surroundings of every scenario of a batch.

    Attributes:
        worlds: the :class:`World` (land) of each scenario, or None for open water.
        scenario: ``(n_ships,)`` scenario index of each ship.
        land_range: ``(n_scenarios,)`` range of the recorded distance to land [m].
        seeds: ``(n_scenarios,)`` seed of each scenario's random streams.
        sensors: the sensor settings of each ship (:class:`~shiplab.sensors.params.SensorParams`);
            empty: every ship has the default sensors.
        dt: step length [s] (for sensor report intervals).
    """

    worlds: tuple[World | None, ...]
    scenario: np.ndarray
    land_range: np.ndarray
    seeds: tuple[int, ...]
    sensors: tuple[SensorParams, ...] = ()
    groups: tuple[tuple[World, np.ndarray], ...] = field(init=False, repr=False)
    active: bool = field(init=False)
    _no_range: tuple[np.ndarray, ...] = field(init=False, repr=False)

    def __post_init__(self) -> None:
        scen = np.asarray(self.scenario, dtype=np.int64)
        set_ = object.__setattr__
        set_(self, "scenario", scen)
        set_(self, "land_range", np.asarray(self.land_range, dtype=np.float64))
        groups: dict[int, tuple[World, list[int]]] = {}
        for k, w in enumerate(self.worlds):
            if w is None or w.empty:
                continue
            idx = np.nonzero(scen == k)[0].tolist()
            if id(w) in groups:
                groups[id(w)][1].extend(idx)
            else:
                groups[id(w)] = (w, idx)
        set_(
            self,
            "groups",
            tuple((w, np.array(sorted(idx), dtype=np.int64)) for w, idx in groups.values()),
        )
        # the step asks for collisions only: no distance range (-1) for any ship
        set_(self, "_no_range", tuple(np.full(idx.size, -1.0) for _, idx in self.groups))
        set_(self, "active", bool(self.groups))
        for a in (self.scenario, self.land_range):
            a.setflags(write=False)

    @classmethod
    def single(cls, world: World | None, n_ships: int) -> BatchWorld:
        """One scenario of ``n_ships`` ships in ``world`` with the default settings."""
        return cls(
            worlds=(world,),
            scenario=np.zeros(n_ships, dtype=np.int64),
            land_range=np.full(1, 2000.0),
            seeds=(0,),
        )

    @property
    def world(self) -> World | None:
        """The world shared by every scenario (the usual case of one scenario), else None."""
        first = self.worlds[0] if self.worlds else None
        return first if all(w is first for w in self.worlds) else None

    def world_of(self, scenario: int) -> World | None:
        """The world of scenario index ``scenario``."""
        return self.worlds[scenario]

    def apply(self, d: np.ndarray, table: np.ndarray, prev: np.ndarray) -> None:
        """Land collisions, in place on the step's fresh array ``d``.

        ``prev`` is the state array before the step (for the area each hull swept on its way).
        Ship-ship collisions, on touch or within the collision distance, are the step kernel's
        (``end_step``).  Ships of model ``track`` are where their record puts them: they do not
        hit land (a coastline is coarser than a pier).
        """
        for (w, index), no_range in zip(self.groups, self._no_range, strict=True):
            moving = table[C.MODEL_KIND, index] != track.KIND  # recorded tracks cross no land
            if not moving.all():
                index, no_range = index[moving], no_range[moving]
            kernel = (
                land_kernels.land_check_parallel
                if index.size >= PARALLEL_MIN_HULLS
                else land_kernels.land_check
            )
            kernel(d, prev, table, index, table[C.COLLISION_DISTANCE], no_range, w.kernel_land)

    def __reduce__(self) -> tuple[Any, ...]:
        # rebuilt through the constructor, so a pickled or deep-copied environment's arrays are
        # read-only again (pickle drops the flag)
        return (
            BatchWorld,
            (self.worlds, self.scenario, self.land_range, self.seeds, self.sensors),
        )

    def __repr__(self) -> str:
        return f"BatchWorld(worlds={list(self.worlds)}, ships={self.scenario.size})"


def world_of(params: Any, scenario: int = 0) -> World | None:
    """The :class:`World` of scenario ``scenario`` of ``ShipParams`` ``params`` (None: open water).

    Accepts a ``params.world`` that is an :class:`BatchWorld`, a bare :class:`World` or None.
    """
    env = params.world
    if isinstance(env, BatchWorld):
        return env.world_of(scenario)
    if isinstance(env, World):
        return env
    return None
