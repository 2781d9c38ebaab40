"""What the classical agents compute about their ship and the others: shared, vectorised helpers.

Own-ship motion is predicted with the closed loop of the step kernel's heading controller
(critically damped, natural frequency ``wn = 0.5 u / L``,
:func:`shiplab.physics.bridge.heading_control`): after a new heading set-point the heading error
decays as ``e(t) = e0 (1 + wn t) exp(-wn t)``, with the turn rate capped at the hard-over rate
``K(u) delta_max`` of the Nomoto model.  Other ships keep their velocity over ground.
"""

from __future__ import annotations

import math

import numpy as np

from shiplab.core.angles import wrap_2pi_float, wrap_pi
from shiplab.core.layout import C, F
from shiplab.core.state import ShipParams, ShipStatus, SimState
from shiplab.physics.bridge import OMEGA_PER_U_L

__all__ = ["Scene", "predict_tracks", "route_heading", "scene", "track_distances"]


def _mates(params: ShipParams) -> list[np.ndarray]:
    """Per ship, the indices of the other ships of its scenario (cached on the params object)."""
    cached = params.__dict__.get("_agent_mates")
    if cached is None:
        scen = params.scenario
        cached = [
            np.nonzero((scen == scen[i]) & (np.arange(scen.size) != i))[0] for i in range(scen.size)
        ]
        params.__dict__["_agent_mates"] = cached
    return cached


class Scene:
    """One ship and the other ships of its scenario at one instant (arrays, SI).

    Attributes:
        index: the own ship.
        others: ``(n_t,)`` indices of the other ships.
        pos: ``(2,)`` own position [m]; ``psi`` heading [rad]; ``u`` surge [m/s] (at least 0.1).
        vel: ``(2,)`` own velocity over ground [m/s].
        length: own length [m]; ``wn`` closed-loop heading bandwidth [rad/s]; ``r_max`` hard-over
            turn rate [rad/s].
        t_pos, t_vel: ``(n_t, 2)`` positions [m] and velocities [m/s] of the others.
        t_psi: ``(n_t,)`` their headings [rad]; ``t_length`` their lengths [m].
    """

    def __init__(self, state: SimState, index: int):
        d = state.data
        tb = state.params.table
        i = index
        self.index = i
        self.others = o = _mates(state.params)[i]
        psi = float(d[F.PSI, i])
        u_raw, v_raw = float(d[F.U, i]), float(d[F.V, i])
        c, s = math.cos(psi), math.sin(psi)
        self.pos = np.array([d[F.X, i], d[F.Y, i]])
        self.psi = psi
        self.u = max(u_raw, 0.1)
        self.vel = np.array([u_raw * c - v_raw * s, u_raw * s + v_raw * c])
        self.length = float(tb[C.LENGTH, i])
        self.wn = OMEGA_PER_U_L * self.u / self.length
        u_ref = float(tb[C.U_REF, i])
        speed = max(self.u, 0.25 * u_ref)
        k = float(tb[C.NOMOTO_K, i]) * (speed / u_ref) ** float(tb[C.K_EXP, i])
        self.r_max = k * float(tb[C.RUDDER_MAX, i])
        sub = d[:, o]
        self.t_pos = sub[F.X : F.Y + 1].T
        t_psi = sub[F.PSI]
        ct, st = np.cos(t_psi), np.sin(t_psi)
        moving = sub[F.STATUS] == ShipStatus.SAILING
        tu, tv = sub[F.U] * moving, sub[F.V] * moving
        self.t_vel = np.column_stack([tu * ct - tv * st, tu * st + tv * ct])
        self.t_psi = t_psi
        self.t_length = tb[C.LENGTH, o]


def scene(state: SimState, index: int) -> Scene:
    """The :class:`Scene` of ship ``index``."""
    return Scene(state, index)


def route_heading(state: SimState, index: int) -> float | None:
    """Bearing [rad] from ship ``index`` to the route point it steers for; None without a route."""
    p = state.params
    if p.table[C.N_ROUTE, index] <= 0:
        return None
    k = int(state.data[F.WAYPOINT, index])
    dx = p.route[index, k, 0] - state.data[F.X, index]
    dy = p.route[index, k, 1] - state.data[F.Y, index]
    return wrap_2pi_float(math.atan2(dy, dx))


def predict_tracks(
    sc: Scene, headings: np.ndarray, times: np.ndarray, speed: float | None = None
) -> np.ndarray:
    """``(n_cand, n_times, 2)`` predicted own positions [m] after ordering each heading [rad].

    ``times`` ``(n_times,)`` [s] start at 0 and are evenly spaced.
    """
    u = sc.u if speed is None else speed
    e0 = wrap_pi(sc.psi - np.asarray(headings, dtype=np.float64))[:, None]  # (m, 1)
    wt = sc.wn * times
    decay = (1.0 + wt) * np.exp(-wt)  # (n_times,)
    cap = sc.r_max * times
    change = np.clip(e0 * (1.0 - decay), -cap, cap)  # turn-rate cap
    psi = sc.psi - change
    dt = float(times[1] - times[0]) if times.size > 1 else 0.0
    out = np.empty((*psi.shape, 2))
    out[..., 0] = np.cos(psi)
    out[..., 1] = np.sin(psi)
    out *= u * dt
    travelled = np.cumsum(out, axis=1)
    travelled -= out  # left Riemann sum, starts at 0
    travelled += sc.pos
    return travelled


def track_distances(sc: Scene, tracks: np.ndarray, times: np.ndarray) -> np.ndarray:
    """``(n_cand, n_t, n_times)`` distances [m] from predicted own tracks to the other ships."""
    t_future = sc.t_pos[None, :, None, :] + sc.t_vel[None, :, None, :] * times[None, None, :, None]
    diff = t_future - tracks[:, None, :, :]
    return np.hypot(diff[..., 0], diff[..., 1])
