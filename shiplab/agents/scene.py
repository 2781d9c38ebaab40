"""What the classical agents compute about their ship and the others: shared, vectorised helpers.

Own-ship motion is predicted with the closed loop of the step kernel's heading controller
(critically damped, natural frequency ``wn = 0.5 u / L``,
:func:`shiplab.physics.bridge.heading_control`): after a new heading set-point the heading error
decays as ``e(t) = e0 (1 + wn t) exp(-wn t)``, with the turn rate capped at the hard-over rate
``K(u) delta_max`` of the Nomoto model.  A turning ship loses speed: the speed through the water
follows ``u0 / (1 + c r'^2)`` (``r' = r L / u0`` the non-dimensional turn rate) with a lag of
``SPEED_LAG_LENGTHS`` ``L / u0``; ``c`` = :data:`SPEED_LOSS` (from turning trials of the thesis and
MMG models, where ``u / u0`` falls to 0.75 at ``r' = 0.4``; 0 for the Nomoto model, which keeps its
speed).  Other ships keep their velocity over ground.  In a current (the one at each ship,
:func:`shiplab.physics.environment.current_field`) velocities are over ground and the own track
drifts with it; :func:`course_heading` gives the heading that makes good a course.  Land
(:meth:`Scene.land_distances`) is the scenario's :class:`~shiplab.world.World`, queried with the
predicted hull outlines.
"""

from __future__ import annotations

import math

import numpy as np

from shiplab.core.angles import wrap_2pi_float, wrap_pi
from shiplab.core.hull import hull_corners
from shiplab.core.layout import C, F
from shiplab.core.state import ShipParams, ShipStatus, SimState
from shiplab.physics.bridge import OMEGA_PER_U_L
from shiplab.physics.environment import current_field
from shiplab.physics.models import nomoto
from shiplab.sim.environment import world_of
from shiplab.world import _land

__all__ = [
    "SPEED_LOSS",
    "Scene",
    "course_heading",
    "predict_motion",
    "predict_tracks",
    "route_heading",
    "scene",
    "track_distances",
]

#: Speed loss in a turn: ``u_ss / u0 = 1 / (1 + SPEED_LOSS r'^2)`` (0 for the Nomoto model).
SPEED_LOSS = 2.0
#: Time constant of the speed's response to the turn, in ``L / u0``.
SPEED_LAG_LENGTHS = 2.0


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
        width, bow: own breadth and bow distance [m] (the hull outline).
        speed_loss: the coefficient ``c`` of the speed lost in a turn.
        current: ``(2,)`` the current at the own ship [m/s] (north, east; zeros in still water).
        world: the land of the own ship's scenario, or None (open water).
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
        self.width = float(tb[C.WIDTH, i])
        self.bow = float(tb[C.BOW, i])
        self.speed_loss = 0.0 if tb[C.MODEL_KIND, i] == nomoto.KIND else SPEED_LOSS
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
        p = state.params
        self.current = np.zeros(2)
        here = current_field(tb, p.env, p.env_grid, d[F.X][None, :], d[F.Y][None, :])
        if here is not None:  # velocities over ground
            c_n, c_e = here[0][0], here[1][0]
            self.current = np.array([c_n[i], c_e[i]])
            self.vel = self.vel + self.current
            self.t_vel = self.t_vel + np.column_stack([c_n[o], c_e[o]])
        self.world = world_of(p, int(p.scenario[i]))

    def land_distances(
        self, tracks: np.ndarray, psi: np.ndarray, cap: float = math.inf
    ) -> np.ndarray:
        """``tracks.shape[:-1]`` the gaps [m] from the own hull on predicted poses to land.

        Args:
            tracks: ``(..., 2)`` predicted positions [m] (:func:`predict_motion`).
            psi: ``(...)`` the headings there [rad].
            cap: farther land counts as this far [m] (a shorter query).

        Returns:
            Hull-to-land gaps [m], 0 on land; ``cap`` (``inf``) in open water.
        """
        shape = tracks.shape[:-1]
        if self.world is None or self.world.empty:
            return np.full(shape, cap)
        reach = float(np.hypot(*(tracks - self.pos).reshape(-1, 2).T).max()) + self.length
        here = hull_corners(
            np.array([self.pos[0]]), np.array([self.pos[1]]), np.array([self.psi]),
            np.array([self.length]), np.array([self.width]), np.array([self.bow]),
        )  # fmt: skip
        if np.isnan(self.world.hull_distance(here, reach + cap)[0]):
            return np.full(shape, cap)  # no land within reach of any of the tracks
        n = int(np.prod(shape))
        one = np.ones(n)
        corners = hull_corners(
            tracks[..., 0].ravel(), tracks[..., 1].ravel(), psi.ravel(),
            self.length * one, self.width * one, self.bow * one,
        )  # fmt: skip
        # the serial kernel: an agent's few thousand hulls a decision gain nothing from threads
        dist, _ = _land.hull_land_distance(
            np.ascontiguousarray(corners), np.full(n, float(cap)), self.world.kernel_land
        )
        return np.where(np.isfinite(dist), dist, cap).reshape(shape)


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


