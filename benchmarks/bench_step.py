"""Benchmark of the public ``shiplab.step()`` against a plain per-ship Python loop.

Every ship sails a turning manoeuvre in open water: it starts at 10 kn with the rudder amidships,
gets "hard to starboard" (35 deg) in an untimed first step, and is then stepped with its standing
orders (``step(state, None)``, dt = 1 s).  Fleets of up to 100 ships form one scenario on a 10 x 10
grid spaced ``SPACING_L`` ship lengths apart; larger fleets are several such scenarios side by side
(10 000 ships = 100 scenarios of 100 ships), so no two ships ever touch.

The baseline (:func:`baseline_step`) implements the same thesis model (``shiplab.physics.models.thesis``)
with ``math`` scalars: actuators moved at their rate limits, held at the sub-step's midpoint,
classical RK4 with the same sub-step count, speed clipped to its limits, heading wrapped to
[0, 2 pi).  It has no autopilot, no set-point controllers and no arrival or collision checks, which
only favours it.  ``tests/test_physics.py`` checks that it reproduces ``shiplab.step`` to 1e-9.

The MMG rows (preset ``kvlcc2``, ``shiplab.physics.models.mmg``) use a baseline of the same shape
(:func:`mmg_baseline_step`): the same RK4 sub-steps in plain Python around the model's force
function run as Python (``mmg._accel.py_func``); ``tests/test_mmg.py`` checks it against
``shiplab.step``.  Issue 3's targets for MMG: one ship >= 50 000 steps/s, 10 000 ships >= 500 000
ship-steps/s (the fastest Python MMG peers: about 25 000 steps/s for one ship, one Euler
derivative per 1 s step).

Usage::

    python benchmarks/bench_step.py            # full run (about a minute)
    python benchmarks/bench_step.py --quick    # short run
"""

from __future__ import annotations

import argparse
import math
import sys
import time
from typing import NamedTuple

import numpy as np

import shiplab
from shiplab.core.state import C, F, ShipStatus, SimState
from shiplab.physics.models import mmg, thesis
from shiplab.scenario.schema import Scenario, ShipSpec

SIZES = (1, 10, 100, 1000, 10000)
SHIPS_PER_SCENARIO = 100
SPACING_L = 10.0  # grid spacing in ship lengths (a 35 deg turning circle is a few lengths wide)
START_SPEED_KN = 10.0
TURN_RUDDER_DEG = 35.0
DT = 1.0
TARGET_ONE_SHIP_STEPS_PER_S = 100_000.0
TARGET_10K_SHIP_STEPS_PER_S = 1_000_000.0
# MMG (issue 3, item 7): the fastest Python MMG peers make about 25 000 steps/s for one ship
TARGET_MMG_ONE_SHIP_STEPS_PER_S = 50_000.0
TARGET_MMG_10K_SHIP_STEPS_PER_S = 500_000.0
PRESETS = ("lifeboat", "oil_tanker", "kvlcc2")
TWO_PI = 2.0 * math.pi


# --- the pure-Python baseline -------------------------------------------------------------------
class BaselineParams(NamedTuple):
    """Static parameters of one ship for the baseline (SI units, as in ``ShipParams.table``)."""

    mass: float
    length: float
    prop_coef: float
    prop_diameter: float
    drag_coef: float
    rudder_coef: float
    rudder_area: float
    yaw_damping: float
    rudder_max: float
    rudder_rate: float
    n_max: float
    n_min: float
    n_rate: float
    u_max: float
    u_min: float
    max_substep: float
    added_mass: float = 0.0  # k_x (thesis model extensions, shiplab/models/thesis.py)
    turn_drag: float = 0.0  # c_t
    speed_fraction: float = 0.0  # f_u
    astern_slope: float = 0.0  # c_a
    astern_drag: float = 1.0  # c_d
    pivot_shift: float = 0.0  # c_v
    thrust_n: tuple[float, ...] = ()  # thrust curve: revolutions [rev/s], ascending
    thrust_factor: tuple[float, ...] = ()  # and thrust factors tau


# indices of a baseline ship's mutable state list
BX, BY, BPSI, BU, BR, BDELTA, BN, BRUDDER_ORDER, BN_ORDER, BV = range(10)


