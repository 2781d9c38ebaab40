"""The encounter table of a run: COLREG type, distance, CPA and TCPA of every ship pair, per step.

One row per step per ordered pair ``(ship, target)`` of the same scenario.  The records table
(:mod:`shiplab.analysis.records`) carries the same quantities for each ship and its closest ship
(:func:`closest_columns`).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
import pandas as pd

from shiplab.core.layout import F
from shiplab.core.state import ShipParams
from shiplab.rules.colreg import ENCOUNTER_NAMES, ColregSectors, classify, relative_bearing
from shiplab.rules.cpa import cpa_tcpa, velocity_over_ground

if TYPE_CHECKING:
    from shiplab.run.trajectory import Trajectory

__all__ = ["closest_columns", "encounters", "pair_arrays", "pair_index"]


def pair_index(params: ShipParams) -> tuple[np.ndarray, np.ndarray]:
    """``(n_pairs,)`` own and target indices of every ordered pair of ships of one scenario."""
    scen = params.scenario
    i, j = np.nonzero((scen[:, None] == scen[None, :]) & ~np.eye(params.n_ships, dtype=bool))
    return i.astype(np.int64), j.astype(np.int64)


def pair_arrays(
    stack: np.ndarray,
    own: np.ndarray,
    target: np.ndarray,
    sectors: ColregSectors | None = None,
) -> dict[str, np.ndarray]:
    """Geometry of pairs at every step.

    Args:
        stack: ``(n_steps, F.COUNT, n_ships)`` stacked states.
        own: ``(n_pairs,)`` or ``(n_steps, n_pairs)`` own-ship indices.
        target: ``(n_pairs,)`` or ``(n_steps, n_pairs)`` target-ship indices.
        sectors: COLREG sector limits.

    Returns:
        ``(n_steps, n_pairs)`` arrays: ``distance`` [m], ``beta`` (target from own bow) and
        ``alpha`` (own from target bow) [rad], ``dcpa`` [m], ``tcpa`` [s], ``encounter`` (int8
        :class:`~shiplab.rules.colreg.Encounter` codes).
    """
    t_len = stack.shape[0]
    own = np.broadcast_to(own, (t_len, np.shape(own)[-1]))
    target = np.broadcast_to(target, own.shape)
    rows = np.arange(t_len)[:, None]

    def take(field: int, idx: np.ndarray) -> np.ndarray:
        return np.asarray(stack[rows, field, idx])

    p_o = np.stack([take(F.X, own), take(F.Y, own)], axis=-1)
    p_t = np.stack([take(F.X, target), take(F.Y, target)], axis=-1)
    psi_o, psi_t = take(F.PSI, own), take(F.PSI, target)
    v_o = velocity_over_ground(psi_o, take(F.U, own), take(F.V, own))
    v_t = velocity_over_ground(psi_t, take(F.U, target), take(F.V, target))
    rel = p_t - p_o
    dcpa, tcpa = cpa_tcpa(rel, v_t - v_o)
    beta = relative_bearing(rel, psi_o)
    alpha = relative_bearing(-rel, psi_t)
    return {
        "distance": np.hypot(rel[..., 0], rel[..., 1]),
        "beta": beta,
        "alpha": alpha,
        "dcpa": dcpa,
        "tcpa": tcpa,
        "encounter": classify(beta, alpha, sectors),
    }


def closest_columns(
    stack: np.ndarray, closest: np.ndarray, sectors: ColregSectors | None = None
) -> dict[str, np.ndarray]:
    """Record columns for each ship and its closest ship, flattened step-major like the records.

    Args:
        stack: ``(n_steps, F.COUNT, n_ships)`` stacked states.
        closest: ``(n_steps, n_ships)`` index of the closest ship of the same scenario (-1: none).
        sectors: COLREG sector limits.

    Returns:
        ``encounter_closest`` (type name, ``""`` when alone), ``cpa_closest_m`` [m] and
        ``tcpa_closest_s`` [s] (NaN when alone), each ``(n_steps * n_ships,)``.
    """
    t_len, _, n = stack.shape
    own = np.broadcast_to(np.arange(n), (t_len, n))
    has = closest >= 0
    g = pair_arrays(stack, own, np.where(has, closest, own), sectors)
    names = np.array(ENCOUNTER_NAMES, dtype=object)[g["encounter"]]
    return {
        "encounter_closest": np.where(has, names, "").ravel(),
        "cpa_closest_m": np.where(has, g["dcpa"], np.nan).ravel(),
        "tcpa_closest_s": np.where(has, g["tcpa"], np.nan).ravel(),
    }


def encounters(
    trajectory: Trajectory, sectors: ColregSectors | None = None, every: int = 1
) -> pd.DataFrame:
    """The COLREG/CPA table of a run: one row per step per ordered pair of one scenario.

    Args:
        trajectory: the run.
        sectors: COLREG sector limits (default :class:`~shiplab.rules.colreg.ColregSectors`).
        every: keep every ``every``-th step.

    Returns:
        Columns ``step``, ``t`` [s], ``scenario``, ``ship``, ``target``, ``distance_m``,
        ``bearing_deg`` (target from own bow, (-180, 180]), ``aspect_deg`` (own from target's
        bow), ``encounter`` (type name), ``cpa_m``, ``tcpa_s`` (signed; negative: past).

    Examples:
        >>> import shiplab
        >>> from shiplab.analysis import encounters
        >>> sc = shiplab.load_scenario("scenarios/head_on.yaml")
        >>> table = encounters(shiplab.simulate(sc, steps=10))
        >>> table.loc[0, ["ship", "target", "encounter"]].tolist()
        ['own', 'target', 'head_on']
    """
    p = trajectory.params
    own, target = pair_index(p)
    k = np.arange(0, len(trajectory), max(1, int(every)))
    stack = trajectory.stack[k]
    g = pair_arrays(stack, own, target, sectors)
    n_pairs = own.size
    ids = np.array(p.ids, dtype=object)
    steps = np.array([trajectory.states[int(i)].step_index for i in k])
    scen = np.array(p.scenario_names, dtype=object)[p.scenario[own]]
    return pd.DataFrame(
        {
            "step": np.repeat(steps, n_pairs),
            "t": np.repeat(trajectory.times[k], n_pairs),
            "scenario": np.tile(scen, k.size).astype(str),
            "ship": np.tile(ids[own], k.size).astype(str),
            "target": np.tile(ids[target], k.size).astype(str),
            "distance_m": g["distance"].ravel(),
            "bearing_deg": np.degrees(g["beta"]).ravel(),
            "aspect_deg": np.degrees(g["alpha"]).ravel(),
            "encounter": np.array(ENCOUNTER_NAMES, dtype=object)[g["encounter"]].ravel(),
            "cpa_m": g["dcpa"].ravel(),
            "tcpa_s": g["tcpa"].ravel(),
        }
    )
