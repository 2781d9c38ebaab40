"""Benchmark of the public ``shiplab.step()`` against a plain per-ship Python loop.

Every ship sails a turning manoeuvre in open water: it starts at 10 kn with the rudder amidships,
gets "hard to starboard" (35 deg) in an untimed first step, and is then stepped with its standing
orders (``step(state, None)``, dt = 1 s).  Fleets of up to 100 ships form one scenario on a 10 x 10
grid spaced ``SPACING_L`` ship lengths apart; larger fleets are several such scenarios side by side
(10 000 ships = 100 scenarios of 100 ships), so no two ships ever touch.

The baseline (``baseline_step`` of ``tests/reference/models.py``, the tests' plain-Python
reference, imported from there) implements the same thesis model
(``shiplab.physics.models.thesis``) with ``math`` scalars: actuators moved at their rate limits,
held at the sub-step's midpoint, classical RK4 with the same sub-step count, speed clipped to its
limits, heading wrapped to [0, 2 pi).  It has no autopilot, no set-point controllers and no arrival
or collision checks, which only favours it.  ``tests/physics/test_thesis.py`` checks that it
reproduces ``shiplab.step`` to 1e-9.

The MMG rows (preset ``kvlcc2``, ``shiplab.physics.models.mmg``) use a baseline of the same shape
(``mmg_baseline_step``): the same RK4 sub-steps in plain Python around the paper's force
equations written out afresh (``tests/reference/models.py:mmg_accelerations``);
``tests/physics/test_mmg.py`` checks it against ``shiplab.step``.  Issue 3's targets for MMG: one
ship >= 50 000 steps/s, 10 000 ships >= 500 000 ship-steps/s (the fastest Python MMG peers: about
25 000 steps/s for one ship, one Euler derivative per 1 s step).

Usage::

    python benchmarks/bench_step.py            # full run (about a minute)
    python benchmarks/bench_step.py --quick    # short run
    python benchmarks/bench_step.py --environment-only   # current and wind against calm only
    python benchmarks/bench_step.py --rollout-only       # shiplab.rollout against step calls

``shiplab.rollout(state, n)`` (issue 30) runs the same steps in one compiled call; its rows time
it against ``step`` called n times, in the same run, from the same turning state.
"""

from __future__ import annotations

import argparse
import math
import os
import sys
import time
from collections.abc import Callable
from pathlib import Path
from typing import NamedTuple

import numpy as np

import shiplab
from shiplab.core.state import F, ShipStatus, SimState
from shiplab.scenario.limits import ENV as LIMITS_ENV
from shiplab.scenario.schema import EnvironmentSpec, Scenario, ShipSpec

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))  # the repository root: tests/
from tests.reference.models import (
    baseline_from_state,
    baseline_order,
    baseline_step,
    mmg_baseline_from_state,
    mmg_baseline_order,
    mmg_baseline_step,
)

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
# issue 14: current and wind on, within 1.3x of calm water at 1 and 10 000 ships
ENVIRONMENT = {
    "current": {"speed_kn": 2.0, "direction_deg": 90.0},
    "wind": {"speed_kn": 30.0, "direction_deg": 270.0},
}
TARGET_ENV_SLOWDOWN = 1.3
ENV_SIZES = (1, 10000)
# issue 30: shiplab.rollout(state, n) runs n steps in one compiled call, for planners and RL
TARGET_ROLLOUT_ONE_SHIP_STEPS_PER_S = 2_000_000.0
ROLLOUT_SIZES = (1, 100)


# --- fleets and timing --------------------------------------------------------------------------
def make_fleet(preset: str, n_ships: int, environment: dict | None = None) -> tuple[SimState, str]:
    """Initial state of ``n_ships`` ships of ``preset`` on grids, and a layout description.

    ``environment``: the ``environment:`` root of every scenario (None: calm water).
    """
    env = EnvironmentSpec.model_validate(environment or {})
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
        scenarios.append(Scenario(name=f"fleet{k}", ships=ships, environment=env))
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


def bench_environment(
    preset: str, n_ships: int, min_time: float, repeats: int
) -> tuple[float, float]:
    """``(calm, current and wind)`` steps/s of the turning fleet, timed in the same run.

    The environment is :data:`ENVIRONMENT` (a 2 kn current and a 30 kn wind on every ship).
    The two fleets are timed in turn, ``repeats`` rounds of each, and the best of each kept, so
    that a change in the machine's load during the run weighs on both alike.
    """
    turn = shiplab.Controls.from_degrees(rudder_deg=TURN_RUDDER_DEG)
    holders = []
    for env in (None, ENVIRONMENT):
        state, _ = make_fleet(preset, n_ships, env)
        holders.append([shiplab.step(shiplab.step(state, turn, dt=DT), None, dt=DT)])

    def runner(holder: list[SimState]) -> Callable[[int], None]:
        def run(k: int) -> None:
            s = holder[0]
            for _ in range(k):
                s = shiplab.step(s, None, dt=DT)
            holder[0] = s

        return run

    runs = [runner(h) for h in holders]
    best = [0.0, 0.0]
    for _ in range(repeats):
        for k, run in enumerate(runs):
            best[k] = max(best[k], _time_loop(run, min_time))
    return best[0], best[1]


