"""First-order Nomoto steering with a simple surge model: the teaching and fast model.

Steering (K. Nomoto et al. 1957; Fossen 2011, *Handbook of Marine Craft Hydrodynamics and Motion
Control*, ch. 7.2), with the gain and time constant scaled with speed through their
nondimensional values ``K' = K L / U`` and ``T' = T U / L``::

    T r' + r = K delta,      K = K' u / L,      T = T' L / max(|u|, 0.1 u_max)

(``u`` signed in ``K``, so the rudder acts the other way astern; the floor on the speed in ``T``
lets a stopped ship's yaw rate die away.)  The presets give ``K`` [1/s] and ``T`` [s] at a
reference speed ``u_ref`` [m/s] (``model_params``: ``nomoto_k_per_s``, ``nomoto_t_s``,
``nomoto_u_ref_mps``), or ``K'`` and ``T'`` directly (``nomoto_k_prime``, ``nomoto_t_prime``).

Surge, as the thesis model (Hupponen 2020, 4.4.1)::

    M u' = K_pt n |n| D_p^4 - b_d M u |u| - K_rd A_rd u |u| delta sin(delta)

with ``b_d = K_pt n_max^2 D_p^4 / (M u_max^2)`` unless ``drag_coef`` is given, so full ahead
holds ``speed_max``; the rudder term is the rudder's drag, which slows the ship in a turn.

No sway: ``v = 0`` and the position reference point is the pivot point, a third of the length
behind the bow (as the thesis model).  Kinematics ``x' = u cos psi``, ``y' = u sin psi``,
``psi' = r``.  Speed is clipped to ``[speed_min, speed_max]``.  Integration: RK4 with the actuators
at their rate limits, held at the sub-step's midpoint; sub-steps at most a quarter of the fastest
time constant (``T`` and ``1 / (2 b_d u_max)`` at full speed).

Examples:
    >>> from shiplab import presets
    >>> from shiplab.physics.models import get_model
    >>> coef = get_model("nomoto").coefficients(presets.load("mariner_nomoto").ship)
    >>> round(coef["nomoto_k_prime"], 3), round(coef["nomoto_t_prime"], 3)
    (3.858, 5.146)
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any

import numpy as np
from numba import njit

from shiplab.core.layout import C, F, ShipStatus
from shiplab.core.units import KNOT
from shiplab.physics.bridge import bridge_substep, load_ship, speed_control, store_ship
from shiplab.physics.integrate import rk4_step
from shiplab.physics.models.sea import advance_in_sea
from shiplab.physics.sea import Sea, sea_leeway
from shiplab.physics.shallow import resistance_factor, yaw_damping_factor

__all__ = ["COEF_NAMES", "KIND", "NomotoModel"]

KIND = 2  # compiled-model id in the fused step kernel
COEF_NAMES = (
    "nomoto_k_prime",
    "nomoto_t_prime",
    "prop_coef",
    "prop_diameter_m",
    "drag_coef",
    "rudder_coef",
    "rudder_area_m2",
    "u_floor_mps",
)
KP, TP, KPT, DP, BD, KRD, ARD, UFLOOR = (C.COEF0 + k for k in range(len(COEF_NAMES)))
SUBSTEP_FRACTION = 0.25
U_FLOOR_FRACTION = 0.1  # T uses max(|u|, U_FLOOR_FRACTION * u_max)


@njit(cache=True, inline="always")
def _coefs(tb: np.ndarray, i: int) -> tuple[float, ...]:
    """Ship ``i``'s coefficients of :func:`_derivs_of`, its per-ship products worked out.

    ``(M, L, K', T' L, u_floor, f_N, K_pt, D_p^4, b_d f_R M, K_rd A_rd)`` (``f_N``, ``f_R``: the
    shallow-water factors of :mod:`shiplab.physics.shallow`, 1.0 in deep water), each the same
    expression, and so the same bits, as the equations of the module docstring evaluate.
    """
    m = tb[C.MASS, i]
    length = tb[C.LENGTH, i]
    return (
        m,
        length,
        tb[KP, i],
        tb[TP, i] * length,
        tb[UFLOOR, i],
        yaw_damping_factor(tb, i),
        tb[KPT, i],
        tb[DP, i] ** 4,
        tb[BD, i] * resistance_factor(tb, i) * m,
        tb[KRD, i] * tb[ARD, i],
    )


@njit(cache=True, inline="always")
def _derivs_of(
    psi: float, u: float, r: float, delta: float, n: float, k: tuple[float, ...]
) -> tuple[float, float, float, float, float, float]:
    """``(x', y', psi', u', v', r')`` (no sway: ``v' = 0``), ``k`` of :func:`_coefs`.

    ``delta`` [rad] and ``n`` [rev/s] are held within the sub-step.
    """
    m, length, k_prime, t_l, u_floor, f_n, kpt, dp4, drag_m, rudder = k
    gain = k_prime * u / length
    t = t_l / max(abs(u), u_floor)
    dr = (gain * delta - f_n * r) / t  # K / f, T / f in shallow water
    thrust = kpt * n * abs(n) * dp4
    drag = drag_m * u * abs(u)
    rudder_drag = rudder * u * abs(u) * delta * math.sin(delta)
    du = (thrust - drag - rudder_drag) / m
    return u * math.cos(psi), u * math.sin(psi), r, du, 0.0, dr


@njit(cache=True, inline="always")
def _derivs(
    psi: float, u: float, v: float, r: float, args: tuple[float, float, np.ndarray, int]
) -> tuple[float, float, float, float, float, float]:
    """``(x', y', psi', u', v', r')`` of ship ``i`` (no sway: ``v`` is 0 and ``v' = 0``).

    ``args = (delta, n, tb, i)``, held within the sub-step (:func:`_derivs_of`).
    """
    delta, n, tb, i = args
    return _derivs_of(psi, u, r, delta, n, _coefs(tb, i))


@njit(cache=True)
def advance_ship(d: np.ndarray, tb: np.ndarray, i: int, dt: float) -> None:
    """Advance sailing Nomoto ship ``i`` of the fresh array ``d`` by ``dt`` seconds (in place)."""
    n_sub = max(1, int(math.ceil(dt / tb[C.MAX_SUBSTEP, i] - 1e-9)))  # noqa: RUF046
    h = dt / n_sub
    x, y, psi, u, _, r, delta, n, integ, rudder_order, n_order, heading_order, speed_order = (
        load_ship(d, i)
    )
    v = 0.0  # no sway
    for _ in range(n_sub):
        n_cmd = math.nan if math.isnan(speed_order) else speed_control(u, speed_order, tb, i)
        delta, n, dm, nm, integ, rudder_order, n_order = bridge_substep(
            psi, r, u, delta, n, integ, rudder_order, n_order, heading_order, n_cmd, h, tb, i
        )
        x, y, psi, u, v, r = rk4_step(_derivs, h, x, y, psi, u, v, r, (dm, nm, tb, i))
        u = min(max(u, tb[C.U_MIN, i]), tb[C.U_MAX, i])
    store_ship(d, i, x, y, psi, u, 0.0, r, delta, n, integ, rudder_order, n_order)


@njit(cache=True, inline="always")
def _derivs_env(
    psi: float, u: float, v: float, r: float, args: tuple[Any, ...]
) -> tuple[float, float, float, float, float, float]:
    """:func:`_derivs` at the velocity through the water, with current, wind and waves.

    ``args = (delta, n, k, cur_n, cur_e, du_load, dr_load, v_lw)``, held within the sub-step
    (:func:`_hold_env`; ``k`` of :func:`_coefs`, read once per step).  Surge takes
    ``du_load = X / M``; yaw ``T r' + r = K delta + T N / I_z``, ``dr_load = N / I_z``
    (``I_z = M L^2 / 12``, the yaw damping moment is then ``I_z r / T``); the sway ``v`` (0 in
    calm water) relaxes to the leeway ``v_lw`` (:func:`~shiplab.physics.sea.leeway`)
    with the time constant ``T``.
    """
    delta, n, k, cur_n, cur_e, du_load, dr_load, v_lw = args
    _, _, dpsi, du, _, dr = _derivs_of(psi, u, r, delta, n, k)
    t = k[3] / max(abs(u), k[4])
    du += du_load
    dr += dr_load
    dv = (v_lw - v) / t
    c = math.cos(psi)
    s = math.sin(psi)
    return u * c - v * s + cur_n, u * s + v * c + cur_e, dpsi, du, dv, dr


@njit(cache=True, inline="always")
def _hold_env(
    tb: np.ndarray, i: int, k: tuple[float, ...], sea: Sea, u: float, dm: float, nm: float,
    cur_n: float, cur_e: float, fx: float, fy: float, fn: float,
) -> tuple[Any, ...]:  # fmt: skip
    """What :func:`_derivs_env` holds within a sub-step: the loads' accelerations, the leeway.

    The ``hold`` of :func:`~shiplab.physics.models.sea.advance_in_sea`; ``k`` is
    :func:`_coefs`.
    """
    m = k[0]
    length = k[1]
    du_load = fx / m
    dr_load = fn * 12.0 / (m * length * length)
    return (dm, nm, k, cur_n, cur_e, du_load, dr_load, sea_leeway(sea, u, fy))


@njit(cache=True)
def advance_ship_env(
    d: np.ndarray, tb: np.ndarray, et: np.ndarray, g: np.ndarray, t: float, i: int, dt: float
) -> None:
    """:func:`advance_ship` in current, wind and waves (``ShipParams.env``, ``env_grid``).

    The shared sub-step loop :func:`~shiplab.physics.models.sea.advance_in_sea` with this
    model's speed controller and :func:`_hold_env`, :func:`_derivs_env`.
    """
    advance_in_sea(d, tb, et, g, t, i, dt, _coefs(tb, i), speed_control, _hold_env, _derivs_env)


@njit(cache=True)
def advance_group(d: np.ndarray, tb: np.ndarray, index: np.ndarray, dt: float) -> None:
    """Advance the sailing ships ``index`` (the path for models stepped from Python)."""
    for j in range(index.size):
        i = index[j]
        if d[F.STATUS, i] == ShipStatus.SAILING:
            advance_ship(d, tb, i, dt)


class NomotoModel:
    """First-order Nomoto steering with the thesis's surge (see the module docstring)."""

    name: str = "nomoto"
    kind: int = KIND
    coef_names: tuple[str, ...] = COEF_NAMES
    bow_fraction: float = 1.0 / 3.0

    def coefficients(self, ship: Mapping[str, Any]) -> dict[str, float]:
        """Nomoto indices (nondimensional) and surge coefficients (SI) of one ship."""
        mp = {k: float(v) for k, v in (ship.get("model_params") or {}).items()}
        known = {
            "nomoto_k_prime",
            "nomoto_t_prime",
            "nomoto_k_per_s",
            "nomoto_t_s",
            "nomoto_u_ref_mps",
        }
        unknown = sorted(set(mp) - known)
        if unknown:
            raise ValueError(f"unknown Nomoto model_params {unknown}; known: {sorted(known)}")
        length = float(ship["length_m"])
        u_max = float(ship["speed_max_kn"]) * KNOT
        if "nomoto_k_prime" in mp and "nomoto_t_prime" in mp:
            k_prime, t_prime = mp["nomoto_k_prime"], mp["nomoto_t_prime"]
        elif {"nomoto_k_per_s", "nomoto_t_s"} <= set(mp):
            u_ref = mp.get("nomoto_u_ref_mps", u_max)
            k_prime = mp["nomoto_k_per_s"] * length / u_ref
            t_prime = mp["nomoto_t_s"] * u_ref / length
        else:
            raise ValueError(
                "the Nomoto model needs model_params nomoto_k_prime and nomoto_t_prime, or "
                "nomoto_k_per_s and nomoto_t_s (with nomoto_u_ref_mps)"
            )
        mass = float(ship["mass_t"]) * 1000.0
        kpt = float(ship["prop_coef"])
        dp = float(ship["prop_diameter_m"])
        n_max = float(ship["rpm_max"]) / 60.0
        drag = ship.get("drag_coef")
        if drag is None:
            drag = kpt * n_max**2 * dp**4 / (mass * u_max**2)
        return {
            "nomoto_k_prime": float(k_prime),
            "nomoto_t_prime": float(t_prime),
            "prop_coef": kpt,
            "prop_diameter_m": dp,
            "drag_coef": float(drag),
            "rudder_coef": float(ship["rudder_coef"]),
            "rudder_area_m2": float(ship["rudder_area_m2"]),
            "u_floor_mps": U_FLOOR_FRACTION * max(u_max, 0.1),
        }

    def derived(self, coef: Mapping[str, float], common: Mapping[str, float]) -> dict[str, float]:
        """Controller and integrator data of one ship (its Nomoto K and T at full speed)."""
        length = common["length"]
        u_ref = max(common["u_max"], 0.1)
        t_ref = coef["nomoto_t_prime"] * length / u_ref
        surge_rate = 2.0 * coef["drag_coef"] * max(u_ref, abs(common["u_min"]))
        fastest = max(1.0 / abs(t_ref), surge_rate, 1e-9)
        return {
            "max_substep": SUBSTEP_FRACTION / fastest,
            "nomoto_k": coef["nomoto_k_prime"] * u_ref / length,
            "nomoto_t": t_ref,
            "u_ref": u_ref,
            "k_exp": 1.0,
            "t_exp": -1.0,
            "n_per_u": self.steady_revolutions(coef, common, 1.0),
        }

    def steady_revolutions(
        self, coef: Mapping[str, float], common: Mapping[str, float], speed: float
    ) -> float:
        """Propeller revolutions [rev/s] that hold ``speed`` [m/s] straight ahead."""
        return speed * math.sqrt(
            coef["drag_coef"] * common["mass"] / (coef["prop_coef"] * coef["prop_diameter_m"] ** 4)
        )

    def advance(self, data: np.ndarray, table: np.ndarray, index: np.ndarray, dt: float) -> None:
        """Advance the sailing Nomoto ships ``index`` by ``dt`` seconds, in place on ``data``."""
        advance_group(data, table, index, dt)
