"""Angle wrapping, written once: every layer (compiled kernels included) calls these.

Each is a numba ufunc: it takes a float or an array in Python and a float inside compiled code,
and gives the same bits either way (``(a + pi) % 2 pi - pi`` with Python's float modulo); NaN
stays NaN.  Over an array, numpy may report an 'invalid value' for NaN entries (the compiled
loop is vectorised, so the NaN test does not stop the modulo): wrap arrays that hold NaN under
``np.errstate(invalid="ignore")``.  A ufunc
call on one Python float costs a few microseconds; :func:`wrap_pi_float` and
:func:`wrap_2pi_float` are the same definitions as plain Python functions for code that wraps one
float at a time.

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

from numba import vectorize

__all__ = [
    "TWO_PI",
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


wrap_pi = vectorize(["float64(float64)"], cache=True)(wrap_pi_float)
"""Angle [rad] wrapped to [-pi, pi) (ufunc; callable in compiled code)."""
wrap_2pi = vectorize(["float64(float64)"], cache=True)(wrap_2pi_float)
"""Angle [rad] wrapped to [0, 2 pi) (ufunc; callable in compiled code)."""


@vectorize(["float64(float64)"], cache=True)
def wrap_deg(deg: float) -> float:  # pragma: no cover - compiled
    """Angle [deg] wrapped to [0, 360)."""
    if math.isnan(deg):
        return deg
    r = deg % 360.0
    return 0.0 if r >= 360.0 else r


@vectorize(["float64(float64)"], cache=True)
def heading_deg(psi: float) -> float:  # pragma: no cover - compiled
    """Heading [rad] as compass degrees in [0, 360)."""
    if math.isnan(psi):
        return psi
    r = math.degrees(psi) % 360.0
    return 0.0 if r >= 360.0 else r
