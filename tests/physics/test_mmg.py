"""The MMG standard model (shiplab/physics/models/mmg.py) against the paper's equations and figures.

Published figures: Yasukawa & Yoshimura (2015), Table 4 (via shared/reference/kvlcc2_mmg.yaml,
unconfirmed secondary transcription): KVLCC2 L7 model, 35 deg turning, calculated advance 3.31 L
and tactical diameter 3.36 L.  Measured here (midship point, dt = 0.1 s, 15.68 deg/s rudder,
1.18 m/s approach at the self-propulsion point 11.86 rps): starboard 3.081 L / 3.118 L
(-6.9 % / -7.2 %), port 3.092 L / 3.105 L (-6.6 % / -7.6 %).  At the 17.95 rps of public test
fixtures (not a steady approach: the model then accelerates to 1.79 m/s) the turn is tighter
still (2.59 L / 2.81 L), so the operating point does not close the gap.

The turning figures are measured with a small harness of this module (advance = distance along
the approach heading when the heading has changed 90 deg, tactical diameter = distance across it
at 180 deg, both of the midship point, interpolated between steps).
"""

from __future__ import annotations

import functools
import math

import numpy as np
import pytest

import shiplab
from shiplab import presets
from shiplab.core.angles import wrap_pi_float as _wrap
from shiplab.core.state import C, F
from shiplab.core.units import KNOT
from shiplab.physics.bridge import begin_step
from shiplab.physics.contact import end_step
from shiplab.physics.models import get_model, mmg
from tests.helpers import ship_column as _scenario
from tests.reference import models as reference
from tests.reference import published as pub

PAPER_ADVANCE_L = pub.KVLCC2_L7_TURNING_ADVANCE_L  # Yasukawa & Yoshimura (2015) Table 4, L7, 35 deg
PAPER_TACTICAL_L = pub.KVLCC2_L7_TURNING_TACTICAL_L
REL_TOL_PAPER = 0.10  # issue 3, item 6
REL_TOL_DT = 0.005  # halving the step changes a figure by less than 0.5 % (issue 3, item 6)
REL_TOL_EQUATIONS = 1e-9  # compiled forces vs the hand-written paper formulas below
REL_TOL_MIRROR = 1e-9
REL_TOL_STEADY = 1e-6  # steady speed after 60 surge time constants
APPROACH_MPS = pub.SIMMAN_L7_APPROACH_MPS  # SIMMAN 2020 case 1.2
RUDDER_DEG = 35.0
MIN_DRIFT_DEG = 5.0  # a 35 deg turn of a full-form ship drifts well over 5 deg


@functools.cache
def _turn(
    preset: str = "kvlcc2_l7",
    side: int = 1,
    dt: float = 0.1,
    params: tuple[tuple[str, float], ...] = (),
    speed_mps: float = APPROACH_MPS,
) -> dict[str, np.ndarray | float]:
    """A 35 deg turn from a straight approach: figures [m] and the recorded track."""
    spec = {"speed_kn": speed_mps / KNOT, "model_params": dict(params)}
    state = shiplab.make_state(_scenario(preset, dt, **spec))
    state = shiplab.step(state, shiplab.Controls.from_degrees(rudder_deg=[side * RUDDER_DEG]))
    rows = [(0.0, 0.0, 0.0, 0.0, speed_mps, 0.0, 0.0, 0.0)]
    turned, psi = 0.0, 0.0
    while abs(turned) < 1.5 * math.pi:
        turned += _wrap(float(state.psi[0]) - psi)
        psi = float(state.psi[0])
        rows.append(
            (state.t, turned, state.x[0], state.y[0], state.u[0], state.v[0], state.r[0], psi)
        )
        assert state.t < 2000.0, "the turn did not finish"
        state = shiplab.step(state)
    t, h, x, y, u, v, r, p = (np.array(c) for c in zip(*rows, strict=True))
    h = np.abs(h)
    return {
        "advance": float(np.interp(0.5 * math.pi, h, x)),
        "tactical_diameter": float(np.interp(math.pi, h, np.abs(y))),
        "t": t,
        "heading_change": h,
        "x": x,
        "y": y,
        "u": u,
        "v": v,
        "r": r,
        "psi": p,
    }


