"""Compiled kernels of the step pipeline that do not depend on the dynamics model.

``begin_step`` merges new orders and runs the autopilot's guidance on a fresh copy of the
state's array; the model kernels (``shiplab.physics.models.*``) then advance their ships in place on it,
calling ``heading_control``/``speed_control``/``move_toward`` every sub-step; ``end_step``
wraps headings, advances routes, marks arrivals and ship-ship collisions.  Inputs are never written.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from shiplab.core.layout import (
    ARRIVAL_RADIUS,
    ARRIVED,
    AUTOPILOT,
    BOW,
    COLLIDED,
    COLLISION_DISTANCE,
    DELTA,
    HEADING_INT,
    HEADING_ORDER,
    K_AUTOPILOT,
    K_EXP,
    K_HEADING,
    K_N,
    K_RUDDER,
    K_SPEED,
    LENGTH,
    LOOKAHEAD,
    N_MAX,
    N_MIN,
    N_ORDER,
    N_PER_U,
    N_RATE,
    N_ROUTE,
    NOMOTO_K,
    NOMOTO_T,
    PSI,
    RUDDER_MAX,
    RUDDER_ORDER,
    RUDDER_RATE,
    SAILING,
    SCENARIO,
    SPEED_ORDER,
    STATUS,
    T_EXP,
    U_REF,
    WAYPOINT,
    WIDTH,
    N,
    R,
    U,
    V,
    X,
    Y,
)

TWO_PI = 2.0 * math.pi
ZETA = 1.0  # closed-loop damping of the heading controller
OMEGA_PER_U_L = 0.5  # closed-loop natural frequency = OMEGA_PER_U_L * u / L  [rad/s]
SPEED_GAIN = 1.0  # proportional speed correction, in units of the feed-forward
INTEGRATE_BELOW = math.radians(5.0)  # the heading integral only acts on small errors


@njit(cache=True, inline="always")
def wrap_pi(a: float) -> float:
    """Angle wrapped to [-pi, pi)."""
    return (a + math.pi) % TWO_PI - math.pi


@njit(cache=True, inline="always")
def move_toward(value: float, target: float, rate: float, h: float) -> float:
    """``value`` moved toward ``target`` by at most ``rate * h``."""
    step = rate * h
    diff = target - value
    if diff > step:
        return value + step
    if diff < -step:
        return value - step
    return target


@njit(cache=True, inline="always")
def heading_control(
    psi: float, r: float, u: float, order: float, integral: float, h: float, tb: np.ndarray, i: int
) -> tuple[float, float]:
    """Rudder command [rad] of the heading set-point controller and the updated error integral.

    A PID designed by pole placement on the first-order Nomoto model ``T r' + r = K delta``
    (Fossen 2011, ch. 15): ``Kp = wn^2 T / K``, ``Kd = (2 zeta wn T - 1) / K``, ``Ki = wn Kp / 10``,
    with ``K`` and ``T`` scheduled on the current speed and ``wn = 0.5 u / L``.  Critically damped,
    it turns onto a new heading without the overshoot-and-hunt of the thesis's autopilot (4.7.3);
    the integral only accumulates small errors (below 5 deg) while the rudder is not saturated
    (anti-windup), so large turns carry no stored error into the new heading.
    """
    if math.isnan(order):
        return math.nan, integral
    u_ref = tb[U_REF, i]
    speed = max(abs(u), 0.25 * u_ref)
    ratio = speed / u_ref
    k = tb[NOMOTO_K, i] * ratio ** tb[K_EXP, i]
    t = tb[NOMOTO_T, i] * ratio ** tb[T_EXP, i]
    wn = OMEGA_PER_U_L * speed / tb[LENGTH, i]
    kp = wn * wn * t / k
    kd = max((2.0 * ZETA * wn * t - 1.0) / k, 0.0)
    ki = 0.1 * wn * kp
    e = wrap_pi(psi - order)
    if u < 0.0:  # astern the rudder acts the other way
        kp, kd, ki = -kp, -kd, -ki
    cmd = -(kp * e + kd * r + ki * integral)
    limit = tb[RUDDER_MAX, i]
    if abs(cmd) < limit and abs(e) < INTEGRATE_BELOW:  # conditional integration (anti-windup)
        integral += e * h
    return min(max(cmd, -limit), limit), integral


@njit(cache=True, inline="always")
def speed_control(u: float, order: float, tb: np.ndarray, i: int) -> float:
    """Revolutions command [rev/s] for a speed set-point: steady-state feed-forward plus a P term."""
    n_c = tb[N_PER_U, i] * (order + SPEED_GAIN * (order - u))
    return min(max(n_c, tb[N_MIN, i]), tb[N_MAX, i])


# -- what every model's sub-step loop shares ---------------------------------------------------
# A model's ``advance_ship`` reads ship i with ``load_ship``, runs ``bridge_substep`` then its own
# forces and RK4 each sub-step, and writes the ship back with ``store_ship``.


@njit(cache=True, inline="always")
def load_ship(d: np.ndarray, i: int) -> tuple[float, ...]:
    """Ship ``i``'s ``(x, y, psi, u, v, r, delta, n, integral, rudder_order, n_order,
    heading_order, speed_order)`` from the state array ``d``."""
    return (
        d[X, i], d[Y, i], d[PSI, i], d[U, i], d[V, i], d[R, i], d[DELTA, i], d[N, i],
        d[HEADING_INT, i], d[RUDDER_ORDER, i], d[N_ORDER, i], d[HEADING_ORDER, i],
        d[SPEED_ORDER, i],
    )  # fmt: skip


@njit(cache=True, inline="always")
def store_ship(
    d: np.ndarray,
    i: int,
    x: float,
    y: float,
    psi: float,
    u: float,
    v: float,
    r: float,
    delta: float,
    n: float,
    integral: float,
    rudder_order: float,
    n_order: float,
) -> None:
    """Write ship ``i``'s advanced motion, actuators and controller state back into ``d``."""
    d[X, i] = x
    d[Y, i] = y
    d[PSI, i] = psi
    d[U, i] = u
    d[V, i] = v
    d[R, i] = r
    d[DELTA, i] = delta
    d[N, i] = n
    d[HEADING_INT, i] = integral
    d[RUDDER_ORDER, i] = rudder_order
    d[N_ORDER, i] = n_order


