r"""Recorded tracks of ``model: track`` ships: fixes from a CSV file or written inline.

A ship ``{model: track, track: {file: fixes.csv}}`` sails the fixes of the file (a path relative
to the scenario file), ``{track: {fixes: [[t, x, y], ...]}}`` the fixes written inline
(:mod:`shiplab.physics.models.track` says how it moves between them).  A track file is CSV with
a header and the columns

================  ====================================================================
``t``             time of the fix from the scenario's start [s], strictly increasing
``x``, ``y``      position [m], x north, y east (the scenario's plane)
``heading_deg``   optional: heading [deg], clockwise from north (empty: from the track)
``ship``          optional: the ship each row belongs to (one file for many ships, as
                  :func:`shiplab.ais.to_scenario` writes it); a ship takes the rows of
                  ``track: {ship: ...}``, by default those of its own id
================  ====================================================================

Files are read within the loader's ``file_bytes`` limit, at most :data:`MAX_FIXES` fixes, as data
only (no code, no objects); values must be finite.  A track needs at least one fix and must end
after ``t = 0``.

Examples:
    >>> import tempfile, os
    >>> with tempfile.TemporaryDirectory() as tmp:
    ...     path = os.path.join(tmp, "fixes.csv")
    ...     _ = open(path, "w").write("t,x,y\n0,0,0\n60,300,0\n")
    ...     fixes = read_track_file(path)[None]
    >>> fixes.t.tolist(), fixes.x.tolist(), fixes.heading_rad is None
    ([0.0, 60.0], [0.0, 300.0], True)
"""

from __future__ import annotations

import io
import math
import os
from collections.abc import Sequence
from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from shiplab.scenario.limits import FILE_BYTES, read_regular_file

__all__ = ["MAX_FIXES", "Fixes", "check_fixes", "fixes_from_rows", "read_track_file"]

MAX_FIXES = 1_000_000  # most fixes of one track file (or one inline track)
_COLUMNS = ("t", "x", "y")
_OPTIONAL = ("heading_deg", "ship")


@dataclass(frozen=True, eq=False)
class Fixes:
    """One ship's recorded fixes, in SI (read-only arrays).

    Attributes:
        t: ``(n,)`` time from the scenario's start [s], strictly increasing.
        x: ``(n,)`` north position [m].
        y: ``(n,)`` east position [m].
        heading_rad: ``(n,)`` heading [rad] clockwise from north (NaN: none at that fix), or
            None when no fix gives one.
    """

    t: np.ndarray
    x: np.ndarray
    y: np.ndarray
    heading_rad: np.ndarray | None = None


def check_fixes(
    t: np.ndarray, x: np.ndarray, y: np.ndarray, heading_deg: np.ndarray | None = None
) -> Fixes:
    """The fixes ``t, x, y (, heading_deg)``, checked, in SI.

    Raises:
        ValueError: no fix, too many, a non-finite value, times not strictly increasing, or a
            track that ends at or before ``t = 0`` (the message says which fix).
    """
    arrays = [np.asarray(a, dtype=np.float64).ravel() for a in (t, x, y)]
    n = arrays[0].size
    if n == 0:
        raise ValueError("a track needs at least one fix")
    if n > MAX_FIXES:
        raise ValueError(f"a track has at most {MAX_FIXES} fixes, this one {n}")
    for name, a in zip(_COLUMNS, arrays, strict=True):
        bad = np.nonzero(~np.isfinite(a))[0]
        if bad.size:
            raise ValueError(f"fix {bad[0] + 1}: {name} is not a finite number")
    back = np.nonzero(np.diff(arrays[0]) <= 0.0)[0]
    if back.size:
        k = int(back[0])
        raise ValueError(
            f"fix {k + 2}: t = {arrays[0][k + 1]:g} s is not after the fix before it "
            f"({arrays[0][k]:g} s); times must increase strictly"
        )
    if arrays[0][-1] <= 0.0:
        raise ValueError(f"the track ends at t = {arrays[0][-1]:g} s, before the scenario starts")
    heading = None
    if heading_deg is not None:
        h = np.asarray(heading_deg, dtype=np.float64).ravel()
        if np.isinf(h).any():
            raise ValueError(
                f"fix {int(np.nonzero(np.isinf(h))[0][0]) + 1}: heading_deg is infinite"
            )
        if np.isfinite(h).any():
            heading = np.radians(h)
    for a in arrays:
        a.setflags(write=False)
    if heading is not None:
        heading.setflags(write=False)
    return Fixes(t=arrays[0], x=arrays[1], y=arrays[2], heading_rad=heading)