# --- published figures ----------------------------------------------------------------------
@pytest.mark.parametrize("side", [1, -1], ids=["starboard", "port"])
@pytest.mark.parametrize(
    ("figure", "paper"),
    [("advance", PAPER_ADVANCE_L), ("tactical_diameter", PAPER_TACTICAL_L)],
)
def test_kvlcc2_l7_turning_figures_match_the_paper(side: int, figure: str, paper: float) -> None:
    length = presets.load("kvlcc2_l7").ship["length_m"]
    sim = _turn(side=side)[figure] / length
    assert abs(sim / paper - 1.0) <= REL_TOL_PAPER, f"{figure}: {sim:.3f} L vs paper {paper} L"


def test_full_scale_kvlcc2_turns_like_the_model() -> None:
    """Froude similarity: the 320 m ship at 15.5 kn turns within 10 % of the paper as well."""
    length = presets.load("kvlcc2").ship["length_m"]
    res = _turn("kvlcc2", 1, 1.0, speed_mps=15.5 * KNOT)
    assert abs(res["advance"] / length / PAPER_ADVANCE_L - 1.0) <= REL_TOL_PAPER
    assert abs(res["tactical_diameter"] / length / PAPER_TACTICAL_L - 1.0) <= REL_TOL_PAPER


@pytest.mark.parametrize(("preset", "dt"), [("kvlcc2_l7", 0.1), ("kvlcc2", 1.0)])
def test_halving_the_step_changes_no_turning_figure_by_half_a_percent(
    preset: str, dt: float
) -> None:
    speed = APPROACH_MPS if preset == "kvlcc2_l7" else 15.5 * KNOT
    coarse = _turn(preset, 1, dt, speed_mps=speed)
    fine = _turn(preset, 1, dt / 2.0, speed_mps=speed)
    for fig in ("advance", "tactical_diameter"):
        assert abs(coarse[fig] / fine[fig] - 1.0) < REL_TOL_DT, fig


# --- physics --------------------------------------------------------------------------------
SYMMETRIC = (("gamma_r_neg", 0.5), ("gamma_r_pos", 0.5), ("c_2_neg", 1.3), ("c_2_pos", 1.3))


def test_port_and_starboard_turns_mirror_with_symmetric_coefficients() -> None:
    """The paper's gamma_R and C_2 differ with the flow's side (a single right-handed propeller);
    made equal, a port turn is the starboard turn's mirror image."""
    stb = _turn(side=1, params=SYMMETRIC)
    port = _turn(side=-1, params=SYMMETRIC)
    assert stb["x"].shape == port["x"].shape
    scale = float(np.max(np.abs(stb["x"])))
    np.testing.assert_allclose(port["x"], stb["x"], rtol=0, atol=REL_TOL_MIRROR * scale)
    np.testing.assert_allclose(port["y"], -stb["y"], rtol=0, atol=REL_TOL_MIRROR * scale)
    np.testing.assert_allclose(port["v"], -stb["v"], rtol=0, atol=REL_TOL_MIRROR)
    np.testing.assert_allclose(port["r"], -stb["r"], rtol=0, atol=REL_TOL_MIRROR)
    np.testing.assert_allclose(port["u"], stb["u"], rtol=REL_TOL_MIRROR)


def test_the_published_asymmetry_is_small_but_real() -> None:
    stb, port = _turn(side=1), _turn(side=-1)
    for fig in ("advance", "tactical_diameter"):
        gap = abs(stb[fig] / port[fig] - 1.0)
        assert 0.0 < gap < 0.02, fig


