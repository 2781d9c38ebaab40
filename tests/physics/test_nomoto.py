"""The Nomoto model (shiplab/physics/models/nomoto.py) and the K, T fit (physics/models/fit.py).

Numbers from outside the code: the Mariner's first-order K = 0.185 1/s and T = 107.3 s at
7.7175 m/s (cybergalactic/MSS SIMmariner.m, shared/reference/nomoto_mariner.yaml), and the
thesis model's exact first-order form at constant speed, ``r' = c u^2 delta - b_y r`` with
``c = 6 K_rd A_rd / (M L)``: ``T = 1 / b_y`` and ``K = c u^2 / b_y``, computed here by hand from
the preset's coefficients.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import pytest

import shiplab
from shiplab import presets
from shiplab.core.angles import wrap_pi_float
from shiplab.core.state import C, SimState
from shiplab.core.units import KNOT
from shiplab.physics.bridge import begin_step
from shiplab.physics.contact import end_step
from shiplab.physics.models import get_model
from shiplab.physics.models.fit import fit_nomoto, simulate_nomoto
from shiplab.run.trajectory import Trajectory
from shiplab.scenario.schema import Scenario, ShipSpec, SimulationSpec
from tests.helpers import ship_column
from tests.reference import published as pub

MARINER_K = pub.MARINER_K_PER_S  # 1/s, MSS SIMmariner.m
MARINER_T = pub.MARINER_T_S  # s
MARINER_U = pub.MARINER_U_MPS  # m/s, the speed of K and T
REL_TOL_SELF_FIT = 0.01  # issue 3 / brief: the Nomoto model's own K, T within 1 %
REL_TOL_THESIS_FIT = 0.02  # the thesis model's exact K, T within 2 %
REL_TOL_MIRROR = 1e-12
REL_TOL_STEADY = 1e-6


def _state(preset: str, dt: float, n: int = 1, **kw: object) -> SimState:
    speed = presets.load(preset).ship["speed_max_kn"]
    return shiplab.make_state(ship_column(preset, dt, n, spacing_m=5000.0, speed_kn=speed, **kw))


def _step_run(
    preset: str, rudder_deg: float, duration: float, dt: float, plain: bool = False
) -> Trajectory:
    """A rudder step from a straight run at full speed; ``plain``: the preset's fields on the
    thesis model without extensions."""
    if plain:
        fields = _plain_thesis_fields(preset)
        spec = ShipSpec(id="s0", position=(0.0, 0.0), speed_kn=fields["speed_max_kn"], **fields)
        sc = Scenario(name="t", ships=[spec], simulation=SimulationSpec(dt_s=dt))
        state = shiplab.make_state(sc)
    else:
        state = _state(preset, dt)
    states = [state]
    state = shiplab.step(state, shiplab.Controls.from_degrees(rudder_deg=[rudder_deg]))
    states.append(state)
    while state.t < duration:
        state = shiplab.step(state)
        states.append(state)
    return Trajectory(states=tuple(states))


def _zigzag_run(preset: str, angle_deg: float, duration: float, dt: float) -> Trajectory:
    """A zig-zag angle/angle: rudder to the other side each time the heading passes +-angle."""
    state = _state(preset, dt)
    states = [state]
    side = 1.0
    state = shiplab.step(state, shiplab.Controls.from_degrees(rudder_deg=[angle_deg]))
    states.append(state)
    while state.t < duration:
        change = math.degrees(wrap_pi_float(float(state.psi[0])))
        order = None
        if side * change >= angle_deg:
            side = -side
            order = shiplab.Controls.from_degrees(rudder_deg=[side * angle_deg])
        state = shiplab.step(state, order)
        states.append(state)
    return Trajectory(states=tuple(states))


# --- the Nomoto model -----------------------------------------------------------------------
def test_mariner_preset_carries_the_published_constants() -> None:
    """K = 0.185 1/s and T = 107.3 s at U0 = 7.7175 m/s, L = 160.93 m (MSS SIMmariner.m,
    mariner.m; shared/reference/nomoto_mariner.yaml, confirmed), T = T1 + T2 - T3 of the
    second-order model (exNomoto.m).  The model keeps the nondimensional K' = K L / U and
    T' = T U / L, so the table's K and T hold at its own reference speed."""
    tb = _state("mariner_nomoto", 1.0).params.table
    assert tb[C.LENGTH, 0] == pub.MARINER_L_M
    assert tb[C.U_REF, 0] == pytest.approx(pub.MARINER_U_MPS, rel=2e-4)  # U0 = 15 kn
    t1, t2, t3 = pub.MARINER_T1_T2_T3_S
    assert pub.MARINER_T_S == pytest.approx(t1 + t2 - t3, rel=1e-12)
    k_prime = pub.MARINER_K_PER_S * pub.MARINER_L_M / pub.MARINER_U_MPS
    t_prime = pub.MARINER_T_S * pub.MARINER_U_MPS / pub.MARINER_L_M
    assert (k_prime, t_prime) == pytest.approx((3.858, 5.146), abs=5e-4)  # by hand
    assert tb[C.NOMOTO_K, 0] * tb[C.LENGTH, 0] / tb[C.U_REF, 0] == pytest.approx(k_prime, rel=1e-12)
    assert tb[C.NOMOTO_T, 0] * tb[C.U_REF, 0] / tb[C.LENGTH, 0] == pytest.approx(t_prime, rel=1e-12)


def test_steady_turn_rate_is_k_prime_u_delta_over_l() -> None:
    """After 20 T the yaw rate is K' u delta / L at the (reduced) speed of the turn."""
    delta = math.radians(10.0)
    traj = _step_run("mariner_nomoto", 10.0, 2200.0, 1.0)
    final = traj.final
    length = presets.load("mariner_nomoto").ship["length_m"]
    k_prime = MARINER_K * length / MARINER_U
    assert final.r[0] == pytest.approx(k_prime * final.u[0] * delta / length, rel=REL_TOL_STEADY)
    assert final.u[0] < MARINER_U  # the rudder's drag slows the ship in the turn
    assert final.v[0] == 0.0


