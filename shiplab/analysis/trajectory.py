"""Deprecated: :class:`Trajectory` lives beside the run loop, in :mod:`shiplab.run.trajectory`.

A pure alias (``tests/test_layers.py`` holds it to that): the names are looked up there on
first use, with a :class:`DeprecationWarning`.
"""

from __future__ import annotations

import importlib
import warnings
from typing import Any

__all__ = ["StackedStates", "Trajectory"]  # noqa: F822 (looked up in the new home)


def __getattr__(name: str) -> Any:
    if name in __all__:
        warnings.warn(
            f"shiplab.analysis.trajectory.{name} moved to shiplab.run.trajectory",
            DeprecationWarning,
            stacklevel=2,
        )
        return getattr(importlib.import_module("shiplab.run.trajectory"), name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