@pytest.mark.parametrize("side", [1, -1], ids=["starboard", "port"])
def test_a_turning_ship_sways_and_its_bow_points_inside_the_circle(side: int) -> None:
    res = _turn(side=side)
    k = int(np.searchsorted(res["heading_change"], math.pi))  # half way round
    u, v, r = res["u"][k], res["v"][k], res["r"][k]
    drift = math.degrees(math.atan2(-v, u))  # beta, positive: bow to starboard of the course
    assert np.sign(r) == side
    assert side * drift > MIN_DRIFT_DEG  # bow inside the circle, drift well above zero
    # the course (direction of travel of midship) lags the heading toward the outside
    course = math.atan2(res["y"][k + 1] - res["y"][k - 1], res["x"][k + 1] - res["x"][k - 1])
    assert side * _wrap(res["psi"][k] - course) > math.radians(MIN_DRIFT_DEG)
    # and the centre of the circle lies on the side of the turn (inside = where the bow points)
    cx, cy = np.mean(res["x"][k:]), np.mean(res["y"][k:])
    to_centre = math.atan2(cy - res["y"][k], cx - res["x"][k])
    assert side * _wrap(to_centre - course) > 0.0


def _paper_self_propulsion_rps(u: float) -> float:
    """Revolutions [rev/s] at which (1 - t_P) rho n^2 D^4 K_T(J) = 1/2 rho L d R'_0 u^2 (hand
    calculation by bisection, the paper's formulas written out)."""
    p = presets.load("kvlcc2_l7").ship
    mp = p["model_params"]
    length, dp = p["length_m"], p["prop_diameter_m"]
    resistance = 0.5 * mp["rho_kg_m3"] * length * mp["draught_m"] * u**2 * mp["r_0_prime"]

    def surplus(n: float) -> float:
        j = u * (1.0 - mp["w_p0"]) / (n * dp)
        kt = mp["k_0"] + mp["k_1"] * j + mp["k_2"] * j * j
        return (1.0 - mp["t_p"]) * mp["rho_kg_m3"] * n * n * dp**4 * kt - resistance

    lo, hi = 1.0, 50.0
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if surplus(mid) < 0.0 else (lo, mid)
    return 0.5 * (lo + hi)


def test_rpm_max_is_the_self_propulsion_point_at_the_approach_speed() -> None:
    n_sp = _paper_self_propulsion_rps(APPROACH_MPS)
    assert n_sp == pytest.approx(11.8616, abs=1e-4)
    assert presets.load("kvlcc2_l7").ship["rpm_max"] / 60.0 == pytest.approx(n_sp, rel=1e-6)
    state = shiplab.make_state(_scenario("kvlcc2_l7", 0.1, speed_kn=APPROACH_MPS / KNOT))
    assert state.n[0] == pytest.approx(n_sp, rel=1e-9)


def test_straight_run_settles_at_the_self_propulsion_speed() -> None:
    """From 0.5 m/s at the self-propulsion revolutions the model accelerates to 1.18 m/s."""
    rpm = 60.0 * _paper_self_propulsion_rps(APPROACH_MPS)
    state = shiplab.make_state(_scenario("kvlcc2_l7", 1.0, speed_kn=0.5 / KNOT, rpm=rpm))
    for _ in range(600):
        state = shiplab.step(state)
    assert state.u[0] == pytest.approx(APPROACH_MPS, rel=REL_TOL_STEADY)
    assert state.v[0] == 0.0 and state.r[0] == 0.0 and state.y[0] == 0.0


def _paper_coefficients() -> dict[str, float]:
    """The L7 preset's coefficients as the paper's equations take them, read from the preset file
    (not from the state's table)."""
    p = presets.load("kvlcc2_l7").ship
    return {
        **p["model_params"],
        "length_m": p["length_m"],
        "mass_kg": p["mass_t"] * 1000.0,
        "prop_diameter_m": p["prop_diameter_m"],
        "rudder_area_m2": p["rudder_area_m2"],
    }


