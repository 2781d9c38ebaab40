"""Sweeps: one function over many parameter rows, on one core, a machine's cores or a cluster.

``run(fn, params, backend=...)`` calls ``fn(row, **shared)`` for every row of ``params`` and
returns one DataFrame row per params row; ``grid(**axes)`` builds a Cartesian params table. Each
row's ``seed`` is spawned from one root seed by the row's position, so the results are the same on
every backend (``"serial"``, ``"local"``, ``"ray"``, ``"dask"``) and every worker count.

Ray and Dask are optional (``pip install shiplab[ray]`` / ``shiplab[dask]``) and imported only by
their backends.

Examples:
    >>> from shiplab import sweep
    >>> def area(row):
    ...     return {"area_m2": row["length_m"] * row["beam_m"]}
    >>> sweep.run(area, sweep.grid(length_m=[10, 20], beam_m=3), backend="serial",
    ...           progress=False)["area_m2"].tolist()
    [30, 60]
"""

from __future__ import annotations

from shiplab.sweep.backends import BACKENDS
from shiplab.sweep.errors import ClusterError, RowError, SweepError
from shiplab.sweep.runner import run
from shiplab.sweep.table import grid

__all__ = ["BACKENDS", "ClusterError", "RowError", "SweepError", "grid", "run"]