def course_heading(sc: Scene, course: float) -> float:
    """The heading [rad] that makes good ``course`` [rad] over ground in the own ship's current.

    ``u sin(psi - course)`` cancels the current's cross component; the course itself in still
    water (or when the current is too strong to cancel).
    """
    c_n, c_e = float(sc.current[0]), float(sc.current[1])
    if c_n == 0.0 and c_e == 0.0:
        return course
    cross = -c_n * math.sin(course) + c_e * math.cos(course)  # to starboard of the course
    ratio = cross / sc.u
    if abs(ratio) >= 1.0:
        return course
    return float(wrap_2pi_float(course - math.asin(ratio)))


def predict_motion(
    sc: Scene, headings: np.ndarray, times: np.ndarray, speed: float | None = None
) -> tuple[np.ndarray, np.ndarray]:
    """Predicted own positions ``(n_cand, n_times, 2)`` [m] and headings ``(n_cand, n_times)``.

    After ordering each heading [rad] at ``times`` ``(n_times,)`` [s] (from 0, evenly spaced):
    the heading of the closed loop, the speed ``speed`` (default the present one) less the
    speed lost in the turn, the track drifting with the current (see the module).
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
    if sc.speed_loss > 0.0 and dt > 0.0 and u > 0.0:
        from scipy.signal import lfilter  # a first-order lag along each track

        r_nd = np.abs(np.diff(psi, axis=1, prepend=psi[:, :1])) / dt * sc.length / u
        loss = 1.0 / (1.0 + sc.speed_loss * r_nd**2) - 1.0  # (m, n_times), 0 on a straight
        a = math.exp(-dt * u / (SPEED_LAG_LENGTHS * sc.length))
        out *= (u * dt) * (1.0 + lfilter([1.0 - a], [1.0, -a], loss, axis=1))[..., None]
    else:
        out *= u * dt
    if sc.current.any():
        out += sc.current * dt
    travelled = np.cumsum(out, axis=1)
    travelled -= out  # left Riemann sum, starts at 0
    travelled += sc.pos
    return travelled, psi


def predict_tracks(
    sc: Scene, headings: np.ndarray, times: np.ndarray, speed: float | None = None
) -> np.ndarray:
    """``(n_cand, n_times, 2)`` predicted own positions [m] (:func:`predict_motion`)."""
    return predict_motion(sc, headings, times, speed)[0]


def track_distances(sc: Scene, tracks: np.ndarray, times: np.ndarray) -> np.ndarray:
    """``(n_cand, n_t, n_times)`` distances [m] from predicted own tracks to the other ships."""
    t_future = sc.t_pos[None, :, None, :] + sc.t_vel[None, :, None, :] * times[None, None, :, None]
    diff = t_future - tracks[:, None, :, :]
    return np.hypot(diff[..., 0], diff[..., 1])
