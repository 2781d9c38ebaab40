"""Orders given to ships for one step.

Each field is one value per ship (or a scalar for all ships); NaN, or leaving the field out, means
"no new order": the ship keeps its standing order.  SI inside: radians, rev/s, m/s; the
``from_*`` constructors take degrees, rpm and knots.

Examples:
    >>> import numpy as np
    >>> c = Controls.from_degrees(rudder_deg=[10.0, np.nan])
    >>> c.pack(2).shape
    (5, 2)
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from numba import njit, types
from numba.extending import overload
from numpy.typing import ArrayLike

from shiplab.core.layout import K
from shiplab.core.units import KNOT

__all__ = ["Controls", "merge_orders", "telegraph_revolutions"]


def _telegraph(engine: float, n_max: float, n_min: float) -> float:
    """The one formula of :func:`telegraph_revolutions`, on floats."""
    if math.isnan(engine):  # no order (tested first: a NaN comparison would flag 'invalid')
        return engine
    return engine * n_max if engine >= 0.0 else -engine * n_min


_telegraph_compiled = njit(cache=True)(_telegraph)
_CACHED: Any = {"cache": True}  # numba's jit options (its typed dict has no "cache" key)


def telegraph_revolutions(engine: ArrayLike, n_max: ArrayLike, n_min: ArrayLike) -> Any:
    """Revolutions [rev/s] of an engine telegraph order in [-1, 1].

    The order is the fraction ``engine`` of full ahead ``n_max`` when positive, of full astern
    ``n_min`` (negative) when negative; NaN (no order) stays NaN.  Floats or arrays in Python
    (broadcast), floats in compiled code (a numba overload of the same formula): nothing is
    compiled when shiplab is imported.

    Examples:
        >>> float(telegraph_revolutions(0.5, 2.0, -1.0))
        1.0
        >>> float(telegraph_revolutions(-1.0, 2.0, -1.0))
        -1.0
        >>> telegraph_revolutions(np.array([1.0, np.nan, -0.5]), 2.0, -4.0).tolist()
        [2.0, nan, -2.0]
    """
    e, hi, lo = (np.asarray(a, dtype=np.float64) for a in (engine, n_max, n_min))
    if e.ndim == hi.ndim == lo.ndim == 0:
        return np.float64(_telegraph(float(e), float(hi), float(lo)))
    ahead = np.greater_equal(
        e, 0.0, where=~np.isnan(e), out=np.zeros(np.broadcast(e, hi, lo).shape, bool)
    )
    out = np.where(ahead, e * hi, -e * lo)
    return np.where(np.isnan(e), e, out)


@overload(telegraph_revolutions, jit_options=_CACHED)
def _telegraph_overload(engine: Any, n_max: Any, n_min: Any) -> Any:
    scalar = (types.Float, types.Integer)
    if all(isinstance(a, scalar) for a in (engine, n_max, n_min)):

        def one(engine: Any, n_max: Any, n_min: Any) -> Any:
            return _telegraph_compiled(float(engine), float(n_max), float(n_min))

        return one
    return None


def _vec(value: ArrayLike | None, n: int, name: str) -> np.ndarray:
    if value is None:
        return np.full(n, np.nan)
    arr = np.asarray(value, dtype=np.float64)
    if arr.ndim == 0:
        return np.full(n, float(arr))
    if arr.shape != (n,):
        raise ValueError(f"Controls.{name} has shape {arr.shape}; expected a scalar or ({n},)")
    return arr


@dataclass(frozen=True, eq=False, kw_only=True)
class Controls:
    """Orders for every ship of a state.

    Attributes:
        rudder: ``(n_ships,)`` rudder order [rad], positive to starboard; cancels a heading
            set-point and switches the autopilot off.
        engine: ``(n_ships,)`` engine telegraph in [-1, 1]: fraction of the maximum revolutions
            ahead (positive) or astern (negative).
        rpm: ``(n_ships,)`` revolutions order [rev/min] (used where ``engine`` is NaN).
        heading: ``(n_ships,)`` heading set-point [rad] for the heading controller; switches the
            autopilot off.
        speed: ``(n_ships,)`` speed set-point [m/s] for the speed controller.
        autopilot: ``(n_ships,)`` 1 to switch the autopilot on, 0 to switch it off.
    """

    rudder: ArrayLike | None = None
    engine: ArrayLike | None = None
    rpm: ArrayLike | None = None
    heading: ArrayLike | None = None
    speed: ArrayLike | None = None
    autopilot: ArrayLike | None = None

    @classmethod
    def from_degrees(
        cls,
        *,
        rudder_deg: ArrayLike | None = None,
        engine: ArrayLike | None = None,
        rpm: ArrayLike | None = None,
        heading_deg: ArrayLike | None = None,
        speed_kn: ArrayLike | None = None,
        autopilot: ArrayLike | None = None,
    ) -> Controls:
        """Orders in the units of a ship's bridge: degrees, telegraph or rpm, knots."""
        rad = None if rudder_deg is None else np.radians(np.asarray(rudder_deg, dtype=float))
        hdg = None if heading_deg is None else np.radians(np.asarray(heading_deg, dtype=float))
        spd = None if speed_kn is None else np.asarray(speed_kn, dtype=float) * KNOT
        return cls(rudder=rad, engine=engine, rpm=rpm, heading=hdg, speed=spd, autopilot=autopilot)

    def pack(
        self, n_ships: int, n_max: np.ndarray | None = None, n_min: np.ndarray | None = None
    ) -> np.ndarray:
        """``(K.COUNT, n_ships)`` float64 rows for the step kernel (NaN = no order).

        ``engine`` is turned into revolutions with the ships' limits ``n_max``/``n_min`` [rev/s].
        """
        out = np.empty((K.COUNT, n_ships))
        out[K.RUDDER] = _vec(self.rudder, n_ships, "rudder")
        n = _vec(self.rpm, n_ships, "rpm") / 60.0
        if self.engine is not None:
            if n_max is None or n_min is None:
                raise ValueError("engine orders need the ships' revolution limits")
            e = _vec(self.engine, n_ships, "engine")
            if np.any(np.abs(e[~np.isnan(e)]) > 1.0):
                raise ValueError(
                    "Controls.engine must lie in [-1, 1] (fraction of full ahead/astern)"
                )
            tele = telegraph_revolutions(e, n_max, n_min)
            n = np.where(np.isnan(e), n, tele)
        out[K.N] = n
        out[K.HEADING] = _vec(self.heading, n_ships, "heading")
        out[K.SPEED] = _vec(self.speed, n_ships, "speed")
        out[K.AUTOPILOT] = _vec(self.autopilot, n_ships, "autopilot")
        return out

    def __repr__(self) -> str:
        given: dict[str, Any] = {k: v for k, v in self.__dict__.items() if v is not None}
        return f"Controls({', '.join(f'{k}={v!r}' for k, v in given.items())})"


def merge_orders(base: np.ndarray | None, over: np.ndarray | None) -> np.ndarray | None:
    """Packed orders ``base`` overridden ship by ship and field by field where ``over`` gives one.

    Either may be None (no orders); NaN in ``over`` keeps ``base``'s entry.

    Examples:
        >>> a = np.array([[1.0, 2.0]]); b = np.array([[np.nan, 5.0]])
        >>> merge_orders(a, b).tolist(), merge_orders(None, b) is b, merge_orders(a, None) is a
        ([[1.0, 5.0]], True, True)
    """
    if base is None or over is None:
        return over if base is None else base
    return np.where(np.isnan(over), base, over)
