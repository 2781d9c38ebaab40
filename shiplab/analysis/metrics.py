"""Per-episode metrics of one ship of a run: success, safety, efficiency and COLREG conduct.

All quantities come from the stacked states ``(n_steps, F.COUNT, n_ships)`` and count only while
the ship sails (an arrived ship is frozen at its destination and others may sail over it).

COLREG conduct is judged per encounter (a target whose CPA falls below the risk distance within
the horizon; its type is fixed at that first moment, Rule 13(d)):

- ``colreg_13``: overtaking, and the ship came closer than the safe distance (did not keep out of
  the way);
- ``colreg_14``: head-on, and the ship's first alteration (over 5 deg) was to port, or the ships
  passed starboard to starboard;
- ``colreg_15``: crossing give-way, and the ship crossed ahead of the other;
- ``colreg_17``: stand-on, and the ship altered to port for a ship on her port side
  (Rule 17(c)), or collided with it (17(b)).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from shiplab.core.angles import wrap_pi
from shiplab.core.layout import C, F
from shiplab.core.state import ShipParams, ShipStatus
from shiplab.rules.colreg import ColregSectors, Encounter, classify, relative_bearing
from shiplab.rules.cpa import cpa_tcpa, velocity_over_ground

__all__ = ["RULES", "episode_metrics"]

#: The rules whose violations are counted.
RULES: tuple[str, ...] = ("colreg_13", "colreg_14", "colreg_15", "colreg_17")

_ALTER_DEG = 5.0  # a heading change larger than this is an alteration


def _route_length(params: ShipParams, i: int, start: np.ndarray) -> float:
    n = int(params.table[C.N_ROUTE, i])
    if n == 0:
        return math.nan
    pts = np.vstack([start[None, :], params.route[i, :n]])
    legs = np.hypot(*np.diff(pts, axis=0).T)
    return float(legs.sum() - params.table[C.ARRIVAL_RADIUS, i])


def episode_metrics(
    stack: np.ndarray,
    times: np.ndarray,
    params: ShipParams,
    index: int,
    *,
    safe_distance_m: float | None = None,
    safe_lengths: float = 2.0,
    horizon_lengths: float = 25.0,
    imminent_lengths: float = 5.0,
    sectors: ColregSectors | None = None,
) -> dict[str, Any]:
    """The metrics of ship ``index`` in one run.

    Args:
        stack: ``(n_steps, F.COUNT, n_ships)`` stacked states of the run.
        times: ``(n_steps,)`` their times [s].
        params: the static parameters.
        index: the ship judged.
        safe_distance_m: the safe passing distance [m]; None: ``safe_lengths`` times the longer
            ship's length (per pair).
        safe_lengths: see above.
        horizon_lengths: an encounter starts when the CPA falls below the safe distance within
            ``horizon_lengths * L / u`` [s].
        imminent_lengths: ``min_cpa_m`` counts the CPAs expected within this many ``L / u`` [s]
            (and the present distance), so a collision course far off does not count.
        sectors: COLREG sector limits.

    Returns:
        ``success``, ``collision``, ``grounding`` (bool), ``min_distance_m``, ``min_cpa_m`` [m],
        ``time_to_goal_s`` [s], ``path_length_m``, ``extra_distance_m`` [m],
        ``rudder_travel_deg``, ``mean_abs_rudder_deg`` [deg], the violation counts of
        :data:`RULES` and ``colreg_violations`` (their sum), ``n_encounters``.
    """
    i = index
    st = stack[:, F.STATUS, i]
    end = _episode_end(st)
    seg = stack[:end]
    arrived = bool(np.any(st[:end] == ShipStatus.ARRIVED))
    collided = bool(np.any(st[:end] == ShipStatus.COLLIDED))
    scen = params.scenario
    others = np.nonzero((scen == scen[i]) & (np.arange(params.n_ships) != i))[0]
    out: dict[str, Any] = {
        "success": arrived and not collided,
        "collision": False,
        "grounding": False,
        "min_distance_m": math.nan,
        "min_cpa_m": math.nan,
        **_efficiency(seg, times, params, i, arrived),
        **{r: 0 for r in RULES},
        "colreg_violations": 0,
        "n_encounters": 0,
    }
    if collided:
        out |= _what_was_hit(stack, st, others)
    if others.size == 0:
        return out
    g = _Geometry.of(seg, i, others)
    length = params.table[C.LENGTH]
    u = max(float(np.abs(seg[0, F.U, i])), 0.1)
    soon = (g.tcpa >= 0.0) & (g.tcpa <= imminent_lengths * length[i] / u)
    out["min_distance_m"] = float(g.dist.min())
    out["min_cpa_m"] = float(np.where(soon, g.dcpa, g.dist).min())
    safe = (
        np.full(others.size, float(safe_distance_m))
        if safe_distance_m is not None
        else safe_lengths * np.maximum(length[i], length[others])
    )
    horizon = horizon_lengths * length[i] / u
    out |= _colreg_conduct(g, seg, i, others, length, safe, horizon, out["collision"], sectors)
    out["colreg_violations"] = int(sum(out[r] for r in RULES))
    return out


def _episode_end(status: np.ndarray) -> int:
    """Steps of the ship's episode: while it sails, and the step that arrived or collided."""
    sailing = status == ShipStatus.SAILING
    last = int(np.nonzero(sailing)[0][-1]) + 1 if sailing.any() else 0
    return min(last + 1, status.shape[0])


