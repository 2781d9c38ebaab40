"""The sweep's table: parameter rows in, one result row per parameter row out.

``params`` is a DataFrame, a list of mappings or :func:`grid`; each row gets a seed spawned from
``numpy.random.SeedSequence(seed)`` by its position, so a row's seed (and every number a seeded
``fn`` draws from it) is the same whatever backend, worker count or chunk size runs it.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Iterable, Mapping, Sequence
from typing import Any

import numpy as np
import pandas as pd

SEED = "seed"
ERROR = "error"
ELAPSED = "elapsed_s"
RESERVED = (SEED, ERROR, ELAPSED)


def grid(**axes: Any) -> pd.DataFrame:
    """The Cartesian product of named axes, one row per combination, the first axis slowest.

    Args:
        **axes: ``name=values``; a scalar (or a string) is an axis of one value.

    Returns:
        A DataFrame with one column per axis, in the order given.

    Examples:
        >>> from shiplab import sweep
        >>> sweep.grid(speed_kn=[5, 10], rudder_deg=[-35, 35]).values.tolist()
        [[5, -35], [5, 35], [10, -35], [10, 35]]
    """
    _check_names(axes)
    values = [_axis(v) for v in axes.values()]
    rows = list(itertools.product(*values))
    return pd.DataFrame(rows, columns=list(axes)) if rows else pd.DataFrame(columns=list(axes))


def _axis(values: Any) -> list[Any]:
    if isinstance(values, str | bytes) or not isinstance(values, Iterable):
        return [values]
    return list(values.tolist() if isinstance(values, np.ndarray) else values)


def _check_names(names: Iterable[Any]) -> None:
    for name in names:
        if not isinstance(name, str):
            raise TypeError(f"parameter names must be strings, got {name!r}")
        if name in (ERROR, ELAPSED):
            raise ValueError(f"parameter name {name!r} is reserved for the sweep's own column")


def as_table(params: Any) -> pd.DataFrame:
    """``params`` as a DataFrame of parameter rows (a DataFrame is kept as it is, index and all).

    Raises:
        TypeError: ``params`` is neither a DataFrame nor a sequence of mappings.
        ValueError: a column is named ``error`` or ``elapsed_s``.
    """
    if isinstance(params, pd.DataFrame):
        table = params
    elif isinstance(params, Sequence) and not isinstance(params, str | bytes):
        bad = next((r for r in params if not isinstance(r, Mapping)), None)
        if bad is not None:
            raise TypeError(f"params rows must be mappings of name to value, got {bad!r}")
        table = pd.DataFrame([dict(r) for r in params])
    else:
        raise TypeError(
            "params must be a DataFrame, a list of mappings or sweep.grid(...), "
            f"got {type(params).__name__}"
        )
    _check_names(table.columns)
    if table.columns.has_duplicates:
        raise ValueError(f"params has duplicate columns: {list(table.columns)}")
    return table


def row_seeds(table: pd.DataFrame, seed: int) -> np.ndarray:
    """``(n_rows,)`` int64 seed of each row: the table's own ``seed`` column, else spawned.

    Row ``i`` gets ``SeedSequence(seed).spawn(n)[i]``'s first 63 bits, so it depends on ``seed``
    and the row's position only (63 bits rather than 32 keep a 10^6-row sweep free of repeats).

    Examples:
        >>> import pandas as pd
        >>> a = row_seeds(pd.DataFrame({"x": range(3)}), 7)
        >>> b = row_seeds(pd.DataFrame({"x": range(5)}), 7)
        >>> bool((a == b[:3]).all()), bool(len(set(b)) == 5)
        (True, True)
    """
    if SEED in table.columns:
        own = table[SEED].to_numpy()
        if not np.issubdtype(own.dtype, np.integer):
            raise TypeError(f"the params' own seed column must hold integers, not {own.dtype}")
        return own.astype(np.int64)
    children = np.random.SeedSequence(seed).spawn(len(table))
    state = (c.generate_state(1, np.uint64)[0] >> np.uint64(1) for c in children)
    return np.fromiter(state, dtype=np.int64, count=len(table))


class Rows:
    """The table's rows as plain dicts ``{column: value, "seed": int}``, built chunk by chunk."""

    def __init__(self, table: pd.DataFrame, seeds: np.ndarray) -> None:
        self.names = [str(c) for c in table.columns if c != SEED]
        self._columns = [table[c].tolist() for c in self.names]
        self._seeds = seeds.tolist()
        self.n = len(table)

    def row(self, i: int) -> dict[str, Any]:
        """Row ``i`` as ``fn`` sees it."""
        out = {name: col[i] for name, col in zip(self.names, self._columns, strict=True)}
        out[SEED] = self._seeds[i]
        return out

    def chunk(self, start: int, stop: int) -> list[tuple[int, dict[str, Any]]]:
        """Rows ``start:stop`` as ``(position, row)`` pairs."""
        return [(i, self.row(i)) for i in range(start, stop)]


def assemble(
    table: pd.DataFrame,
    seeds: np.ndarray,
    metrics: Sequence[Mapping[str, Any] | None],
    errors: Sequence[str | None],
    elapsed: Sequence[float],
) -> pd.DataFrame:
    """The result: parameter columns, metrics (first seen first), seed, error, elapsed_s.

    A metric a row lacks (it failed, or ``fn`` left it out) is NaN.
    """
    names: dict[str, None] = {}
    for m in metrics:
        if m:
            names.update(dict.fromkeys(m))
    out = table.drop(columns=[SEED], errors="ignore").copy()
    for name in names:
        out[name] = [math.nan if m is None else m.get(name, math.nan) for m in metrics]
    out[SEED] = seeds
    out[ERROR] = pd.Series(list(errors), index=out.index, dtype=object)
    out[ELAPSED] = np.asarray(elapsed, dtype=float)
    return out
