"""Golden outputs of the simulator, to prove that a refactor changes no result, bit for bit.

Usage::

    python tools/goldens.py record OUT.pkl [--quick]   # compute every golden, pickle them
    python tools/goldens.py compare A.pkl B.pkl         # exact comparison; exit 1 on any DIFF

``record`` pickles ``{name: value}``; each value is a pandas DataFrame, a numpy array, a plain
scalar or string, or a dict of those (nested).  A golden that raises is stored as the string
``"ERROR: <type>: <message>"`` instead, so one failure does not stop the others.  The key
``__meta__`` (versions, options, timings) is informative only and is not compared.

Only shiplab's public API is used (``import shiplab``, ``shiplab.envs``, ``shiplab.manoeuvres``,
``shiplab.presets``, ``shiplab.evaluation``, ``shiplab.calibration``, ``shiplab.pilot_cards``),
and the pickle holds no shiplab objects, so a file recorded before a restructuring of the
package still loads and compares after it.

``compare`` needs neither shiplab nor the simulator: DataFrames are compared with
``pandas.testing.assert_frame_equal(check_exact=True)``, arrays by dtype, shape and
``np.array_equal(equal_nan=True)``, scalars exactly (NaN equal to NaN).
"""

from __future__ import annotations

import argparse
import io
import math
import pickle
import platform
import sys
import time
import traceback
import warnings
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

ROOT = Path(__file__).resolve().parent.parent
META = "__meta__"
ERROR = "ERROR: "

ENV_SEED = 123  # first reset seed of the env rollouts (later episodes: 124, 125, ...)
ACTION_SEED = 7  # seed of the action spaces
ENV_STEPS = 200
LONG_STEPS = 4000  # long enough for truncations, arrivals, collisions and the resets after them
EVAL_AGENTS = ("keep_course", "colreg", "velocity_obstacle")
CALIBRATION_BUDGET_S = 30.0  # calibrate() is meant to fit in this (it takes ~3 s); warns if not


# ---------------------------------------------------------------------------------------------
# plain values (the pickle must not reference shiplab: it has to load after a restructuring)


def _plain(v: Any) -> Any:
    """``v`` as DataFrames, arrays, dicts and Python scalars only."""
    if isinstance(v, pd.DataFrame):
        return v.copy()
    if isinstance(v, pd.Series):
        return v.to_frame()
    if isinstance(v, np.ndarray):
        return np.array(v)  # writeable copy, drops read-only flags and views
    if isinstance(v, dict) or (hasattr(v, "keys") and hasattr(v, "__getitem__")):
        return {str(k): _plain(v[k]) for k in v.keys()}
    if isinstance(v, list | tuple):
        items = [_plain(x) for x in v]
        if all(isinstance(x, bool | int | float | str) for x in items):
            return np.array(items) if items else np.array([], dtype=float)
        return {str(k): x for k, x in enumerate(items)}
    if isinstance(v, np.generic):
        return v.item()
    if isinstance(v, bool):
        return bool(v)
    if isinstance(v, int):
        return int(v)  # IntEnum -> int
    if isinstance(v, float):
        return float(v)
    if isinstance(v, str):
        return str(v)
    if v is None:
        return None
    raise TypeError(f"not a plain value: {type(v).__module__}.{type(v).__qualname__}")


class _NoShiplab(pickle.Unpickler):
    def find_class(self, module: str, name: str) -> Any:
        if module.split(".")[0] == "shiplab":
            raise pickle.UnpicklingError(f"golden pickle references {module}.{name}")
        return super().find_class(module, name)


# ---------------------------------------------------------------------------------------------
# the goldens: generators of (name, thunk)

Golden = tuple[str, Callable[[], Any]]


def _records_goldens() -> Iterator[Golden]:
    import shiplab

    files = [(p.stem, p) for p in sorted((ROOT / "scenarios").glob("*.yaml"))]
    files.append(("demo", ROOT / "shiplab" / "data" / "demo.yaml"))
    for stem, path in files:
        try:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")
                names = list(shiplab.load_scenarios(path))
        except Exception as exc:  # the file itself fails: one golden holds the error
            msg = f"{type(exc).__name__}: {exc}"
            yield f"records/{stem}", lambda msg=msg: _raise(msg)
            continue
        for name in names:
            yield f"records/{stem}/{name}", lambda path=path, name=name: _records(path, name)