def baseline_from_state(state: SimState) -> tuple[list[list[float]], list[BaselineParams]]:
    """Per-ship Python lists of the dynamic state and tuples of the parameters of ``state``."""
    tb = state.params.table
    d = state.data
    ships: list[list[float]] = []
    params: list[BaselineParams] = []
    for i in range(state.n_ships):
        if tb[C.MODEL_KIND, i] != thesis.KIND:
            raise ValueError("the baseline implements the thesis model only")
        params.append(
            BaselineParams(
                mass=float(tb[C.MASS, i]),
                length=float(tb[C.LENGTH, i]),
                prop_coef=float(tb[thesis.KPT, i]),
                prop_diameter=float(tb[thesis.DP, i]),
                drag_coef=float(tb[thesis.BD, i]),
                rudder_coef=float(tb[thesis.KRD, i]),
                rudder_area=float(tb[thesis.ARD, i]),
                yaw_damping=float(tb[thesis.BY, i]),
                rudder_max=float(tb[C.RUDDER_MAX, i]),
                rudder_rate=float(tb[C.RUDDER_RATE, i]),
                n_max=float(tb[C.N_MAX, i]),
                n_min=float(tb[C.N_MIN, i]),
                n_rate=float(tb[C.N_RATE, i]),
                u_max=float(tb[C.U_MAX, i]),
                u_min=float(tb[C.U_MIN, i]),
                max_substep=float(tb[C.MAX_SUBSTEP, i]),
                added_mass=float(tb[thesis.KX, i]),
                turn_drag=float(tb[thesis.CT, i]),
                speed_fraction=float(tb[thesis.FU, i]),
                astern_slope=float(tb[thesis.CA, i]),
                astern_drag=float(tb[thesis.CD, i]),
                pivot_shift=float(tb[thesis.CV, i]),
                thrust_n=tuple(float(tb[thesis.TN0 + k, i]) for k in range(int(tb[thesis.NT, i]))),
                thrust_factor=tuple(
                    float(tb[thesis.TF0 + k, i]) for k in range(int(tb[thesis.NT, i]))
                ),
            )
        )
        row = (F.X, F.Y, F.PSI, F.U, F.R, F.DELTA, F.N, F.RUDDER_ORDER, F.N_ORDER, F.V)
        ships.append([float(d[k, i]) for k in row])
    return ships, params


def baseline_order(
    ship: list[float], p: BaselineParams, rudder: float | None = None, n: float | None = None
) -> None:
    """Give ``ship`` a rudder order [rad] and/or a revolutions order [rev/s], clipped to limits."""
    if rudder is not None:
        ship[BRUDDER_ORDER] = min(max(rudder, -p.rudder_max), p.rudder_max)
    if n is not None:
        ship[BN_ORDER] = min(max(n, p.n_min), p.n_max)


def _move_toward(value: float, target: float, rate: float, h: float) -> float:
    step = rate * h
    diff = target - value
    if diff > step:
        return value + step
    if diff < -step:
        return value - step
    return target


def _tau(n: float, p: BaselineParams) -> float:
    """Thrust factor of the telegraph table (linear in n between orders, constant beyond)."""
    tn, tf = p.thrust_n, p.thrust_factor
    if not tn:
        return 1.0
    if n <= tn[0]:
        return tf[0]
    for k in range(1, len(tn)):
        if n <= tn[k]:
            w = (n - tn[k - 1]) / (tn[k] - tn[k - 1])
            return tf[k - 1] + w * (tf[k] - tf[k - 1])
    return tf[-1]


