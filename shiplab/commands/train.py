"""``shiplab train SCENARIO.yaml [...] --algo dqn|ppo|sac|ddpg --steps N --out DIR``.

Trains an agent with stable-baselines3 on the scenarios of the files (one drawn at random each
episode; thesis 4.6.1, where it was ``python train.py -p path steps``), with a progress bar,
periodic evaluation and checkpoints, and writes ``DIR/model.zip`` (load it back with a ship's
``agent: sb3`` and ``weights: DIR/model.zip``), ``DIR/model.shiplab.json``, ``DIR/best_model.zip``,
``DIR/evaluations.csv``, ``DIR/evaluation.csv`` and ``DIR/checkpoints/``.

``--suite NAME [--suite NAME ...] --ships PRESET,PRESET`` trains on benchmark suites instead of (or
besides) files: the suites' generator with training seeds that the published suites never use
(:func:`training_scenarios`), ``--suite-n`` scenarios per suite and preset; the periodic
evaluation runs on a validation draw of the same suites (another seed set).  ``--pretrain
colreg`` first clones the rule-based agent by DAgger (:mod:`shiplab.training.pretrain`), then
PPO fine-tunes for ``--steps``.

``--backend rllib [--address HOST:PORT] [--env-runners N]`` trains PPO with RLlib instead, its
env runners on a Ray cluster (an embedded local Ray without ``--address``), and writes
``DIR/policy.pt`` (load it back with ``agent: rllib`` and ``weights: DIR/policy.pt``),
``DIR/policy.shiplab.json``, ``DIR/checkpoint/`` (RLlib's), ``DIR/progress.csv`` and
``DIR/evaluation.csv``.
"""

from __future__ import annotations

import argparse
from collections.abc import Sequence
from dataclasses import replace
from pathlib import Path
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from shiplab.scenario.schema import Scenario

from shiplab.commands.args import count, finite, seed

__all__ = ["TRAIN_SEED_STRIDE", "add_parser", "run", "training_scenarios"]

#: Seeds of the suites drawn for training: ``suite.seed + TRAIN_SEED_STRIDE * part`` (part 1 the
#: training draw, 2 the validation draw).  Every published suite's seed is below it, so the
#: training draws never repeat a published (evaluation) seed.
TRAIN_SEED_STRIDE = 1_000_000


def training_scenarios(
    names: Sequence[str], ships: Sequence[str], n: int, part: int = 1
) -> list[Scenario]:
    """Scenarios of the benchmark suites ``names`` drawn with training seeds.

    Args:
        names: built-in suite names (:func:`shiplab.benchmark.suites`).
        ships: the own ship's presets.
        n: scenarios per suite and preset.
        part: 1 the training draw, 2 the validation draw (another seed each).

    Returns:
        The scenarios, named ``<suite>_train<part>-v<version>/<preset>/<k>``.

    Raises:
        KeyError: an unknown suite.
        ValueError: ``part`` not 1 or 2, or a published seed not below the stride.
    """
    from shiplab.benchmark import make_suite, suites

    if part not in (1, 2):
        raise ValueError(f"part must be 1 (training) or 2 (validation), got {part}")
    table = suites()
    if max(s.seed for s in table.values()) >= TRAIN_SEED_STRIDE:
        raise ValueError("a published suite seed reaches the training seeds; raise the stride")
    out: list[Scenario] = []
    for name in names:
        if name not in table:
            raise KeyError(f"unknown suite {name!r} (available: {', '.join(table)})")
        base = table[name]
        drawn = replace(
            base, name=f"{name}_train{part}", seed=base.seed + TRAIN_SEED_STRIDE * part, n=n
        )
        out += make_suite(drawn, ships=list(ships))
    return out