def _raise(msg: str) -> Any:
    raise RuntimeError(msg)


def _records(path: Path, name: str) -> dict[str, Any]:
    import shiplab

    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        sc = shiplab.load_scenarios(path)[name]
    traj = shiplab.simulate(sc)
    return {
        "records": traj.to_dataframe(),
        "summary": traj.summary(),
        "events": traj.events,
        "times": np.asarray(traj.times),
        "load_warnings": np.array(
            [f"{w.category.__name__}: {w.message}" for w in caught], dtype=str
        ),
    }


def _frame(obj: Any, names: tuple[str, ...]) -> pd.DataFrame:
    return pd.DataFrame({n: np.asarray(getattr(obj, n)) for n in names})


def _scalars(obj: Any, names: tuple[str, ...]) -> dict[str, Any]:
    return {n: _plain(getattr(obj, n)) for n in names}


def _turning_circle(preset: str, side: str | None = None) -> dict[str, Any]:
    from shiplab import manoeuvres

    tc = (
        manoeuvres.turning_circle(preset)
        if side is None
        else manoeuvres.turning_circle(preset, side=side)
    )
    return {
        "table": tc.table(),
        "figures": tc.figures(),
        "meta": _scalars(tc, ("side", "rudder_deg", "approach_speed_kn", "dt")),
        "series": _frame(tc, ("t", "x", "y", "psi", "along", "lateral", "heading_change")),
    }


def _zigzag(preset: str, angle: float) -> dict[str, Any]:
    from shiplab import manoeuvres

    z = manoeuvres.zigzag(preset, angle)
    return {
        "table": z.table(),
        "meta": _scalars(
            z,
            (
                "side",
                "rudder_deg",
                "check_deg",
                "approach_speed_kn",
                "dt",
                "first_overshoot_deg",
                "second_overshoot_deg",
                "execute_times_s",
                "initial_turning_time_s",
                "initial_turning_distance",
                "period_s",
            ),
        ),
        "series": _frame(z, ("t", "psi", "delta", "heading_change")),
    }


def _crash_stop(preset: str) -> dict[str, Any]:
    from shiplab import manoeuvres

    s = manoeuvres.crash_stop(preset)
    return {
        "table": s.table(),
        "meta": _scalars(
            s,
            (
                "approach_speed_kn",
                "dt",
                "head_reach",
                "track_reach",
                "lateral_deviation",
                "time_to_stop",
            ),
        ),
        "series": _frame(s, ("t", "x", "y", "psi", "u", "along", "lateral")),
    }


def _spiral(preset: str) -> dict[str, Any]:
    from shiplab import manoeuvres

    s = manoeuvres.spiral(preset)
    return {
        "table": s.table(),
        "meta": _scalars(s, ("approach_speed_kn", "dt", "loop_width_deg", "stable")),
    }


def _pull_out(preset: str) -> dict[str, Any]:
    from shiplab import manoeuvres

    p = manoeuvres.pull_out(preset)
    return {
        "table": p.table(),
        "meta": _scalars(
            p,
            (
                "rudder_deg",
                "approach_speed_kn",
                "dt",
                "steady_rate_deg_s",
                "residual_rate_deg_s",
                "stable",
            ),
        ),
        "series": {
            side: pd.DataFrame(
                {"t": np.asarray(p.t[side]), "yaw_rate_deg_s": np.asarray(p.yaw_rate_deg_s[side])}
            )
            for side in p.t
        },
    }


def _check_imo(preset: str) -> pd.DataFrame:
    from shiplab import manoeuvres

    return manoeuvres.check_imo(preset)


