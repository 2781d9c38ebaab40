"""Values derived from a frozen object, held beside it: never written into the object.

A run's :class:`~shiplab.core.state.ShipParams` are frozen and shared by every state; the
engine and the agents derive things from them once (which kernels a batch needs, the other
ships of each ship's scenario).  :func:`derived` keeps those here, keyed by the object's
identity, and forgets them when the object goes.

Examples:
    >>> from shiplab.core.derived import derived
    >>> class Box:
    ...     pass
    >>> box, calls = Box(), []
    >>> def area(b):
    ...     calls.append(b)
    ...     return 6.0
    >>> derived(box, "area", area), derived(box, "area", area), len(calls)
    (6.0, 6.0, 1)
"""

from __future__ import annotations

import weakref
from collections.abc import Callable
from typing import Any, TypeVar

__all__ = ["derived"]

T = TypeVar("T")
_HELD: dict[int, dict[str, Any]] = {}
_MISSING = object()


def derived(owner: Any, key: str, compute: Callable[[Any], T]) -> T:
    """``compute(owner)``, computed once per ``owner`` and ``key`` and held until ``owner`` goes.

    ``owner`` must allow weak references (any plain class or dataclass without slots).  An
    exception from ``compute`` is raised each time and nothing is held.
    """
    slot = _HELD.get(id(owner))
    if slot is None:
        slot = _HELD[id(owner)] = {}
        weakref.finalize(owner, _HELD.pop, id(owner), None)
    value = slot.get(key, _MISSING)
    if value is _MISSING:
        value = slot[key] = compute(owner)
    return value
