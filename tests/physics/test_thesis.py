"""The thesis model (shiplab/physics/models/thesis.py) against hand calculations from its equations.

Surge:  M (1 + k_x) u' = K_pt tau(n) n|n| D^4 q - b_d M u|u| (c_d astern) - F_r sin(delta)
                         + c_t M (v - r L/6) r
Yaw:    I_z r' = F_r L/2 - b_y(u) I_z r,   F_r = K_rd A_rd u|u| delta,   I_z = M L^2 / 12,
        b_y(u) = b_y (1 - f_u + f_u |u| / u_max)
Sway:   v' = b_y(u) (-c_v L r - v)
(the thesis's equations with tau = q = c_d = 1 and k_x = c_t = f_u = c_v = 0; see
shiplab/physics/models/thesis.py for the extensions).

Coefficients are read from the state (``ShipParams.table``) or the preset at test time, never
hard-coded, so the tests survive a re-fit of the presets; the numbers typed in are the pilot
card's (tests/reference/published.py), which a re-fit does not change.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import shiplab
from shiplab import presets
from shiplab.core.angles import wrap_pi
from shiplab.core.state import C, F, ShipStatus
from shiplab.physics.models import thesis
from shiplab.scenario.schema import ShipSpec
from tests.helpers import make_scenario as _scenario
from tests.helpers import one_ship as _one
from tests.helpers import preset_length as _length
from tests.reference import models as reference
from tests.reference.published import KNOT_MPS, THESIS_TANKER

PRESETS = ("lifeboat", "oil_tanker")
REL_TOL_STEADY = 1e-9  # steady speed after > 30 surge time constants
REL_TOL_MIRROR = 1e-9  # port vs starboard turn
REL_TOL_BASELINE = 1e-9  # pure-Python reference model vs shiplab.step
REL_TOL_DT = 0.005  # dt = 1 s vs dt = 0.05 s, 0.5 % of the distance made good
ROUNDING = 1e-12  # slack for floating-point rounding in rate-limit checks
TWO_PI = 2.0 * math.pi


def _close(a, b, rel: float) -> bool:
    a = np.asarray(a, dtype=float)
    b = np.asarray(b, dtype=float)
    return bool(np.all(np.abs(a - b) <= rel * np.maximum(1.0, np.maximum(np.abs(a), np.abs(b)))))


# --- steady speed: thrust = drag -------------------------------------------------------------
TELEGRAPH = (1.0, 0.6, 0.3, -0.2, -0.4)
THESIS_ONLY = {  # the extensions switched off: the thesis's own equations
    "surge_added_mass": 0.0,
    "turn_drag": 0.0,
    "yaw_damping_speed_fraction": 0.0,
    "astern_thrust_slope": 0.0,
    "astern_drag_factor": 1.0,
    "pivot_shift": 0.0,
}


def _hand_steady_speed(preset: str, n: np.ndarray) -> tuple[np.ndarray, float]:
    """Steady speed [m/s] at revolutions ``n`` [rev/s] from the preset's data and the model's
    documented equations: thrust K_pt tau(n) n|n| D^4 = drag b_d M u|u| (times c_d astern), with
    b_d = K_pt n_max^2 D^4 / (M u_max^2) and tau the telegraph table's thrust factors
    tau_k = b_d M u_k|u_k| c_d / (K_pt n_k|n_k| D^4), linear in n between the orders, constant
    beyond.  Also returns b_d."""
    ship = presets.load(preset).ship
    mp = ship["model_params"]
    kpt, dp, mass = ship["prop_coef"], ship["prop_diameter_m"], ship["mass_t"] * 1000.0
    n_max, u_max = ship["rpm_max"] / 60.0, ship["speed_max_kn"] * 1852.0 / 3600.0
    bd = kpt * n_max**2 * dp**4 / (mass * u_max**2)
    cd = mp["astern_drag_factor"]
    k = sorted(int(key.rsplit("_", 1)[1]) for key in mp if key.startswith("telegraph_rpm_"))
    nodes = sorted((mp[f"telegraph_rpm_{j}"] / 60.0, mp[f"telegraph_speed_kn_{j}"]) for j in k)
    n_k = np.array([a for a, _ in nodes])
    u_k = np.array([b for _, b in nodes]) * 1852.0 / 3600.0
    drag_k = bd * mass * u_k * np.abs(u_k) * np.where(u_k < 0, cd, 1.0)
    tau_k = drag_k / (kpt * n_k * np.abs(n_k) * dp**4)
    tau = np.interp(n, n_k, tau_k)
    u = n * np.sqrt(tau * kpt * dp**4 / (bd * mass * np.where(n < 0, cd, 1.0)))
    return u, bd


def test_steady_speed_where_thrust_equals_drag():
    """u_ss from thrust = drag with the telegraph table's thrust curve, ahead and astern."""
    scenarios = []
    for preset in PRESETS:
        gap = 4.0 * _length(preset)
        ships = [
            ShipSpec(id=f"e{k}", preset=preset, position=(0.0, k * gap))
            for k in range(len(TELEGRAPH))
        ]
        scenarios.append(_scenario(preset, ships, dt=20.0))
    s = shiplab.make_state(scenarios)
    tb = s.params.table
    engine = np.tile(TELEGRAPH, len(PRESETS))

    n_exp = np.empty(s.n_ships)
    u_ss = np.empty(s.n_ships)
    rate = np.empty(s.n_ships)
    for i in range(s.n_ships):
        preset = PRESETS[s.scenario[i]]
        ship = presets.load(preset).ship
        e = engine[i]
        n_exp[i] = e * ship["rpm_max"] / 60.0 if e >= 0 else -e * ship["rpm_min"] / 60.0
        (u_ss[i],), bd = _hand_steady_speed(preset, np.array([n_exp[i]]))
        # surge time constant about u_ss: (1 + k_x) / (2 b_d c_d |u_ss|)
        mp = ship["model_params"]
        cd = mp["astern_drag_factor"] if u_ss[i] < 0 else 1.0
        rate[i] = 2.0 * bd * cd * abs(u_ss[i]) / (1.0 + mp["surge_added_mass"])
    u_ss = np.clip(u_ss, tb[C.U_MIN], tb[C.U_MAX])
    t_end = 30.0 / np.min(rate)  # > 30 time constants
    assert t_end < 60_000.0

    s = shiplab.step(s, shiplab.Controls(engine=engine))
    while s.t < t_end:
        s = shiplab.step(s, None)
    assert np.all(s.status == ShipStatus.SAILING)
    np.testing.assert_allclose(s.n, n_exp, rtol=1e-12)
    np.testing.assert_allclose(s.u, u_ss, rtol=REL_TOL_STEADY)
    assert np.all(np.sign(s.u) == np.sign(engine))


