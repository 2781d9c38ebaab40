"""Angle wrapping, written once: every layer (compiled kernels included) calls these.

Each takes a float or an array in Python (numpy, element by element) and a float (or an array)
inside compiled code (numba's ``overload`` of the same name, the float definition compiled), and
gives the same bits either way (``(a + pi) % 2 pi - pi`` with Python's float modulo, which is
numpy's ``remainder``); NaN stays NaN.  A scalar gives a numpy float64, as a ufunc would.  They
are plain Python functions, not numba ufuncs, so that importing them compiles and loads nothing
(four cached ufuncs took half a second of ``import shiplab``).  :func:`wrap_pi_float` and
:func:`wrap_2pi_float` are the float definitions as plain Python functions, for code that wraps
one float at a time.

Examples:
    >>> import math
    >>> float(wrap_pi(3 * math.pi / 2)), float(wrap_2pi(-math.pi / 2)) == 3 * math.pi / 2
    (-1.5707963267948966, True)
    >>> float(wrap_deg(-90.0)), float(heading_deg(math.pi))
    (270.0, 180.0)
    >>> float(wrap_2pi(-1e-17)), float(wrap_pi(-math.pi - 1e-17)) == -math.pi  # stay half-open
    (0.0, True)
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from numba import njit, types
from numba.extending import overload

__all__ = [
    "TWO_PI",
    "compass_unit",
    "heading_deg",
    "wrap_2pi",
    "wrap_2pi_float",
    "wrap_deg",
    "wrap_pi",
    "wrap_pi_float",
]

TWO_PI = 2.0 * math.pi


def wrap_pi_float(a: float) -> float:
    """Angle [rad] wrapped to [-pi, pi) (one Python float)."""
    if math.isnan(a):  # NaN passes through quietly (an ordered NaN comparison flags 'invalid')
        return a
    r = (a + math.pi) % TWO_PI
    if r >= TWO_PI:  # a tiny negative ``a + pi`` rounds up to 2 pi: the range stays half-open
        r = 0.0
    return r - math.pi


def wrap_2pi_float(a: float) -> float:
    """Angle [rad] wrapped to [0, 2 pi) (one Python float)."""
    if math.isnan(a):
        return a
    r = a % TWO_PI
    return 0.0 if r >= TWO_PI else r  # a tiny negative ``a`` rounds up to 2 pi


def _wrap_deg_float(deg: float) -> float:
    """Angle [deg] wrapped to [0, 360) (one Python float)."""
    if math.isnan(deg):
        return deg
    r = deg % 360.0
    return 0.0 if r >= 360.0 else r


def _heading_deg_float(psi: float) -> float:
    """Heading [rad] as compass degrees in [0, 360) (one Python float)."""
    if math.isnan(psi):
        return psi
    r = math.degrees(psi) % 360.0
    return 0.0 if r >= 360.0 else r


def _on_arrays(a: Any, shift: float, period: float, scale: float | None) -> Any:
    """``(scale * a + shift) % period`` (Python's float modulo, as numpy's), half-open, ``-shift``.

    The same operations as the float definitions, element by element, so the same bits; a
    scalar in gives a numpy float64 out (as a ufunc would).
    """
    x = np.asarray(a, dtype=np.float64)
    if scale is not None:
        x = np.degrees(x)
    r = np.remainder(x + shift if shift else x, period)
    r = np.where(r >= period, 0.0, r)
    if shift:
        r = r - shift
    return r[()] if r.ndim == 0 else r


def wrap_pi(a: Any) -> Any:
    """Angle [rad] wrapped to [-pi, pi): a float or an array; callable in compiled code."""
    if isinstance(a, float):
        return np.float64(wrap_pi_float(a))
    return _on_arrays(a, math.pi, TWO_PI, None)


def wrap_2pi(a: Any) -> Any:
    """Angle [rad] wrapped to [0, 2 pi): a float or an array; callable in compiled code."""
    if isinstance(a, float):
        return np.float64(wrap_2pi_float(a))
    return _on_arrays(a, 0.0, TWO_PI, None)


def wrap_deg(deg: Any) -> Any:
    """Angle [deg] wrapped to [0, 360): a float or an array; callable in compiled code."""
    if isinstance(deg, float):
        return np.float64(_wrap_deg_float(deg))
    return _on_arrays(deg, 0.0, 360.0, None)


def heading_deg(psi: Any) -> Any:
    """Heading [rad] as compass degrees in [0, 360): a float or an array; also compiled."""
    if isinstance(psi, float):
        return np.float64(_heading_deg_float(psi))
    return _on_arrays(psi, 0.0, 360.0, 1.0)


# In compiled code each name is its float definition, compiled (numba's overload); an array
# argument is wrapped element by element.
_COMPILED = {
    wrap_pi: njit(cache=True)(wrap_pi_float),
    wrap_2pi: njit(cache=True)(wrap_2pi_float),
    wrap_deg: njit(cache=True)(_wrap_deg_float),
    heading_deg: njit(cache=True)(_heading_deg_float),
}


_CACHED: Any = {"cache": True}  # numba's jit options (its typed dict has no "cache" key)


def _register(python_function: Any, scalar: Any) -> None:
    """Let compiled code call ``python_function``: ``scalar`` on numbers, looped over arrays."""

    @overload(python_function, jit_options=_CACHED)
    def _compiled(a: Any) -> Any:
        if isinstance(a, (types.Float, types.Integer)):

            def one(a: Any) -> Any:  # (annotated as _compiled: numba compares the two)
                return scalar(float(a))

            return one
        if isinstance(a, types.Array):

            def loop(a: Any) -> Any:
                out = np.empty(a.shape)
                for index in np.ndindex(a.shape):
                    out[index] = scalar(float(a[index]))
                return out

            return loop
        return None


for _python, _scalar in _COMPILED.items():
    _register(_python, _scalar)


def compass_unit(direction_deg: float) -> tuple[float, float]:
    """``(north, east)`` of a compass direction [deg], exact at the quarter turns.

    A wind from dead ahead then has no sideways part at all: a symmetric run stays symmetric.
    """
    quarter = direction_deg / 90.0
    if quarter == round(quarter):
        return ((1.0, 0.0), (0.0, 1.0), (-1.0, 0.0), (0.0, -1.0))[round(quarter) % 4]
    a = math.radians(direction_deg)
    return math.cos(a), math.sin(a)
