"""Running scenarios: the one run loop and its output, the :class:`Trajectory`.

:mod:`~shiplab.run.loop` holds the orders of each step (:class:`RunOrders`), :func:`simulate`
(a scenario to the end) and :func:`rollout` (n steps in one compiled call);
:mod:`~shiplab.run.trajectory` holds what they return, the states of a run with their records
and events.  (``shiplab.analysis.trajectory`` is the old home of :class:`Trajectory`, kept as a
deprecated alias.)
"""

from shiplab.run.loop import Policy, RunOrders, packed_orders, rollout, simulate
from shiplab.run.trajectory import StackedStates, Trajectory

__all__ = [
    "Policy",
    "RunOrders",
    "StackedStates",
    "Trajectory",
    "packed_orders",
    "rollout",
    "simulate",
]