@pytest.mark.parametrize(
    ("u", "v", "r", "delta_deg", "n"),
    [
        (1.0, -0.10, 0.05, 20.0, 11.86),  # turning to starboard
        (0.8, 0.12, -0.07, -35.0, 11.86),  # to port
        (1.2, 0.03, 0.01, 5.0, 15.0),  # checking a swing
        (0.6, -0.20, 0.09, -10.0, 8.0),  # counter-rudder in a turn
    ],
)
def test_compiled_forces_follow_the_paper_equations(
    u: float, v: float, r: float, delta_deg: float, n: float
) -> None:
    state = shiplab.make_state(_scenario("kvlcc2_l7", 0.1))
    got = mmg.accelerations(state.params.table, 0, u, v, r, math.radians(delta_deg), n)
    want = reference.mmg_accelerations(u, v, r, math.radians(delta_deg), n, _paper_coefficients())
    np.testing.assert_allclose(got, want, rtol=REL_TOL_EQUATIONS, atol=1e-15)


# --- the compiled step ----------------------------------------------------------------------
def test_fused_kernel_equals_the_python_advance_path_for_a_fleet() -> None:
    n = 40
    state = shiplab.make_state(_scenario("kvlcc2", 1.0, n=n, speed_kn=15.5))
    rudder = np.linspace(-35.0, 35.0, n)
    orders = shiplab.Controls.from_degrees(rudder_deg=rudder).pack(
        n, state.params.table[C.N_MAX], state.params.table[C.N_MIN]
    )
    fused, manual = state, state.data
    model = get_model("mmg")
    tb = state.params.table
    index = np.arange(n)
    for k in range(300):
        ctl = orders if k == 0 else np.empty((len(orders), 0))
        fused = shiplab.step(fused, orders if k == 0 else None)
        d = manual.copy()
        begin_step(d, ctl, tb, state.params.route)
        model.advance(d, tb, index, 1.0)
        end_step(d, tb, state.params.route, manual)
        manual = d
    np.testing.assert_array_equal(fused.data, manual)
    # ships are independent: each ship of the fleet moves as it would alone
    alone = shiplab.make_state(_scenario("kvlcc2", 1.0, speed_kn=15.5))
    alone = shiplab.step(alone, shiplab.Controls.from_degrees(rudder_deg=[rudder[7]]))
    for _ in range(299):
        alone = shiplab.step(alone)
    np.testing.assert_allclose(fused.data[F.PSI : F.R + 1, 7], alone.data[F.PSI : F.R + 1, 0])
    assert np.all(fused.v[rudder > 0] < 0) and np.all(fused.v[rudder < 0] > 0)


@pytest.mark.parametrize(
    ("name", "particulars", "rudder_rate_deg_s"),
    [
        ("kvlcc2_l7", pub.KVLCC2_L7, pub.SIMMAN_L7_RUDDER_RATE_DEG_S),
        ("kvlcc2", pub.KVLCC2_FULL, pub.SIMMAN_FULL_RUDDER_RATE_DEG_S),
    ],
)
def test_presets_carry_the_papers_values(
    name: str, particulars: dict[str, float], rudder_rate_deg_s: float
) -> None:
    """Every coefficient and particular against shared/reference/kvlcc2_mmg.yaml (cross-checked;
    the paper's w_P0 = 0.40, k_2 = -0.1385, x'_P = -0.48 where the sources disagree) and the
    SIMMAN 2020 rudder rates (confirmed)."""
    p = presets.load(name)
    assert p.ship["model"] == "mmg"
    mp = p.ship["model_params"]
    assert set(mp) == set(mmg.COEF_NAMES) - {"prop_diameter_m", "rudder_area_m2"}
    paper = {
        **pub.KVLCC2_HULL,
        **pub.KVLCC2_PROPELLER,
        **pub.KVLCC2_RUDDER,
        "k_zz_over_l": pub.KVLCC2_K_ZZ_OVER_L,
    }
    assert {k: mp[k] for k in paper} == paper
    assert {k: p.ship.get(k, mp.get(k)) for k in particulars} == particulars
    hard_over_rate = 2.0 * p.ship["rudder_max_deg"] / p.ship["rudder_hard_over_s"]
    assert hard_over_rate == pytest.approx(rudder_rate_deg_s, rel=1e-9)
    assert "paper's" in p.notes