@njit(cache=True, inline="always")
def bridge_substep(
    psi: float,
    r: float,
    u: float,
    delta: float,
    n: float,
    integral: float,
    rudder_order: float,
    n_order: float,
    heading_order: float,
    n_command: float,
    h: float,
    tb: np.ndarray,
    i: int,
) -> tuple[float, float, float, float, float, float, float]:
    """One sub-step of ``h`` seconds of the bridge and the actuators of ship ``i``.

    The heading set-point (when set) commands the rudder, ``n_command`` [rev/s] (the model's
    speed controller's answer, NaN: no speed set-point) the engine; the rudder and the
    revolutions then move toward their orders at their rate limits, within their ranges.

    Returns ``(delta, n, delta_mid, n_mid, integral, rudder_order, n_order)``: the actuators at
    the end and at the middle of the sub-step (where the forces take them) [rad, rev/s], and
    the updated controller integral and standing orders.
    """
    cmd, integral = heading_control(psi, r, u, heading_order, integral, h, tb, i)
    if not math.isnan(cmd):
        rudder_order = cmd
    if not math.isnan(n_command):
        n_order = n_command
    lim = tb[RUDDER_MAX, i]
    delta1 = min(max(move_toward(delta, rudder_order, tb[RUDDER_RATE, i], h), -lim), lim)
    n1 = min(max(move_toward(n, n_order, tb[N_RATE, i], h), tb[N_MIN, i]), tb[N_MAX, i])
    return delta1, n1, 0.5 * (delta + delta1), 0.5 * (n + n1), integral, rudder_order, n_order


