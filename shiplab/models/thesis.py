"""The thesis's ship model (Hupponen 2020, ch. 4.4, after Ueng et al. 2008), with consistent units.

Surge, with thrust from the propeller against the water's drag (4.4.1)::

    M du/dt = F_p - R - X_rudder
    F_p = K_pt * n |n| * D_p^4          thrust [N]; n [rev/s], D_p [m], K_pt [kg/m^3]
    R   = b_d * M * u |u|               hull drag [N]; b_d [1/m], M [kg]
    X_rudder = F_r * sin(delta)         drag of the rudder's normal force [N]

Yaw, with the rudder force turning the ship against the water's resistance (4.4.2)::

    I_z dr/dt = F_r * L/2 - b_y * I_z * r
    F_r = K_rd * A_rd * u |u| * delta   rudder normal force [N]; A_rd [m^2], K_rd [kg/m^3], delta [rad]
    I_z = M * L^2 / 12                  yaw inertia [kg m^2] of a slender hull of length L

Sway is not modelled (4.4.3: only external forces would cause it), so ``v = 0`` and the position
reference point is the ship's pivot point, one third of the length behind the bow (4.3.1), which is
where a turning ship has no sideways velocity.  Kinematics: ``x' = u cos psi``, ``y' = u sin psi``,
``psi' = r``.

Fixes made to the formulas as printed in the thesis, so that the units add up:

1. ``F_r`` is a force, so it enters the yaw equation as a moment through the lever ``L/2`` from
   midships (where ``I_z`` is taken) to the rudder at the stern.
2. ``I_z = M L^2 / 12`` (the text extraction reads "M 2L/12": the square was lost).
3. The propeller law ``K_pt rpm^2 D_p^4`` is used with revolutions per second, as in the standard
   open-water law ``T = rho K_T n^2 D^4``; ``K_pt`` then has the units of a density (``rho K_T``).
4. Squares carry their sign (``n|n|``, ``u|u|``), so reverse thrust, drag astern and the rudder astern
   all act the right way.
5. The rudder's normal force also slows the ship (``X_rudder``), the same term as MMG's
   ``-(1 - t_R) F_N sin(delta)``; the thesis says the speed falls in a turn (5.5.2) but gives no term.
6. Speed is clipped to ``[speed_min, speed_max]`` as the thesis prescribes (4.2).

If ``drag_coef`` is not given it follows from the speed limit: ``b_d = K_pt n_max^2 D_p^4 /
(M u_max^2)``, so full ahead holds exactly ``speed_max``.  If ``yaw_damping_per_s`` is not given it is
``u_max / (2 L)`` (a Nomoto time constant of two ship lengths of travel).

Integration: classical Runge-Kutta (RK4) with the rudder and revolutions moved at their rate limits
and held within each sub-step; sub-steps are at most a quarter of the fastest time constant
(``1 / b_y`` and ``1 / (2 b_d u_max)``), which keeps the 16 m lifeboat accurate at 1 s steps.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any

import numpy as np
from numba import njit

from shiplab._kernels import heading_control, move_toward, speed_control
from shiplab._layout import (
    COEF0,
    DELTA,
    HEADING_INT,
    HEADING_ORDER,
    LENGTH,
    MASS,
    MAX_SUBSTEP,
    N_MAX,
    N_MIN,
    N_ORDER,
    N_RATE,
    PSI,
    RUDDER_MAX,
    RUDDER_ORDER,
    RUDDER_RATE,
    SAILING,
    SPEED_ORDER,
    STATUS,
    U_MAX,
    U_MIN,
    N,
    R,
    U,
    V,
    X,
    Y,
)
from shiplab.units import KNOT

KIND = 0  # compiled-model id in the fused step kernel
KPT, DP, BD, KRD, ARD, BY = (COEF0 + k for k in range(6))
COEF_NAMES = (
    "prop_coef",
    "prop_diameter_m",
    "drag_coef",
    "rudder_coef",
    "rudder_area_m2",
    "yaw_damping_per_s",
)
SUBSTEP_FRACTION = 0.25


@njit(cache=True, inline="always")
def _derivs(
    psi: float, u: float, r: float, delta: float, n: float, tb: np.ndarray, i: int
) -> tuple[float, float, float, float, float]:
    m = tb[MASS, i]
    length = tb[LENGTH, i]
    thrust = tb[KPT, i] * n * abs(n) * tb[DP, i] ** 4
    drag = tb[BD, i] * m * u * abs(u)
    f_rudder = tb[KRD, i] * tb[ARD, i] * u * abs(u) * delta
    du = (thrust - drag - f_rudder * math.sin(delta)) / m
    iz = m * length * length / 12.0
    dr = f_rudder * 0.5 * length / iz - tb[BY, i] * r
    return u * math.cos(psi), u * math.sin(psi), r, du, dr


@njit(cache=True)
def advance_ship(d: np.ndarray, tb: np.ndarray, i: int, dt: float) -> None:
    """Advance sailing ship ``i`` of the fresh array ``d`` by ``dt`` seconds (in place)."""
    n_sub = max(1, int(math.ceil(dt / tb[MAX_SUBSTEP, i] - 1e-9)))  # noqa: RUF046
    h = dt / n_sub
    x = d[X, i]
    y = d[Y, i]
    psi = d[PSI, i]
    u = d[U, i]
    r = d[R, i]
    delta = d[DELTA, i]
    n = d[N, i]
    integ = d[HEADING_INT, i]
    rudder_order = d[RUDDER_ORDER, i]
    n_order = d[N_ORDER, i]
    heading_order = d[HEADING_ORDER, i]
    speed_order = d[SPEED_ORDER, i]
    lim = tb[RUDDER_MAX, i]
    for _ in range(n_sub):
        cmd, integ = heading_control(psi, r, u, heading_order, integ, h, tb, i)
        if not math.isnan(cmd):
            rudder_order = cmd
        if not math.isnan(speed_order):
            n_order = speed_control(u, speed_order, tb, i)
        delta0 = delta
        n0 = n
        delta = min(max(move_toward(delta, rudder_order, tb[RUDDER_RATE, i], h), -lim), lim)
        n = min(max(move_toward(n, n_order, tb[N_RATE, i], h), tb[N_MIN, i]), tb[N_MAX, i])
        dm = 0.5 * (delta0 + delta)  # actuators at the sub-step's midpoint
        nm = 0.5 * (n0 + n)
        k1 = _derivs(psi, u, r, dm, nm, tb, i)
        k2 = _derivs(psi + 0.5 * h * k1[2], u + 0.5 * h * k1[3], r + 0.5 * h * k1[4], dm, nm, tb, i)
        k3 = _derivs(psi + 0.5 * h * k2[2], u + 0.5 * h * k2[3], r + 0.5 * h * k2[4], dm, nm, tb, i)
        k4 = _derivs(psi + h * k3[2], u + h * k3[3], r + h * k3[4], dm, nm, tb, i)
        x += h / 6.0 * (k1[0] + 2.0 * k2[0] + 2.0 * k3[0] + k4[0])
        y += h / 6.0 * (k1[1] + 2.0 * k2[1] + 2.0 * k3[1] + k4[1])
        psi += h / 6.0 * (k1[2] + 2.0 * k2[2] + 2.0 * k3[2] + k4[2])
        u += h / 6.0 * (k1[3] + 2.0 * k2[3] + 2.0 * k3[3] + k4[3])
        r += h / 6.0 * (k1[4] + 2.0 * k2[4] + 2.0 * k3[4] + k4[4])
        u = min(max(u, tb[U_MIN, i]), tb[U_MAX, i])
    d[X, i] = x
    d[Y, i] = y
    d[PSI, i] = psi
    d[U, i] = u
    d[V, i] = 0.0
    d[R, i] = r
    d[DELTA, i] = delta
    d[N, i] = n
    d[HEADING_INT, i] = integ
    d[RUDDER_ORDER, i] = rudder_order
    d[N_ORDER, i] = n_order


@njit(cache=True)
def advance_group(d: np.ndarray, tb: np.ndarray, index: np.ndarray, dt: float) -> None:
    """Advance the sailing ships ``index`` (the path for models stepped from Python)."""
    for j in range(index.size):
        i = index[j]
        if d[STATUS, i] == SAILING:
            advance_ship(d, tb, i, dt)


class ThesisModel:
    """The thesis's surge-yaw model (see the module docstring for equations, units and fixes)."""

    name: str = "thesis"
    kind: int = KIND
    coef_names: tuple[str, ...] = COEF_NAMES
    bow_fraction: float = 1.0 / 3.0

    def coefficients(self, ship: Mapping[str, Any]) -> dict[str, float]:
        mass = float(ship["mass_t"]) * 1000.0
        length = float(ship["length_m"])
        kpt = float(ship["prop_coef"])
        dp = float(ship["prop_diameter_m"])
        n_max = float(ship["rpm_max"]) / 60.0
        u_max = float(ship["speed_max_kn"]) * KNOT
        drag = ship.get("drag_coef")
        if drag is None:
            drag = kpt * n_max**2 * dp**4 / (mass * u_max**2)
        yaw = ship.get("yaw_damping_per_s")
        if yaw is None:
            yaw = u_max / (2.0 * length)
        return {
            "prop_coef": kpt,
            "prop_diameter_m": dp,
            "drag_coef": float(drag),
            "rudder_coef": float(ship["rudder_coef"]),
            "rudder_area_m2": float(ship["rudder_area_m2"]),
            "yaw_damping_per_s": float(yaw),
        }

    def derived(self, coef: Mapping[str, float], common: Mapping[str, float]) -> dict[str, float]:
        mass = common["mass"]
        length = common["length"]
        u_ref = max(common["u_max"], 0.1)
        c_yaw = 6.0 * coef["rudder_coef"] * coef["rudder_area_m2"] / (mass * length)
        b_y = coef["yaw_damping_per_s"]
        rudder_drag = (
            coef["rudder_coef"] * coef["rudder_area_m2"] * 0.62 / mass
        )  # delta*sin(delta) at 35 deg
        surge_rate = 2.0 * (coef["drag_coef"] + rudder_drag) * max(u_ref, abs(common["u_min"]))
        fastest = max(b_y, surge_rate, 1e-9)
        return {
            "max_substep": SUBSTEP_FRACTION / fastest,
            "nomoto_k": c_yaw * u_ref**2 / b_y,
            "nomoto_t": 1.0 / b_y,
            "u_ref": u_ref,
            "k_exp": 2.0,
            "t_exp": 0.0,
            "n_per_u": math.sqrt(
                coef["drag_coef"] * mass / (coef["prop_coef"] * coef["prop_diameter_m"] ** 4)
            ),
        }

    def steady_revolutions(
        self, coef: Mapping[str, float], common: Mapping[str, float], speed: float
    ) -> float:
        n_per_u = math.sqrt(
            coef["drag_coef"] * common["mass"] / (coef["prop_coef"] * coef["prop_diameter_m"] ** 4)
        )
        return n_per_u * speed

    def advance(self, data: np.ndarray, table: np.ndarray, index: np.ndarray, dt: float) -> None:
        advance_group(data, table, index, dt)