def test_thesis_steady_speed_without_extensions():
    """The thesis's own law u_ss = n sqrt(K_pt D^4 / (b_d M)) when the extensions are off.

    With b_d set by full ahead (b_d = K_pt n_max^2 D^4 / (M u_max^2)) the law makes the steady
    speed proportional to the revolutions, u_ss = u_max n / n_max, so the tanker's pilot card
    (thesis appendix A.1, table 5.1 rows 7, 8 and 10: 15.6 kn at 103.7 rpm, 88.2 rpm astern)
    gives every telegraph order's speed by hand, e.g. -0.4 -> -0.4 x 88.2 / 103.7 x 15.6 kn
    = -5.31 kn.
    """
    preset = "oil_tanker"
    ship = presets.load(preset).ship
    params = dict(THESIS_ONLY)  # and no telegraph table: a ship given field by field
    fields = {k: v for k, v in ship.items() if k != "model_params"}
    ships = [
        ShipSpec(id=f"e{k}", position=(0.0, 1000.0 * k), model_params=params, **fields)
        for k in range(len(TELEGRAPH))
    ]
    s = shiplab.make_state(_scenario("plain", ships, dt=20.0))
    card = THESIS_TANKER
    rpm = np.array(
        [e * (card["full_ahead_rpm"] if e >= 0 else card["full_astern_rpm"]) for e in TELEGRAPH]
    )
    u_ss = rpm / card["full_ahead_rpm"] * card["full_ahead_kn"] * KNOT_MPS
    assert u_ss[-1] == pytest.approx(-5.307 * KNOT_MPS, abs=1e-3 * KNOT_MPS)  # by hand, above
    bd = s.params.table[thesis.BD]
    t_end = 30.0 / np.min(2.0 * bd * np.abs(u_ss))  # > 30 surge time constants
    s = shiplab.step(s, shiplab.Controls(engine=np.array(TELEGRAPH)))
    while s.t < t_end:
        s = shiplab.step(s, None)
    np.testing.assert_allclose(s.n, rpm / 60.0, rtol=1e-12)
    np.testing.assert_allclose(s.u, u_ss, rtol=REL_TOL_STEADY)