@njit(cache=True)
def begin_step(d: np.ndarray, controls: np.ndarray, tb: np.ndarray, route: np.ndarray) -> None:
    """Merge new orders and apply the autopilot's guidance, in place on the fresh array ``d``.

    ``controls`` is ``(N_CONTROLS, n_ships)`` with NaN where a ship gets no new order, or
    ``(N_CONTROLS, 0)`` for no orders at all.  A rudder order switches the heading set-point off,
    an engine order the speed set-point; a rudder or heading order also switches the autopilot off
    (manual override, as on a real bridge).
    """
    n_ships = d.shape[1]
    has_controls = controls.shape[1] == n_ships and n_ships > 0
    for i in range(n_ships):
        if d[STATUS, i] != SAILING:
            continue
        if has_controls:
            c = controls[K_AUTOPILOT, i]
            if not math.isnan(c):
                d[AUTOPILOT, i] = 1.0 if c != 0.0 else 0.0
            c = controls[K_RUDDER, i]
            if not math.isnan(c):
                lim = tb[RUDDER_MAX, i]
                d[RUDDER_ORDER, i] = min(max(c, -lim), lim)
                d[HEADING_ORDER, i] = math.nan
                d[AUTOPILOT, i] = 0.0
            c = controls[K_HEADING, i]
            if not math.isnan(c):
                d[HEADING_ORDER, i] = c % TWO_PI
                d[HEADING_INT, i] = 0.0
                d[AUTOPILOT, i] = 0.0
            c = controls[K_N, i]
            if not math.isnan(c):
                d[N_ORDER, i] = min(max(c, tb[N_MIN, i]), tb[N_MAX, i])
                d[SPEED_ORDER, i] = math.nan
            c = controls[K_SPEED, i]
            if not math.isnan(c):
                d[SPEED_ORDER, i] = c
        if d[AUTOPILOT, i] != 0.0 and tb[N_ROUTE, i] > 0:
            d[HEADING_ORDER, i] = _guidance(d, tb, route, i)


@njit(cache=True, inline="always")
def _turning_radius(u: float, tb: np.ndarray, i: int) -> float:
    """Steady turning radius [m] at hard-over rudder from the Nomoto gain at speed ``u``."""
    u_ref = tb[U_REF, i]
    speed = max(abs(u), 0.25 * u_ref)
    k = tb[NOMOTO_K, i] * (speed / u_ref) ** tb[K_EXP, i]
    return speed / max(k * tb[RUDDER_MAX, i], 1e-9)


@njit(cache=True)
def _guidance(d: np.ndarray, tb: np.ndarray, route: np.ndarray, i: int) -> float:
    """Heading set-point [rad] of ship ``i``'s autopilot.

    Line of sight along the leg from the previous route point (look-ahead ``LOOKAHEAD``), and pure
    pursuit of the first point or of a point whose leg end the ship has already passed (so a ship
    that misses the acceptance circle turns back instead of sailing on along the leg).
    """
    k = int(d[WAYPOINT, i])
    px = route[i, k, 0]
    py = route[i, k, 1]
    pursuit = math.atan2(py - d[Y, i], px - d[X, i])
    dist = math.hypot(py - d[Y, i], px - d[X, i])
    if abs(wrap_pi(pursuit - d[PSI, i])) > 0.5 * math.pi and dist < 2.2 * _turning_radius(
        d[U, i], tb, i
    ):
        # the point is behind and inside the turning circles: pursuit would orbit it for ever, so
        # hold the heading until the ship is far enough to turn back onto it
        target = d[PSI, i]
    elif k == 0:
        target = pursuit
    else:
        qx = route[i, k - 1, 0]
        qy = route[i, k - 1, 1]
        leg = math.atan2(py - qy, px - qx)
        along = (px - d[X, i]) * math.cos(leg) + (py - d[Y, i]) * math.sin(leg)
        if along <= 0.0:
            target = pursuit
        else:
            cross = -(d[X, i] - qx) * math.sin(leg) + (d[Y, i] - qy) * math.cos(leg)
            target = leg + math.atan2(-cross, tb[LOOKAHEAD, i])
    target = target % TWO_PI
    old = d[HEADING_ORDER, i]
    if math.isnan(old) or abs(wrap_pi(target - old)) > 0.5:
        d[HEADING_INT, i] = 0.0
    return target


@njit(cache=True, inline="always")
def _hull_axes(d: np.ndarray, tb: np.ndarray, i: int) -> tuple[float, float, float, float]:
    """Centre (x, y) of ship ``i``'s hull rectangle and its heading's cosine and sine."""
    return _axes_at(d[X, i], d[Y, i], d[PSI, i], tb, i)


@njit(cache=True, inline="always")
def _axes_at(
    x: float, y: float, psi: float, tb: np.ndarray, i: int
) -> tuple[float, float, float, float]:
    """Centre (x, y) of ship ``i``'s hull rectangle with its pivot at ``(x, y)`` and heading
    ``psi``, and the heading's cosine and sine."""
    c = math.cos(psi)
    s = math.sin(psi)
    back = 0.5 * tb[LENGTH, i] - tb[BOW, i]  # centre lies this far behind the reference
    return x - back * c, y - back * s, c, s


