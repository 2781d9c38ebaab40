"""Encounter analysis: CPA/TCPA, COLREG classification and per-episode metrics, vectorised.

Examples:
    >>> import numpy as np
    >>> from shiplab import analysis
    >>> d, t = analysis.cpa_tcpa(np.array([2000.0, 100.0]), np.array([-10.0, 0.0]))
    >>> round(float(d)), round(float(t))
    (100, 200)
    >>> analysis.Encounter(1).name
    'HEAD_ON'
"""

from shiplab.analysis.encounters import closest_columns, encounters, pair_arrays, pair_index
from shiplab.analysis.metrics import RULES, episode_metrics
from shiplab.rules.colreg import (
    ENCOUNTER_NAMES,
    ColregSectors,
    Encounter,
    classify,
    relative_bearing,
    wrap_pi,
)
from shiplab.rules.cpa import cpa_tcpa, pairwise_cpa, velocity_over_ground

__all__ = [
    "ENCOUNTER_NAMES",
    "RULES",
    "ColregSectors",
    "Encounter",
    "classify",
    "closest_columns",
    "cpa_tcpa",
    "encounters",
    "episode_metrics",
    "pair_arrays",
    "pair_index",
    "pairwise_cpa",
    "relative_bearing",
    "velocity_over_ground",
    "wrap_pi",
]