def _derivs(
    psi: float, u: float, v: float, r: float, delta: float, n: float, p: BaselineParams
) -> tuple[float, float, float, float, float, float]:
    """Right-hand side of the thesis model (shiplab/models/thesis.py docstring)."""
    m = p.mass
    length = p.length
    thrust = p.prop_coef * _tau(n, p) * n * abs(n) * p.prop_diameter**4  # K_pt tau n|n| D^4
    if n * u < 0.0:
        thrust *= 1.0 + p.astern_slope * abs(u) / (abs(n) * p.prop_diameter)  # q
    drag = p.drag_coef * m * u * abs(u) * (p.astern_drag if u < 0.0 else 1.0)  # b_d M u|u| c_d
    f_rudder = p.rudder_coef * p.rudder_area * u * abs(u) * delta  # F_r = K_rd A_rd u|u| delta
    x_turn = p.turn_drag * m * (length / 6.0 * r - v) * r  # -c_t M v_G r
    du = (thrust - drag - f_rudder * math.sin(delta) - x_turn) / (m * (1.0 + p.added_mass))
    iz = m * length * length / 12.0  # I_z = M L^2 / 12
    b_y = p.yaw_damping * (1.0 - p.speed_fraction + p.speed_fraction * abs(u) / p.u_max)
    dr = f_rudder * 0.5 * length / iz - b_y * r  # I_z r' = F_r L/2 - b_y(u) I_z r
    dv = b_y * (-p.pivot_shift * length * r - v)  # v' = b_y(u) (-c_v L r - v)
    c, s = math.cos(psi), math.sin(psi)
    return u * c - v * s, u * s + v * c, r, du, dv, dr


def baseline_step(ships: list[list[float]], params: list[BaselineParams], dt: float) -> None:
    """Advance every ship by ``dt`` seconds under its standing orders (in place), ship by ship."""
    for s, p in zip(ships, params, strict=True):
        n_sub = max(1, math.ceil(dt / p.max_substep - 1e-9))
        h = dt / n_sub
        x, y, psi, u, r, delta, n, rudder_order, n_order, v = s
        lim = p.rudder_max
        for _ in range(n_sub):
            delta0 = delta
            n0 = n
            delta = min(max(_move_toward(delta, rudder_order, p.rudder_rate, h), -lim), lim)
            n = min(max(_move_toward(n, n_order, p.n_rate, h), p.n_min), p.n_max)
            dm = 0.5 * (delta0 + delta)
            nm = 0.5 * (n0 + n)
            k1 = _derivs(psi, u, v, r, dm, nm, p)
            k2 = _derivs(
                psi + 0.5 * h * k1[2],
                u + 0.5 * h * k1[3],
                v + 0.5 * h * k1[4],
                r + 0.5 * h * k1[5],
                dm,
                nm,
                p,
            )
            k3 = _derivs(
                psi + 0.5 * h * k2[2],
                u + 0.5 * h * k2[3],
                v + 0.5 * h * k2[4],
                r + 0.5 * h * k2[5],
                dm,
                nm,
                p,
            )
            k4 = _derivs(psi + h * k3[2], u + h * k3[3], v + h * k3[4], r + h * k3[5], dm, nm, p)
            x += h / 6.0 * (k1[0] + 2.0 * k2[0] + 2.0 * k3[0] + k4[0])
            y += h / 6.0 * (k1[1] + 2.0 * k2[1] + 2.0 * k3[1] + k4[1])
            psi += h / 6.0 * (k1[2] + 2.0 * k2[2] + 2.0 * k3[2] + k4[2])
            u += h / 6.0 * (k1[3] + 2.0 * k2[3] + 2.0 * k3[3] + k4[3])
            v += h / 6.0 * (k1[4] + 2.0 * k2[4] + 2.0 * k3[4] + k4[4])
            r += h / 6.0 * (k1[5] + 2.0 * k2[5] + 2.0 * k3[5] + k4[5])
            u = min(max(u, p.u_min), p.u_max)
        s[BX] = x
        s[BY] = y
        s[BPSI] = psi % TWO_PI
        s[BU] = u
        s[BR] = r
        s[BDELTA] = delta
        s[BN] = n
        s[BV] = v


# --- the pure-Python MMG baseline ---------------------------------------------------------------
class MMGBaselineParams(NamedTuple):
    """One MMG ship for the baseline: the model's constants as Python floats, and the limits."""

    consts: tuple[float, ...]
    rudder_max: float
    rudder_rate: float
    n_max: float
    n_min: float
    n_rate: float
    u_max: float
    u_min: float
    max_substep: float


# indices of an MMG baseline ship's mutable state list
MX, MY, MPSI, MU, MV, MR, MDELTA, MN, MRUDDER_ORDER, MN_ORDER = range(10)