# --- yaw decay with the rudder amidships -----------------------------------------------------
@pytest.mark.parametrize("preset", PRESETS)
@pytest.mark.parametrize("variant", ["thesis", "speed_damping"])
def test_yaw_rate_decays_exponentially(preset, variant):
    """r' = -b_y(u) r at constant speed: r = r0 exp(-b_eff t), b_eff = b_y (1 - f_u + f_u u/u_max).

    ``thesis``: the extensions off (b_eff = b_y); ``speed_damping``: the preset's f_u with the
    turn drag off (which keeps the speed constant).
    """
    speed = 8.0 * 1852.0 / 3600.0
    r0 = 0.5 * speed / _length(preset)  # a brisk turn: radius of two ship lengths
    params = dict(THESIS_ONLY) if variant == "thesis" else {"turn_drag": 0.0}
    s = _one(preset, speed_kn=8.0, model_params=params).replace(r=r0)
    tb = s.params.table[:, 0]
    fu = tb[thesis.FU]
    assert (fu == 0.0) == (variant == "thesis")
    b_y = tb[thesis.BY] * (1.0 - fu + fu * speed / tb[C.U_MAX])
    dt = s.params.dt
    n_sub = max(1, math.ceil(dt / tb[C.MAX_SUBSTEP] - 1e-9))
    h = dt / n_sub
    z = -b_y * h
    rk4_factor = 1 + z + z**2 / 2 + z**3 / 6 + z**4 / 24  # RK4 applied to r' = -b_y r
    for t_check in (10.0, 30.0):
        while s.t < t_check - 1e-9:
            s = shiplab.step(s, None)
        assert s.u[0] == pytest.approx(speed, rel=1e-9)  # thrust = drag, no turn drag
        exact = r0 * math.exp(-b_y * s.t)
        # RK4 local error ~ z^5/120 per sub-step, relative; over b_y t / |z| sub-steps
        tol = 2.0 * b_y * s.t * z**4 / 120.0 + 1e-12
        assert s.delta[0] == 0.0
        assert abs(s.r[0] - exact) <= tol * abs(exact), (s.r[0], exact, tol)
        # and exactly the RK4 amplification factor
        steps = round(s.t / dt) * n_sub
        assert s.r[0] == pytest.approx(r0 * rk4_factor**steps, rel=1e-10)


@pytest.mark.parametrize("preset", PRESETS)
def test_reference_point_drifts_outward_in_a_steady_turn(preset):
    """Extension 7: in a steady turn v -> -c_v L r (the pivot lies c_v L ahead of the reference)."""
    s = _one(preset, speed_kn=presets.load(preset).ship["speed_max_kn"])
    s = shiplab.step(s, shiplab.Controls.from_degrees(rudder_deg=20.0))
    t_end = 40.0 / s.params.table[thesis.BY, 0]
    while s.t < t_end:
        s = shiplab.step(s, None)
    tb = s.params.table[:, 0]
    assert s.r[0] > 0 and s.v[0] < 0  # turning to starboard, drifting to port (outward)
    assert s.v[0] == pytest.approx(-tb[thesis.CV] * tb[C.LENGTH] * s.r[0], rel=1e-3)


