"""shiplab.step: purity, determinism, orders, time, validation, arrival, guidance.

Its collision stage is tested in tests/physics/test_contact.py."""

from __future__ import annotations

import math

import numpy as np
import pytest

import shiplab
from shiplab import presets
from shiplab.core.angles import wrap_pi
from shiplab.core.layout import K
from shiplab.core.state import C, F, ShipStatus, SimState
from shiplab.core.units import KNOT
from shiplab.scenario.schema import ShipSpec
from tests.helpers import make_scenario as _scenario
from tests.helpers import one_ship as _one
from tests.helpers import preset_length as _length

PRESETS = ("lifeboat", "oil_tanker")
TWO_PI = 2.0 * math.pi
HEADING_TOL_DEG = 2.0  # heading set-point reached within a few degrees
HEADING_OVERSHOOT_TOL_DEG = 2.0  # heading set-point: largest overshoot past the new heading
OVERSHOOT_TOL_DEG = 5.0  # autopilot: largest heading error after the first zero crossing
SPEED_REL_TOL = 1e-6  # speed set-point: steady error (feed-forward + P is exact at steady state)


def _mixed_fleet() -> SimState:
    """Two scenarios with turning ships, an autopilot with waypoints and a collision course."""
    a = _scenario(
        "a",
        [
            ShipSpec(id="turn", preset="lifeboat", position=(0, 0), speed_kn=10, rudder_deg=20),
            ShipSpec(
                id="route",
                preset="lifeboat",
                position=(500, 0),
                speed_kn=12,
                waypoints=((800, 100), (900, 400)),
                destination=(600, 600),
                autopilot=True,
            ),
            ShipSpec(id="tanker", preset="oil_tanker", position=(-3000, 0), speed_kn=8),
        ],
    )
    b = _scenario(
        "b",
        [
            ShipSpec(id="p", preset="lifeboat", position=(0, 0), heading_deg=0, speed_kn=8),
            ShipSpec(id="q", preset="lifeboat", position=(200, 0), heading_deg=180, speed_kn=8),
        ],
    )
    return shiplab.make_state([a, b])


# --- purity and determinism ------------------------------------------------------------------
def test_step_does_not_modify_its_inputs():
    s = _mixed_fleet()
    data_before = s.data.tobytes()
    table_before = s.params.table.tobytes()
    rudder = np.radians([10.0, np.nan, -5.0, 20.0, np.nan])
    engine = np.array([0.5, np.nan, 1.0, -0.5, 0.2])
    heading = np.array([np.nan, np.nan, np.nan, np.nan, 1.0])
    c = shiplab.Controls(rudder=rudder, engine=engine, heading=heading)
    copies = [rudder.copy(), engine.copy(), heading.copy()]
    s1 = shiplab.step(s, c)
    assert s.data.tobytes() == data_before
    assert s.params.table.tobytes() == table_before
    for a, b in zip([rudder, engine, heading], copies, strict=True):
        assert a.tobytes() == b.tobytes()
    assert s1.data is not s.data
    assert s1.data.tobytes() != data_before
    packed = c.pack(s.n_ships, s.params.table[C.N_MAX], s.params.table[C.N_MIN])
    packed_before = packed.tobytes()
    s2 = shiplab.step(s, packed)
    assert packed.tobytes() == packed_before
    assert s.data.tobytes() == data_before
    assert s2.data.tobytes() == s1.data.tobytes()  # packed and Controls give the same step


