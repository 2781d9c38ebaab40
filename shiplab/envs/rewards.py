"""The reward terms, by name; the reward of a step is their sum (each already weighted).

=============  =====================================================================  =========
term           raw value per step                                                     weight
=============  =====================================================================  =========
``progress``   distance sailed toward the goal / start distance to the goal           +10
``arrival``    1 when the ship reaches its destination (arrival radius)               +10
``collision``  1 when its hull touches another ship's                                 -20
``near_miss``  ``max(0, 1 - d_min / near_miss_m) * dt / 60 s`` (d_min: nearest ship)   -5
``colreg``     turning to port (``-r L / u_max``, at most 1) ``* dt / 60 s`` while a   -1
               target is head-on (Rule 14) or crossing from starboard (Rule 15) with
               risk of collision (CPA < ``colreg_cpa_m``, TCPA > 0, within
               ``colreg_range_m``); Rules 14 and 15 both require an alteration to
               starboard
``rudder``     ``|delta| / delta_max * dt / 60 s``                                    -0.05
=============  =====================================================================  =========

The weights are :class:`~shiplab.observation.config.RewardWeights`; the per-minute terms scale
with the step length so that an episode's total does not depend on it.  The COLREG rule here is a
simple sector test (head-on: relative bearing within 10 deg and course difference within 20 deg
of reciprocal; crossing: target between 10 deg and 112.5 deg on the starboard side, course
difference above 67.5 deg).

Examples:
    >>> import numpy as np
    >>> t = RewardTerms(np.array([[1.0, 0, 0, 0, 0, -0.5]]), 0)
    >>> t["progress"], t["rudder"], sum(t.values())
    (1.0, -0.5, 0.5)
"""

from __future__ import annotations

from collections.abc import Iterator, Mapping

import numpy as np

from shiplab.observation.config import REWARD_TERMS

__all__ = ["REWARD_TERMS", "RewardTerms"]

_INDEX = {name: k for k, name in enumerate(REWARD_TERMS)}


class RewardTerms(Mapping[str, float]):
    """Read-only mapping ``term name -> weighted value`` of one row of a term array.

    Lazy (values are read when asked for), so a batch of 512 environments can report every term
    in its infos without building 512 dictionaries each step.
    """

    __slots__ = ("_row", "_terms")

    def __init__(self, terms: np.ndarray, row: int) -> None:
        self._terms = terms
        self._row = row

    def __getitem__(self, name: str) -> float:
        return float(self._terms[self._row, _INDEX[name]])

    def __iter__(self) -> Iterator[str]:
        return iter(REWARD_TERMS)

    def __len__(self) -> int:
        return len(REWARD_TERMS)

    def __repr__(self) -> str:
        return repr(dict(self))