# --- port/starboard mirror -------------------------------------------------------------------
@pytest.mark.parametrize("preset", PRESETS)
def test_port_and_starboard_turns_mirror(preset):
    starboard = _scenario("stbd", [ShipSpec(id="a", preset=preset, position=(0, 0), speed_kn=9)])
    port = _scenario("port", [ShipSpec(id="a", preset=preset, position=(0, 0), speed_kn=9)])
    s = shiplab.make_state([starboard, port])  # two scenarios: they overlap but never collide
    orders = [(35, 1.0), (-20, 0.5), (10, -0.3), (0, 0.8)]
    for rudder, engine in orders:
        s = shiplab.step(
            s, shiplab.Controls.from_degrees(rudder_deg=[rudder, -rudder], engine=engine)
        )
        for _ in range(80):
            s = shiplab.step(s, None)
            assert _close(s.x[0], s.x[1], REL_TOL_MIRROR)
            assert _close(s.y[0], -s.y[1], REL_TOL_MIRROR)
            assert _close(wrap_pi(s.psi[0] + s.psi[1]), 0.0, REL_TOL_MIRROR)
            assert _close(s.r[0], -s.r[1], REL_TOL_MIRROR)
            assert _close(s.v[0], -s.v[1], REL_TOL_MIRROR)
            assert _close(s.delta[0], -s.delta[1], REL_TOL_MIRROR)
            assert _close(s.u[0], s.u[1], REL_TOL_MIRROR)
    assert np.all(s.status == ShipStatus.SAILING)
    assert abs(s.y[0]) > _length(preset)  # the manoeuvre went somewhere


# --- actuator limits (hypothesis) ------------------------------------------------------------
orders_strategy = st.lists(
    st.tuples(
        st.floats(-60.0, 60.0),  # rudder order [deg], also beyond the limit
        st.floats(-1.0, 1.0),  # telegraph
        st.integers(1, 6),  # steps held
    ),
    min_size=1,
    max_size=8,
)


@settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(preset=st.sampled_from(PRESETS), orders=orders_strategy, dt=st.sampled_from([0.5, 1.0, 3.0]))
def test_rudder_and_revolutions_respect_rate_and_limit(preset, orders, dt):
    ship = presets.load(preset).ship
    rudder_max = math.radians(ship.get("rudder_max_deg", 35.0))
    assert ship.get("rudder_max_deg", 35.0) == 35.0
    rudder_rate = 2.0 * rudder_max / ship["rudder_hard_over_s"]  # hard over to hard over
    n_max = ship["rpm_max"] / 60.0
    n_min = ship["rpm_min"] / 60.0
    n_rate = (n_max - n_min) / ship["engine_reversal_s"]
    s = _one(preset, dt=dt, speed_kn=6.0)
    for rudder_deg, engine, hold in orders:
        s_prev = s
        s = shiplab.step(s, shiplab.Controls.from_degrees(rudder_deg=rudder_deg, engine=engine))
        for k in range(hold):
            if k:
                s_prev, s = s, shiplab.step(s, None)
            assert abs(s.delta[0] - s_prev.delta[0]) <= rudder_rate * dt * (1 + ROUNDING) + ROUNDING
            assert abs(s.delta[0]) <= rudder_max * (1 + ROUNDING)
            assert abs(s.n[0] - s_prev.n[0]) <= n_rate * dt * (1 + ROUNDING) + ROUNDING
            assert n_min * (1 + ROUNDING) <= s.n[0] <= n_max * (1 + ROUNDING)
    # held long enough, the rudder reaches the (clipped) order exactly
    target = min(max(math.radians(orders[-1][0]), -rudder_max), rudder_max)
    for _ in range(math.ceil(2 * rudder_max / (rudder_rate * dt)) + 1):
        s = shiplab.step(s, None)
    assert s.delta[0] == pytest.approx(target, abs=ROUNDING)