def _run(n: int) -> SimState:
    s = _mixed_fleet()
    for k in range(n):
        c = None
        if k % 50 == 0:
            c = shiplab.Controls.from_degrees(
                rudder_deg=[(-1) ** (k // 50) * 25.0, np.nan, 10.0, np.nan, np.nan],
                engine=[0.7, np.nan, 0.5, np.nan, np.nan],
            )
        s = shiplab.step(s, c)
    return s


def test_step_is_deterministic():
    a = _run(500)
    b = _run(500)
    assert np.array_equal(a.data, b.data, equal_nan=True)
    assert a.data.tobytes() == b.data.tobytes()
    assert np.isnan(a.data[F.HEADING_ORDER]).any()  # NaN rows compared too
    assert a.t == b.t == 500.0
    # the run exercised collisions and route progress
    assert ShipStatus.COLLIDED in a.status.tolist()
    assert a.waypoint[1] >= 1


def test_none_keeps_standing_orders():
    s = _one("lifeboat", speed_kn=10)
    c = shiplab.Controls.from_degrees(rudder_deg=15.0, engine=0.6)
    s1 = shiplab.step(s, c)
    order_rudder = s1.data[F.RUDDER_ORDER, 0]
    order_n = s1.data[F.N_ORDER, 0]
    assert order_rudder == pytest.approx(math.radians(15.0), rel=1e-15)
    n_max = presets.load("lifeboat").ship["rpm_max"] / 60.0
    assert order_n == pytest.approx(0.6 * n_max, rel=1e-15)
    s_none = s1
    for _ in range(30):
        s_none = shiplab.step(s_none, None)
        assert s_none.data[F.RUDDER_ORDER, 0] == order_rudder
        assert s_none.data[F.N_ORDER, 0] == order_n
    assert s_none.delta[0] == pytest.approx(math.radians(15.0), abs=1e-12)
    assert s_none.n[0] == pytest.approx(0.6 * n_max, abs=1e-12)
    # None, empty Controls and the same orders again are all the same step
    a = shiplab.step(s1, None)
    b = shiplab.step(s1, shiplab.Controls())
    c2 = shiplab.step(s1, c)
    assert a.data.tobytes() == b.data.tobytes() == c2.data.tobytes()


# --- time and dt -----------------------------------------------------------------------------
def test_time_and_step_index_advance():
    s = _one("lifeboat", speed_kn=5)
    for k in range(1, 6):
        s = shiplab.step(s, None)
        assert s.t == float(k)
        assert s.step_index == k
    s = shiplab.step(s, None, dt=0.25)
    assert s.t == 5.25 and s.step_index == 6


def test_custom_dt():
    s0 = _one("lifeboat", dt=0.5, speed_kn=10)
    assert s0.params.dt == 0.5
    s1 = shiplab.step(s0, None)  # the scenario's default step
    assert s1.t == 0.5
    u = 10 * KNOT
    assert s1.x[0] == pytest.approx(u * 0.5, rel=1e-6)  # steady straight run: x = u t
    s2 = shiplab.step(s0, None, dt=3.0)
    assert s2.t == 3.0
    assert s2.x[0] == pytest.approx(u * 3.0, rel=1e-6)
    s3 = shiplab.step(s0, None, dt=np.float32(2.0))
    assert s3.t == 2.0 and isinstance(s3.t, float)


@pytest.mark.parametrize("dt", [0.0, -1.0, float("nan"), -float("inf")])
def test_invalid_dt_raises(dt):
    s = _one("lifeboat", speed_kn=5)
    with pytest.raises(ValueError):
        shiplab.step(s, None, dt=dt)


def test_infinite_dt_raises():
    s = _one("lifeboat", speed_kn=5)
    with pytest.raises(ValueError):
        shiplab.step(s, None, dt=float("inf"))


def test_wrong_control_shapes_raise():
    s = _mixed_fleet()  # 5 ships
    with pytest.raises(ValueError):
        shiplab.step(s, shiplab.Controls(rudder=[0.1, 0.2, 0.3]))
    with pytest.raises(ValueError):
        shiplab.step(s, shiplab.Controls(engine=np.zeros((5, 1))))
    with pytest.raises(ValueError):
        shiplab.step(s, np.zeros((5, 3)))
    with pytest.raises(ValueError):
        shiplab.step(s, np.zeros((4, 5)))
    with pytest.raises(ValueError):
        shiplab.step(s, shiplab.Controls(engine=1.5))  # telegraph beyond full ahead


# --- arrival and routes ----------------------------------------------------------------------
@pytest.mark.parametrize("preset", PRESETS)
def test_autopilot_arrives_and_stops(preset):
    length = _length(preset)
    dest = (20 * length, 5 * length)
    s = _one(preset, speed_kn=10, destination=dest, autopilot=True)
    radius = s.params.table[C.ARRIVAL_RADIUS, 0]
    assert radius == length  # default arrival radius: one ship length
    t_max = 3 * math.hypot(*dest) / (10 * KNOT)
    while s.status[0] == ShipStatus.SAILING and s.t < t_max:
        s = shiplab.step(s, None)
    assert s.status[0] == ShipStatus.ARRIVED
    assert math.hypot(dest[0] - s.x[0], dest[1] - s.y[0]) <= radius
    assert s.u[0] == 0.0 and s.r[0] == 0.0 and s.n[0] == 0.0
    assert s.done
    frozen = s.data.copy()
    s2 = shiplab.step(s, shiplab.Controls.from_degrees(rudder_deg=20, engine=1.0))
    np.testing.assert_array_equal(s2.data, frozen)


def test_waypoints_are_passed_in_order():
    length = _length("lifeboat")
    wps = ((30 * length, 0.0), (30 * length, 30 * length))
    dest = (0.0, 30 * length)
    s = _one("lifeboat", speed_kn=10, waypoints=wps, destination=dest, autopilot=True)
    points = [*wps, dest]
    radius = s.params.table[C.ARRIVAL_RADIUS, 0]
    assert s.params.n_route[0] == 3
    np.testing.assert_array_equal(s.params.route[0], np.array(points))
    np.testing.assert_array_equal(s.params.destination[0], dest)
    seen = [0]
    while s.status[0] == ShipStatus.SAILING and s.t < 2000:
        k = s.waypoint[0]
        s = shiplab.step(s, None)
        if s.waypoint[0] != k:
            assert s.waypoint[0] == k + 1  # one at a time
            # passed within the arrival radius of the point it was heading for
            assert math.hypot(points[k][0] - s.x[0], points[k][1] - s.y[0]) <= radius
            seen.append(int(s.waypoint[0]))
    assert seen == [0, 1, 2]
    assert s.status[0] == ShipStatus.ARRIVED
    assert math.hypot(dest[0] - s.x[0], dest[1] - s.y[0]) <= radius


def test_ship_that_misses_a_route_point_still_arrives():
    length = _length("lifeboat")
    wps = ((0.0, 0.0),)
    dest = (60 * length, 0.0)  # the leg runs north along y = 0
    s = _one("lifeboat", speed_kn=10, waypoints=wps, destination=dest, autopilot=True)
    radius = s.params.table[C.ARRIVAL_RADIUS, 0]
    # on the second leg, just short of its end and 5 arrival radii beside it, heading north
    s = s.replace(x=dest[0] - length, y=5 * radius, waypoint=1)
    s = shiplab.step(s, None)
    assert s.waypoint[0] == 1
    passed_abeam = False
    t_max = s.t + 100 * length / (10 * KNOT)  # time to sail 100 lengths
    while s.status[0] == ShipStatus.SAILING and s.t < t_max:
        s = shiplab.step(s, None)
        passed_abeam = passed_abeam or s.x[0] > dest[0]
    assert passed_abeam  # it did miss the circle on its first pass
    assert s.status[0] == ShipStatus.ARRIVED, (s.x[0], s.y[0])


@pytest.mark.parametrize("preset", PRESETS)
def test_autopilot_turns_onto_destination_abeam_without_oscillating(preset):
    length = _length(preset)
    dest = (0.0, 20 * length)  # abeam to starboard
    s = _one(preset, speed_kn=10, destination=dest, autopilot=True)
    errors = []
    t_max = 4 * 20 * length / (10 * KNOT)
    while s.status[0] == ShipStatus.SAILING and s.t < t_max:
        s = shiplab.step(s, None)
        dx, dy = dest[0] - s.x[0], dest[1] - s.y[0]
        if math.hypot(dx, dy) > 3 * length:  # near the goal the bearing swings fast
            errors.append(math.degrees(wrap_pi(math.atan2(dy, dx) - s.psi[0])))
    e = np.array(errors)
    assert e[0] > 45.0  # it starts with the destination on the starboard beam
    signs = np.sign(e[np.abs(e) > 1e-6])
    crossings = np.flatnonzero(np.diff(signs) != 0)
    assert len(crossings) <= 1
    if len(crossings):
        overshoot = np.max(np.abs(e[crossings[0] + 1 :]))
        assert overshoot <= OVERSHOOT_TOL_DEG, overshoot
    assert s.status[0] == ShipStatus.ARRIVED


# --- set-point controllers -------------------------------------------------------------------
@pytest.mark.parametrize("preset", PRESETS)
@pytest.mark.parametrize("change_deg", [90.0, -30.0])
def test_heading_set_point_converges(preset, change_deg):
    length = _length(preset)
    u0 = 10 * KNOT
    s = _one(preset, speed_kn=10, heading_deg=20.0)
    target = math.radians(20.0 + change_deg)
    s = shiplab.step(s, shiplab.Controls(heading=target))
    assert s.data[F.HEADING_ORDER, 0] == pytest.approx(target % TWO_PI)
    wn = 0.5 * u0 / length  # design bandwidth of the heading controller [rad/s]
    t_end = 40.0 / wn
    late = []
    overshoot = 0.0  # deg past the set-point, in the direction of the turn
    while s.t < t_end:
        s = shiplab.step(s, None)
        err = math.degrees(wrap_pi(s.psi[0] - target))
        overshoot = max(overshoot, math.copysign(1.0, change_deg) * err)
        if s.t > 0.8 * t_end:
            late.append(abs(err))
    assert max(late) <= HEADING_TOL_DEG, max(late)
    assert overshoot <= HEADING_OVERSHOOT_TOL_DEG, overshoot
    assert not s.autopilot[0]
    assert s.status[0] == ShipStatus.SAILING


@pytest.mark.parametrize("preset", PRESETS)
@pytest.mark.parametrize("target_kn", [6.0, 12.0])
def test_speed_set_point_converges(preset, target_kn):
    s = _one(preset, dt=5.0, speed_kn=9)
    target = target_kn * KNOT
    s = shiplab.step(s, shiplab.Controls.from_degrees(speed_kn=target_kn))
    bd = s.params.table[C.COEF0 + 2, 0]  # drag_coef (shiplab.physics.models.thesis.COEF_NAMES[2])
    t_end = 40.0 / (2.0 * bd * target)  # 40 open-loop surge time constants
    while s.t < t_end:
        s = shiplab.step(s, None)
    assert s.u[0] == pytest.approx(target, rel=SPEED_REL_TOL)
    assert s.data[F.SPEED_ORDER, 0] == target


def test_large_fleet_parallel_kernel_is_bit_identical_to_the_serial_one():
    from shiplab.scenario.schema import Scenario, ShipSpec
    from shiplab.sim import engine

    ships = tuple(
        ShipSpec(
            id=f"s{k}", preset=("lifeboat", "oil_tanker")[k % 2], position=(0.0, 0.0), speed_kn=8
        )
        for k in range(2)
    )
    batch = [Scenario(name=f"sc{j}", ships=ships) for j in range(engine.PARALLEL_MIN_SHIPS // 2)]
    s = shiplab.make_state(batch)
    assert s.n_ships >= engine.PARALLEL_MIN_SHIPS
    orders = shiplab.Controls.from_degrees(rudder_deg=25.0)
    par = shiplab.step(shiplab.step(s, orders), None)
    d = s.data
    for _ in range(2):
        d, bad = engine.step_kernel(
            d,
            orders.pack(s.n_ships, s.params.table[C.N_MAX], s.params.table[C.N_MIN])
            if d is s.data
            else engine._NO_CONTROLS,
            s.params.table,
            s.params.route,
            engine._NO_ENV,
            s.params.env_grid,
            s.params.track,
            0.0,
            1.0,
        )
        assert bad == -1
    assert np.array_equal(par.data, d, equal_nan=True)


def test_step_refuses_a_state_that_goes_non_finite_naming_the_ship():
    from shiplab.scenario import parse_scenarios
    from shiplab.scenario.limits import Limits
    from shiplab.sim.engine import NonFiniteStateError

    calm = {"id": "calm", "preset": "lifeboat", "position": [0, 0]}
    wild = {"id": "wild", "preset": "lifeboat", "position": [0, 500], "mass_t": 1e-300}
    data = {"scenarios": {"s": [calm, {**wild, "speed_kn": 5, "rudder_deg": 35}]}}
    sc = parse_scenarios(data, limits=Limits(unchecked_ranges=True))["s"]
    state = shiplab.make_state(sc)
    with pytest.raises(NonFiniteStateError, match=r"step 1 .*ship 'wild' went non-finite") as info:
        shiplab.step(state, None)
    assert info.value.ship == "wild" and info.value.step_index == 1
    assert isinstance(info.value, ValueError)


def test_step_refuses_a_step_longer_than_an_hour():
    sc = shiplab.ScenarioBuilder("b").ship("a", preset="lifeboat", position=(0, 0)).build()
    with pytest.raises(ValueError, match="at most 3600 s"):
        shiplab.step(shiplab.make_state(sc), None, dt=1e10)


def test_orders_of_any_array_layout_give_the_same_step() -> None:
    """Packed orders in C, Fortran or read-only arrays, and states from any layout, step alike.

    From the second step on, a batch calls its compiled step without numba's type dispatch; the
    step makes every argument the one type that code takes (C-ordered, the orders writable).
    """
    s0 = _mixed_fleet()
    s1 = shiplab.step(s0)
    n = s1.n_ships
    orders = np.full((K.COUNT, n), np.nan)
    orders[K.RUDDER] = np.radians(np.linspace(-20.0, 20.0, n))
    fortran = np.asfortranarray(orders)
    frozen = orders.copy()
    frozen.setflags(write=False)
    want = shiplab.step(s1, orders)
    for given in (fortran, frozen, orders[:, ::1]):
        assert shiplab.step(s1, given).data.tobytes() == want.data.tobytes()
    again = SimState(data=np.asfortranarray(s1.data), t=s1.t, step_index=1, params=s1.params)
    assert again.data.flags.c_contiguous
    assert shiplab.step(again, orders).data.tobytes() == want.data.tobytes()


def test_a_later_step_that_goes_non_finite_is_refused_too() -> None:
    """The non-finite check holds on the fast path (steps after the first) as on the first."""
    from shiplab.scenario import parse_scenarios
    from shiplab.scenario.limits import Limits
    from shiplab.sim.engine import NonFiniteStateError

    still = {"id": "wild", "preset": "lifeboat", "position": [0, 0], "mass_t": 1e-300}
    data = {"scenarios": {"s": [{**still, "speed_kn": 0, "rpm": 0}]}}
    sc = parse_scenarios(data, limits=Limits(unchecked_ranges=True))["s"]
    s = shiplab.step(shiplab.step(shiplab.make_state(sc)))  # at rest: no force, finite
    assert np.isfinite(s.data[: F.R + 1]).all()
    with pytest.raises(NonFiniteStateError, match=r"step 3 .*ship 'wild'") as info:
        shiplab.step(s, shiplab.Controls(engine=1.0))  # thrust on a weightless hull
    assert info.value.step_index == 3