def environment_section(
    presets: tuple[str, ...], sizes: list[int], min_time: float, repeats: int
) -> list[str]:
    """Print the current-and-wind rows (calm against :data:`ENVIRONMENT`); missed targets."""
    print(
        f"\ncurrent {ENVIRONMENT['current']} and wind {ENVIRONMENT['wind']} on, against calm "
        f"water (same run); target: at most {TARGET_ENV_SLOWDOWN:g}x slower"
    )
    missed = []
    for preset in presets:
        for n in sizes:
            calm, windy = bench_environment(preset, n, min_time, repeats)
            slow = calm / windy
            ok = slow <= TARGET_ENV_SLOWDOWN
            print(
                f"{preset:>12} {n:>6} ships | calm {_fmt(calm * n):>12} ship-steps/s | "
                f"current+wind {_fmt(windy * n):>12} | {slow:.2f}x -> "
                f"{'MET' if ok else 'MISSED'}"
            )
            missed += [] if ok else [f"{preset}: environment at {n} ships"]
    return missed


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


# --- one big scenario (issue 15): the broad phase ---------------------------------------------
SPREAD_CELL_M = 1000.0  # one ship per km^2
SPREAD_JITTER = 0.3  # each ship uniformly within +-0.3 km of its cell's centre
TILES = 10  # the split layout: 10 x 10 tiles, one scenario each
TARGET_ONE_SCENARIO_SHIP_STEPS_PER_S = 1_000_000.0
TARGET_ONE_SCENARIO_RATIO = 0.7