@njit(cache=True)
def hulls_overlap(d: np.ndarray, tb: np.ndarray, i: int, j: int) -> bool:
    """Whether the hull rectangles of ships ``i`` and ``j`` touch (separating-axis test)."""
    return _rects_overlap(_hull_axes(d, tb, i), _hull_axes(d, tb, j), tb, i, j)


@njit(cache=True, inline="always")
def _rects_overlap(
    axes_i: tuple[float, float, float, float],
    axes_j: tuple[float, float, float, float],
    tb: np.ndarray,
    i: int,
    j: int,
) -> bool:
    """Separating-axis test of ships ``i`` and ``j``'s hull rectangles at the given axes
    (:func:`_axes_at`)."""
    xi, yi, ci, si = axes_i
    xj, yj, cj, sj = axes_j
    ai = 0.5 * tb[LENGTH, i]
    bi = 0.5 * tb[WIDTH, i]
    aj = 0.5 * tb[LENGTH, j]
    bj = 0.5 * tb[WIDTH, j]
    tx = xj - xi
    ty = yj - yi
    axes = ((ci, si), (-si, ci), (cj, sj), (-sj, cj))
    for ax, ay in axes:
        dist = abs(tx * ax + ty * ay)
        ri = ai * abs(ci * ax + si * ay) + bi * abs(-si * ax + ci * ay)
        rj = aj * abs(cj * ax + sj * ay) + bj * abs(-sj * ax + cj * ay)
        if dist > ri + rj:
            return False
    return True


SWEEP_SPACING_M = 0.05  # poses of a pair tried along the step at most this far apart [m]
CONTACT_TOL_M = 1e-9  # the first contact is found to within this much relative travel [m]


@njit(cache=True, inline="always")
def _pose(prev: np.ndarray, d: np.ndarray, tb: np.ndarray, i: int, lam: float) -> tuple:
    """Hull axes of ship ``i`` at fraction ``lam`` of the step: pivot and heading on straight
    lines (the heading the short way round) from its pose in ``prev`` to its pose in ``d``."""
    x, y, psi = _pose_xy(prev, d, i, lam)
    return _axes_at(x, y, psi, tb, i)


@njit(cache=True, inline="always")
def _point_edge(px: float, py: float, ax: float, ay: float, bx: float, by: float) -> float:
    """Distance [m] from point p to segment ab."""
    dx = bx - ax
    dy = by - ay
    ll = dx * dx + dy * dy
    t = 0.0 if ll == 0.0 else min(max(((px - ax) * dx + (py - ay) * dy) / ll, 0.0), 1.0)
    return math.hypot(ax + t * dx - px, ay + t * dy - py)


@njit(cache=True)
def _rect_gap(
    axes_i: tuple[float, float, float, float],
    axes_j: tuple[float, float, float, float],
    tb: np.ndarray,
    i: int,
    j: int,
) -> float:
    """Distance [m] between the hull rectangles of ships ``i`` and ``j`` at the given axes, for
    rectangles that do not overlap: two disjoint convex polygons are nearest at a corner of
    one of them against an edge of the other."""
    q = np.empty((2, 4, 2))
    for k in range(2):
        x, y, c, s = axes_i if k == 0 else axes_j
        m = i if k == 0 else j
        a = 0.5 * tb[LENGTH, m]
        b = 0.5 * tb[WIDTH, m]
        for v in range(4):
            sa = 1.0 if v < 2 else -1.0
            sb = 1.0 if v == 1 or v == 2 else -1.0
            q[k, v, 0] = x + sa * a * c - sb * b * s
            q[k, v, 1] = y + sa * a * s + sb * b * c
    best = math.inf
    for k in range(2):
        o = 1 - k
        for v in range(4):
            for e in range(4):
                f = (e + 1) % 4
                dist = _point_edge(
                    q[k, v, 0], q[k, v, 1], q[o, e, 0], q[o, e, 1], q[o, f, 0], q[o, f, 1]
                )
                best = min(best, dist)
    return best


@njit(cache=True, inline="always")
def _rects_within(
    axes_i: tuple[float, float, float, float],
    axes_j: tuple[float, float, float, float],
    tb: np.ndarray,
    i: int,
    j: int,
    gap: float,
) -> bool:
    """Whether the hull rectangles touch or come within ``gap`` [m] of each other."""
    if _rects_overlap(axes_i, axes_j, tb, i, j):
        return True
    return gap > 0.0 and _rect_gap(axes_i, axes_j, tb, i, j) <= gap