def test_nomoto_port_and_starboard_mirror() -> None:
    stb = _step_run("mariner_nomoto", 20.0, 300.0, 1.0).stack
    port = _step_run("mariner_nomoto", -20.0, 300.0, 1.0).stack
    from shiplab.core.state import F

    np.testing.assert_allclose(port[:, F.X], stb[:, F.X], rtol=REL_TOL_MIRROR)
    np.testing.assert_allclose(port[:, F.Y], -stb[:, F.Y], rtol=REL_TOL_MIRROR, atol=1e-9)
    np.testing.assert_allclose(port[:, F.R], -stb[:, F.R], rtol=REL_TOL_MIRROR, atol=1e-15)


def test_nomoto_fused_kernel_equals_the_python_advance_path() -> None:
    n = 12
    state = _state("mariner_nomoto", 1.0, n=n)
    tb, route = state.params.table, state.params.route
    orders = shiplab.Controls.from_degrees(rudder_deg=np.linspace(-35, 35, n)).pack(
        n, tb[C.N_MAX], tb[C.N_MIN]
    )
    fused, manual = state, state.data
    model = get_model("nomoto")
    for k in range(200):
        fused = shiplab.step(fused, orders if k == 0 else None)
        d = manual.copy()
        begin_step(d, orders if k == 0 else np.empty((len(orders), 0)), tb, route)
        model.advance(d, tb, np.arange(n), 1.0)
        end_step(d, tb, route, manual)
        manual = d
    np.testing.assert_array_equal(fused.data, manual)