@settings(max_examples=15, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(
    preset=st.sampled_from(PRESETS),
    orders=st.lists(
        st.tuples(
            st.sampled_from(["rudder", "engine", "heading", "speed", "autopilot", "rpm"]),
            st.floats(-1.0, 1.0),
        ),
        min_size=1,
        max_size=25,
    ),
)
def test_values_stay_finite_for_random_orders(preset, orders):
    ship = presets.load(preset).ship
    length = ship["length_m"]
    s = _one(preset, speed_kn=5.0, destination=(20 * length, 5 * length), autopilot=True)
    for kind, v in orders:
        if kind == "rudder":
            c = shiplab.Controls.from_degrees(rudder_deg=35.0 * v)
        elif kind == "engine":
            c = shiplab.Controls(engine=v)
        elif kind == "heading":
            c = shiplab.Controls.from_degrees(heading_deg=360.0 * v)
        elif kind == "speed":
            c = shiplab.Controls.from_degrees(speed_kn=ship["speed_max_kn"] * v)
        elif kind == "rpm":
            c = shiplab.Controls(rpm=2.0 * ship["rpm_max"] * v)  # beyond the limits too
        else:
            c = shiplab.Controls(autopilot=float(v > 0))
        s = shiplab.step(s, c)
        for _ in range(3):
            s = shiplab.step(s, None)
        dyn = s.data[[F.X, F.Y, F.PSI, F.U, F.V, F.R, F.DELTA, F.N, F.HEADING_INT]]
        assert np.all(np.isfinite(dyn))
        assert 0.0 <= s.psi[0] < TWO_PI
        tb = s.params.table[:, 0]
        assert tb[C.U_MIN] <= s.u[0] <= tb[C.U_MAX]


# --- integration accuracy --------------------------------------------------------------------
def test_lifeboat_one_second_steps_agree_with_fine_steps():
    """Positions after 120 s of a 35 deg turn: dt = 1 s vs dt = 0.05 s within 0.5 %."""
    out = {}
    for dt in (1.0, 0.05):
        s = _one("lifeboat", dt=dt, speed_kn=10.0)
        s = shiplab.step(s, shiplab.Controls.from_degrees(rudder_deg=35.0))
        while s.step_index < round(120.0 / dt):
            s = shiplab.step(s, None)
        assert s.t == pytest.approx(120.0, abs=1e-9)
        out[dt] = s
    coarse, fine = out[1.0], out[0.05]
    made_good = math.hypot(fine.x[0], fine.y[0])
    assert made_good > 2 * _length("lifeboat")
    err = math.hypot(coarse.x[0] - fine.x[0], coarse.y[0] - fine.y[0])
    assert err <= REL_TOL_DT * made_good, (err, made_good)
    assert abs(wrap_pi(coarse.psi[0] - fine.psi[0])) <= REL_TOL_DT * math.pi
    assert coarse.u[0] == pytest.approx(fine.u[0], rel=REL_TOL_DT)


# --- the plain-Python reference model (also the benchmark's baseline) -------------------------
def test_plain_python_reference_matches_shiplab_step():
    ships = [
        _scenario("a", [ShipSpec(id="a", preset="lifeboat", position=(0, 0), speed_kn=10)]),
        _scenario("b", [ShipSpec(id="b", preset="oil_tanker", position=(0, 0), speed_kn=12)]),
    ]
    s = shiplab.make_state(ships)
    b_ships, b_params = reference.baseline_from_state(s)
    plan = [(35.0, 1.0, 60), (-35.0, 0.5, 60), (15.0, -0.5, 80), (0.0, 0.2, 50)]
    tb = s.params.table
    for rudder_deg, engine, hold in plan:
        c = shiplab.Controls.from_degrees(rudder_deg=rudder_deg, engine=engine)
        packed = c.pack(s.n_ships, tb[C.N_MAX], tb[C.N_MIN])
        for i in range(s.n_ships):
            reference.baseline_order(b_ships[i], b_params[i], rudder=packed[0, i], n=packed[1, i])
        for k in range(hold):
            s = shiplab.step(s, c if k == 0 else None)
            reference.baseline_step(b_ships, b_params, s.params.dt)
            got = np.array([[b[j] for j in (*range(7), reference.BV)] for b in b_ships]).T
            want = s.data[[F.X, F.Y, F.PSI, F.U, F.R, F.DELTA, F.N, F.V]]
            assert _close(got, want, REL_TOL_BASELINE), np.abs(got - want).max()
    assert np.all(s.status == ShipStatus.SAILING)
