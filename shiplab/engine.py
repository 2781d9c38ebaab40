"""The simulation core: ``make_state`` builds the initial state, ``step`` advances it, purely.

``step(state, controls) -> state`` runs a fixed sequence of stages over all ships at once::

    merge orders -> autopilot guidance            (begin_step, compiled)
    per model: [heading/speed control -> rudder and engine at their rate limits
                -> forces -> RK4 sub-step] * n_sub        (model kernel, compiled)
    wrap heading -> route progress, arrival -> hull collisions -> freeze stopped ships
                                                   (end_step, compiled)
    hull-to-land collisions, collisions within the scenario's threshold distance
                                                   (shiplab.world, compiled; only with land
                                                    or a threshold)

It never writes its inputs, reads no globals, clock or random state: the same inputs give
bit-identical outputs.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from shiplab._kernels import begin_step, end_step
from shiplab._layout import C, F, K
from shiplab._step_kernel import advance_compiled, advance_compiled_parallel, step_kernel
from shiplab.controls import Controls
from shiplab.models import DynamicsModel, get_model
from shiplab.scenario.resolve import resolve_ship
from shiplab.scenario.schema import Scenario
from shiplab.state import ShipParams, ShipStatus, SimState
from shiplab.units import KNOT, TONNE

__all__ = ["make_params", "make_state", "step"]

PARALLEL_MIN_SHIPS = 4096  # from this fleet size the ships are advanced on all cores
_NO_CONTROLS = np.empty((K.COUNT, 0))
_NO_CONTROLS.setflags(write=False)


def _as_list(scenarios: Scenario | Sequence[Scenario]) -> list[Scenario]:
    if isinstance(scenarios, Scenario):
        return [scenarios]
    out = list(scenarios)
    if not out or not all(isinstance(s, Scenario) for s in out):
        raise TypeError("make_state takes a Scenario or a non-empty sequence of Scenarios")
    return out


def make_state(scenarios: Scenario | Sequence[Scenario], world: object = None) -> SimState:
    """The initial state of one scenario, or of many side by side (a batch).

    The land of each scenario (map image, ``land`` obstacles, GeoJSON files) is built once into a
    :class:`~shiplab.world.World`; ``params.world`` is the batch's
    :class:`~shiplab.world.environment.Environment` (worlds, collision thresholds, sensors).
    ``world`` (a ``World``) replaces the land of every scenario.

    Ships of different scenarios never see each other: distances, collisions and arrival count
    only within a scenario (``state.scenario``).  All scenarios of a batch share one step length.

    Examples:
        >>> import shiplab
        >>> sc = shiplab.ScenarioBuilder("demo").ship("a", preset="lifeboat", position=(0, 0)).build()
        >>> s0 = shiplab.make_state(sc)
        >>> s0.n_ships, s0.t
        (1, 0.0)
    """
    params, data = make_params(_as_list(scenarios), world=world)
    return SimState(data=data, t=0.0, step_index=0, params=params)


def make_params(
    scenarios: Sequence[Scenario], world: object = None
) -> tuple[ShipParams, np.ndarray]:
    """Static parameters of the ships of ``scenarios`` and their initial ``(F.COUNT, n)`` array."""
    dts = {s.simulation.dt_s for s in scenarios}
    if len(dts) != 1:
        raise ValueError(f"all scenarios of a batch need the same step length; got {sorted(dts)}")
    ships = [(k, sc, sp) for k, sc in enumerate(scenarios) for sp in sc.ships]
    n = len(ships)
    table = np.full((C.COUNT, n), np.nan)
    data = np.zeros((F.COUNT, n))
    data[F.HEADING_ORDER] = np.nan
    data[F.SPEED_ORDER] = np.nan
    max_pts = max([len(sp.waypoints) + 1 for _, _, sp in ships] + [1])
    route = np.zeros((n, max_pts, 2))
    model_names: list[str] = []
    for i, (k, sc, spec) in enumerate(ships):
        f = resolve_ship(spec, scenario=sc.name)
        model = get_model(f["model"])
        coef = model.coefficients(f)
        length = float(f["length_m"])
        u_max = float(f["speed_max_kn"]) * KNOT
        u_min = float(f["speed_min_kn"]) * KNOT
        n_max = float(f["rpm_max"]) / 60.0
        n_min = float(f["rpm_min"]) / 60.0
        rudder_max = math.radians(float(f["rudder_max_deg"]))
        base = {
            "length": length,
            "width": float(f["width_m"]),
            "mass": float(f["mass_t"]) * TONNE,
            "u_max": u_max,
            "u_min": u_min,
        }
        der = model.derived(coef, base)
        col = table[:, i]
        col[C.LENGTH] = length
        col[C.WIDTH] = base["width"]
        col[C.MASS] = base["mass"]
        col[C.RUDDER_MAX] = rudder_max
        col[C.RUDDER_RATE] = 2.0 * rudder_max / float(f["rudder_hard_over_s"])
        col[C.N_MAX] = n_max
        col[C.N_MIN] = n_min
        col[C.N_RATE] = (n_max - n_min) / float(f["engine_reversal_s"])
        col[C.U_MAX] = u_max
        col[C.U_MIN] = u_min
        col[C.ARRIVAL_RADIUS] = float(f.get("arrival_radius_m") or length)
        col[C.MAX_SUBSTEP] = der["max_substep"]
        col[C.NOMOTO_K] = der["nomoto_k"]
        col[C.NOMOTO_T] = der["nomoto_t"]
        col[C.U_REF] = der["u_ref"]
        col[C.K_EXP] = der["k_exp"]
        col[C.T_EXP] = der["t_exp"]
        col[C.N_PER_U] = der["n_per_u"]
        col[C.BOW] = model.bow_fraction * length
        col[C.LOOKAHEAD] = 3.0 * length
        col[C.SCENARIO] = k
        col[C.MODEL_KIND] = model.kind
        col[C.COLLISION_DISTANCE] = float(sc.simulation.collision_distance_m)
        if len(model.coef_names) > C.N_COEF:
            raise ValueError(f"model {model.name!r} has more than {C.N_COEF} coefficients")
        for r, name in enumerate(model.coef_names):
            col[C.COEF0 + r] = coef[name]
        points = [*spec.waypoints, *([spec.destination] if spec.destination is not None else [])]
        col[C.N_ROUTE] = len(points) if spec.destination is not None else 0
        if spec.destination is not None:
            route[i, : len(points)] = points
        speed = float(f.get("speed_kn", 0.0)) * KNOT
        rpm = f.get("rpm")
        n0 = float(rpm) / 60.0 if rpm is not None else model.steady_revolutions(coef, base, speed)
        n0 = min(max(n0, n_min), n_max)
        dcol = data[:, i]
        dcol[F.X], dcol[F.Y] = spec.position
        dcol[F.PSI] = math.radians(spec.heading_deg) % (2 * math.pi)
        dcol[F.U] = speed
        dcol[F.DELTA] = math.radians(spec.rudder_deg)
        dcol[F.RUDDER_ORDER] = dcol[F.DELTA]
        dcol[F.N] = n0
        dcol[F.N_ORDER] = n0
        if spec.target_speed_kn is not None:
            dcol[F.SPEED_ORDER] = spec.target_speed_kn * KNOT
        dcol[F.AUTOPILOT] = 1.0 if spec.autopilot else 0.0
        model_names.append(model.name)
    from shiplab.world.environment import make_environment

    env = make_environment(scenarios, table[C.SCENARIO].astype(np.int64), world)
    params = ShipParams(
        ids=tuple(sp.id for _, _, sp in ships),
        scenario_names=tuple(s.name for s in scenarios),
        table=table,
        route=route,
        models=tuple(model_names),
        world=env,
        dt=float(dts.pop()),
    )
    return params, data


def _python_models(params: ShipParams) -> list[tuple[DynamicsModel, np.ndarray]]:
    """Models without a compiled branch, with their ships (cached on the params object)."""
    cached = params.__dict__.get("_python_models")
    if cached is None:
        names = sorted({m for m in params.models if get_model(m).kind < 0})
        models = np.array(params.models)
        cached = [(get_model(m), np.nonzero(models == m)[0]) for m in names]
        params.__dict__["_python_models"] = cached
    return cached


def step(
    state: SimState, controls: Controls | np.ndarray | None = None, dt: float | None = None
) -> SimState:
    """The state ``dt`` seconds later (default: the scenario's step, 1 s), under ``controls``.

    Pure: ``state`` and ``controls`` are not modified and the result depends on nothing else.
    ``controls=None`` keeps every ship's standing orders.  ``controls`` may also be an already
    packed ``(K.COUNT, n_ships)`` array (see :meth:`Controls.pack`).

    Examples:
        >>> import shiplab
        >>> sc = shiplab.ScenarioBuilder("demo").ship("a", preset="lifeboat", position=(0, 0),
        ...                                           speed_kn=10).build()
        >>> s1 = shiplab.step(shiplab.make_state(sc), None)
        >>> s1.t, s1.step_index, bool(s1.x[0] > 4.0)
        (1.0, 1, True)
    """
    p = state.params
    if controls is None:
        packed = _NO_CONTROLS
    elif isinstance(controls, Controls):
        packed = controls.pack(p.n_ships, p.table[C.N_MAX], p.table[C.N_MIN])
    else:
        packed = np.asarray(controls, dtype=np.float64)
        if packed.shape != (K.COUNT, p.n_ships):
            raise ValueError(
                f"packed controls must have shape {(K.COUNT, p.n_ships)}, got {packed.shape}"
            )
    h = p.dt if dt is None else float(dt)
    if not (h > 0.0 and math.isfinite(h)):
        raise ValueError(f"dt must be a positive finite number of seconds, got {h}")
    slow = _python_models(p)
    if not slow and p.n_ships < PARALLEL_MIN_SHIPS:
        d = step_kernel(state.data, packed, p.table, p.route, h)
    else:
        d = state.data.copy()
        begin_step(d, packed, p.table, p.route)
        if p.n_ships >= PARALLEL_MIN_SHIPS:
            advance_compiled_parallel(d, p.table, h)
        else:
            advance_compiled(d, p.table, h)
        for model, index in slow:
            model.advance(d, p.table, index, h)
        end_step(d, p.table, p.route, state.data)
    env = p.world
    if env is not None and getattr(env, "active", False):  # land (shiplab.world)
        env.apply(d, p.table, state.data)
    return SimState._trusted(d, state.t + h, state.step_index + 1, p)


def n_sailing(state: SimState) -> int:
    """Number of ships still sailing."""
    return int(np.count_nonzero(state.data[F.STATUS] == ShipStatus.SAILING))