def _manoeuvre_goldens(quick: bool) -> Iterator[Golden]:
    from shiplab import presets

    for p in presets.names():
        base = f"manoeuvres/{p}"
        yield f"{base}/turning_circle", lambda p=p: _turning_circle(p)
        yield f"{base}/turning_circle_port", lambda p=p: _turning_circle(p, "port")
        yield f"{base}/zigzag_10_10", lambda p=p: _zigzag(p, 10.0)
        yield f"{base}/zigzag_20_20", lambda p=p: _zigzag(p, 20.0)
        yield f"{base}/crash_stop", lambda p=p: _crash_stop(p)
        if not quick:
            yield f"{base}/spiral", lambda p=p: _spiral(p)
        yield f"{base}/pull_out", lambda p=p: _pull_out(p)
        yield f"{base}/check_imo", lambda p=p: _check_imo(p)


def _gym_rollout(env_id: str, steps: int = ENV_STEPS) -> dict[str, Any]:
    import gymnasium as gym

    import shiplab.envs  # noqa: F401 (registers the ids)

    env = gym.make(env_id)
    seed = ENV_SEED
    obs, info = env.reset(seed=seed)
    env.action_space.seed(ACTION_SEED)
    observations = [obs]
    actions, rewards, terminated, truncated, reset_at = [], [], [], [], [0]
    scenarios, terms, flags = [info.get("scenario", "")], [], []
    for k in range(steps):
        a = env.action_space.sample()
        obs, r, term, trunc, info = env.step(a)
        actions.append(a)
        observations.append(obs)
        rewards.append(r)
        terminated.append(term)
        truncated.append(trunc)
        terms.append(dict(info.get("reward_terms", {})))
        flags.append((bool(info.get("arrived")), bool(info.get("collided"))))
        if term or trunc:
            seed += 1
            obs, info = env.reset(seed=seed)
            observations.append(obs)
            reset_at.append(k + 1)
            scenarios.append(info.get("scenario", ""))
    env.close()
    return {
        "observations": np.stack(observations),
        "actions": np.stack([np.asarray(a) for a in actions]),
        "rewards": np.asarray(rewards),
        "terminated": np.asarray(terminated),
        "truncated": np.asarray(truncated),
        "arrived": np.asarray([f[0] for f in flags]),
        "collided": np.asarray([f[1] for f in flags]),
        "reward_terms": pd.DataFrame(terms),
        "reset_at_step": np.asarray(reset_at),
        "episode_scenarios": np.asarray(scenarios),
    }


def _vec_rollout(steps: int = ENV_STEPS, n_envs: int = 4) -> dict[str, Any]:
    from shiplab.envs import ShipVecEnv

    venv = ShipVecEnv("family:Encounters", n_envs=n_envs)
    venv.seed(ENV_SEED)
    venv.action_space.seed(ACTION_SEED)
    obs = venv.reset()
    reset_scenarios = [i["scenario"] for i in venv.reset_infos]
    observations, actions, rewards, dones, terms = [obs], [], [], [], []
    done_rows: list[dict[str, Any]] = []
    terminal_obs = []
    for k in range(steps):
        a = np.array([venv.action_space.sample() for _ in range(n_envs)])
        obs, r, d, infos = venv.step(a)
        observations.append(obs)
        actions.append(a)
        rewards.append(r)
        dones.append(d)
        terms.append(np.array(venv.last_terms))
        for i in np.flatnonzero(d):
            inf = infos[i]
            done_rows.append(
                {
                    "step": k,
                    "env": int(i),
                    "truncated": bool(inf["TimeLimit.truncated"]),
                    "arrived": bool(inf["arrived"]),
                    "collided": bool(inf["collided"]),
                    "scenario": str(inf["scenario"]),
                }
            )
            terminal_obs.append(np.asarray(inf["terminal_observation"]))
    venv.close()
    cols = ["step", "env", "truncated", "arrived", "collided", "scenario"]
    return {
        "observations": np.stack(observations),
        "actions": np.stack(actions),
        "rewards": np.stack(rewards),
        "dones": np.stack(dones),
        "last_terms": np.stack(terms),
        "episode_ends": pd.DataFrame(done_rows, columns=cols),
        "terminal_observations": (
            np.stack(terminal_obs) if terminal_obs else np.zeros((0, obs.shape[1]), obs.dtype)
        ),
        "reset_scenarios": np.asarray(reset_scenarios),
    }


