"""The sweep's errors: a row's ``fn`` failed, or the workers (a pool, a cluster) did."""

from __future__ import annotations

from typing import Any


class SweepError(RuntimeError):
    """A sweep could not finish; no partial result is returned."""


class RowError(SweepError):
    """``fn`` raised on a row (``on_error="raise"``); the original exception is the ``__cause__``.

    Attributes:
        index: the row's position in the params table.
        row: the row as ``fn`` saw it (its parameters and ``seed``).
    """

    def __init__(self, message: str, index: int, row: dict[str, Any]) -> None:
        super().__init__(message)
        self.index = index
        self.row = row


class ClusterError(SweepError, ConnectionError):
    """The backend's cluster cannot be reached, or went away during the sweep."""