def test_l7_model_is_the_simman_tank_model() -> None:
    """SIMMAN 2020 case 1.2 (confirmed): fresh water; the mass is rho x 3.27 m^3 (cross-checked)."""
    ship = presets.load("kvlcc2_l7").ship
    assert ship["model_params"]["rho_kg_m3"] == pub.SIMMAN_TANK_RHO_KG_M3
    assert ship["mass_t"] * 1000.0 == pytest.approx(pub.SIMMAN_TANK_RHO_KG_M3 * 3.27, rel=1e-12)
    assert ship["speed_max_kn"] * pub.KNOT_MPS == pytest.approx(APPROACH_MPS, rel=1e-9)


def test_position_reference_is_midship() -> None:
    model = get_model("mmg")
    assert model.bow_fraction == 0.5
    state = shiplab.make_state(_scenario("kvlcc2", 1.0))
    assert state.params.table[C.BOW, 0] == 160.0


def test_unknown_model_params_are_errors() -> None:
    with pytest.raises(ValueError, match="unknown MMG model_params"):
        shiplab.make_state(_scenario("kvlcc2", 1.0, model_params={"y_vv": 1.0}))


def test_plain_python_reference_reproduces_the_compiled_step() -> None:
    """tests/reference/models.py's MMG model (the paper's forces written out afresh, plain-Python
    RK4; also benchmarks/bench_step.py's baseline) is the same computation."""
    bench = reference
    state = shiplab.make_state(_scenario("kvlcc2", 1.0, n=3, speed_kn=12.0))
    ships, params = bench.mmg_baseline_from_state(state)
    rudders = (35.0, -20.0, 5.0)
    state = shiplab.step(state, shiplab.Controls.from_degrees(rudder_deg=list(rudders)))
    for s, p, rud in zip(ships, params, rudders, strict=True):
        bench.mmg_baseline_order(s, p, math.radians(rud))
    bench.mmg_baseline_step(ships, params, 1.0)
    for _ in range(200):
        state = shiplab.step(state)
        bench.mmg_baseline_step(ships, params, 1.0)
    rows = (F.X, F.Y, F.PSI, F.U, F.V, F.R)
    got = np.array([[s[k] for k in range(6)] for s in ships]).T
    np.testing.assert_allclose(got, state.data[list(rows)], rtol=1e-9, atol=1e-9)


MAX_HEADING_OVERSHOOT_DEG = 2.0  # a well-tuned autopilot's overshoot on a 40 deg course change


def test_heading_controller_turns_kvlcc2_onto_a_new_course_without_hunting() -> None:
    state = shiplab.make_state(_scenario("kvlcc2", 1.0, speed_kn=15.5))
    state = shiplab.step(state, shiplab.Controls.from_degrees(heading_deg=[40.0]))
    heading = []
    for _ in range(1500):
        state = shiplab.step(state)
        heading.append(math.degrees(state.psi[0]))
    assert max(heading) < 40.0 + MAX_HEADING_OVERSHOOT_DEG
    assert heading[-1] == pytest.approx(40.0, abs=0.5)
    tb = state.params.table
    assert tb[C.NOMOTO_K, 0] > 0.0 and tb[C.NOMOTO_T, 0] > 0.0


def test_autopilot_brings_kvlcc2_to_a_destination_behind_it() -> None:
    sc = (
        shiplab.ScenarioBuilder("back")
        .ship(
            "k",
            preset="kvlcc2",
            position=(0, 0),
            speed_kn=15.5,
            destination=(-6000, 500),
            autopilot=True,
        )
        .simulation(max_steps=3000)
        .build()
    )
    traj = shiplab.simulate(sc)
    assert traj.final.status.tolist() == [1]  # arrived