def _efficiency(
    seg: np.ndarray, times: np.ndarray, params: ShipParams, i: int, arrived: bool
) -> dict[str, float]:
    """Time to the goal, path length, extra distance over the route, rudder use."""
    end = seg.shape[0]
    xy = seg[:, F.X : F.Y + 1, i]
    path = float(np.hypot(*np.diff(xy, axis=0).T).sum()) if end > 1 else 0.0
    return {
        "time_to_goal_s": float(times[end - 1] - times[0]) if arrived else math.nan,
        "path_length_m": path,
        "extra_distance_m": path - _route_length(params, i, xy[0]) if arrived else math.nan,
        "rudder_travel_deg": float(np.degrees(np.abs(np.diff(seg[:, F.DELTA, i])).sum())),
        "mean_abs_rudder_deg": float(np.degrees(np.abs(seg[:, F.DELTA, i]).mean())),
    }


def _what_was_hit(stack: np.ndarray, status: np.ndarray, others: np.ndarray) -> dict[str, bool]:
    """``collision`` when another ship was wrecked at the same step, else ``grounding``."""
    k = int(np.argmax(status == ShipStatus.COLLIDED))
    hit = others[(stack[k, F.STATUS, others] == ShipStatus.COLLIDED)]
    hit = hit[stack[k - 1, F.STATUS, hit] != ShipStatus.COLLIDED] if k > 0 else hit
    return {"collision": hit.size > 0, "grounding": hit.size == 0}


@dataclass(frozen=True, eq=False)
class _Geometry:
    """The ship against the others of its scenario over its episode.

    The episode has ``T`` steps and there are ``n_t`` others.

    Attributes:
        rel: ``(T, n_t, 2)`` the others' positions relative to the ship [m] (north, east).
        dist: ``(T, n_t)`` distances [m].
        dcpa: ``(T, n_t)`` distances at the closest point of approach [m].
        tcpa: ``(T, n_t)`` times to it [s] (an arrived or wrecked other counts as still).
    """

    rel: np.ndarray
    dist: np.ndarray
    dcpa: np.ndarray
    tcpa: np.ndarray

    @classmethod
    def of(cls, seg: np.ndarray, i: int, others: np.ndarray) -> _Geometry:
        p_o = seg[:, F.X : F.Y + 1, i][:, None, :]
        p_t = np.moveaxis(seg[:, F.X : F.Y + 1][:, :, others], 1, 2)  # (T, n_t, 2)
        v_o = velocity_over_ground(seg[:, F.PSI, i], seg[:, F.U, i], seg[:, F.V, i])[:, None, :]
        v_t = velocity_over_ground(
            seg[:, F.PSI][:, others], seg[:, F.U][:, others], seg[:, F.V][:, others]
        )
        v_t = v_t * (seg[:, F.STATUS][:, others] == ShipStatus.SAILING)[..., None]
        rel = p_t - p_o
        dist = np.hypot(rel[..., 0], rel[..., 1])  # (T, n_t)
        dcpa, tcpa = cpa_tcpa(rel, v_t - v_o)
        return cls(rel, dist, dcpa, tcpa)


def _colreg_conduct(
    g: _Geometry,
    seg: np.ndarray,
    i: int,
    others: np.ndarray,
    length: np.ndarray,
    safe: np.ndarray,
    horizon: float,
    collided: bool,
    sectors: ColregSectors | None,
) -> dict[str, int]:
    """Violations of each rule of :data:`RULES` and ``n_encounters``, encounter by encounter."""
    out = {**{r: 0 for r in RULES}, "n_encounters": 0}
    rel, dist, dcpa, tcpa = g.rel, g.dist, g.dcpa, g.tcpa
    beta = relative_bearing(rel, seg[:, F.PSI, i][:, None])
    alpha = relative_bearing(-rel, seg[:, F.PSI][:, others])
    kinds = classify(beta, alpha, sectors)
    psi = np.unwrap(seg[:, F.PSI, i])
    for k in range(others.size):
        risk = (dcpa[:, k] < safe[k]) & (tcpa[:, k] > 0.0) & (tcpa[:, k] < horizon)
        if not risk.any():
            continue
        k0 = int(np.argmax(risk))
        kind = Encounter(int(kinds[k0, k]))
        out["n_encounters"] += 1
        k_cpa = k0 + int(np.argmin(dist[k0:, k]))
        window = slice(k0, k_cpa + 1)
        change = np.degrees(psi[window] - psi[k0])
        big = np.nonzero(np.abs(change) > _ALTER_DEG)[0]
        first_port = big.size > 0 and change[big[0]] < 0.0
        if kind == Encounter.HEAD_ON:
            stbd_pass = beta[k_cpa, k] > 0.0
            out["colreg_14"] += int(first_port or stbd_pass)
        elif kind == Encounter.OVERTAKING:
            out["colreg_13"] += int(dist[window, k].min() < safe[k])
        elif kind == Encounter.CROSSING_GIVE_WAY:
            psi_t = seg[window, F.PSI, others[k]]
            out["colreg_15"] += int(_crossed_ahead(-rel[window, k], psi_t))
        elif kind in (Encounter.CROSSING_STAND_ON, Encounter.OVERTAKEN):
            on_port = wrap_pi(beta[k0, k]) < 0.0
            touch = 0.5 * (length[i] + length[others[k]])
            struck = collided and bool(np.any(dist[window, k] < touch))
            out["colreg_17"] += int((first_port and on_port) or struck)
    return out


def _crossed_ahead(r_ot: np.ndarray, psi_t: np.ndarray) -> bool:
    """Whether the ship crossed the other's heading line ahead of it.

    The ship is at ``r_ot`` ``(W, 2)`` from the other, whose heading is ``psi_t``.
    """
    h = np.stack([np.cos(psi_t), np.sin(psi_t)], -1)
    along = np.sum(r_ot * h, axis=-1)
    cross = r_ot[:, 0] * -h[:, 1] + r_ot[:, 1] * h[:, 0]
    flipped = np.sign(cross) != np.sign(cross[0])
    return bool(np.any(flipped & (along > 0.0)))