def mmg_baseline_from_state(
    state: SimState,
) -> tuple[list[list[float]], list[MMGBaselineParams]]:
    """Per-ship Python lists of the dynamic state and the parameters of the MMG ships."""
    tb = np.ascontiguousarray(state.params.table)
    d = state.data
    ships: list[list[float]] = []
    params: list[MMGBaselineParams] = []
    for i in range(state.n_ships):
        if tb[C.MODEL_KIND, i] != mmg.KIND:
            raise ValueError("the MMG baseline implements the MMG model only")
        params.append(
            MMGBaselineParams(
                consts=tuple(float(c) for c in mmg._constants(tb, i)),
                rudder_max=float(tb[C.RUDDER_MAX, i]),
                rudder_rate=float(tb[C.RUDDER_RATE, i]),
                n_max=float(tb[C.N_MAX, i]),
                n_min=float(tb[C.N_MIN, i]),
                n_rate=float(tb[C.N_RATE, i]),
                u_max=float(tb[C.U_MAX, i]),
                u_min=float(tb[C.U_MIN, i]),
                max_substep=float(tb[C.MAX_SUBSTEP, i]),
            )
        )
        row = (F.X, F.Y, F.PSI, F.U, F.V, F.R, F.DELTA, F.N, F.RUDDER_ORDER, F.N_ORDER)
        ships.append([float(d[k, i]) for k in row])
    return ships, params


def mmg_baseline_step(ships: list[list[float]], params: list[MMGBaselineParams], dt: float) -> None:
    """Advance every MMG ship by ``dt`` seconds (in place), ship by ship, in plain Python: the
    same RK4 sub-steps as ``shiplab.step``, the forces from the model's own Python source
    (``mmg._accel.py_func``)."""
    accel = mmg._accel.py_func
    for s, p in zip(ships, params, strict=True):
        n_sub = max(1, math.ceil(dt / p.max_substep - 1e-9))
        h = dt / n_sub
        x, y, psi, u, v, r, delta, n, rudder_order, n_order = s
        lim = p.rudder_max
        k = p.consts
        for _ in range(n_sub):
            delta0 = delta
            n0 = n
            delta = min(max(_move_toward(delta, rudder_order, p.rudder_rate, h), -lim), lim)
            n = min(max(_move_toward(n, n_order, p.n_rate, h), p.n_min), p.n_max)
            dm = 0.5 * (delta0 + delta)
            nm = 0.5 * (n0 + n)
            sd, cd = math.sin(dm), math.cos(dm)
            a1 = accel(u, v, r, sd, cd, nm, k)
            p2 = psi + 0.5 * h * r
            u2, v2, r2 = u + 0.5 * h * a1[0], v + 0.5 * h * a1[1], r + 0.5 * h * a1[2]
            a2 = accel(u2, v2, r2, sd, cd, nm, k)
            p3 = psi + 0.5 * h * r2
            u3, v3, r3 = u + 0.5 * h * a2[0], v + 0.5 * h * a2[1], r + 0.5 * h * a2[2]
            a3 = accel(u3, v3, r3, sd, cd, nm, k)
            p4 = psi + h * r3
            u4, v4, r4 = u + h * a3[0], v + h * a3[1], r + h * a3[2]
            a4 = accel(u4, v4, r4, sd, cd, nm, k)
            w = h / 6.0
            xs = [
                (uu * math.cos(pp) - vv * math.sin(pp), uu * math.sin(pp) + vv * math.cos(pp))
                for uu, vv, pp in ((u, v, psi), (u2, v2, p2), (u3, v3, p3), (u4, v4, p4))
            ]
            x += w * (xs[0][0] + 2.0 * xs[1][0] + 2.0 * xs[2][0] + xs[3][0])
            y += w * (xs[0][1] + 2.0 * xs[1][1] + 2.0 * xs[2][1] + xs[3][1])
            psi += w * (r + 2.0 * r2 + 2.0 * r3 + r4)
            u += w * (a1[0] + 2.0 * a2[0] + 2.0 * a3[0] + a4[0])
            v += w * (a1[1] + 2.0 * a2[1] + 2.0 * a3[1] + a4[1])
            r += w * (a1[2] + 2.0 * a2[2] + 2.0 * a3[2] + a4[2])
            u = min(max(u, p.u_min), p.u_max)
        s[MX], s[MY], s[MPSI] = x, y, psi % TWO_PI
        s[MU], s[MV], s[MR], s[MDELTA], s[MN] = u, v, r, delta, n


