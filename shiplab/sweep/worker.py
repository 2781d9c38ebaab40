"""What runs on a worker: ``fn`` over one chunk of rows, each row's outcome caught and timed.

Every backend runs :func:`run_chunk`; it catches ``fn``'s exceptions itself, so an exception that
reaches the backend means the worker, not ``fn``, failed (a killed process, a lost node), which the
backend may retry.
"""

from __future__ import annotations

import pickle
import time
import traceback
from collections.abc import Callable, Mapping
from typing import Any, NamedTuple

from shiplab.sweep.table import RESERVED


class Outcome(NamedTuple):
    """One row's result.

    Attributes:
        position: the row's position in the params table.
        metrics: ``fn``'s metrics, or None if it raised.
        error: ``"Type: message"`` if ``fn`` raised, else None.
        elapsed_s: wall time of the ``fn`` call [s].
        detail: the remote traceback and the exception (when it pickles), for ``on_error="raise"``.
    """

    position: int
    metrics: dict[str, Any] | None
    error: str | None
    elapsed_s: float
    detail: tuple[str, BaseException | None] | None = None


class SharedFile(NamedTuple):
    """Shared inputs pickled to a file once; each worker process reads them once.

    Attributes:
        path: the cloudpickle file.
        token: unique per sweep, the worker's cache key.
    """

    path: str
    token: str


# the shared inputs this worker process last read: (token, inputs)
_CACHE: list[tuple[str, Mapping[str, Any]]] = []


def load_shared(shared: Mapping[str, Any] | SharedFile) -> Mapping[str, Any]:
    """The shared inputs: as given, or read from their file (once per worker and sweep)."""
    if not isinstance(shared, SharedFile):
        return shared
    if not _CACHE or _CACHE[0][0] != shared.token:
        import cloudpickle

        with open(shared.path, "rb") as f:
            _CACHE[:] = [(shared.token, cloudpickle.load(f))]
    return _CACHE[0][1]


def run_chunk(
    fn: Callable[..., Mapping[str, Any]],
    rows: list[tuple[int, dict[str, Any]]],
    shared: Mapping[str, Any] | SharedFile,
    stop_at_error: bool,
) -> list[Outcome]:
    """``fn(row, **shared)`` for each row.

    Args:
        fn: the sweep's function.
        rows: ``(position, row)`` pairs.
        shared: keyword inputs for every call (or the file they are in).
        stop_at_error: return at the first failing row (``on_error="raise"``).
    """
    kwargs = load_shared(shared)
    out = []
    for position, row in rows:
        t0 = time.perf_counter()
        try:
            metrics = _checked(fn(row, **kwargs), row)
        except Exception as exc:
            elapsed = time.perf_counter() - t0
            detail = (traceback.format_exc(), _picklable(exc)) if stop_at_error else None
            out.append(Outcome(position, None, f"{type(exc).__name__}: {exc}", elapsed, detail))
            if stop_at_error:
                break
        else:
            out.append(Outcome(position, metrics, None, time.perf_counter() - t0))
    return out


def _checked(metrics: Any, row: Mapping[str, Any]) -> dict[str, Any]:
    if not isinstance(metrics, Mapping):
        raise TypeError(f"fn must return a mapping of metric names, got {type(metrics).__name__}")
    out = dict(metrics)
    for name, value in out.items():
        if not isinstance(name, str):
            raise TypeError(f"metric names must be strings, got {name!r}")
        if name in row or name in RESERVED:
            raise ValueError(f"metric {name!r} has the name of a parameter or sweep column")
        if value is not None and not _is_scalar(value):
            raise TypeError(f"metric {name!r} must be a scalar, got {type(value).__name__}")
    return out


def _is_scalar(value: Any) -> bool:
    import numpy as np

    return isinstance(value, int | float | complex | str | bool | np.generic)


def _picklable(exc: BaseException) -> BaseException | None:
    try:
        pickle.loads(pickle.dumps(exc))
    except Exception:
        return None
    return exc
