"""The fused compiled step: one call per step for every ship of every built-in model.

Built-in models have a ``kind`` id and a per-ship kernel ``advance_ship(d, tb, i, dt)``; this is
where their branches meet.  Models registered from outside use ``kind = -1`` and are advanced
from Python between ``begin_step`` and ``end_step`` (see :func:`shiplab.sim.engine.step`).

numba's on-disk cache (``cache=True``) keys each function on its own file only: after editing a
kernel in another module (``bridge.py``, ``contact.py``, ``integrate.py``, ``models/*.py``), touch
this file or delete ``__pycache__`` so the fused kernel is recompiled.
"""

from __future__ import annotations

import numpy as np
from numba import njit, prange

from shiplab.core.layout import C, F, ShipStatus
from shiplab.physics.bridge import begin_step
from shiplab.physics.contact import end_step
from shiplab.physics.models import mmg, nomoto, thesis, track
from shiplab.physics.shallow import ground

__all__ = ["advance_compiled", "advance_compiled_parallel", "first_non_finite", "step_kernel"]


@njit(cache=True, inline="always")
def _advance_ship(
    d: np.ndarray,
    tb: np.ndarray,
    et: np.ndarray,
    g: np.ndarray,
    trk: np.ndarray,
    t: float,
    dt: float,
    i: int,
) -> None:
    """Advance sailing ship ``i`` by its model's branch (the one dispatch of both loops)."""
    kind = tb[C.MODEL_KIND, i]
    if kind == track.KIND:  # a prescribed track: no dynamics, no environment
        track.advance_ship(d, tb, trk, i, t, dt)
    elif tb[C.ENV, i] > 0.0:
        if kind == thesis.KIND:
            thesis.advance_ship_env(d, tb, et, g, t, i, dt)
        elif kind == mmg.KIND:
            mmg.advance_ship_env(d, tb, et, g, t, i, dt)
        elif kind == nomoto.KIND:
            nomoto.advance_ship_env(d, tb, et, g, t, i, dt)
    elif kind == thesis.KIND:
        thesis.advance_ship(d, tb, i, dt)
    elif kind == mmg.KIND:
        mmg.advance_ship(d, tb, i, dt)
    elif kind == nomoto.KIND:
        nomoto.advance_ship(d, tb, i, dt)


@njit(cache=True)
def advance_compiled(
    d: np.ndarray,
    tb: np.ndarray,
    et: np.ndarray,
    g: np.ndarray,
    trk: np.ndarray,
    t: float,
    dt: float,
) -> None:
    """Advance every sailing ship of a built-in model (in place on the fresh array ``d``).

    ``et`` and ``g`` are ``ShipParams.env`` and ``env_grid`` (read only for ships with
    ``C.ENV`` set: current, wind, waves; :mod:`shiplab.physics.environment`); ``t`` [s] is the
    time at the step's start (for gusts, and tracks); ``trk`` is ``ShipParams.track`` (the
    fixes of ``track`` ships, :mod:`shiplab.physics.models.track`).
    """
    for i in range(d.shape[1]):
        if d[F.STATUS, i] == ShipStatus.SAILING:
            _advance_ship(d, tb, et, g, trk, t, dt, i)


@njit(cache=True, parallel=True)
def advance_compiled_parallel(
    d: np.ndarray,
    tb: np.ndarray,
    et: np.ndarray,
    g: np.ndarray,
    trk: np.ndarray,
    t: float,
    dt: float,
) -> None:
    """:func:`advance_compiled` with the ships spread over the CPU cores (for large fleets).

    Every ship's update reads and writes only its own column, so the result is bit-identical to
    the serial kernel whatever the number of threads.
    """
    for i in prange(d.shape[1]):
        if d[F.STATUS, i] == ShipStatus.SAILING:
            _advance_ship(d, tb, et, g, trk, t, dt, i)


@njit(cache=True)
def step_kernel(
    data: np.ndarray,
    controls: np.ndarray,
    tb: np.ndarray,
    route: np.ndarray,
    et: np.ndarray,
    g: np.ndarray,
    trk: np.ndarray,
    t: float,
    dt: float,
) -> tuple[np.ndarray, int]:
    """The new state array one step of ``dt`` seconds after ``data`` (inputs are not written).

    ``et``, ``g``: the environment, ``trk``: the tracks (:func:`advance_compiled`); ``t``: the
    time of ``data`` [s].

    Returns:
        The new array and :func:`first_non_finite` of it (checked here, in the same call, so
        that the check costs no second dispatch).
    """
    d = data.copy()
    begin_step(d, controls, tb, route)
    advance_compiled(d, tb, et, g, trk, t, dt)
    ground(d, tb, data)  # keels on the bottom (shallow water only)
    end_step(d, tb, route, data)
    return d, first_non_finite(d)


N_CHECKED = int(F.R) + 1
"""Rows ``F.X..F.R`` (position, heading, velocities) are checked for non-finite values."""


@njit(cache=True, nogil=True)
def first_non_finite(d: np.ndarray) -> int:  # pragma: no cover - compiled
    """Index of the first ship whose rows ``F.X..F.R`` hold a NaN or infinity, else -1."""
    for j in range(d.shape[1]):
        for i in range(N_CHECKED):
            v = d[i, j]
            if v - v != 0.0:  # NaN or +-inf (x - x is 0 for every finite x)
                return j
    return -1