def mmg_baseline_order(ship: list[float], p: MMGBaselineParams, rudder: float) -> None:
    """Give an MMG baseline ship a rudder order [rad], clipped to its limit."""
    ship[MRUDDER_ORDER] = min(max(rudder, -p.rudder_max), p.rudder_max)


# --- fleets and timing --------------------------------------------------------------------------
def make_fleet(preset: str, n_ships: int) -> tuple[SimState, str]:
    """Initial state of ``n_ships`` ships of ``preset`` on grids, and a layout description."""
    length = float(shiplab.presets.load(preset).ship["length_m"])
    spacing = SPACING_L * length
    per = min(n_ships, SHIPS_PER_SCENARIO)
    n_scen = math.ceil(n_ships / per)
    side = math.ceil(math.sqrt(per))
    scenarios = []
    for k in range(n_scen):
        count = min(per, n_ships - k * per)
        ships = [
            ShipSpec(
                id=f"s{j}",
                preset=preset,
                position=(spacing * (j // side), spacing * (j % side)),
                speed_kn=START_SPEED_KN,
            )
            for j in range(count)
        ]
        scenarios.append(Scenario(name=f"fleet{k}", ships=ships))
    layout = f"{n_scen} sc x {per}" if n_scen > 1 else f"1 sc x {n_ships}"
    return shiplab.make_state(scenarios), layout


def _time_loop(advance, min_time: float, repeats: int = 1) -> float:
    """Best rate [steps/s] of ``repeats`` runs of ``advance(k)`` (k steps), each >= ``min_time`` s.

    Each run grows its chunk until it lasts ``min_time``; the best run is the least disturbed by
    other processes on the machine.
    """
    best = 0.0
    for _ in range(repeats):
        steps = 0
        chunk = 1
        t0 = time.perf_counter()
        while True:
            advance(chunk)
            steps += chunk
            elapsed = time.perf_counter() - t0
            if elapsed >= min_time:
                break
            chunk = max(1, min(4 * chunk, int(steps * (min_time / max(elapsed, 1e-9) - 1.0)) + 1))
        best = max(best, steps / elapsed)
    return best


class Row(NamedTuple):
    n_ships: int
    layout: str
    steps_per_s: float
    base_steps_per_s: float
    ok_ships: int


def bench(preset: str, n_ships: int, min_time: float, base_time: float, repeats: int) -> Row:
    state, layout = make_fleet(preset, n_ships)
    turn = shiplab.Controls.from_degrees(rudder_deg=TURN_RUDDER_DEG)
    is_mmg = _model_of(preset) == "mmg"
    if is_mmg:
        mships, mparams = mmg_baseline_from_state(state)
    else:
        ships, params = baseline_from_state(state)
    state = shiplab.step(state, turn, dt=DT)  # orders in, and numba warm-up (compile or cache load)
    state = shiplab.step(state, None, dt=DT)
    holder = [state]

    def run_shiplab(k: int) -> None:
        s = holder[0]
        for _ in range(k):
            s = shiplab.step(s, None, dt=DT)
        holder[0] = s

    rate = _time_loop(run_shiplab, min_time, repeats)
    final = holder[0]
    ok = int(np.count_nonzero(final.status == ShipStatus.SAILING))
    if not np.all(np.isfinite(final.data[F.X : F.N + 1])):
        raise RuntimeError("non-finite state in the benchmark run")

    if is_mmg:
        for ms, mp in zip(mships, mparams, strict=True):
            mmg_baseline_order(ms, mp, rudder=math.radians(TURN_RUDDER_DEG))
        mmg_baseline_step(mships, mparams, DT)
    else:
        for s, p in zip(ships, params, strict=True):
            baseline_order(s, p, rudder=math.radians(TURN_RUDDER_DEG))
        baseline_step(ships, params, DT)

    def run_baseline(k: int) -> None:
        for _ in range(k):
            if is_mmg:
                mmg_baseline_step(mships, mparams, DT)
            else:
                baseline_step(ships, params, DT)

    base_rate = _time_loop(run_baseline, base_time, repeats)
    return Row(n_ships, layout, rate, base_rate, ok)


def _model_of(preset: str) -> str:
    return str(shiplab.presets.load(preset).ship.get("model", "thesis"))


def _targets(preset: str) -> tuple[float, float]:
    """(1 ship [steps/s], 10 000 ships [ship-steps/s]) targets of a preset's model."""
    if _model_of(preset) == "mmg":
        return TARGET_MMG_ONE_SHIP_STEPS_PER_S, TARGET_MMG_10K_SHIP_STEPS_PER_S
    return TARGET_ONE_SHIP_STEPS_PER_S, TARGET_10K_SHIP_STEPS_PER_S


def _fmt(v: float) -> str:
    return f"{v:,.0f}" if v >= 100 else f"{v:,.2f}"


def print_table(preset: str, rows: list[Row]) -> None:
    head = (
        f"{'ships':>6} {'layout':>13} | {'steps/s':>10} {'ship-steps/s':>13} {'RTF':>10} | "
        f"{'base st/s':>10} {'base sh-st/s':>12} {'base RTF':>9} | {'ratio':>7} | sailing"
    )
    print(f"\npreset {preset!r}: turning manoeuvre (35 deg rudder), open water, dt = {DT:g} s")
    print(head)
    print("-" * len(head))
    for r in rows:
        print(
            f"{r.n_ships:>6} {r.layout:>13} | {_fmt(r.steps_per_s):>10} "
            f"{_fmt(r.steps_per_s * r.n_ships):>13} {_fmt(r.steps_per_s * DT):>10} | "
            f"{_fmt(r.base_steps_per_s):>10} {_fmt(r.base_steps_per_s * r.n_ships):>12} "
            f"{_fmt(r.base_steps_per_s * DT):>9} | {r.steps_per_s / r.base_steps_per_s:>6.1f}x"
            f" | {r.ok_ships}/{r.n_ships}"
        )


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--quick", action="store_true", help="short timings (a few seconds in all)")
    ap.add_argument("--preset", choices=(*PRESETS, "all"), default="all", help="ship preset")
    ap.add_argument("--sizes", type=int, nargs="+", default=list(SIZES), help="fleet sizes")
    ap.add_argument("--strict", action="store_true", help="exit 1 when a target is missed")
    args = ap.parse_args(argv)
    min_time, base_time, repeats = (0.1, 0.1, 1) if args.quick else (0.5, 0.5, 3)
    presets = PRESETS if args.preset == "all" else (args.preset,)
    print(
        f"shiplab {shiplab.__version__}, numpy {np.__version__}, python {sys.version.split()[0]}; "
        f"best of {repeats} timings >= {min_time:g} s each (shiplab), >= {base_time:g} s (baseline)"
    )
    print(
        f"layout: up to {SHIPS_PER_SCENARIO} ships per scenario on a grid "
        f"{SPACING_L:g} lengths apart; more ships = more scenarios in one batch"
    )
    print("RTF = simulated seconds per wall second (whole fleet); ratio = shiplab / baseline")
    missed = []
    for preset in presets:
        rows = [bench(preset, n, min_time, base_time, repeats) for n in args.sizes]
        print_table(preset, rows)
        by_n = {r.n_ships: r for r in rows}
        target_one, target_10k = _targets(preset)
        if 1 in by_n:
            v = by_n[1].steps_per_s
            ok = v >= target_one
            print(
                f"target 1 ship >= {target_one:,.0f} steps/s: "
                f"{v:,.0f} -> {'MET' if ok else 'MISSED'}"
            )
            missed += [] if ok else [f"{preset}: 1 ship"]
        if 10000 in by_n:
            v = by_n[10000].steps_per_s * 10000
            ok = v >= target_10k
            print(
                f"target 10000 ships >= {target_10k:,.0f} ship-steps/s: "
                f"{v:,.0f} -> {'MET' if ok else 'MISSED'}"
            )
            missed += [] if ok else [f"{preset}: 10000 ships"]
    if missed:
        print("missed targets: " + ", ".join(missed))
    return 1 if (missed and args.strict) else 0


if __name__ == "__main__":
    raise SystemExit(main())