def fixes_from_rows(rows: Sequence[Sequence[float]]) -> Fixes:
    """The fixes of inline rows ``[t, x, y]`` or ``[t, x, y, heading_deg]`` (all one length).

    Raises:
        ValueError: rows of another length, or bad fixes (:func:`check_fixes`).
    """
    widths = {len(r) for r in rows}
    if not widths <= {3, 4} or len(widths) > 1:
        raise ValueError("each fix is [t, x, y] or [t, x, y, heading_deg], all of one length")
    a = np.asarray(rows, dtype=np.float64).reshape(len(rows), -1)
    heading = a[:, 3] if a.shape[1] == 4 else None
    return check_fixes(a[:, 0], a[:, 1], a[:, 2], heading)


def read_track_file(path: str, max_bytes: int = FILE_BYTES) -> dict[str | None, Fixes]:
    """The tracks of the CSV file ``path``: ship id -> fixes (key None: a file without ``ship``).

    Raises:
        FileNotFoundError: no such file.
        ValueError: not a regular file, too large, not CSV with the columns ``t, x, y``, an
            unknown column, or bad fixes (the message names the ship and the fix).
    """
    info = os.stat(path)
    return _read(path, max_bytes, info.st_mtime_ns, info.st_size)


@lru_cache(maxsize=16)
def _read(path: str, max_bytes: int, mtime_ns: int, size: int) -> dict[str | None, Fixes]:
    """:func:`read_track_file`, cached while the file is unchanged (its time and size)."""
    import pandas as pd

    raw = read_regular_file(path, "track file (.csv)", max_bytes)
    try:
        df = pd.read_csv(io.BytesIO(raw), dtype={"ship": str}, nrows=MAX_FIXES + 1)
    except (ValueError, pd.errors.ParserError, UnicodeDecodeError) as exc:
        raise ValueError(f"not a CSV table: {exc}") from None
    missing = [c for c in _COLUMNS if c not in df.columns]
    if missing:
        raise ValueError(
            f"a track file needs the columns t, x, y (and may have heading_deg, ship); "
            f"missing: {', '.join(missing)}"
        )
    unknown = [c for c in df.columns if c not in _COLUMNS + _OPTIONAL]
    if unknown:
        raise ValueError(f"unknown column(s) {', '.join(map(str, unknown))}; expected t, x, y, "
                         "heading_deg, ship")  # fmt: skip
    if len(df) > MAX_FIXES:
        raise ValueError(f"a track file has at most {MAX_FIXES} fixes")
    for c in (*_COLUMNS, "heading_deg"):
        if c in df.columns and not pd.api.types.is_numeric_dtype(df[c]):
            raise ValueError(f"column {c} holds values that are not numbers")
    groups = df.groupby("ship", sort=False) if "ship" in df.columns else [(None, df)]
    out: dict[str | None, Fixes] = {}
    for ship, g in groups:
        key = None if ship is None else str(ship)
        heading = g["heading_deg"].to_numpy() if "heading_deg" in g.columns else None
        try:
            out[key] = check_fixes(g["t"].to_numpy(), g["x"].to_numpy(), g["y"].to_numpy(), heading)
        except ValueError as exc:
            raise ValueError(f"ship {key!r}: {exc}" if key is not None else str(exc)) from None
    return out


def start_of(fixes: Fixes) -> tuple[float, float, float, float]:
    """``(x [m], y [m], heading [deg], speed [kn])`` of a track at ``t = 0`` (its ship's start)."""
    from shiplab.core.units import KNOT
    from shiplab.physics.models.track import pack_tracks, start_pose

    pool, _ = pack_tracks([(fixes.t, fixes.x, fixes.y, fixes.heading_rad)])
    x, y, psi, u, v, _ = start_pose(pool, 0, fixes.t.size, fixes.heading_rad is not None)
    return x, y, math.degrees(psi), math.hypot(u, v) / KNOT
