"""Several ships' trials on one figure, normalised by their length: ``compare(ships, trial)``.

Examples:
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> from shiplab.analysis.manoeuvres import compare
    >>> ax = compare(["lifeboat", "oil_tanker"], trial="turning")
    >>> ax.get_xlabel(), len(ax.get_legend().get_texts()) >= 2
    ('transfer / L [-]', True)
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any

from shiplab.analysis.manoeuvres.common import ShipLike
from shiplab.analysis.manoeuvres.stopping import crash_stop
from shiplab.analysis.manoeuvres.turning import turning_circle
from shiplab.analysis.manoeuvres.zigzag import zigzag

__all__ = ["COMPARED_TRIALS", "TrialComparison", "compare"]

COMPARED_TRIALS: dict[str, Callable[..., Any]] = {
    "turning": turning_circle,
    "zigzag": zigzag,
    "crash_stop": crash_stop,
}
"""The trials :func:`compare` draws, by name (``turning_circle`` and ``stop`` are aliases)."""

_ALIASES = {"turning_circle": "turning", "stop": "crash_stop", "zig-zag": "zigzag"}


def _named(ships: Sequence[ShipLike] | Mapping[str, ShipLike]) -> list[tuple[str, ShipLike]]:
    if isinstance(ships, Mapping):
        return [(str(k), v) for k, v in ships.items()]
    out = []
    for k, s in enumerate(ships):
        name = s if isinstance(s, str) else str(getattr(s, "preset", None) or f"ship {k + 1}")
        if isinstance(s, Mapping):
            name = str(s.get("preset", f"ship {k + 1}"))
        out.append((name, s))
    return out


def compare(
    ships: Sequence[ShipLike] | Mapping[str, ShipLike],
    trial: str = "turning",
    normalise: bool = True,
    ax: Any = None,
    **kwargs: Any,
) -> Any:
    """Draw the ``trial`` of several ships on one axes, lengths over ``L`` with ``normalise``.

    Args:
        ships: preset names or ship fields (``{"preset": ..., ...}``), or ``{label: ship}``.
        trial: ``"turning"`` (track: transfer and advance), ``"zigzag"`` (heading change over
            time, time in ``L/V`` with ``normalise``) or ``"crash_stop"`` (head reach over
            time, distances in ``L``).
        normalise: divide lengths by each ship's length (and zig-zag time by ``L/V``); the
            turning circle then shows IMO's limits (advance 4.5 L, tactical diameter 5 L).
        ax: the axes to draw on (default a new figure).
        **kwargs: keywords of the trial (``rudder_deg``, ``speed_kn``, ``side``, ...).

    Returns:
        The matplotlib axes.
    """
    key = _ALIASES.get(trial, trial)
    if key not in COMPARED_TRIALS:
        raise ValueError(f"unknown trial {trial!r}; choose one of {sorted(COMPARED_TRIALS)}")
    fn = COMPARED_TRIALS[key]
    runs = tuple((name, fn(ship, **kwargs)) for name, ship in _named(ships))
    comparison = TrialComparison(trial=key, normalise=normalise, runs=runs)
    from shiplab.core.registry import figure_of

    return figure_of(comparison)(comparison, ax)  # shiplab.plots.manoeuvres.draw_comparison


@dataclass(frozen=True)
class TrialComparison:
    """The trials :func:`compare` ran, for its figure (:mod:`shiplab.plots.manoeuvres`).

    Attributes:
        trial: ``turning``, ``zigzag`` or ``crash_stop``.
        normalise: lengths over each ship's length (and zig-zag time over L/V).
        runs: ``(label, result)`` of each ship, in order.
    """

    trial: str
    normalise: bool
    runs: tuple[tuple[str, Any], ...]