@njit(cache=True, inline="always")
def _pose_xy(prev: np.ndarray, d: np.ndarray, i: int, lam: float) -> tuple[float, float, float]:
    """Pivot (x, y) and heading of ship ``i`` at fraction ``lam`` of the step (as :func:`_pose`)."""
    dp = (d[PSI, i] - prev[PSI, i] + math.pi) % TWO_PI - math.pi
    return (
        prev[X, i] + lam * (d[X, i] - prev[X, i]),
        prev[Y, i] + lam * (d[Y, i] - prev[Y, i]),
        prev[PSI, i] + lam * dp,
    )


@njit(cache=True, inline="always")
def _circles_meet(
    prev: np.ndarray, d: np.ndarray, i: int, j: int, radius: np.ndarray, gap: float
) -> tuple[float, float, float]:
    """``(lo, hi, travel)``: the fractions of the step between which the circles of radius
    ``radius`` about the pivots of ships ``i`` and ``j`` (which hold their hulls at every pose,
    the pivots moving on straight lines) overlap (``lo > hi``: never), and how far the pivots
    move relative to each other in the whole step [m].  The circles count as meeting within
    ``gap`` [m] of each other."""
    ex = prev[X, j] - prev[X, i]
    ey = prev[Y, j] - prev[Y, i]
    fx = (d[X, j] - d[X, i]) - ex
    fy = (d[Y, j] - d[Y, i]) - ey
    reach = radius[i] + radius[j] + gap
    a = fx * fx + fy * fy
    b = ex * fx + ey * fy
    c = ex * ex + ey * ey - reach * reach
    if a == 0.0:
        return (0.0, 1.0, 0.0) if c <= 0.0 else (1.0, 0.0, 0.0)
    disc = b * b - a * c
    if disc < 0.0:
        return 1.0, 0.0, 0.0
    root = math.sqrt(disc)
    return max((-b - root) / a, 0.0), min((-b + root) / a, 1.0), math.sqrt(a)


@njit(cache=True)
def first_contact(
    prev: np.ndarray,
    d: np.ndarray,
    tb: np.ndarray,
    i: int,
    j: int,
    radius: np.ndarray,
    gap: float,
) -> float:
    """The fraction of the step at which the hulls of ships ``i`` and ``j`` first touch (or come
    within ``gap`` [m] of each other) as both
    move from their poses in ``prev`` to those in ``d`` (see :func:`_pose`), or -1 if they never
    do.

    Only the part of the step in which the circles about the pivots that hold the hulls
    (radius ``radius``, see :func:`_circles_meet`) overlap is searched: there, poses
    ``SWEEP_SPACING_M`` of relative travel apart are tried, and the first touching one is
    bisected down to ``CONTACT_TOL_M``.
    """
    lo, hi, pivots = _circles_meet(prev, d, i, j, radius, gap)
    if lo > hi:
        return -1.0
    # relative travel over [lo, hi]: the pivots' and the turning of both hulls about them
    turn_i = abs((d[PSI, i] - prev[PSI, i] + math.pi) % TWO_PI - math.pi) * radius[i]
    turn_j = abs((d[PSI, j] - prev[PSI, j] + math.pi) % TWO_PI - math.pi) * radius[j]
    travel = (pivots + turn_i + turn_j) * (hi - lo)
    n_try = max(1, math.ceil(travel / SWEEP_SPACING_M))
    last = -1.0
    for k in range(n_try + 1):
        lam = lo + (hi - lo) * k / n_try
        if _rects_within(_pose(prev, d, tb, i, lam), _pose(prev, d, tb, j, lam), tb, i, j, gap):
            if last < 0.0:
                return lam
            n_half = math.ceil(math.log2(max(travel * (lam - last) / CONTACT_TOL_M, 1.0)))
            top = lam
            for _ in range(n_half):
                mid = 0.5 * (last + top)
                if _rects_within(
                    _pose(prev, d, tb, i, mid), _pose(prev, d, tb, j, mid), tb, i, j, gap
                ):
                    top = mid
                else:
                    last = mid
            return top
        last = lam
    return -1.0


