"""COLREG conduct the benchmark adds to the evaluation's: encounter types and Rule 16.

:func:`shiplab.analysis.episode_metrics` counts violations of Rules 13, 14, 15 and 17. The
benchmark also names each encounter's type at its first detection and judges Rule 16 ("take
early and substantial action to keep well clear"), with the same detection
(:func:`shiplab.analysis.metrics.encounter_conduct`): an encounter with another ship starts at the
first step whose CPA falls below the safe distance within the horizon (``horizon_lengths`` own
``L / u``), and its type is fixed then (Rule 13(d)); the sectors are those of
:mod:`shiplab.rules.colreg` (the conventions: ``shared/reference/colreg.md``).

- ``colreg_16``: a crossing from starboard (the own ship gives way, Rule 15) in which the own
  ship's first alteration of over 5 deg was to port (a turn towards the other ship, not away from
  it) or in which it came closer than the safe distance (it did not keep well clear). An
  overtaking ship that does not keep clear is Rule 13's violation and is not counted again.

Examples:
    >>> from shiplab.rules.colreg import Encounter
    >>> encounter_label([Encounter.HEAD_ON, Encounter.CROSSING_STAND_ON])
    'head_on+crossing_stand_on'
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np

from shiplab.analysis.metrics import encounter_conduct
from shiplab.core.state import ShipParams
from shiplab.rules.colreg import ENCOUNTER_NAMES, ColregSectors

__all__ = ["conduct", "encounter_label"]


def encounter_label(kinds: Sequence[int]) -> str:
    """The encounter types, in order of first detection, joined by ``+`` (``""``: none)."""
    return "+".join(ENCOUNTER_NAMES[int(k)] for k in kinds)


def conduct(
    stack: np.ndarray,
    params: ShipParams,
    index: int,
    *,
    safe_lengths: float = 2.0,
    horizon_lengths: float = 25.0,
    sectors: ColregSectors | None = None,
) -> dict[str, Any]:
    """Encounter types at first detection and Rule 16 violations of ship ``index`` in one run.

    Args:
        stack: ``(n_steps, F.COUNT, n_ships)`` stacked states of the run.
        params: the static parameters.
        index: the ship judged.
        safe_lengths: the safe distance in the longer ship's lengths (per pair).
        horizon_lengths: the detection horizon in own ``L / u`` [s].
        sectors: COLREG sector limits.

    Returns:
        ``encounter`` (the first detected encounter's type name, ``""`` for none),
        ``encounters`` (every encounter's, :func:`encounter_label`) and ``colreg_16``.
    """
    c = encounter_conduct(
        stack,
        params,
        index,
        safe_lengths=safe_lengths,
        horizon_lengths=horizon_lengths,
        sectors=sectors,
    )
    kinds = c["kinds"]
    return {
        "encounter": encounter_label(kinds[:1]),
        "encounters": encounter_label(kinds),
        "colreg_16": int(c["colreg_16"]),
    }
