"""Scheduled orders of scenario ships (``orders:`` in the file) as a policy for :func:`simulate`.

The schedule is plain data; its progress (which order each ship waits for) is kept in the policy
object of one run, never in the state, so stepping stays pure.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from shiplab.core.angles import wrap_pi_float
from shiplab.core.controls import Controls
from shiplab.core.layout import C, F
from shiplab.core.state import SimState
from shiplab.scenario.schema import OrderSpec, Scenario

__all__ = ["OrderSchedule"]


class OrderSchedule:
    """Fires each ship's scheduled orders when their triggers are met (time or heading change).

    Call it with the state before each step; it returns the packed orders of that step or None.
    """

    def __init__(self, scenarios: Sequence[Scenario], initial: SimState):
        self._orders: list[tuple[OrderSpec, ...]] = [
            sp.orders for sc in scenarios for sp in sc.ships
        ]
        self._next = np.zeros(len(self._orders), dtype=np.int64)
        self._psi0 = initial.psi.copy()
        self._active = [i for i, o in enumerate(self._orders) if o]

    @property
    def empty(self) -> bool:
        """Whether no ship has orders."""
        return not self._active

    def __call__(self, state: SimState) -> np.ndarray | None:
        """Fire the orders due at ``state`` and return them packed, or None if none is due."""
        if not self._active:
            return None
        n = state.n_ships
        fields: dict[str, np.ndarray] = {}
        for i in self._active:
            while self._next[i] < len(self._orders[i]):
                order = self._orders[i][self._next[i]]
                if not self._fires(order, state, i):
                    break
                for name, value in order.model_dump(exclude_none=True).items():
                    if name in ("at_s", "when_heading_change_deg"):
                        continue
                    fields.setdefault(name, np.full(n, np.nan))[i] = value
                self._next[i] += 1
        if not fields:
            return None
        return Controls.from_degrees(**fields).pack(
            n, state.params.table[C.N_MAX], state.params.table[C.N_MIN]
        )

    def _fires(self, order: OrderSpec, state: SimState, i: int) -> bool:
        if order.at_s is not None:
            return state.t + 1e-9 >= order.at_s
        if order.when_heading_change_deg is not None:
            change = np.degrees(wrap_pi_float(state.data[F.PSI, i] - self._psi0[i]))
            target = order.when_heading_change_deg
            return bool(change >= target) if target >= 0 else bool(change <= target)
        return True
