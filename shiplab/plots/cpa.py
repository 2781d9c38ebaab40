"""Closest point of approach (CPA) of two ships from their recorded positions and velocities.

With ``p = p_b - p_a`` the position of ship b relative to ship a and ``w = v_b - v_a`` its relative
velocity over ground (x north, y east), both held constant, the time to the closest point of
approach and the distance there are::

    TCPA = -(p . w) / |w|^2          DCPA = |p + TCPA w|

(``TCPA < 0``: the closest point is already past.  With ``|w| = 0`` the distance never changes:
TCPA is 0 and DCPA the present distance.)  The ground velocity of a ship with heading ``psi``,
surge ``u`` and sway ``v`` is ``(u cos psi - v sin psi, u sin psi + v cos psi)``.

Examples:
    >>> import pandas as pd
    >>> df = pd.DataFrame({"t": [0.0, 0.0], "scenario": ["s", "s"], "ship": ["a", "b"],
    ...                    "x": [0.0, 1000.0], "y": [0.0, 100.0], "heading_deg": [0.0, 180.0],
    ...                    "u": [5.0, 5.0], "v": [0.0, 0.0]})
    >>> r = cpa(df, "a", "b")
    >>> round(float(r["tcpa_s"].iloc[0]), 6), round(float(r["dcpa_m"].iloc[0]), 6)
    (100.0, 100.0)
"""

from __future__ import annotations

from typing import Any

import numpy as np
import pandas as pd

__all__ = ["as_records", "cpa", "relative_motion"]


def as_records(data: Any) -> pd.DataFrame:
    """A records DataFrame from a :class:`~shiplab.Trajectory` or a DataFrame (returned as is)."""
    if isinstance(data, pd.DataFrame):
        return data
    to_df = getattr(data, "to_dataframe", None)
    if to_df is None:
        raise TypeError("expected a Trajectory or a records DataFrame")
    return to_df()


def _ship(df: pd.DataFrame, ship: str, scenario: str | None) -> pd.DataFrame:
    g = df[df["ship"] == ship]
    if scenario is not None:
        g = g[g["scenario"] == scenario]
    elif g["scenario"].nunique() > 1:
        raise ValueError(f"ship {ship!r} is in several scenarios; pass scenario=")
    if g.empty:
        raise KeyError(f"no ship {ship!r} in the records")
    return g.set_index("t")


def relative_motion(
    data: Any, ship_a: str, ship_b: str, scenario: str | None = None
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Relative position and velocity of ship b seen from ship a, at each recorded time.

    Returns:
        ``(t, p, w)``: times ``(n,)`` [s], relative positions ``(n, 2)`` [m] and relative ground
        velocities ``(n, 2)`` [m/s], x north / y east.
    """
    df = as_records(data)
    a = _ship(df, ship_a, scenario)
    b = _ship(df, ship_b, scenario)
    t = np.intersect1d(a.index.to_numpy(), b.index.to_numpy())
    a, b = a.loc[t], b.loc[t]

    def vel(g: pd.DataFrame) -> np.ndarray:
        psi = np.radians(g["heading_deg"].to_numpy())
        u, v = g["u"].to_numpy(), g["v"].to_numpy()
        return np.stack([u * np.cos(psi) - v * np.sin(psi), u * np.sin(psi) + v * np.cos(psi)], -1)

    p = np.stack([b["x"].to_numpy() - a["x"].to_numpy(), b["y"].to_numpy() - a["y"].to_numpy()], -1)
    return t, p, vel(b) - vel(a)


def cpa(data: Any, ship_a: str, ship_b: str, scenario: str | None = None) -> pd.DataFrame:
    """CPA of ships a and b at each recorded time (formulas in the module docstring).

    Returns:
        A DataFrame with ``t`` [s], ``distance_m`` (present distance), ``tcpa_s`` and ``dcpa_m``.
    """
    t, p, w = relative_motion(data, ship_a, ship_b, scenario)
    w2 = np.einsum("ij,ij->i", w, w)
    with np.errstate(invalid="ignore", divide="ignore"):
        tcpa = np.where(w2 > 0.0, -np.einsum("ij,ij->i", p, w) / np.where(w2 > 0, w2, 1.0), 0.0)
    dcpa = np.hypot(p[:, 0] + tcpa * w[:, 0], p[:, 1] + tcpa * w[:, 1])
    return pd.DataFrame(
        {"t": t, "distance_m": np.hypot(p[:, 0], p[:, 1]), "tcpa_s": tcpa, "dcpa_m": dcpa}
    )
