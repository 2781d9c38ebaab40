"""Fit the first-order Nomoto constants ``K`` and ``T`` to any ship's yaw response.

The fit is output-error least squares (scipy ``least_squares``): it simulates
``T r' + r = K delta`` along the recorded rudder angle ``delta(t)`` (linear between samples,
integrated exactly over each sample interval, from the recorded initial yaw rate) and moves
``K`` and ``T`` until the simulated yaw rate matches the recorded ``r(t)``.  A rudder step or a
zig-zag run both work; the start guess comes from a linear regression of ``r'`` on ``r`` and
``delta`` (equation-error fit).

Speed can change during a run (a ship slows in a turn).  With ``speed_exponents = (a, b)`` the
model is ``K(t) = K (u / u_ref)^a``, ``T(t) = T (u / u_ref)^b`` with the recorded surge speed:
``(1, -1)`` is Nomoto's usual scaling ``K = K' U / L``, ``T = T' L / U`` (shiplab's Nomoto and
MMG models), ``(2, 0)`` the thesis model's (``K ~ u^2``, ``T = 1 / b_y``).  The default ``(0, 0)``
fits constant ``K`` and ``T``.

Examples:
    >>> import numpy as np
    >>> t = np.arange(0.0, 300.0, 1.0)
    >>> delta = np.full_like(t, 0.1)
    >>> r = 0.05 * 0.1 * (1.0 - np.exp(-t / 40.0))   # K = 0.05 1/s, T = 40 s
    >>> fit = fit_nomoto(t, delta, r)
    >>> round(fit.k, 4), round(fit.t, 2)
    (0.05, 40.0)
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from shiplab.core.layout import C, F

__all__ = ["NomotoFit", "fit_nomoto", "simulate_nomoto"]


@dataclass(frozen=True)
class NomotoFit:
    """Fitted first-order Nomoto constants.

    Attributes:
        k: gain ``K`` [1/s] at ``u_ref`` (yaw rate per rudder angle, rad/s per rad).
        t: time constant ``T`` [s] at ``u_ref``.
        u_ref: reference speed [m/s] of ``k`` and ``t`` (NaN when no speed was given).
        k_prime: ``K L / u_ref`` (NaN without a length and speed).
        t_prime: ``T u_ref / L`` (NaN without a length and speed).
        rms: root-mean-square yaw-rate residual [rad/s].
        n_samples: number of samples fitted.
    """

    k: float
    t: float
    u_ref: float
    k_prime: float
    t_prime: float
    rms: float
    n_samples: int


def simulate_nomoto(
    times: np.ndarray,
    delta: np.ndarray,
    k: float,
    t: float,
    r0: float = 0.0,
    *,
    u: np.ndarray | None = None,
    u_ref: float | None = None,
    speed_exponents: tuple[float, float] = (0.0, 0.0),
) -> np.ndarray:
    """Yaw rate ``(n,)`` [rad/s] of ``T r' + r = K delta`` along ``delta`` ``(n,)`` [rad].

    ``delta`` is linear between the samples ``times`` ``(n,)`` [s]; each interval is integrated
    exactly, with ``K`` and ``T`` scaled on the interval's mean speed when ``u`` ``(n,)`` [m/s] is
    given (see the module docstring).
    """
    times = np.asarray(times, dtype=float)
    delta = np.asarray(delta, dtype=float)
    dt = np.diff(times)
    slope = np.diff(delta) / dt
    if u is not None:
        um = 0.5 * (np.asarray(u, dtype=float)[1:] + np.asarray(u, dtype=float)[:-1])
        ratio = np.maximum(np.abs(um), 1e-9) / float(u_ref if u_ref is not None else u[0])
        ks = k * ratio ** speed_exponents[0]
        ts = t * ratio ** speed_exponents[1]
    else:
        ks = np.full(dt.shape, k)
        ts = np.full(dt.shape, t)
    phi = np.exp(-dt / ts)
    # r(t_k + dt) = K d_{k+1} - K T s + (r_k - K d_k + K T s) exp(-dt / T)
    a = ks * delta[1:] - ks * ts * slope
    b = -ks * delta[:-1] + ks * ts * slope
    out = np.empty(times.shape)
    out[0] = r0
    rk = r0
    for j in range(dt.size):
        rk = a[j] + (rk + b[j]) * phi[j]
        out[j + 1] = rk
    return out


def _arrays(
    data: Any, delta: Any, r: Any, u: Any, ship: int
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray | None, float]:
    if hasattr(data, "stack") and hasattr(data, "times"):  # a Trajectory
        stack = data.stack
        length = float(data.params.table[C.LENGTH, ship])
        return (
            np.asarray(data.times, dtype=float),
            stack[:, F.DELTA, ship].astype(float),
            stack[:, F.R, ship].astype(float),
            stack[:, F.U, ship].astype(float),
            length,
        )
    if delta is None or r is None:
        raise TypeError("fit_nomoto takes a Trajectory, or times, delta and r arrays")
    times = np.asarray(data, dtype=float)
    d = np.asarray(delta, dtype=float)
    rr = np.asarray(r, dtype=float)
    uu = None if u is None else np.asarray(u, dtype=float)
    if not (times.shape == d.shape == rr.shape) or (uu is not None and uu.shape != times.shape):
        raise ValueError("times, delta, r (and u) must have the same shape (n,)")
    return times, d, rr, uu, math.nan


def fit_nomoto(
    data: Any,
    delta: Any = None,
    r: Any = None,
    *,
    u: Any = None,
    ship: int = 0,
    length: float | None = None,
    u_ref: float | None = None,
    speed_exponents: tuple[float, float] = (0.0, 0.0),
) -> NomotoFit:
    """Fit ``K`` and ``T`` of ``T r' + r = K delta`` to a recorded yaw response.

    Args:
        data: a :class:`shiplab.Trajectory` (then ship ``ship``'s rudder, yaw rate, speed and
            length are read from it), or the sample times ``(n,)`` [s].
        delta: ``(n,)`` rudder angle [rad], positive to starboard (with a times array).
        r: ``(n,)`` yaw rate [rad/s], positive to starboard (with a times array).
        u: ``(n,)`` surge speed [m/s]; needed for ``speed_exponents`` other than ``(0, 0)``.
        ship: ship index in a trajectory.
        length: ship length [m] for ``K'`` and ``T'`` (read from a trajectory).
        u_ref: reference speed [m/s] of the fitted ``K`` and ``T``; default the first speed.
        speed_exponents: ``(a, b)`` with ``K ~ u^a``, ``T ~ u^b`` during the run.

    Returns:
        The fitted :class:`NomotoFit`.

    Raises:
        ValueError: fewer than 4 samples, or no rudder activity to fit.
    """
    times, d, rr, uu, length_t = _arrays(data, delta, r, u, ship)
    if length is None:
        length = length_t
    if times.size < 4:
        raise ValueError("fit_nomoto needs at least 4 samples")
    if not np.any(np.abs(d) > 0.0):
        raise ValueError("the rudder never moves: K and T cannot be fitted")
    scaled = speed_exponents != (0.0, 0.0)
    if scaled and uu is None:
        raise ValueError("speed_exponents need the surge speed u")
    ref = float(u_ref) if u_ref is not None else (float(uu[0]) if uu is not None else math.nan)
    u_arg = uu if scaled else None

    # equation-error start: r' = -r / T + (K / T) delta
    rdot = np.gradient(rr, times)
    lhs = np.column_stack([-rr, d])
    (a, b), *_ = np.linalg.lstsq(lhs, rdot, rcond=None)
    span = float(times[-1] - times[0])
    if a > 0.0 and 1.0 / a < 100.0 * span:
        t0, k0 = 1.0 / a, b / a
    else:
        t0 = span / 5.0
        k0 = float(np.dot(d, rr) / max(np.dot(d, d), 1e-300))
    scale_r = max(float(np.max(np.abs(rr))), 1e-12)

    def residual(p: np.ndarray) -> np.ndarray:
        sim = simulate_nomoto(
            times,
            d,
            p[0],
            math.exp(p[1]),
            rr[0],
            u=u_arg,
            u_ref=ref,
            speed_exponents=speed_exponents,
        )
        return (sim - rr) / scale_r

    from scipy.optimize import least_squares  # (scipy.optimize takes 0.2 s to import)

    sol = least_squares(
        residual,
        np.array([k0, math.log(t0)]),
        x_scale=np.array([max(abs(k0), 1e-9), 1.0]),
        xtol=1e-12,
        ftol=1e-12,
        gtol=1e-12,
    )
    k_fit, t_fit = float(sol.x[0]), math.exp(float(sol.x[1]))
    rms = float(np.sqrt(np.mean((sol.fun * scale_r) ** 2)))
    has_lu = length is not None and math.isfinite(length) and math.isfinite(ref) and ref != 0.0
    return NomotoFit(
        k=k_fit,
        t=t_fit,
        u_ref=ref,
        k_prime=k_fit * length / ref if has_lu else math.nan,
        t_prime=t_fit * ref / length if has_lu else math.nan,
        rms=rms,
        n_samples=int(times.size),
    )