def make_spread(preset: str, n_ships: int, layout: str, seed: int = 0) -> SimState:
    """``n_ships`` ships at one per km^2: ``"uniform"`` in ONE scenario, the same ships
    ``"split"`` into 10 x 10 tiles (one scenario each), or a regular 1 km ``"grid"`` in one.

    The uniform positions are jittered about a square grid of 1 km cells (seeded), so no two
    hulls start within 400 m; every ship sails the same manoeuvre, so none ever meet.
    """
    side = math.ceil(math.sqrt(n_ships))
    k = np.arange(n_ships)
    row, col = k // side, k % side
    jitter = (
        np.zeros((2, n_ships))
        if layout == "grid"
        else np.random.default_rng(seed).uniform(-SPREAD_JITTER, SPREAD_JITTER, (2, n_ships))
    )
    x = (row + 0.5 + jitter[0]) * SPREAD_CELL_M
    y = (col + 0.5 + jitter[1]) * SPREAD_CELL_M
    tile = (row * TILES // side) * TILES + col * TILES // side if layout == "split" else 0 * k
    groups: dict[int, list[ShipSpec]] = {}
    for i in range(n_ships):
        groups.setdefault(int(tile[i]), []).append(
            ShipSpec(
                id=f"s{i}",
                preset=preset,
                position=(float(x[i]), float(y[i])),
                speed_kn=START_SPEED_KN,
            )
        )
    # 100 000 ships in one scenario is past the default limit (20 000): raise it for this run
    os.environ[LIMITS_ENV] = f"ships_per_scenario={n_ships},ships_per_file={n_ships}"
    scenarios = [Scenario(name=f"tile{t}", ships=ships) for t, ships in sorted(groups.items())]
    return shiplab.make_state(scenarios)


def bench_spread(preset: str, n_ships: int, layout: str, min_time: float, repeats: int) -> float:
    """Ship-steps/s of :func:`make_spread`'s layout (the turning manoeuvre, as :func:`bench`)."""
    state = make_spread(preset, n_ships, layout)
    state = shiplab.step(state, shiplab.Controls.from_degrees(rudder_deg=TURN_RUDDER_DEG), dt=DT)
    state = shiplab.step(state, None, dt=DT)
    holder = [state]

    def run(k: int) -> None:
        s = holder[0]
        for _ in range(k):
            s = shiplab.step(s, None, dt=DT)
        holder[0] = s

    rate = _time_loop(run, min_time, repeats) * n_ships
    sailing = int(np.count_nonzero(holder[0].status == ShipStatus.SAILING))
    if sailing != n_ships:
        raise RuntimeError(f"{layout}: {n_ships - sailing} ships stopped in the benchmark run")
    return rate


def one_scenario_section(preset: str, sizes: list[int], min_time: float, repeats: int) -> list[str]:
    """Print the one-scenario rows (uniform, split into 100, grid) and return missed targets."""
    print(f"\npreset {preset!r}: one ship per km^2 (the broad phase; ships never meet)")
    print(f"{'ships':>7} | {'1 scenario':>12} {'100 tiles':>12} {'grid':>12} | ratio 1sc/tiles")
    missed = []
    for n in sizes:
        one = bench_spread(preset, n, "uniform", min_time, repeats)
        split = bench_spread(preset, n, "split", min_time, repeats) if n <= 20_000 else math.nan
        grid = bench_spread(preset, n, "grid", min_time, repeats) if n <= 20_000 else math.nan
        ratio = one / split
        print(f"{n:>7} | {_fmt(one):>12} {_fmt(split):>12} {_fmt(grid):>12} | {ratio:>6.2f}x")
        if n == 10_000:
            ok = one >= TARGET_ONE_SCENARIO_SHIP_STEPS_PER_S and ratio >= TARGET_ONE_SCENARIO_RATIO
            print(
                f"target 10000 ships in one scenario >= "
                f"{TARGET_ONE_SCENARIO_SHIP_STEPS_PER_S:,.0f} ship-steps/s and >= "
                f"{TARGET_ONE_SCENARIO_RATIO:g}x the 100 tiles: {one:,.0f}, {ratio:.2f}x -> "
                f"{'MET' if ok else 'MISSED'}"
            )
            missed += [] if ok else [f"{preset}: 10000 ships in one scenario"]
    return missed


def rollout_section(presets: tuple[str, ...], min_time: float, repeats: int) -> list[str]:
    """``shiplab.rollout`` against ``step`` in a Python loop; the misses of its target."""
    print(f"\nshiplab.rollout(state, n): n steps in one compiled call (dt = {DT:g} s)")
    print(f"{'preset':>12} {'ships':>6} | {'step loop':>12} {'rollout':>12} | ratio")
    missed = []
    for preset in presets:
        for n in ROLLOUT_SIZES:
            state, _ = make_fleet(preset, n)
            state = shiplab.step(state, shiplab.Controls(rudder=math.radians(TURN_RUDDER_DEG)))
            shiplab.rollout(state, 2)  # compile (or load) the kernels first
            shiplab.step(state, None)
            box = [state]

            def by_step(k: int, box: list[SimState] = box) -> None:
                s = box[0]
                for _ in range(k):
                    s = shiplab.step(s, None)
                box[0] = s

            def by_rollout(k: int, start: SimState = state) -> None:
                shiplab.rollout(start, k)

            loop = _time_loop(by_step, min_time, repeats)
            roll = _time_loop(by_rollout, min_time, repeats)
            print(f"{preset:>12} {n:>6} | {_fmt(loop):>12} {_fmt(roll):>12} | {roll / loop:.1f}x")
            if n == 1:
                ok = roll >= TARGET_ROLLOUT_ONE_SHIP_STEPS_PER_S
                print(
                    f"target rollout, 1 ship >= {TARGET_ROLLOUT_ONE_SHIP_STEPS_PER_S:,.0f} "
                    f"steps/s: {roll:,.0f} -> {'MET' if ok else 'MISSED'}"
                )
                missed += [] if ok else [f"{preset}: rollout 1 ship"]
    return missed


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--quick", action="store_true", help="short timings (a few seconds in all)")
    ap.add_argument("--preset", choices=(*PRESETS, "all"), default="all", help="ship preset")
    ap.add_argument("--sizes", type=int, nargs="+", default=list(SIZES), help="fleet sizes")
    ap.add_argument("--strict", action="store_true", help="exit 1 when a target is missed")
    ap.add_argument(
        "--one-scenario",
        type=int,
        nargs="*",
        default=[10_000, 100_000],
        help="sizes of the one-big-scenario rows (oil_tanker; none: skip)",
    )
    ap.add_argument(
        "--no-environment", action="store_true", help="skip the current-and-wind comparison"
    )
    ap.add_argument(
        "--environment-only",
        action="store_true",
        help="only the current-and-wind comparison (at 1 and 10 000 ships, or --sizes)",
    )
    ap.add_argument("--rollout-only", action="store_true", help="only the rollout rows")
    args = ap.parse_args(argv)
    min_time, base_time, repeats = (0.1, 0.1, 1) if args.quick else (0.5, 0.5, 3)
    presets = PRESETS if args.preset == "all" else (args.preset,)
    if args.rollout_only:
        missed = rollout_section(presets, min_time, repeats)
        if missed:
            print("missed targets: " + ", ".join(missed))
        return 1 if (missed and args.strict) else 0
    if args.environment_only:
        sizes = [n for n in args.sizes if n in ENV_SIZES] or args.sizes
        missed = environment_section(presets, sizes, min_time, max(repeats, 3))
        if missed:
            print("missed targets: " + ", ".join(missed))
        return 1 if (missed and args.strict) else 0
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
    env_sizes = [n for n in ENV_SIZES if n in args.sizes]
    if env_sizes and not args.no_environment:
        missed += environment_section(presets, env_sizes, min_time, repeats)
    if args.one_scenario:
        missed += one_scenario_section("oil_tanker", args.one_scenario, min_time, repeats)
    missed += rollout_section(presets, min_time, repeats)
    if missed:
        print("missed targets: " + ", ".join(missed))
    return 1 if (missed and args.strict) else 0


if __name__ == "__main__":
    raise SystemExit(main())
