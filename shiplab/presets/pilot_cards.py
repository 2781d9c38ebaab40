"""Pilot cards: a ship's manoeuvring figures as printed on the bridge (IMO A.601(15)), as data.

A pilot card gives, for deep water, the turning circle (advance, transfer, tactical diameter at a
rudder angle and engine order), the stopping figures (time and head reach from one engine order
to its astern counterpart) and the engine telegraph table (rpm, pitch and steady speed of each
order).  The cards of the thesis's appendix A live in the ``pilot_card`` section of the presets'
data files (``shiplab/presets/data/*.yaml``; metres, seconds, knots); :func:`load` reads one into
a :class:`PilotCard`.

Revolutions in the telegraph table are signed here as they are in shiplab (negative = astern
thrust): a controllable-pitch propeller's astern orders (positive shaft rpm, negative pitch) are
given negative revolutions.

Examples:
    >>> from shiplab import pilot_cards
    >>> card = pilot_cards.load("lifeboat")
    >>> card.turning.advance_m, card.stopping["FAH_to_FAS"].head_reach_m
    (85.2, 40.7)
    >>> [o.signed_rpm for o in card.telegraph][-1]
    -1050.0
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

__all__ = ["PilotCard", "StoppingFigures", "TelegraphOrder", "TurningFigures", "load", "names"]


@dataclass(frozen=True)
class TelegraphOrder:
    """One row of the engine telegraph table.

    Attributes:
        order: the order's name on the card ("Full Ahead", "80 %", ...).
        speed_kn: steady speed in deep water [kn], negative astern.
        rpm: shaft revolutions as printed [rev/min].
        power_kw: engine power [kW].
        pitch_ratio: propeller pitch ratio P/D (1 for a fixed-pitch propeller's table).
    """

    order: str
    speed_kn: float
    rpm: float
    power_kw: float
    pitch_ratio: float

    @property
    def astern(self) -> bool:
        """Whether the order drives the ship astern."""
        return self.speed_kn < 0.0

    @property
    def signed_rpm(self) -> float:
        """Revolutions with the sign of the thrust [rev/min] (negative astern)."""
        return -abs(self.rpm) if self.astern else abs(self.rpm)


@dataclass(frozen=True)
class TurningFigures:
    """The card's turning circle (from a steady approach at ``engine_pct`` of full ahead).

    Attributes:
        rudder_deg: rudder angle [deg] (to starboard).
        engine_pct: engine order [% of full ahead].
        advance_m, transfer_m, tactical_diameter_m: the figures [m].
        final_time_s, final_speed_kn: time to 360 deg [s] and speed there [kn], where known.
    """

    rudder_deg: float
    engine_pct: float
    advance_m: float
    transfer_m: float
    tactical_diameter_m: float
    final_time_s: float | None = None
    final_speed_kn: float | None = None


@dataclass(frozen=True)
class StoppingFigures:
    """One stopping row: from an ahead order to its astern counterpart.

    Attributes:
        time_s: time until the ship stops in the water [s].
        head_reach_m: distance along the original heading until then [m].
    """

    time_s: float
    head_reach_m: float


@dataclass(frozen=True)
class PilotCard:
    """A ship's pilot card (deep water).

    Attributes:
        name: the preset the card belongs to.
        source: where the card comes from.
        length_m, breadth_m, displacement_t: particulars [m, m, t].
        turning: the turning circle.
        stopping: stopping rows by name (``"FAH_to_FAS"``, ``"HAH_to_HAS"``, ``"SAH_to_SAS"``).
        telegraph: the telegraph table, ahead orders first.
        propeller_type: ``"FPP"`` or ``"CPP"``.
    """

    name: str
    source: str
    length_m: float
    breadth_m: float
    displacement_t: float
    turning: TurningFigures
    stopping: Mapping[str, StoppingFigures]
    telegraph: tuple[TelegraphOrder, ...]
    propeller_type: str = "FPP"

    @classmethod
    def from_dict(cls, name: str, raw: Mapping[str, Any]) -> PilotCard:
        """A card from the ``pilot_card`` section of a preset file."""
        tc = raw["turning_circle"]
        turning = TurningFigures(
            rudder_deg=float(tc["rudder_deg"]),
            engine_pct=float(tc.get("engine_pct", 100.0)),
            advance_m=float(tc["advance_m"]),
            transfer_m=float(tc["transfer_m"]),
            tactical_diameter_m=float(tc["tactical_diameter_m"]),
            final_time_s=None if tc.get("final_time_s") is None else float(tc["final_time_s"]),
            final_speed_kn=(
                None if tc.get("final_speed_kn") is None else float(tc["final_speed_kn"])
            ),
        )
        stopping = {
            k: StoppingFigures(float(v["time_s"]), float(v["head_reach_m"]))
            for k, v in raw.get("stopping", {}).items()
        }
        telegraph = tuple(
            TelegraphOrder(
                order=str(row["order"]),
                speed_kn=float(row["speed_kn"]),
                rpm=float(row["rpm"]),
                power_kw=float(row.get("power_kw", float("nan"))),
                pitch_ratio=float(row.get("pitch_ratio", 1.0)),
            )
            for row in raw.get("telegraph", ())
        )
        return cls(
            name=name,
            source=str(raw.get("source", "")),
            length_m=float(raw["length_overall_m"]),
            breadth_m=float(raw["breadth_m"]),
            displacement_t=float(raw["displacement_t"]),
            turning=turning,
            stopping=stopping,
            telegraph=telegraph,
            propeller_type=str(raw.get("main_engine", {}).get("propeller_type", "FPP")),
        )

    def telegraph_params(self) -> dict[str, float]:
        """The thesis model's ``model_params`` of this card's telegraph table (its thrust curve)."""
        from shiplab.physics.models.thesis import telegraph_params

        return telegraph_params([(o.signed_rpm, o.speed_kn) for o in self.telegraph])


_CARD_KEYS = ("turning_circle", "stopping", "telegraph", "length_overall_m")


def _is_card(raw: Mapping[str, Any]) -> bool:
    """Whether a preset's ``pilot_card`` section is a whole card (turning, stopping, telegraph).

    Other presets keep published figures of another kind there (e.g. a paper's turning circle).
    """
    return all(k in raw for k in _CARD_KEYS) and "transfer_m" in raw["turning_circle"]


def names() -> list[str]:
    """Presets that carry a whole pilot card, sorted."""
    from shiplab import presets

    return [n for n in presets.names() if _is_card(presets.load(n).pilot_card)]


def load(name: str) -> PilotCard:
    """The pilot card of preset ``name``.

    Raises:
        KeyError: no such preset, or it has no pilot card.
    """
    from shiplab import presets

    raw = presets.load(name).pilot_card
    if not _is_card(raw):
        raise KeyError(f"preset {name!r} has no pilot card; cards: {names()}")
    return PilotCard.from_dict(name, raw)