def _parallel_rollout(scenario: Path, steps: int = ENV_STEPS) -> dict[str, Any]:
    from shiplab.envs import make_parallel_env

    env = make_parallel_env(str(scenario))
    seed = ENV_SEED
    obs, _ = env.reset(seed=seed)
    for k, a in enumerate(env.possible_agents):
        env.action_space(a).seed(ACTION_SEED + k)
    rows: list[dict[str, Any]] = []
    observations = [obs[a] for a in sorted(obs)]
    obs_rows = [{"step": -1, "agent": a} for a in sorted(obs)]
    for k in range(steps):
        if not env.agents:
            seed += 1
            obs, _ = env.reset(seed=seed)
            observations += [obs[a] for a in sorted(obs)]
            obs_rows += [{"step": k, "agent": a, "reset": True} for a in sorted(obs)]
        acts = {a: env.action_space(a).sample() for a in env.agents}
        obs, rewards, terms, truncs, infos = env.step(acts)
        for a in sorted(obs):
            observations.append(obs[a])
            obs_rows.append({"step": k, "agent": a, "reset": False})
            rows.append(
                {
                    "step": k,
                    "agent": a,
                    **{f"action_{j}": x for j, x in enumerate(np.atleast_1d(acts[a]).tolist())},
                    "reward": rewards[a],
                    "terminated": bool(terms[a]),
                    "truncated": bool(truncs[a]),
                    "arrived": bool(infos[a]["arrived"]),
                    "collided": bool(infos[a]["collided"]),
                    **{f"term_{t}": v for t, v in infos[a]["reward_terms"].items()},
                }
            )
    env.close()
    index = pd.DataFrame(obs_rows)
    index["reset"] = index["reset"].fillna(True).astype(bool)
    return {
        "steps": pd.DataFrame(rows),
        "observation_index": index,
        "observations": np.stack(observations),
    }


def _env_goldens() -> Iterator[Golden]:
    import gymnasium as gym

    import shiplab.envs  # noqa: F401 (registers the ids)

    ids = sorted(i for i in gym.registry if i.startswith("shiplab/") and i != "shiplab/Scenario-v0")
    head_on = ROOT / "scenarios" / "head_on.yaml"
    # the 200-step runs end no episode (the thesis encounters take 1100+ steps), so each
    # rollout also runs LONG_STEPS steps, through truncations, arrivals, collisions and resets
    for tag, n in (("", ENV_STEPS), ("_long", LONG_STEPS)):
        for env_id in ids:
            yield f"envs/gym{tag}/{env_id}", lambda env_id=env_id, n=n: _gym_rollout(env_id, n)
        yield f"envs/vec{tag}/family:Encounters", lambda n=n: _vec_rollout(n)
        yield f"envs/parallel{tag}/head_on", lambda n=n: _parallel_rollout(head_on, n)


def _evaluation_goldens(quick: bool) -> Iterator[Golden]:
    def standard() -> pd.DataFrame:
        from shiplab.evaluation import evaluate, standard_scenarios

        return evaluate(list(EVAL_AGENTS), standard_scenarios(), episodes=1 if quick else 3, seed=0)

    def encounters() -> pd.DataFrame:
        from shiplab.evaluation import evaluate, random_encounters

        scs = random_encounters(4 if quick else 8, seed=0)
        return evaluate(list(EVAL_AGENTS), scs, episodes=1, seed=0)

    def shipped_ppo() -> pd.DataFrame:
        from shiplab.evaluation import evaluate, standard_scenarios

        import shiplab.envs  # noqa: F401 (registers the sb3 agent)
        from shiplab import agents

        weights = ROOT / "shiplab" / "data" / "agents" / "ppo_encounters.zip"
        ppo = agents.make("sb3", weights=weights)
        return evaluate({"ppo_encounters": ppo}, standard_scenarios(), episodes=1, seed=0)

    yield "evaluation/standard", standard
    yield "evaluation/random_encounters", encounters
    yield "evaluation/shipped_ppo", shipped_ppo