@njit(cache=True)
def end_step(d: np.ndarray, tb: np.ndarray, route: np.ndarray, prev: np.ndarray) -> None:
    """Wrap headings, advance routes, mark arrivals and hull-to-hull collisions (in place).

    ``prev`` is the state array before the step: a pair of hulls that touched, or came within
    their scenario's collision distance (``C.COLLISION_DISTANCE``), at any moment of the step
    (both moving on straight lines between their poses, see :func:`first_contact`) collides,
    and both ships are put back to where they first did."""
    n_ships = d.shape[1]
    for i in range(n_ships):
        d[PSI, i] = d[PSI, i] % TWO_PI
        if d[STATUS, i] != SAILING or tb[N_ROUTE, i] == 0:
            continue
        k = int(d[WAYPOINT, i])
        px = route[i, k, 0]
        py = route[i, k, 1]
        dist = math.hypot(px - d[X, i], py - d[Y, i])
        last = k + 1 >= tb[N_ROUTE, i]
        if dist <= tb[ARRIVAL_RADIUS, i]:
            if last:
                d[STATUS, i] = ARRIVED
            else:
                d[WAYPOINT, i] = k + 1
        elif not last and k > 0:
            # an intermediate point also counts as passed once the ship is beyond the line through
            # it square to its leg (standard waypoint switching), so a missed circle does not stall
            leg = math.atan2(py - route[i, k - 1, 1], px - route[i, k - 1, 0])
            if (d[X, i] - px) * math.cos(leg) + (d[Y, i] - py) * math.sin(leg) > 0.0:
                d[WAYPOINT, i] = k + 1
    if n_ships > 1:
        # sweep and prune along x within each scenario: sort by (scenario, x) and test only ships
        # whose circumscribed circles can meet
        radius = np.empty(n_ships)  # of the circle about the pivot that holds the hull [m]
        cx = np.empty(n_ships)
        shift = 0.0  # the farthest a pivot moved along x in the step [m]
        for i in range(n_ships):
            cx[i] = d[X, i]
            shift = max(shift, abs(d[X, i] - prev[X, i]))
            ahead = max(tb[BOW, i], tb[LENGTH, i] - tb[BOW, i])
            radius[i] = math.hypot(ahead, 0.5 * tb[WIDTH, i])
        order = np.argsort(cx)
        order = order[np.argsort(tb[SCENARIO][order], kind="mergesort")]
        reach = 2.0 * radius.max() + 2.0 * shift + tb[COLLISION_DISTANCE].max()
        contact = np.full(n_ships, 2.0)  # first contact of each ship, as a fraction of the step
        for a in range(n_ships):
            i = order[a]
            for b in range(a + 1, n_ships):
                j = order[b]
                if tb[SCENARIO, j] != tb[SCENARIO, i] or cx[j] - cx[i] > reach:
                    break
                if d[STATUS, i] == ARRIVED or d[STATUS, j] == ARRIVED:
                    continue
                if d[STATUS, i] == COLLIDED and d[STATUS, j] == COLLIDED:
                    continue
                if prev[STATUS, i] != SAILING and prev[STATUS, j] != SAILING:
                    continue  # both had stopped before this step
                gap = tb[COLLISION_DISTANCE, i]  # the scenario's (i and j share it)
                lo, hi, _ = _circles_meet(prev, d, i, j, radius, gap)
                if lo > hi:  # (inline: most pairs end here, without a call)
                    continue
                lam = first_contact(prev, d, tb, i, j, radius, gap)
                if lam >= 0.0:
                    d[STATUS, i] = COLLIDED
                    d[STATUS, j] = COLLIDED
                    contact[i] = min(contact[i], lam)
                    contact[j] = min(contact[j], lam)
        for i in range(n_ships):
            if contact[i] <= 1.0 and prev[STATUS, i] == SAILING:  # back to its first contact
                x, y, psi = _pose_xy(prev, d, i, contact[i])
                d[X, i] = x
                d[Y, i] = y
                d[PSI, i] = psi % TWO_PI
    for i in range(n_ships):
        if d[STATUS, i] != SAILING:
            d[U, i] = 0.0
            d[V, i] = 0.0
            d[R, i] = 0.0
            d[N, i] = 0.0
            d[N_ORDER, i] = 0.0
            d[SPEED_ORDER, i] = math.nan
            d[HEADING_ORDER, i] = math.nan
            d[AUTOPILOT, i] = 0.0


__all__ = [
    "DELTA",
    "begin_step",
    "end_step",
    "first_contact",
    "heading_control",
    "hulls_overlap",
    "move_toward",
    "speed_control",
    "wrap_pi",
]
