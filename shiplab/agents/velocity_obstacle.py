"""A velocity-obstacle agent (Fiorini and Shiller 1998), preferring starboard as COLREG does.

It steers the velocity closest to the desired one outside every other ship's collision cone, with
a COLREG-friendly preference for starboard.

For another ship at relative position ``p`` [m] with velocity ``v_t``, a candidate own velocity
``v`` is inside its (truncated) velocity obstacle when the relative motion ``w = v - v_t`` brings
the two within the combined radius ``R`` inside the horizon ``tau``::

    min over 0 <= t <= tau of |p - w t| < R

Candidates are headings around the route heading (``step_deg`` apart, ``port_deg`` to port and
``starboard_deg`` to starboard) at fractions ``speed_fractions`` of the cruise speed.  The cost is
``|v - v_des|^2 / u^2`` plus ``port_penalty`` per radian of alteration to port plus ``hold_penalty``
per radian away from the velocity held last step; candidates inside an obstacle cost
``collision_cost`` more.  With the desired velocity free the ship follows its route autopilot.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np

from shiplab.agents.protocol import Action, AgentObservation, StateAgent
from shiplab.agents.scene import Scene, route_heading
from shiplab.core.angles import wrap_2pi_float, wrap_pi
from shiplab.core.layout import F
from shiplab.core.state import ShipStatus

__all__ = ["VelocityObstacleAgent"]

_Memory = tuple[float, float | None]  # (cruise speed [m/s], held heading [rad] or None)


@dataclass(frozen=True, kw_only=True)
class VelocityObstacleAgent(StateAgent[_Memory]):
    """Velocity-obstacle collision avoidance.

    Attributes:
        safe_distance_m: combined radius of the obstacles [m]; None: ``safe_lengths`` times the
            longer ship's length, times ``margin``.
        safe_lengths, margin: the default radius.
        horizon_lengths: horizon ``tau`` of the truncated obstacles in units of ``L / u`` [s].
        step_deg, port_deg, starboard_deg: the heading candidates [deg].
        speed_fractions: the speed candidates, fractions of the cruise speed.
        port_penalty, hold_penalty, collision_cost: cost weights.
    """

    name: str = "velocity_obstacle"
    observes: str = "state"
    safe_distance_m: float | None = None
    safe_lengths: float = 2.0
    margin: float = 1.5
    horizon_lengths: float = 25.0
    step_deg: float = 5.0
    port_deg: float = 60.0
    starboard_deg: float = 120.0
    speed_fractions: tuple[float, ...] = (1.0, 0.75, 0.5)
    port_penalty: float = 1.0
    hold_penalty: float = 0.5
    collision_cost: float = 100.0

    def load(self, path: str | Path) -> VelocityObstacleAgent:
        """A copy with the parameters of a JSON file."""
        import json

        data = json.loads(Path(path).read_text())
        if "speed_fractions" in data:
            data["speed_fractions"] = tuple(data["speed_fractions"])
        return replace(self, **data)

    def __str__(self) -> str:
        return self.name

    def decide(
        self, observation: AgentObservation, memory: _Memory | None
    ) -> tuple[Action | None, _Memory]:
        """Orders for the observed ship; the memory is ``(cruise speed, held heading or None)``."""
        s, i = observation.state, observation.index
        cruise, held = (float(s.data[F.U, i]), None) if memory is None else memory
        if s.data[F.STATUS, i] != ShipStatus.SAILING:
            return None, (cruise, held)
        sc = Scene(s, i)
        goal = route_heading(s, i)
        goal = sc.psi if goal is None else goal
        cruise = max(cruise, 0.1)
        radius = (
            np.full(sc.others.size, float(self.safe_distance_m))
            if self.safe_distance_m is not None
            else self.margin * self.safe_lengths * np.maximum(sc.length, sc.t_length)
        )
        tau = self.horizon_lengths * sc.length / sc.u
        rel = np.radians(
            np.arange(-self.port_deg, self.starboard_deg + 1e-9, self.step_deg)
        )  # (h,)
        fr = np.asarray(self.speed_fractions)
        heading = (goal + rel)[:, None] * np.ones_like(fr)[None, :]
        speed = cruise * fr[None, :] * np.ones_like(rel)[:, None]
        v = np.stack([speed * np.cos(heading), speed * np.sin(heading)], axis=-1)  # (h, f, 2)
        p = sc.t_pos - sc.pos  # (n_t, 2)
        w = v[:, :, None, :] - sc.t_vel[None, None, :, :]  # (h, f, n_t, 2)
        ww = np.maximum(np.sum(w * w, axis=-1), 1e-12)
        t_star = np.clip(np.sum(w * p, axis=-1) / ww, 0.0, tau)
        miss = p - w * t_star[..., None]
        d = np.hypot(miss[..., 0], miss[..., 1])
        depth = np.clip((radius - d) / radius, 0.0, None).max(axis=-1)  # (h, f)
        blocked = depth > 0.0
        if not blocked[np.argmin(np.abs(rel)), 0]:  # the desired velocity is free
            if held is not None:  # back to the route and the cruise speed
                if route_heading(s, i) is not None:
                    return Action(autopilot=True, speed=cruise), (cruise, None)
                return Action(heading=goal, speed=cruise), (cruise, None)
            return None, (cruise, None)
        v_des = np.array([math.cos(goal), math.sin(goal)]) * cruise
        cost = np.sum((v - v_des) ** 2, axis=-1) / cruise**2
        cost = cost + self.port_penalty * np.clip(-rel, 0.0, None)[:, None]
        if held is not None:
            cost = cost + self.hold_penalty * np.abs(wrap_pi(heading - held))
        cost = cost + blocked * (self.collision_cost * (1.0 + depth))
        h, f = np.unravel_index(int(np.argmin(cost)), cost.shape)
        new_heading = float(wrap_2pi_float(heading[h, f]))
        return Action(heading=new_heading, speed=float(speed[h, f])), (cruise, new_heading)
