"""COLREG encounter classification from relative bearings (Rules 13, 14 and 15).

Angles (degrees at the edge, radians inside): ``beta`` is the relative bearing of the target ship
(TS) from the own ship (OS), clockwise from the OS bow; ``alpha`` the relative bearing of the OS
seen from the TS bow.  Both are wrapped to (-180, 180] for the tests below.

The rules fix only the 112.5 deg limit (22.5 deg abaft the beam, Rules 13(b) and 21); the head-on
cone and the aspect limit of overtaking are conventions (``/work/shared/reference/colreg.md``).
:class:`ColregSectors` holds them; the default is the DNV ship-traffic-generator's
(``theta13Criteria = 67.5``, ``theta14Criteria = 5``, ``theta15Criteria = 5``;
dnv-opensource/ship-traffic-generator ``encounter.py:determine_colreg``), tested in this order:

==========================  ============================================================
head-on (Rule 14)           ``|beta| <= head_on`` and ``|alpha| <= head_on``
overtaking (13, give way)   ``|alpha| > abaft_beam`` and ``|beta| <= overtaking_aspect``
overtaken (13, stand on)    ``|beta| > abaft_beam`` and ``|alpha| <= overtaking_aspect``
crossing give-way (15)      ``0 < beta < abaft_beam`` and ``-abaft_beam < alpha <= crossing``
crossing stand-on (15, 17)  ``0 < alpha < abaft_beam`` and ``-abaft_beam < beta <= crossing``
none                        anything else (the ships are not in a rule situation)
==========================  ============================================================

``abaft_beam`` = 112.5 deg, ``head_on`` = 5 deg, ``overtaking_aspect`` = 67.5 deg, ``crossing`` =
5 deg by default.  ``ColregSectors.teaching()`` is the common teaching value of a 6 deg head-on
cone.  Risk of collision (CPA, TCPA) is a separate test, see :mod:`shiplab.rules.cpa`.

Examples:
    >>> import numpy as np
    >>> classify(np.radians([0.0, 45.0, -45.0, 180.0]), np.radians([0.0, -45.0, 45.0, 0.0]))
    array([1, 2, 3, 5], dtype=int8)
"""

from __future__ import annotations

from dataclasses import dataclass
from enum import IntEnum

import numpy as np
from numpy.typing import ArrayLike

from shiplab.core.angles import wrap_pi  # re-exported: the COLREG geometry's wrap

__all__ = [
    "ENCOUNTER_NAMES",
    "ColregSectors",
    "Encounter",
    "classify",
    "relative_bearing",
    "wrap_pi",
]


class Encounter(IntEnum):
    """Encounter type of a pair, from the own ship's side (its duty in brackets)."""

    NONE = 0
    HEAD_ON = 1  # Rule 14: both alter to starboard
    CROSSING_GIVE_WAY = 2  # Rule 15: the target is on our starboard side; we keep out of the way
    CROSSING_STAND_ON = 3  # Rules 15, 17: the target is on our port side; we stand on
    OVERTAKING = 4  # Rule 13: we overtake; we keep out of the way
    OVERTAKEN = 5  # Rules 13, 17: we are overtaken; we stand on


#: Lower-case names of :class:`Encounter`, indexed by code (``""`` is used for "no other ship").
ENCOUNTER_NAMES: tuple[str, ...] = tuple(e.name.lower() for e in Encounter)

#: Encounter types in which the own ship must keep out of the way.
GIVE_WAY: frozenset[Encounter] = frozenset(
    {Encounter.HEAD_ON, Encounter.CROSSING_GIVE_WAY, Encounter.OVERTAKING}
)
#: Encounter types in which the own ship stands on (Rule 17).
STAND_ON: frozenset[Encounter] = frozenset({Encounter.CROSSING_STAND_ON, Encounter.OVERTAKEN})


@dataclass(frozen=True, kw_only=True)
class ColregSectors:
    """Sector limits of the classification [deg].

    They are conventions; only ``abaft_beam_deg`` is in the rules.

    Attributes:
        head_on_deg: half-width of the head-on cone on both relative bearings.
        abaft_beam_deg: the sternlight limit, 90 + 22.5 deg (Rules 13(b), 21).
        overtaking_aspect_deg: largest relative bearing of the overtaken ship seen from the
            overtaking one (DNV ``theta13Criteria``).
        crossing_deg: how far to port of the target's bow the own ship may lie and still be the
            give-way ship of a crossing (DNV ``theta15Criteria``).
    """

    head_on_deg: float = 5.0
    abaft_beam_deg: float = 112.5
    overtaking_aspect_deg: float = 67.5
    crossing_deg: float = 5.0

    @classmethod
    def dnv(cls) -> ColregSectors:
        """The DNV ship-traffic-generator's limits (the default)."""
        return cls()

    @classmethod
    def teaching(cls) -> ColregSectors:
        """A 6 deg head-on cone, the usual teaching value (no primary source)."""
        return cls(head_on_deg=6.0, crossing_deg=6.0)


def relative_bearing(rel_pos: ArrayLike, psi: ArrayLike) -> np.ndarray:
    """Bearing [rad] of ``rel_pos`` ``(..., 2)`` (north, east) from a bow heading ``psi`` [rad].

    Measured clockwise, in [-pi, pi).
    """
    p = np.asarray(rel_pos, dtype=np.float64)
    return wrap_pi(np.arctan2(p[..., 1], p[..., 0]) - np.asarray(psi, dtype=np.float64))


def classify(beta: ArrayLike, alpha: ArrayLike, sectors: ColregSectors | None = None) -> np.ndarray:
    """Encounter codes (:class:`Encounter`) of pairs, vectorised.

    Args:
        beta: ``(...)`` relative bearing of the target from the own bow [rad].
        alpha: ``(...)`` relative bearing of the own ship from the target's bow [rad].
        sectors: the sector limits (default :class:`ColregSectors` ()).

    Returns:
        ``(...)`` int8 encounter codes.
    """
    s = sectors or ColregSectors()
    b = np.degrees(wrap_pi(beta))
    a = np.degrees(wrap_pi(alpha))
    b = np.where(b == -180.0, 180.0, b)
    a = np.where(a == -180.0, 180.0, a)
    ab = s.abaft_beam_deg
    head_on = (np.abs(b) <= s.head_on_deg) & (np.abs(a) <= s.head_on_deg)
    overtaking = (np.abs(a) > ab) & (np.abs(b) <= s.overtaking_aspect_deg)
    overtaken = (np.abs(b) > ab) & (np.abs(a) <= s.overtaking_aspect_deg)
    give_way = (b > 0) & (b < ab) & (a > -ab) & (a <= s.crossing_deg)
    stand_on = (a > 0) & (a < ab) & (b > -ab) & (b <= s.crossing_deg)
    out = np.select(
        [head_on, overtaking, overtaken, give_way, stand_on],
        [
            Encounter.HEAD_ON,
            Encounter.OVERTAKING,
            Encounter.OVERTAKEN,
            Encounter.CROSSING_GIVE_WAY,
            Encounter.CROSSING_STAND_ON,
        ],
        Encounter.NONE,
    )
    return out.astype(np.int8)