def _calibration_goldens(quick: bool) -> Iterator[Golden]:
    def comparison(name: str) -> pd.DataFrame:
        from shiplab import calibration, pilot_cards

        return calibration.card_comparison(name, pilot_cards.load(name))

    def calibrate(name: str) -> dict[str, Any]:
        from shiplab import calibration, pilot_cards

        t0 = time.perf_counter()
        c = calibration.calibrate(name, pilot_cards.load(name))
        took = time.perf_counter() - t0
        if took > CALIBRATION_BUDGET_S:
            print(
                f"  (calibrate {name} took {took:.0f} s, over the {CALIBRATION_BUDGET_S:.0f} s budget)"
            )
        return {
            "ship": c.ship,
            "coefficients": c.coefficients,
            "table": c.table,
            "cost": c.cost,
            "n_evaluations": c.n_evaluations,
        }

    from shiplab import pilot_cards

    for name in pilot_cards.names():
        yield f"calibration/card_comparison/{name}", lambda name=name: comparison(name)
    if not quick:  # about 20 s for both cards
        for name in pilot_cards.names():
            yield f"calibration/calibrate/{name}", lambda name=name: calibrate(name)


GOLDEN_SETS: dict[str, Callable[[bool], Iterator[Golden]]] = {
    "records": lambda quick: _records_goldens(),
    "manoeuvres": _manoeuvre_goldens,
    "envs": lambda quick: _env_goldens(),
    "evaluation": _evaluation_goldens,
    "calibration": _calibration_goldens,
}


# ---------------------------------------------------------------------------------------------
# record


def record(out: Path, quick: bool = False, only: list[str] | None = None) -> int:
    import shiplab

    goldens: dict[str, Any] = {}
    timings: dict[str, float] = {}
    errors = 0
    t_all = time.perf_counter()
    for set_name, make in GOLDEN_SETS.items():
        if only and set_name not in only:
            continue
        t_set = time.perf_counter()
        try:
            items = list(make(quick))
        except Exception as exc:
            items = [(set_name, lambda exc=exc: _raise(f"{type(exc).__name__}: {exc}"))]
        for name, thunk in items:
            if name in goldens:
                raise RuntimeError(f"two goldens are called {name!r}")
            t0 = time.perf_counter()
            try:
                with warnings.catch_warnings():
                    warnings.simplefilter("ignore")
                    value = _plain(thunk())
                status = "ok"
            except Exception as exc:
                value = f"{ERROR}{type(exc).__name__}: {exc}"
                status = value
                errors += 1
                traceback.print_exc(file=sys.stderr)
            dt = time.perf_counter() - t0
            goldens[name] = value
            timings[name] = dt
            print(f"{dt:8.2f} s  {name}  {status}", flush=True)
        print(f"{time.perf_counter() - t_set:8.2f} s  == {set_name}", flush=True)
    total = time.perf_counter() - t_all
    goldens[META] = {
        "quick": quick,
        "only": only,
        "shiplab": shiplab.__version__,
        "python": platform.python_version(),
        "numpy": np.__version__,
        "pandas": pd.__version__,
        "platform": platform.platform(),
        "total_s": total,
        "timings_s": timings,
    }
    data = pickle.dumps(goldens, protocol=pickle.HIGHEST_PROTOCOL)
    _NoShiplab(io.BytesIO(data)).load()  # must load without shiplab
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_bytes(data)
    print(f"{total:8.2f} s  total; {len(goldens) - 1} goldens, {errors} errors -> {out}")
    return 0


# ---------------------------------------------------------------------------------------------
# compare


def _max_abs(a: Any, b: Any) -> float:
    try:
        x = np.asarray(a, dtype=float)
        y = np.asarray(b, dtype=float)
    except (TypeError, ValueError):
        return math.nan
    if x.shape != y.shape or x.size == 0:
        return math.nan
    both_nan = np.isnan(x) & np.isnan(y)
    with np.errstate(invalid="ignore"):
        d = np.where(both_nan, 0.0, np.abs(x - y))
    return float(np.nanmax(np.where(np.isnan(d), np.inf, d)))


def _frame_max_abs(a: pd.DataFrame, b: pd.DataFrame) -> float:
    if a.shape != b.shape:
        return math.nan
    worst = 0.0
    for c in a.columns.intersection(b.columns):
        if pd.api.types.is_numeric_dtype(a[c]) and pd.api.types.is_numeric_dtype(b[c]):
            m = _max_abs(a[c].to_numpy(), b[c].to_numpy())
            worst = m if math.isnan(m) else max(worst, m)
    return worst