# --- the fit ---------------------------------------------------------------------------------
def test_fit_recovers_the_nomoto_models_own_constants_from_a_rudder_step() -> None:
    traj = _step_run("mariner_nomoto", 10.0, 600.0, 1.0)
    fit = fit_nomoto(traj, speed_exponents=(1.0, -1.0), u_ref=MARINER_U)
    assert fit.k == pytest.approx(MARINER_K, rel=REL_TOL_SELF_FIT)
    assert fit.t == pytest.approx(MARINER_T, rel=REL_TOL_SELF_FIT)
    length = presets.load("mariner_nomoto").ship["length_m"]
    assert fit.k_prime == pytest.approx(MARINER_K * length / MARINER_U, rel=REL_TOL_SELF_FIT)


def test_fit_recovers_the_nomoto_models_own_constants_from_a_zigzag() -> None:
    traj = _zigzag_run("mariner_nomoto", 10.0, 900.0, 1.0)
    assert np.ptp(traj.stack[:, 6, 0]) > math.radians(19.0)  # the rudder went both ways
    fit = fit_nomoto(traj, speed_exponents=(1.0, -1.0), u_ref=MARINER_U)
    assert fit.k == pytest.approx(MARINER_K, rel=REL_TOL_SELF_FIT)
    assert fit.t == pytest.approx(MARINER_T, rel=REL_TOL_SELF_FIT)


def _plain_thesis_fields(preset: str) -> dict[str, Any]:
    """The preset's ship fields without its model extensions: the thesis's own equations."""
    ship = presets.load(preset).ship
    return {
        k: v
        for k, v in ship.items()
        if k in ShipSpec.model_fields and k not in ("model", "model_params")
    }


def _thesis_exact_k_t(preset: str, u: float) -> tuple[float, float]:
    ship = _plain_thesis_fields(preset)
    mass = ship["mass_t"] * 1000.0
    c = 6.0 * ship["rudder_coef"] * ship["rudder_area_m2"] / (mass * ship["length_m"])
    b_y = ship["yaw_damping_per_s"]
    return c * u * u / b_y, 1.0 / b_y


@pytest.mark.parametrize("preset", ["oil_tanker", "lifeboat"])
def test_fit_recovers_the_thesis_models_exact_constants(preset: str) -> None:
    u0 = presets.load(preset).ship["speed_max_kn"] * KNOT
    k_true, t_true = _thesis_exact_k_t(preset, u0)
    traj = _step_run(preset, 10.0, 12.0 * t_true, 0.5, plain=True)
    fit = fit_nomoto(traj, speed_exponents=(2.0, 0.0))
    assert fit.t == pytest.approx(t_true, rel=REL_TOL_THESIS_FIT)
    assert fit.k == pytest.approx(k_true, rel=REL_TOL_THESIS_FIT)


def test_constant_k_t_fit_of_a_small_rudder_step_finds_the_thesis_t() -> None:
    """At 5 deg the tanker hardly slows, so even constant K and T fit within 2 %."""
    u0 = presets.load("oil_tanker").ship["speed_max_kn"] * KNOT
    k_true, t_true = _thesis_exact_k_t("oil_tanker", u0)
    fit = fit_nomoto(_step_run("oil_tanker", 5.0, 12.0 * t_true, 0.5, plain=True))
    assert fit.t == pytest.approx(t_true, rel=REL_TOL_THESIS_FIT)
    assert fit.k == pytest.approx(k_true, rel=REL_TOL_THESIS_FIT)


def test_fit_from_arrays_matches_the_analytic_step_response() -> None:
    t = np.linspace(0.0, 400.0, 401)
    delta = np.full_like(t, 0.2)  # rudder laid at t = 0
    k, tau = 0.07, 55.0
    r = simulate_nomoto(t, delta, k, tau)
    np.testing.assert_allclose(r, k * 0.2 * (1.0 - np.exp(-t / tau)), rtol=1e-12, atol=1e-15)
    fit = fit_nomoto(t, delta, r)
    assert fit.k == pytest.approx(k, rel=1e-6) and fit.t == pytest.approx(tau, rel=1e-6)


def test_fit_rejects_a_run_without_rudder() -> None:
    t = np.arange(10.0)
    with pytest.raises(ValueError, match="rudder never moves"):
        fit_nomoto(t, np.zeros(10), np.zeros(10))
