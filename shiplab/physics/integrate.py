"""The one integrator of the ship models: a classical Runge-Kutta (RK4) step, compiled.

Every model integrates the same planar rigid-body state, position and heading in the earth frame
and velocities in the body frame (x north, y east [m]; heading ``psi`` [rad] clockwise from
north; surge ``u``, sway ``v`` [m/s]; yaw rate ``r`` [rad/s])::

    s = (x, y, psi, u, v, r),   s' = f(psi, u, v, r; args)
    k1 = f(s),  k2 = f(s + h/2 k1),  k3 = f(s + h/2 k2),  k4 = f(s + h k3)
    s(t + h) = s + h/6 (k1 + 2 k2 + 2 k3 + k4)

The derivative ``f`` is a model's own compiled function ``f(psi, u, v, r, args) -> (x', y', psi',
u', v', r')``; ``args`` is one tuple of what the model holds fixed within the sub-step (the
actuators at the sub-step's midpoint, its coefficients).  ``f`` does not depend on ``x`` and
``y`` (open water has no position-dependent force).  A model without sway passes ``v = 0`` and
returns ``v' = 0``, so ``v`` stays 0.

:func:`rk4_step` is inlined into the caller (``inline="always"``), where ``f`` resolves to the
model's function and is inlined too: the step compiles to the same code as the RK4 each model
used to write out, and gives the same bits.  (numba's inliner takes no ``*args``, hence the one
``args`` tuple.)

Examples:
    >>> import math
    >>> from numba import njit
    >>> @njit
    ... def turn(psi, u, v, r, args):  # constant speed and yaw rate
    ...     return u * math.cos(psi), u * math.sin(psi), r, 0.0, 0.0, 0.0
    >>> @njit
    ... def quarter_circle(h, n):
    ...     x = y = psi = v = 0.0
    ...     u, r = 1.0, 0.5 * math.pi  # a quarter circle of radius u / r = 2 / pi in 1 s
    ...     for _ in range(n):
    ...         x, y, psi, u, v, r = rk4_step(turn, h, x, y, psi, u, v, r, ())
    ...     return x, y, psi
    >>> [round(c, 6) for c in quarter_circle(0.01, 100)]
    [0.63662, 0.63662, 1.570796]
"""

from __future__ import annotations

from typing import Any

from numba import njit

__all__ = ["rk4_step"]


@njit(cache=True, inline="always")
def rk4_step(
    f: Any,
    h: float,
    x: float,
    y: float,
    psi: float,
    u: float,
    v: float,
    r: float,
    args: tuple[Any, ...],
) -> tuple[float, float, float, float, float, float]:
    """``(x, y, psi, u, v, r)`` one classical RK4 step of ``h`` seconds later under ``f``.

    Args:
        f: compiled derivative ``f(psi, u, v, r, args)`` ->
            ``(x', y', psi', u', v', r')`` [m/s, m/s, rad/s, m/s^2, m/s^2, rad/s^2].
        h: step [s].
        x: north position [m].
        y: east position [m].
        psi: heading [rad].
        u: surge [m/s].
        v: sway [m/s].
        r: yaw rate [rad/s].
        args: what ``f`` holds fixed within the step, passed through.
    """
    k1 = f(psi, u, v, r, args)
    k2 = f(
        psi + 0.5 * h * k1[2], u + 0.5 * h * k1[3], v + 0.5 * h * k1[4], r + 0.5 * h * k1[5], args
    )
    k3 = f(
        psi + 0.5 * h * k2[2], u + 0.5 * h * k2[3], v + 0.5 * h * k2[4], r + 0.5 * h * k2[5], args
    )
    k4 = f(psi + h * k3[2], u + h * k3[3], v + h * k3[4], r + h * k3[5], args)
    x += h / 6.0 * (k1[0] + 2.0 * k2[0] + 2.0 * k3[0] + k4[0])
    y += h / 6.0 * (k1[1] + 2.0 * k2[1] + 2.0 * k3[1] + k4[1])
    psi += h / 6.0 * (k1[2] + 2.0 * k2[2] + 2.0 * k3[2] + k4[2])
    u += h / 6.0 * (k1[3] + 2.0 * k2[3] + 2.0 * k3[3] + k4[3])
    v += h / 6.0 * (k1[4] + 2.0 * k2[4] + 2.0 * k3[4] + k4[4])
    r += h / 6.0 * (k1[5] + 2.0 * k2[5] + 2.0 * k3[5] + k4[5])
    return x, y, psi, u, v, r
