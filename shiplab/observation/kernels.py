"""Compiled task kernels of the environments: actions -> orders, state -> observation and reward.

Pure functions over the packed state (``SimState.data``, ``ShipParams.table``): they write only
the output arrays they are given.  One call handles every learning ship of a batch, so a single
environment and a batch of 512 run the same code, column by column (which is why the vector
environment equals N single environments step for step).

Layouts are documented in :mod:`shiplab.observation.vector` and :mod:`shiplab.envs.rewards`.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from shiplab.core.angles import wrap_2pi, wrap_pi
from shiplab.core.controls import telegraph_revolutions
from shiplab.core.layout import C, F, K, ShipStatus

# rows of EnvConfig.packed()
CFG_N_TARGETS = 0
CFG_AIS_RANGE = 1
CFG_GOAL_RANGE = 2
CFG_TCPA_SCALE = 3
CFG_NEAR_MISS = 4
CFG_COLREG_RANGE = 5
CFG_COLREG_CPA = 6
CFG_LIDAR = 7

N_OWN = 7  # own-ship features
N_GOAL = 3  # goal features
N_TARGET = 10  # features per AIS target slot

# reward-term columns (REWARD_TERMS order)
T_PROGRESS = 0
T_ARRIVAL = 1
T_COLLISION = 2
T_NEAR_MISS = 3
T_COLREG = 4
T_RUDDER = 5
N_TERMS = 6

HEAD_ON_BEARING = math.radians(10.0)  # |relative bearing| of a head-on target
HEAD_ON_COURSE = math.radians(20.0)  # |course difference - 180 deg| of a head-on target
STERN_SECTOR = math.radians(112.5)  # 22.5 deg abaft the beam (Rule 13)


@njit(cache=True, inline="always")
def _clip1(a: float) -> float:
    return min(max(a, -1.0), 1.0)


@njit(cache=True, inline="always")
def _velocity(d: np.ndarray, i: int) -> tuple[float, float]:
    """Velocity over ground of ship ``i`` (north, east) [m/s]."""
    c = math.cos(d[F.PSI, i])
    s = math.sin(d[F.PSI, i])
    return d[F.U, i] * c - d[F.V, i] * s, d[F.U, i] * s + d[F.V, i] * c


@njit(cache=True, inline="always")
def _cpa(px: float, py: float, wx: float, wy: float) -> tuple[float, float]:
    """Distance [m] and time [s] of the closest point of approach of a target.

    The target is at relative position ``(px, py)`` and moves with relative velocity
    ``(wx, wy)``; the time is 0 when the closest point is past.
    """
    w2 = wx * wx + wy * wy
    t = 0.0
    if w2 > 1e-12:
        t = max(-(px * wx + py * wy) / w2, 0.0)
    return math.hypot(px + wx * t, py + wy * t), t


@njit(cache=True, inline="always")
def _visible(d: np.ndarray, tb: np.ndarray, i: int, j: int) -> bool:
    """Whether ship ``j`` is a target of ship ``i``: same scenario, another ship, not arrived."""
    return (
        j != i and tb[C.SCENARIO, j] == tb[C.SCENARIO, i] and d[F.STATUS, j] != ShipStatus.ARRIVED
    )


@njit(cache=True)
def observe_into(
    d: np.ndarray,
    tb: np.ndarray,
    i: int,
    lo: int,
    hi: int,
    gx: float,
    gy: float,
    cfg: np.ndarray,
    out: np.ndarray,
) -> None:
    """Write ship ``i``'s observation (goal ``(gx, gy)`` [m]) into the float32 row ``out``.

    Its possible targets are the columns ``lo:hi`` (its scenario's block).
    """
    c = math.cos(d[F.PSI, i])
    s = math.sin(d[F.PSI, i])
    u_max = tb[C.U_MAX, i]
    out[0] = c
    out[1] = s
    out[2] = _clip1(d[F.U, i] / u_max)
    out[3] = _clip1(d[F.V, i] / u_max)
    out[4] = _clip1(d[F.R, i] * tb[C.LENGTH, i] / u_max)
    out[5] = _clip1(d[F.DELTA, i] / tb[C.RUDDER_MAX, i])
    out[6] = _clip1(d[F.N, i] / tb[C.N_MAX, i])
    dx = gx - d[F.X, i]
    dy = gy - d[F.Y, i]
    if math.isnan(dx) or math.isnan(dy):
        out[7] = 0.0
        out[8] = 0.0
        out[9] = 1.0
    else:
        b = wrap_pi(math.atan2(dy, dx) - d[F.PSI, i])
        out[7] = min(math.hypot(dx, dy) / cfg[CFG_GOAL_RANGE], 1.0)
        out[8] = math.sin(b)
        out[9] = math.cos(b)
    n_t = int(cfg[CFG_N_TARGETS])
    rng = cfg[CFG_AIS_RANGE]
    base = N_OWN + N_GOAL
    for k in range(n_t * N_TARGET):
        out[base + k] = 0.0
    if n_t > 0:
        # the n_t nearest targets within range, by insertion into a small sorted list
        best_d = np.full(n_t, np.inf)
        best_j = np.full(n_t, -1, dtype=np.int64)
        for j in range(lo, hi):
            if not _visible(d, tb, i, j):
                continue
            dist = math.hypot(d[F.X, j] - d[F.X, i], d[F.Y, j] - d[F.Y, i])
            if dist > rng or dist >= best_d[n_t - 1]:
                continue
            k = n_t - 1
            while k > 0 and best_d[k - 1] > dist:
                best_d[k] = best_d[k - 1]
                best_j[k] = best_j[k - 1]
                k -= 1
            best_d[k] = dist
            best_j[k] = j
        vox, voy = _velocity(d, i)
        scale_v = 2.0 * u_max
        for k in range(n_t):
            j = best_j[k]
            if j < 0:
                break
            o = base + k * N_TARGET
            px = d[F.X, j] - d[F.X, i]
            py = d[F.Y, j] - d[F.Y, i]
            vtx, vty = _velocity(d, j)
            wx = vtx - vox
            wy = vty - voy
            cpa, tcpa = _cpa(px, py, wx, wy)
            dc = d[F.PSI, j] - d[F.PSI, i]
            out[o] = 1.0
            out[o + 1] = _clip1((px * c + py * s) / rng)
            out[o + 2] = _clip1((-px * s + py * c) / rng)
            out[o + 3] = min(best_d[k] / rng, 1.0)
            out[o + 4] = _clip1((wx * c + wy * s) / scale_v)
            out[o + 5] = _clip1((-wx * s + wy * c) / scale_v)
            out[o + 6] = math.sin(dc)
            out[o + 7] = math.cos(dc)
            out[o + 8] = min(cpa / rng, 1.0)
            out[o + 9] = min(tcpa / cfg[CFG_TCPA_SCALE], 1.0)
    lb = int(cfg[CFG_LIDAR])
    o = base + n_t * N_TARGET
    for k in range(lb):
        out[o + k] = 1.0  # free range until a lidar sensor fills the beams


@njit(cache=True)
def observe_rows(
    d: np.ndarray,
    tb: np.ndarray,
    lcol: np.ndarray,
    span: np.ndarray,
    goal: np.ndarray,
    cfg: np.ndarray,
    out: np.ndarray,
) -> None:
    """Observations of the ships ``lcol`` (goals ``(n, 2)``) into ``out`` ``(n, obs_size)``.

    ``span`` ``(n, 2)`` gives the column range ``[lo, hi)`` of each ship's scenario.
    """
    for k in range(lcol.shape[0]):
        observe_into(d, tb, lcol[k], span[k, 0], span[k, 1], goal[k, 0], goal[k, 1], cfg, out[k])


@njit(cache=True, inline="always")
def _gives_way(
    d: np.ndarray, tb: np.ndarray, i: int, j: int, cfg: np.ndarray, vox: float, voy: float
) -> bool:
    """Whether ship ``i`` must alter to starboard for ship ``j``.

    That is a head-on situation (Rule 14) or a crossing with ``j`` on ``i``'s starboard side
    (Rule 15), with risk of collision.
    """
    px = d[F.X, j] - d[F.X, i]
    py = d[F.Y, j] - d[F.Y, i]
    if math.hypot(px, py) > cfg[CFG_COLREG_RANGE]:
        return False
    vtx, vty = _velocity(d, j)
    cpa, tcpa = _cpa(px, py, vtx - vox, vty - voy)
    if tcpa <= 0.0 or cpa >= cfg[CFG_COLREG_CPA]:
        return False
    beta = wrap_pi(math.atan2(py, px) - d[F.PSI, i])  # relative bearing of j, + to starboard
    course = wrap_pi(d[F.PSI, j] - d[F.PSI, i])
    if abs(beta) <= HEAD_ON_BEARING and abs(wrap_pi(course - math.pi)) <= HEAD_ON_COURSE:
        return True
    # crossing from starboard: j forward of 22.5 deg abaft i's starboard beam, on a crossing course
    return HEAD_ON_BEARING < beta < STERN_SECTOR and abs(course) > math.radians(67.5)


@njit(cache=True)
def reward_rows(
    d: np.ndarray,
    tb: np.ndarray,
    lcol: np.ndarray,
    span: np.ndarray,
    goal: np.ndarray,
    d0: np.ndarray,
    prev_d: np.ndarray,
    cfg: np.ndarray,
    weights: np.ndarray,
    dt: float,
    terms: np.ndarray,
    reward: np.ndarray,
    flags: np.ndarray,
) -> None:
    """Weighted reward terms ``(n, N_TERMS)``, rewards ``(n,)`` and end flags of the ships ``lcol``.

    The end flags ``(n,)`` are 1 arrived, 2 collided, 0 sailing; the other ships are those in the
    column ranges ``span``.  Updates ``prev_d`` (distance to goal [m]).
    """
    per_min = dt / 60.0
    for k in range(lcol.shape[0]):
        i = lcol[k]
        dist = math.hypot(goal[k, 0] - d[F.X, i], goal[k, 1] - d[F.Y, i])
        if math.isnan(dist):
            dist = prev_d[k]
        t_prog = (prev_d[k] - dist) / d0[k]
        prev_d[k] = dist
        status = d[F.STATUS, i]
        t_arr = 1.0 if status == ShipStatus.ARRIVED else 0.0
        t_col = 1.0 if status == ShipStatus.COLLIDED else 0.0
        near = math.inf
        colreg = 0.0
        vox, voy = _velocity(d, i)
        yaw = d[F.R, i] * tb[C.LENGTH, i] / tb[C.U_MAX, i]
        for j in range(span[k, 0], span[k, 1]):
            if not _visible(d, tb, i, j):
                continue
            near = min(near, math.hypot(d[F.X, j] - d[F.X, i], d[F.Y, j] - d[F.Y, i]))
            if yaw < 0.0 and colreg == 0.0 and _gives_way(d, tb, i, j, cfg, vox, voy):
                colreg = min(-yaw, 1.0)
        t_near = max(0.0, 1.0 - near / cfg[CFG_NEAR_MISS]) * per_min
        t_colreg = colreg * per_min
        t_rud = abs(d[F.DELTA, i]) / tb[C.RUDDER_MAX, i] * per_min
        terms[k, T_PROGRESS] = weights[T_PROGRESS] * t_prog
        terms[k, T_ARRIVAL] = weights[T_ARRIVAL] * t_arr
        terms[k, T_COLLISION] = weights[T_COLLISION] * t_col
        terms[k, T_NEAR_MISS] = weights[T_NEAR_MISS] * t_near
        terms[k, T_COLREG] = weights[T_COLREG] * t_colreg
        terms[k, T_RUDDER] = weights[T_RUDDER] * t_rud
        total = 0.0
        for m in range(N_TERMS):
            total += terms[k, m]
        reward[k] = total
        flags[k] = (
            1 if status == ShipStatus.ARRIVED else (2 if status == ShipStatus.COLLIDED else 0)
        )


@njit(cache=True)
def task_rows(
    d: np.ndarray,
    tb: np.ndarray,
    lcol: np.ndarray,
    span: np.ndarray,
    goal: np.ndarray,
    d0: np.ndarray,
    prev_d: np.ndarray,
    cfg: np.ndarray,
    weights: np.ndarray,
    dt: float,
    obs: np.ndarray,
    terms: np.ndarray,
    reward: np.ndarray,
    flags: np.ndarray,
) -> None:
    """:func:`observe_rows` and :func:`reward_rows` in one call (one dispatch per env step)."""
    observe_rows(d, tb, lcol, span, goal, cfg, obs)
    reward_rows(d, tb, lcol, span, goal, d0, prev_d, cfg, weights, dt, terms, reward, flags)


@njit(cache=True)
def decode_discrete(
    actions: np.ndarray,
    d: np.ndarray,
    tb: np.ndarray,
    lcol: np.ndarray,
    dh: np.ndarray,
    ds: np.ndarray,
    out: np.ndarray,
) -> None:
    """Orders of discrete actions into the packed controls ``out`` ``(K.COUNT, n_ships)``.

    Action ``a`` is heading change ``dh[a // len(ds)]`` [rad] (a heading set-point relative to the
    current heading) and speed change ``ds[a % len(ds)]`` [m/s] (a speed set-point relative to the
    current surge speed, within the ship's limits; 0 keeps the engine order as it stands).
    """
    n_s = ds.shape[0]
    for k in range(lcol.shape[0]):
        i = lcol[k]
        a = int(actions[k])
        h = dh[a // n_s]
        sp = ds[a % n_s]
        out[K.HEADING, i] = wrap_2pi(d[F.PSI, i] + h)
        if sp != 0.0:
            out[K.SPEED, i] = min(max(d[F.U, i] + sp, tb[C.U_MIN, i]), tb[C.U_MAX, i])


@njit(cache=True)
def decode_continuous(
    actions: np.ndarray, tb: np.ndarray, lcol: np.ndarray, out: np.ndarray
) -> None:
    """Orders of continuous actions ``(n, 2)`` in [-1, 1] into the packed controls ``out``.

    The rudder order is ``a0 * rudder_max`` [rad] and the engine telegraph ``a1`` (fraction of
    full ahead revolutions when positive, of full astern when negative).
    """
    for k in range(lcol.shape[0]):
        i = lcol[k]
        a0 = _clip1(float(actions[k, 0]))
        a1 = _clip1(float(actions[k, 1]))
        out[K.RUDDER, i] = a0 * tb[C.RUDDER_MAX, i]
        out[K.N, i] = telegraph_revolutions(a1, tb[C.N_MAX, i], tb[C.N_MIN, i])


__all__ = [
    "N_GOAL",
    "N_OWN",
    "N_TARGET",
    "N_TERMS",
    "decode_continuous",
    "decode_discrete",
    "observe_into",
    "observe_rows",
    "reward_rows",
    "task_rows",
]
