"""Current, wind and waves (shiplab.physics.sea) against hand calculations.

Every expected figure is worked out here from the formulas and tables the module cites
(Blendermann 1994 via Fossen's table, Faltinsen's short-wave drift, Fujii & Takahashi's
factor, Clarke et al. 1983), not read from the code under test.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

import shiplab
from shiplab.core.layout import C
from shiplab.core.units import KNOT
from shiplab.physics import sea as env
from shiplab.physics.models import get_model

CURRENT_KN = 2.0
RUN_S = 600
CURRENT_TOL = 1e-3  # the 0.1 %
PRESETS = ("lifeboat", "kvlcc2", "mariner_nomoto")  # thesis, MMG, Nomoto


def _run(preset: str, environment: dict | None, steps: int, **ship: object) -> shiplab.SimState:
    b = shiplab.ScenarioBuilder("t")
    ship.setdefault("speed_kn", 8.0)
    b.ship("a", preset=preset, position=(0.0, 0.0), heading_deg=0.0, **ship)
    if environment:
        b.environment(**environment)
    s = shiplab.make_state(b.build())
    for _ in range(steps):
        s = shiplab.step(s)
    return s


# -- current ----------------------------------------------------------------------------------


@pytest.mark.parametrize("preset", PRESETS)
def test_uniform_current_displaces_by_speed_times_time(preset: str) -> None:
    """Rudder amidships, engine steady: 2 kn x 600 s = 2 x 1852 / 3600 x 600 = 617.33 m east."""
    still = _run(preset, None, RUN_S)
    tide = _run(preset, {"current": {"speed_kn": CURRENT_KN, "direction_deg": 90.0}}, RUN_S)
    expected = 2.0 * 1852.0 / 3600.0 * 600.0  # 617.333 m, the hand figure
    assert expected == pytest.approx(617.3, abs=0.05)
    east = tide.y[0] - still.y[0]
    north = tide.x[0] - still.x[0]
    assert east == pytest.approx(expected, rel=CURRENT_TOL)
    assert abs(north) < CURRENT_TOL * expected
    assert tide.u[0] == pytest.approx(still.u[0], rel=1e-12)  # speed through the water
    assert tide.v[0] == pytest.approx(still.v[0], abs=1e-12)


def test_turning_circle_drifts_with_the_current() -> None:
    """A turn in a current: after one full turn (time T) the circle has moved by c T."""
    steps = 400
    turn = {"rudder_deg": 35.0}
    still = shiplab.ScenarioBuilder("s").ship(
        "a", preset="lifeboat", position=(0, 0), speed_kn=8.0, **turn
    )
    s0 = shiplab.make_state(still.build())
    tide_b = shiplab.ScenarioBuilder("c").ship(
        "a", preset="lifeboat", position=(0, 0), speed_kn=8.0, **turn
    )
    tide_b.environment(current={"speed_kn": CURRENT_KN, "direction_deg": 0.0})
    s1 = shiplab.make_state(tide_b.build())
    turned = 0.0
    last = s0.psi[0]
    t_turn = 0.0
    for _ in range(steps):
        t_turn += 1.0
        s0 = shiplab.step(s0)
        s1 = shiplab.step(s1)
        turned += math.remainder(s0.psi[0] - last, 2.0 * math.pi)
        last = s0.psi[0]
        if turned >= 2.0 * math.pi:
            break
    assert turned >= 2.0 * math.pi, "the lifeboat did not complete a turn"
    assert s1.psi[0] == pytest.approx(s0.psi[0], abs=1e-12)  # the same turn through the water
    drift = s1.x[0] - s0.x[0]  # current sets north
    assert drift == pytest.approx(CURRENT_KN * KNOT * t_turn, rel=CURRENT_TOL)


def test_grid_current_is_bilinear_in_the_step(tmp_path) -> None:
    """A stopped ship in a grid current moves with the hand-interpolated current.

    Grid x = 0, 1000 m; y = 0, 1000 m; east_kn = [[0, 1], [2, 4]].  At (250, 500):
    (1 - 0.25) ((1 - 0.5) 0 + 0.5 x 1) + 0.25 ((1 - 0.5) 2 + 0.5 x 4) = 0.375 + 0.75 = 1.125 kn.
    """
    path = tmp_path / "current.npz"
    np.savez(
        path,
        x_m=[0.0, 1000.0],
        y_m=[0.0, 1000.0],
        north_kn=np.zeros((2, 2)),
        east_kn=[[0.0, 1.0], [2.0, 4.0]],
    )
    b = shiplab.ScenarioBuilder("g").ship(
        "a", preset="lifeboat", position=(250.0, 500.0), speed_kn=0.0, rpm=0.0
    )
    b.environment(current={"file": str(path)})
    sim = shiplab.simulate(b.build(), steps=1)
    rec = sim.to_dataframe()
    hand = 1.125  # kn
    assert rec["sog_kn"].iloc[0] == pytest.approx(hand, rel=1e-12)
    assert rec["course_deg"].iloc[0] == pytest.approx(90.0, abs=1e-9)
    assert rec["stw_kn"].iloc[0] == 0.0
    dy = rec["y"].iloc[1] - rec["y"].iloc[0]
    # the ship moves 0.58 m in the 1 s step: the current changes by 3e-4 kn over it
    assert dy == pytest.approx(hand * KNOT * 1.0, rel=1e-3)


def test_records_have_water_and_ground_columns() -> None:
    """In still water speed and course through the water equal those over ground."""
    b = shiplab.ScenarioBuilder("r").ship("a", preset="lifeboat", position=(0, 0), speed_kn=6)
    rec = shiplab.simulate(b.build(), steps=3).to_dataframe()
    np.testing.assert_array_equal(rec["stw_kn"], rec["sog_kn"])
    np.testing.assert_array_equal(rec["ctw_deg"], rec["course_deg"])
    assert (rec["drift_deg"] == 0.0).all()


def test_calm_water_compiles_to_the_calm_step() -> None:
    """No environment: C.ENV is 0 and the parameters carry no environment arrays."""
    b = shiplab.ScenarioBuilder("calm").ship("a", preset="lifeboat", position=(0, 0))
    p = shiplab.make_state(b.build()).params
    assert p.table[C.ENV, 0] == 0.0
    assert p.env.shape == (0, 0)
    assert math.isinf(p.table[C.DEPTH, 0])


# -- wind -------------------------------------------------------------------------------------


def test_blendermann_coefficients_at_three_angles() -> None:
    """Loaded tanker (C_Dt 0.70, C_Dl,AF 0.90 bow / 0.55 stern, delta 0.40), A_F / A_L = 0.25.

    gamma = 0:      C_X = -0.90, C_Y = 0, C_N = 0.
    gamma = 90 deg: den = 1 (sin 180 deg = 0): C_X = -0.90 cos 90 = 0, C_Y = 0.70, C_N = 0.
    gamma = 135 deg (stern value): C_Dl = 0.55 x 0.25 = 0.1375, sin^2(270 deg) = 1,
        den = 1 - 0.2 (1 - 0.1375 / 0.70) = 0.839286,
        C_X = -0.55 cos 135 / den = 0.463381, C_Y = 0.70 sin 135 / den = 0.589757,
        C_N = (0 - 0.18 x 45 deg in rad) C_Y = -0.141372 x 0.589757 = -0.083375.
    """
    cdt, bow, stern, delta = env.BLENDERMANN["tanker_loaded"]
    assert (cdt, bow, stern, delta) == (0.70, 0.90, 0.55, 0.40)
    hand = {
        0.0: (-0.90, 0.0, 0.0),
        90.0: (0.0, 0.70, 0.0),
        135.0: (0.463381, 0.589757, -0.083375),
    }
    for deg, expected in hand.items():
        got = env.wind_load_coefficients(math.radians(deg), cdt, bow, stern, delta, 0.25, 0.0)
        np.testing.assert_allclose(got, expected, atol=2e-6)
    # port-starboard symmetry: wind from starboard mirrors sway force and moment
    cx, cy, cn = env.wind_load_coefficients(math.radians(-135.0), cdt, bow, stern, delta, 0.25, 0.0)
    np.testing.assert_allclose((cx, cy, cn), (0.463381, -0.589757, 0.083375), atol=2e-6)


def test_wind_loads_at_three_angles_by_hand() -> None:
    """The same tanker at rest, 20 m/s apparent wind, A_F = 250 m^2, A_L = 1000 m^2, L = 100 m.

    q = 1/2 x 1.224 x 20^2 = 244.8 Pa; X = q A_F C_X, Y = q A_L C_Y, N = q A_L L C_N with the
    coefficients worked out in test_blendermann_coefficients_at_three_angles.
    """
    et = np.zeros((env.E.COUNT, 1))
    et[env.E.AREA_F, 0], et[env.E.AREA_L, 0] = 250.0, 1000.0
    (et[env.E.CDT, 0], et[env.E.CDL_BOW, 0], et[env.E.CDL_STERN, 0], et[env.E.DELTA, 0]) = (
        env.BLENDERMANN["tanker_loaded"]
    )
    q = 244.8
    hand = {0.0: (-0.90, 0.0, 0.0), 90.0: (0.0, 0.70, 0.0), 135.0: (0.463381, 0.589757, -0.083375)}
    for deg, (cx, cy, cn) in hand.items():
        g = math.radians(deg)
        # the wind's velocity such that the apparent wind of a ship at rest heading north has
        # angle of attack gamma: (u_rw, v_rw) = 20 (cos gamma, -sin gamma)
        wind_n, wind_e = -20.0 * math.cos(g), 20.0 * math.sin(g)
        x, y, n = env.wind_load(et, 0, 100.0, 0.0, 0.0, 0.0, 0.0, 0.0, wind_n, wind_e)
        np.testing.assert_allclose(
            (x, y, n),
            (q * 250.0 * cx, q * 1000.0 * cy, q * 1000.0 * 100.0 * cn),
            rtol=2e-5,
            atol=1e-6 * q * 1000.0 * 100.0,
        )


def test_head_wind_lowers_the_steady_speed_as_by_hand() -> None:
    """Lifeboat (thesis), 40 kn head wind, revolutions held: thrust = hull drag + wind drag.

    In calm water thrust = b_d M u0^2.  Head on (gamma = 0) the wind drag is
    q (V + u)^2 with q = 1/2 rho_a A_F C_Dl,AF(bow) (C_X = -C_Dl,AF), so the steady speed solves
    (b_d M + q) u^2 + 2 q V u + q V^2 - b_d M u0^2 = 0.
    """
    u0 = 6.0 * KNOT
    wind = 40.0 * KNOT
    ship = shiplab.presets.load("lifeboat").ship
    coef = get_model("thesis").coefficients(ship)
    mass = ship["mass_t"] * 1000.0
    width = ship["width_m"]
    area_f = ship.get("windage_frontal_m2", 0.4 * width * width)
    cdl = env.BLENDERMANN[ship.get("windage_type", "cargo_loaded")][1]
    bm = coef["drag_coef"] * mass
    q = 0.5 * 1.224 * area_f * cdl
    a, b, c = bm + q, 2.0 * q * wind, q * wind**2 - bm * u0**2
    hand = (-b + math.sqrt(b * b - 4.0 * a * c)) / (2.0 * a)
    s = _run("lifeboat", {"wind": {"speed_kn": 40.0, "direction_deg": 0.0}}, 900, speed_kn=6.0)
    calm = _run("lifeboat", None, 10, speed_kn=6.0)
    assert s.u[0] < calm.u[0]
    assert s.u[0] == pytest.approx(hand, rel=2e-3)
    assert s.psi[0] == pytest.approx(0.0, abs=1e-9)  # head on: no sway force, no moment


@pytest.mark.parametrize("preset", PRESETS)
def test_beam_wind_gives_leeway_to_leeward(preset: str) -> None:
    """Wind from the west (port side of a ship heading north): the ship sets east."""
    s = _run(preset, {"wind": {"speed_kn": 40.0, "direction_deg": 270.0}}, 60)
    calm = _run(preset, None, 60)
    assert s.v[0] > 0.0  # sway to starboard, away from the wind
    assert s.y[0] - calm.y[0] > 0.0


def test_leeway_balances_the_lateral_resistance() -> None:
    """Clarke et al. (1983) for L 100 m, B 15 m, T 6 m, C_B 0.7 and cross-flow drag C_D = 1.

    Y'_v = pi (0.06)^2 (1 + 0.4 x 0.7 x 2.5) = 0.019227, c_1 = 1/2 1025 100^2 Y'_v = 98536,
    c_2 = 1/2 1025 x 100 x 6 = 307500.  For Y = 50 kN at u = 5 m/s:
    307500 v^2 + 492680 v - 50000 = 0  ->  v = 0.095762 m/s.
    """
    c1, c2 = env.sway_coefficients(100.0, 15.0, 6.0, 0.7)
    assert c1 == pytest.approx(0.5 * 1025.0 * 100.0**2 * math.pi * 0.06**2 * 1.7, rel=1e-12)
    assert c2 == pytest.approx(307500.0)
    et = np.zeros((env.E.COUNT, 1))
    et[env.E.SWAY_LIN, 0], et[env.E.SWAY_QUAD, 0] = c1, c2
    a, b, c = c2, c1 * 5.0, -50000.0
    hand = (-b + math.sqrt(b * b - 4 * a * c)) / (2 * a)
    assert hand == pytest.approx(0.095762, rel=1e-5)
    assert env.leeway(et, 0, 5.0, 50000.0) == pytest.approx(hand, rel=1e-12)
    assert env.leeway(et, 0, 5.0, -50000.0) == pytest.approx(-hand, rel=1e-12)


def test_gusts_are_seeded_and_follow_the_spectrum() -> None:
    """Same seeds, same gusts; their variance is the Harris spectrum's integral over the band.

    sigma^2 = int S(f) df, S(f) = 4 kappa L V / (2 + (f L / V)^2)^(5/6), L = 1800 m (DNV-RP-C205),
    integrated here with scipy over the harmonics' band.
    """
    from scipy.integrate import quad

    v = 15.0
    g1 = env.gust_harmonics(v, "harris", (3, 7))
    assert np.array_equal(g1, env.gust_harmonics(v, "harris", (3, 7)))
    assert not np.array_equal(g1, env.gust_harmonics(v, "harris", (3, 8)))
    lo, hi = env.GUST_BAND_HZ
    var, _ = quad(
        lambda f: 4 * 0.0026 * 1800.0 * v / (2 + (f * 1800.0 / v) ** 2) ** (5 / 6), lo, hi
    )
    t = np.arange(0.0, 200_000.0, 0.5)
    series = np.array([env.gust_speed(g1, 0, ti) for ti in t[::40]])
    amp = g1[1::3]
    assert 0.5 * np.sum(amp**2) == pytest.approx(var, rel=0.05)
    assert np.std(series) == pytest.approx(math.sqrt(var), rel=0.15)


def test_gusty_runs_repeat_bit_for_bit() -> None:
    wind = {"speed_kn": 30.0, "direction_deg": 270.0, "gusts": {"model": "harris", "seed": 7}}
    a = _run("lifeboat", {"wind": wind}, 50)
    b = _run("lifeboat", {"wind": wind}, 50)
    steady = _run("lifeboat", {"wind": {"speed_kn": 30.0, "direction_deg": 270.0}}, 50)
    assert np.array_equal(a.data, b.data, equal_nan=True)
    assert not np.array_equal(a.data, steady.data, equal_nan=True)


# -- waves ------------------------------------------------------------------------------------


def test_wave_drift_of_the_waterline_by_hand() -> None:
    """Faltinsen's short-wave drift on a 100 m x 16 m waterline with a 20 m wedge bow.

    q = 1/2 rho g H_s^2 / 8 = 0.5 x 1025 x 9.81 x 9 / 8 = 5656.08 N/m (H_s = 3 m).  Wedge: w =
    sqrt(20^2 + 8^2) = 21.5407 m, sin a = 8 / w = 0.371391, cos a = 20 / w = 0.928477.
    Head seas: only the bow faces: X = -2 q w sin^3 a = -q B sin^2 a = -12482.4 N, Y = N = 0.
    Beam seas from starboard: the starboard side (80 m, centred 10 m abaft midships) and the
    starboard bow face (centred 40 m forward, 4 m out):
    Y = -q (80 + w cos^3 a) = -q (80 + 17.2414) = -550005 N,
    X = -q w cos^2 a sin a = -q 6.89655 = -39007.4 N,
    N = sum of x_c F_y - y_c F_x = -10 (-80 q) + 40 (-17.2414 q) - 4 (-6.89655 q)
      = q (800 - 689.655 + 27.586) = 137.931 q = 780149 N m.
    """
    q = 0.5 * 1025.0 * 9.81 * 9.0 / 8.0
    et = np.zeros((env.E.COUNT, 1))
    et[env.E.WAVE_Q, 0] = q
    et[env.E.WAVE_FROM, 0] = 0.0
    x, y, n = env.wave_load(et, 0, 100.0, 16.0, 0.0)
    w = math.hypot(20.0, 8.0)
    sa, ca = 8.0 / w, 20.0 / w
    assert x == pytest.approx(-q * 16.0 * sa * sa, rel=1e-12)
    assert x == pytest.approx(-12482.4, rel=1e-5)
    assert y == pytest.approx(0.0, abs=1e-6) and n == pytest.approx(0.0, abs=1e-3)
    et[env.E.WAVE_FROM, 0] = math.radians(90.0)
    x, y, n = env.wave_load(et, 0, 100.0, 16.0, 0.0)
    assert y == pytest.approx(-q * (80.0 + w * ca**3), rel=1e-9)
    assert y == pytest.approx(-550005.0, rel=1e-5)
    assert x == pytest.approx(-q * w * ca * ca * sa, rel=1e-9)
    assert n == pytest.approx(q * (800.0 - 40.0 * w * ca**3 + 4.0 * w * ca * ca * sa), rel=1e-9)
    assert n == pytest.approx(780149.0, rel=1e-5)


def test_wave_reflection_factor_against_bessel_tables() -> None:
    """Fujii-Takahashi at k T = 1: I_1(1) = 0.5651591040, K_1(1) = 0.6019072302 (A&S 9.8).

    alpha = pi^2 I_1^2 / (pi^2 I_1^2 + K_1^2) = 3.152399 / (3.152399 + 0.362292) = 0.896921.
    k T = 1 with T = 10 m: k = 0.1 /m, omega = sqrt(g k), T_p = 2 pi / omega.
    """
    period = 2.0 * math.pi / math.sqrt(9.81 * 0.1)
    assert env.wave_reflection(period, 10.0) == pytest.approx(0.896921, rel=1e-5)


def test_head_seas_slow_a_ship_and_beam_seas_push_it_downwave() -> None:
    head = _run("kvlcc2", {"waves": {"height_m": 4.0, "period_s": 8.0, "direction_deg": 0}}, 300)
    beam = _run("kvlcc2", {"waves": {"height_m": 4.0, "period_s": 8.0, "direction_deg": 270}}, 60)
    calm = _run("kvlcc2", None, 300)
    assert head.u[0] < calm.u[0]
    assert beam.v[0] > 0.0  # from the west (port): pushed to starboard


def test_a_state_in_an_environment_pickles_and_steps_the_same() -> None:
    import pickle

    b = shiplab.ScenarioBuilder("p").ship("a", preset="lifeboat", position=(0, 0), speed_kn=6)
    b.environment(current={"speed_kn": 1.5, "direction_deg": 45.0}, wind={"speed_kn": 20})
    s = shiplab.make_state(b.build())
    again = pickle.loads(pickle.dumps(s, protocol=4))
    assert not again.params.env.flags.writeable
    assert np.array_equal(shiplab.step(again).data, shiplab.step(s).data, equal_nan=True)
