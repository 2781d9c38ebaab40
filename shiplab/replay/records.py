"""Frames back from a records table (:func:`shiplab.load_records`): the inverse of the records.

Records give back every dynamic field of a state (SI, radians) except the heading controller's
integral, which they do not keep (NaN). Headings and angles went through degrees, so the frames
are close to the run's states but not bit for bit: a records timeline is never re-stepped.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import pandas as pd

from shiplab.analysis.records import STATUS_NAMES, check_records
from shiplab.core.layout import F
from shiplab.core.units import KNOT
from shiplab.replay.static import ship_keys

__all__ = ["REPLAY_COLUMNS", "frames_from_records"]

#: The columns a replay reads from records.
REPLAY_COLUMNS: tuple[str, ...] = (
    "step",
    "t",
    "scenario",
    "ship",
    "x",
    "y",
    "heading_deg",
    "u",
    "v",
    "r",
    "rudder_deg",
    "rpm",
    "rudder_order_deg",
    "rpm_order",
    "heading_order_deg",
    "speed_order_kn",
    "status",
    "autopilot",
    "waypoint",
)


def frames_from_records(
    df: pd.DataFrame, source: str = "<records>"
) -> tuple[np.ndarray, np.ndarray, np.ndarray, list[tuple[str, str]]]:
    """Rebuild the packed frames of a records table.

    The table is checked first (:func:`~shiplab.analysis.records.check_records`, with the
    :data:`REPLAY_COLUMNS`).

    Args:
        df: the records table.
        source: its name in messages (the file it came from).

    Returns:
        ``(stack, times, steps, ships)``: ``stack`` ``(n_steps, F.COUNT, n_ships)`` float64 (NaN
        where the table has no value: the heading integral, missing rows), ``times``
        ``(n_steps,)`` [s], ``steps`` ``(n_steps,)`` step indices and ``ships`` the
        ``(scenario, ship)`` of each column, in the order of their first rows.

    Raises:
        RecordsError: the table is not valid records (names the column and the first bad row).
    """
    df = check_records(df, source, REPLAY_COLUMNS)
    keys = ship_keys(df)
    col = {k: j for j, k in enumerate(keys)}
    steps, row = np.unique(df["step"].to_numpy(), return_inverse=True)
    pairs = zip(df["scenario"].astype(str), df["ship"].astype(str), strict=True)
    j = np.array([col[k] for k in pairs], dtype=np.int64)
    stack = np.full((len(steps), F.COUNT, len(keys)), np.nan)
    status = {name: code for code, name in enumerate(STATUS_NAMES)}

    def put(field: int, values: Any) -> None:
        stack[row, field, j] = np.asarray(values, dtype=np.float64)

    put(F.X, df["x"])
    put(F.Y, df["y"])
    put(F.PSI, np.radians(df["heading_deg"].to_numpy()))
    put(F.U, df["u"])
    put(F.V, df["v"])
    put(F.R, df["r"])
    put(F.DELTA, np.radians(df["rudder_deg"].to_numpy()))
    put(F.N, df["rpm"].to_numpy() / 60.0)
    put(F.RUDDER_ORDER, np.radians(df["rudder_order_deg"].to_numpy()))
    put(F.N_ORDER, df["rpm_order"].to_numpy() / 60.0)
    put(F.HEADING_ORDER, np.radians(df["heading_order_deg"].to_numpy()))
    put(F.SPEED_ORDER, df["speed_order_kn"].to_numpy() * KNOT)
    put(F.STATUS, [status[s] for s in df["status"].astype(str)])
    put(F.AUTOPILOT, df["autopilot"].astype(float))
    put(F.WAYPOINT, df["waypoint"])
    times = np.zeros(len(steps))
    times[row] = df["t"].to_numpy(dtype=np.float64)
    return stack, times, steps, keys