def _diff(a: Any, b: Any, path: str = "") -> list[str]:
    """Differences between two golden values (empty: identical)."""
    where = path or "value"
    if type(a) is not type(b):
        return [f"{where}: type {type(a).__name__} != {type(b).__name__}"]
    if isinstance(a, pd.DataFrame):
        try:
            pd.testing.assert_frame_equal(a, b, check_exact=True)
        except AssertionError as exc:
            first = str(exc).strip().splitlines()[0]
            return [f"{where}: {first} (max abs diff {_frame_max_abs(a, b):.3g})"]
        return []
    if isinstance(a, np.ndarray):
        if a.dtype != b.dtype:
            return [f"{where}: dtype {a.dtype} != {b.dtype}"]
        if a.shape != b.shape:
            return [f"{where}: shape {a.shape} != {b.shape}"]
        numeric = a.dtype.kind in "fc"
        same = np.array_equal(a, b, equal_nan=True) if numeric else np.array_equal(a, b)
        return [] if same else [f"{where}: arrays differ (max abs diff {_max_abs(a, b):.3g})"]
    if isinstance(a, dict):
        out = []
        for k in sorted(set(a) | set(b)):
            sub = f"{path}/{k}" if path else k
            if k not in a or k not in b:
                out.append(f"{sub}: missing in {'A' if k not in a else 'B'}")
            else:
                out.extend(_diff(a[k], b[k], sub))
        return out
    if isinstance(a, float):
        same = a == b or (math.isnan(a) and math.isnan(b))
        return [] if same else [f"{where}: {a!r} != {b!r} (abs diff {abs(a - b):.3g})"]
    return [] if a == b else [f"{where}: {a!r} != {b!r}"]


def compare(path_a: Path, path_b: Path) -> int:
    a = _NoShiplab(io.BytesIO(path_a.read_bytes())).load()
    b = _NoShiplab(io.BytesIO(path_b.read_bytes())).load()
    meta_a, meta_b = a.pop(META, {}), b.pop(META, {})
    for k in ("quick", "only"):
        if meta_a.get(k) != meta_b.get(k):
            print(f"WARNING: recorded with different {k}: {meta_a.get(k)} / {meta_b.get(k)}")
    failed = 0
    errored = 0
    for name in sorted(set(a) | set(b)):
        if name not in a or name not in b:
            print(f"MISSING  {name}  (only in {'B' if name not in a else 'A'})")
            failed += 1
            continue
        diffs = _diff(a[name], b[name])
        if diffs:
            failed += 1
            print(f"DIFF     {name}")
            for d in diffs[:20]:
                print(f"           {d}")
            if len(diffs) > 20:
                print(f"           ... {len(diffs) - 20} more")
        elif isinstance(a[name], str) and a[name].startswith(ERROR):
            errored += 1
            print(f"OK       {name}  (the same error on both sides: {a[name][len(ERROR) :]})")
        else:
            print(f"OK       {name}")
    n = len(set(a) | set(b))
    print(
        f"{n - failed}/{n} identical, {failed} differ or are missing"
        + (f", {errored} the same error on both sides" if errored else "")
    )
    return 1 if failed else 0


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    sub = parser.add_subparsers(dest="command", required=True)
    rec = sub.add_parser("record", help="compute every golden and pickle them")
    rec.add_argument("out", type=Path)
    rec.add_argument("--quick", action="store_true", help="fewer episodes, no spiral trials")
    rec.add_argument(
        "--only", action="append", choices=sorted(GOLDEN_SETS), help="record only these sets"
    )
    cmp_ = sub.add_parser("compare", help="compare two recordings exactly")
    cmp_.add_argument("a", type=Path)
    cmp_.add_argument("b", type=Path)
    args = parser.parse_args(argv)
    if args.command == "record":
        return record(args.out, quick=args.quick, only=args.only)
    return compare(args.a, args.b)


if __name__ == "__main__":
    sys.exit(main())
