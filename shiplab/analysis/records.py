"""Per-step records of a run as a pandas table, saved to Parquet or CSV and loaded back.

One row per ship per step.  Columns (units in the names where they are not SI):

==========================  ========================================================
``step``, ``t``             step index; simulated time [s]
``scenario``, ``ship``      scenario name; ship id
``x``, ``y``                position of the pivot point [m], x north, y east
``heading_deg``             heading [deg], clockwise from north, in [0, 360)
``course_deg``, ``sog_kn``  course [deg] and speed over ground [kn]
``speed_kn``                surge speed [kn]
``u``, ``v``, ``r``          surge [m/s], sway [m/s], yaw rate [rad/s]
``yaw_rate_deg_min``        yaw rate [deg/min] (the pilot-card unit)
``rudder_deg``, ``rpm``     rudder angle [deg] and propeller revolutions [rev/min]
``rudder_order_deg``        standing rudder order [deg]
``rpm_order``               standing revolutions order [rev/min]
``heading_order_deg``       heading set-point [deg] (NaN: none)
``speed_order_kn``          speed set-point [kn] (NaN: none)
``autopilot``, ``waypoint`` autopilot on; index of the route point being steered for
``dist_destination``        distance to the destination [m] (NaN: none)
``dist_closest_ship``       distance to the closest other ship of the scenario [m]
``bearing_closest_ship_deg`` true bearing to that ship [deg]
``closest_ship``            its id ("" when alone)
``encounter_closest``       COLREG encounter with that ship (:mod:`shiplab.rules.colreg`)
``cpa_closest_m``           distance at the closest point of approach to it [m]
``tcpa_closest_s``          time to that point [s] (negative: past; NaN when alone)
``status``                  ``sailing``, ``arrived`` or ``collided``
==========================  ========================================================

and the world's and sensors' columns (:mod:`shiplab.sensors.records`): ``dist_land``,
``closest_land``, ``rel_bearing_closest_ship_deg``, ``ais_n_targets``, ``ais_closest``,
``ais_closest_m``, ``lidar_min_m``, ``lidar_min_bearing_deg``, ``camera_objects``, ``impact``.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import numpy as np
import pandas as pd

from shiplab.core.angles import heading_deg
from shiplab.core.layout import F
from shiplab.core.state import ShipParams, ShipStatus
from shiplab.core.units import KNOT

__all__ = ["STATUS_NAMES", "load_records", "records_frame", "save_records"]

STATUS_NAMES = tuple(s.name.lower() for s in ShipStatus)


def _closest(stack: np.ndarray, scenario: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Distance [m], bearing [rad] and index of the closest ship of the same scenario, per step."""
    t_len, _, n = stack.shape
    dist = np.full((t_len, n), np.nan)
    bearing = np.full((t_len, n), np.nan)
    index = np.full((t_len, n), -1, dtype=np.int64)
    for s in np.unique(scenario):
        idx = np.nonzero(scenario == s)[0]
        if idx.size < 2:
            continue
        chunk = max(1, 4_000_000 // (idx.size * idx.size))
        for a in range(0, t_len, chunk):
            x = stack[a : a + chunk, F.X][:, idx]
            y = stack[a : a + chunk, F.Y][:, idx]
            dx = x[:, None, :] - x[:, :, None]  # [t, i, j] = x_j - x_i
            dy = y[:, None, :] - y[:, :, None]
            d = np.hypot(dx, dy)
            d[:, np.arange(idx.size), np.arange(idx.size)] = np.inf
            j = np.argmin(d, axis=2)
            take = np.take_along_axis
            dist[a : a + chunk, idx] = take(d, j[..., None], axis=2)[..., 0]
            bx = take(dx, j[..., None], axis=2)[..., 0]
            by = take(dy, j[..., None], axis=2)[..., 0]
            bearing[a : a + chunk, idx] = np.arctan2(by, bx)
            index[a : a + chunk, idx] = idx[j]
    return dist, bearing, index


def records_frame(
    stack: np.ndarray, times: np.ndarray, steps: np.ndarray, params: ShipParams
) -> pd.DataFrame:
    """The records table of a run from its stacked state arrays ``(n_steps, F.COUNT, n_ships)``."""
    t_len, _, n = stack.shape
    ids = np.array(params.ids, dtype=object)
    scen_names = np.array(params.scenario_names, dtype=object)
    scenario = params.scenario
    dest = params.destination
    u = stack[:, F.U]
    v = stack[:, F.V]
    psi = stack[:, F.PSI]
    dist, bearing, closest = _closest(stack, scenario)
    closest_id = np.where(closest >= 0, ids[np.maximum(closest, 0)], "")
    with np.errstate(invalid="ignore"):  # NaN: no other ship (see shiplab.core.angles)
        bearing_deg = heading_deg(bearing)
    cols: dict[str, np.ndarray] = {
        "step": np.repeat(steps.astype(np.int64), n),
        "t": np.repeat(times.astype(np.float64), n),
        "scenario": np.tile(scen_names[scenario], t_len),
        "ship": np.tile(ids, t_len),
        "x": stack[:, F.X].ravel(),
        "y": stack[:, F.Y].ravel(),
        "heading_deg": heading_deg(psi).ravel(),
        "course_deg": heading_deg(psi + np.arctan2(v, u)).ravel(),
        "sog_kn": (np.hypot(u, v) / KNOT).ravel(),
        "speed_kn": (u / KNOT).ravel(),
        "u": u.ravel(),
        "v": v.ravel(),
        "r": stack[:, F.R].ravel(),
        "yaw_rate_deg_min": (np.degrees(stack[:, F.R]) * 60.0).ravel(),
        "rudder_deg": np.degrees(stack[:, F.DELTA]).ravel(),
        "rpm": (stack[:, F.N] * 60.0).ravel(),
        "rudder_order_deg": np.degrees(stack[:, F.RUDDER_ORDER]).ravel(),
        "rpm_order": (stack[:, F.N_ORDER] * 60.0).ravel(),
        "heading_order_deg": np.degrees(stack[:, F.HEADING_ORDER]).ravel(),
        "speed_order_kn": (stack[:, F.SPEED_ORDER] / KNOT).ravel(),
        "autopilot": (stack[:, F.AUTOPILOT] != 0.0).ravel(),
        "waypoint": stack[:, F.WAYPOINT].astype(np.int64).ravel(),
        "dist_destination": np.hypot(
            dest[:, 0] - stack[:, F.X], dest[:, 1] - stack[:, F.Y]
        ).ravel(),
        "dist_closest_ship": dist.ravel(),
        "bearing_closest_ship_deg": bearing_deg.ravel(),
        "closest_ship": closest_id.ravel(),
        "status": np.array(STATUS_NAMES, dtype=object)[stack[:, F.STATUS].astype(np.int64)].ravel(),
    }
    from shiplab.analysis.encounters import closest_columns

    cols.update(closest_columns(stack, closest))
    from shiplab.sensors.records import STRING_COLUMNS, sensor_columns

    cols.update(sensor_columns(stack, times, steps, params, cols))
    df = pd.DataFrame(cols)
    for name in STRING_COLUMNS:
        df[name] = df[name].astype(str)
    for name in ("scenario", "ship", "closest_ship", "status", "encounter_closest"):
        df[name] = df[name].astype(str)
    return df


def save_records(df: pd.DataFrame, path: str | Path) -> Path:
    """Write records to ``path``: Parquet for ``.parquet``, CSV for ``.csv``.

    CSV is written with full float precision.
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    if path.suffix == ".parquet":
        df.to_parquet(path, index=False)
    elif path.suffix == ".csv":
        df.to_csv(path, index=False, float_format="%.17g")
    else:
        raise ValueError(f"{path}: records are saved as .parquet or .csv, not {path.suffix!r}")
    return path


_STRING_COLUMNS: Sequence[str] = (
    "scenario",
    "ship",
    "closest_ship",
    "status",
    "encounter_closest",
    "closest_land",
    "ais_closest",
    "camera_objects",
)
_INT_COLUMNS: Sequence[str] = ("step", "waypoint", "ais_n_targets")
_BOOL_COLUMNS: Sequence[str] = ("autopilot", "impact")


def load_records(path: str | Path) -> pd.DataFrame:
    """Records saved by :func:`save_records` (or ``Trajectory.save``), with their dtypes."""
    path = Path(path)
    if path.suffix == ".parquet":
        df = pd.read_parquet(path)
    elif path.suffix == ".csv":
        df = pd.read_csv(
            path,
            dtype={c: str for c in _STRING_COLUMNS},
            keep_default_na=False,
            na_values=[""],
        )
        for c in df.columns:
            if c in _STRING_COLUMNS:
                df[c] = df[c].fillna("").astype(str)
            elif c in _INT_COLUMNS:
                df[c] = df[c].astype(np.int64)
            elif c in _BOOL_COLUMNS:
                df[c] = df[c].astype(str).str.lower().eq("true")
            elif df[c].dtype != object:
                df[c] = df[c].astype(np.float64)
    else:
        raise ValueError(f"{path}: records are read from .parquet or .csv, not {path.suffix!r}")
    for c in _STRING_COLUMNS:
        if c in df:
            df[c] = df[c].astype(str)
    return df