def add_parser(subparsers: Any) -> None:
    """Add the ``train`` sub-command."""
    p = subparsers.add_parser(
        "train", help="train an agent with stable-baselines3 (or RLlib) on scenario files"
    )
    p.add_argument("scenario_files", type=Path, nargs="*", help="scenario YAML file(s)")
    p.add_argument(
        "--suite",
        action="append",
        default=[],
        help="train on a benchmark suite (training seeds; repeat for several)",
    )
    p.add_argument("--ships", default=None, help="own-ship presets of the suites, comma-separated")
    p.add_argument("--suite-n", type=count(), default=64, help="scenarios per suite and preset")
    p.add_argument(
        "--pretrain",
        choices=("colreg", "velocity_obstacle"),
        default=None,
        help="clone this rule-based agent (DAgger) before PPO/DQN fine-tuning",
    )
    p.add_argument("--pretrain-steps", type=count(), default=60_000, help="DAgger env steps")
    p.add_argument("--pretrain-rounds", type=count(), default=3, help="DAgger rounds")
    p.add_argument(
        "--expert-safe-lengths",
        type=finite(0.0, lo_open=True),
        default=None,
        help="the expert's safe distance in ship lengths (its safe_lengths; default its own)",
    )
    p.add_argument(
        "--net-arch", default=None, help="hidden layer widths, comma-separated (e.g. 128,128)"
    )
    p.add_argument(
        "--learning-rate", type=finite(0.0, lo_open=True), default=None, help="the algorithm's rate"
    )
    p.add_argument(
        "--heading-changes",
        default=None,
        help="discrete heading changes [deg], comma-separated (default -30,-10,0,10,30)",
    )
    p.add_argument(
        "--range-lengths",
        type=finite(0.0, lo_open=True),
        default=None,
        help="observation scales in own lengths (EnvConfig.range_lengths)",
    )
    p.add_argument("--algo", choices=("dqn", "ppo", "sac", "ddpg"), default="ppo")
    p.add_argument("--steps", type=count(), required=True, help="environment steps to train for")
    p.add_argument("--out", type=Path, default=Path("shiplab-train"), help="output folder")
    p.add_argument("--n-envs", type=count(), default=16, help="environments in the batch")
    p.add_argument("--seed", type=seed, default=0)
    p.add_argument(
        "--dt", type=finite(0.0, lo_open=True), default=10.0, help="seconds per decision (env step)"
    )
    p.add_argument("--eval-freq", type=count(), default=None, help="evaluate every N steps")
    p.add_argument("--checkpoint-freq", type=count(), default=None, help="checkpoint every N steps")
    p.add_argument("--threads", type=count(), default=1, help="torch CPU threads")
    p.add_argument(
        "--max-minutes", type=finite(0.0, lo_open=True), default=None, help="wall-clock limit [min]"
    )
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.add_argument(
        "--backend",
        choices=("sb3", "rllib"),
        default="sb3",
        help="stable-baselines3 in this process, or RLlib on a Ray cluster (algo ppo)",
    )
    p.add_argument(
        "--address",
        default=None,
        help="rllib: Ray cluster address (auto, host:port or ray://...); default an embedded Ray",
    )
    p.add_argument(
        "--env-runners",
        type=count(0),
        default=None,
        help="rllib: env runner actors (default CPUs - 1)",
    )
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Run ``shiplab train``; returns the exit code."""
    import pandas as pd

    from shiplab.commands.cli import check_out_folder
    from shiplab.training import train

    if args.steps <= 0:
        raise ValueError(f"--steps must be positive, got {args.steps}")
    scenarios: list[Any] = [str(p) for p in args.scenario_files]
    for p in args.scenario_files:
        if not p.exists():
            raise FileNotFoundError(f"no scenario file {p}")
    extra = _suite_keywords(args)
    if args.suite:
        scenarios += training_scenarios(args.suite, args.ships.split(","), args.suite_n)
    if not scenarios:
        raise ValueError("give scenario files or --suite")
    check_out_folder(args.out)
    result = train(
        scenarios,
        algo=args.algo,
        steps=args.steps,
        out=args.out,
        n_envs=args.n_envs,
        config=_config(args),
        seed=args.seed,
        eval_freq=args.eval_freq,
        checkpoint_freq=args.checkpoint_freq,
        progress=not args.quiet,
        threads=args.threads,
        time_limit_s=None if args.max_minutes is None else 60.0 * args.max_minutes,
        **_backend(args),
        **extra,
    )
    with pd.option_context("display.width", 120, "display.max_columns", 20):
        print(f"trained {args.algo} for {result.steps_done} steps in {result.seconds:.0f} s")
        print(result.evaluation.to_string(index=False, float_format=lambda v: f"{v:.1f}"))
    print(f"weights: {result.path}")
    return 0


def _backend(args: argparse.Namespace) -> dict[str, Any]:
    """The backend keywords of :func:`shiplab.training.train` (none for the default, SB3)."""
    if args.backend == "sb3":
        if args.address is not None or args.env_runners is not None:
            raise ValueError("--address and --env-runners need --backend rllib")
        return {}
    return {"backend": "rllib", "address": args.address, "env_runners": args.env_runners}


def _suite_keywords(args: argparse.Namespace) -> dict[str, Any]:
    """The suite and warm-start keywords of :func:`shiplab.training.train`, checked."""
    out: dict[str, Any] = {}
    if args.suite:
        if not args.ships:
            raise ValueError("--suite needs --ships (e.g. --ships oil_tanker,kvlcc2)")
        if args.suite_n <= 0:
            raise ValueError(f"--suite-n must be positive, got {args.suite_n}")
        n_val = max(1, min(4, args.suite_n // 8))
        out["eval_scenarios"] = training_scenarios(args.suite, args.ships.split(","), n_val, part=2)
    elif args.ships:
        raise ValueError("--ships is for --suite")
    params: dict[str, Any] = {}
    if args.net_arch:
        try:
            arch = [int(w) for w in args.net_arch.split(",")]
        except ValueError:
            raise ValueError(
                f"--net-arch must be widths like 128,128, got {args.net_arch!r}"
            ) from None
        if not arch or min(arch) <= 0:
            raise ValueError(f"--net-arch widths must be positive, got {args.net_arch!r}")
        params["policy_kwargs"] = {"net_arch": arch}
    if args.learning_rate is not None:
        if not args.learning_rate > 0.0:
            raise ValueError(f"--learning-rate must be positive, got {args.learning_rate}")
        params["learning_rate"] = args.learning_rate
    if params:
        out["hyperparams"] = params
    if args.pretrain is not None:
        if args.pretrain_steps <= 0 or args.pretrain_rounds <= 0:
            raise ValueError("--pretrain-steps and --pretrain-rounds must be positive")
        out["pretrain"] = args.pretrain
        out["pretrain_steps"] = args.pretrain_steps
        out["pretrain_rounds"] = args.pretrain_rounds
        if args.expert_safe_lengths is not None:
            if not args.expert_safe_lengths > 0.0:
                raise ValueError("--expert-safe-lengths must be positive")
            out["pretrain_params"] = {"safe_lengths": args.expert_safe_lengths}
    return out


def _config(args: argparse.Namespace) -> Any:
    """The environment settings of the run: :data:`~shiplab.training.TRAIN_CONFIG` and options."""
    from shiplab.training import TRAIN_CONFIG

    changes: dict[str, Any] = {"dt_s": args.dt, "range_lengths": args.range_lengths}
    if args.heading_changes:
        try:
            changes["heading_changes_deg"] = tuple(
                float(h) for h in args.heading_changes.split(",")
            )
        except ValueError:
            raise ValueError(
                f"--heading-changes must be degrees like -30,0,30, got {args.heading_changes!r}"
            ) from None
    return TRAIN_CONFIG.with_(**changes)
