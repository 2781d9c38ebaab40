"""The warm start (behaviour cloning by DAgger), training on benchmark suites, own-size scales."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
import torch

import shiplab
from shiplab.agents import ColregAgent
from shiplab.agents.protocol import AgentObservation
from shiplab.benchmark import make_suite, suites
from shiplab.commands.cli import main
from shiplab.commands.train import TRAIN_SEED_STRIDE, training_scenarios
from shiplab.core.layout import C
from shiplab.envs.vector import ShipVecEnv
from shiplab.observation.config import EnvConfig
from shiplab.scenario.builder import ScenarioBuilder
from shiplab.training import TRAIN_CONFIG
from shiplab.training.pretrain import collect, expert_label, fit_policy

torch.set_num_threads(1)


def _tracks(sc: shiplab.Scenario) -> tuple:
    """What an encounter is, without its name: every ship's preset, start, heading, speed."""
    return tuple((s.preset, tuple(s.position), s.heading_deg, s.speed_kn) for s in sc.ships)


def test_training_draws_never_repeat_a_published_scenario() -> None:
    ships = ["oil_tanker", "kvlcc2"]
    published = {
        _tracks(sc) for name in ("three_ship", "four_ship") for sc in make_suite(name, ships)
    }
    train = training_scenarios(["three_ship", "four_ship"], ships, 8)
    valid = training_scenarios(["three_ship", "four_ship"], ships, 2, part=2)
    assert len(train) == 2 * 2 * 8 and len(valid) == 2 * 2 * 2
    assert {_tracks(sc) for sc in train}.isdisjoint(published)
    assert {_tracks(sc) for sc in valid}.isdisjoint(published | {_tracks(sc) for sc in train})
    assert train[0].name == "four_ship_train1-v1/oil_tanker/000" or train[0].name.startswith(
        "three_ship_train1-v1/oil_tanker/"
    )
    assert all(s.seed < TRAIN_SEED_STRIDE for s in suites().values())
    # the same recipe (targets per scenario, ship types), only other seeds
    assert {len(sc.ships) for sc in train} == {3, 4}
    with pytest.raises(KeyError, match="unknown suite"):
        training_scenarios(["no_such_suite"], ships, 1)


def test_expert_label_picks_the_nearest_set_point() -> None:
    cfg = EnvConfig(
        heading_changes_deg=(-30.0, -10.0, 0.0, 10.0, 30.0), speed_changes_kn=(-1, 0, 1)
    )
    psi = math.radians(350.0)
    # wanted 355 deg -> +5 deg: nearest of the changes is 0 (index 2) or +10 (3): 5 is a tie,
    # argmin takes the first; 358 deg -> +8 -> +10; across north: 20 deg -> +30
    assert expert_label(math.radians(358.0), psi, cfg) == 3 * 3 + 1
    assert expert_label(math.radians(20.0), psi, cfg) == 4 * 3 + 1
    assert expert_label(math.radians(300.0), psi, cfg) == 0 * 3 + 1
    assert expert_label(psi, psi, cfg) == 2 * 3 + 1


def test_dagger_round_labels_the_expert_and_the_policy_fits_them() -> None:
    from stable_baselines3 import PPO

    scs = training_scenarios(["four_ship"], ["oil_tanker"], 1)
    cfg = TRAIN_CONFIG.with_(action="discrete", randomize=type(TRAIN_CONFIG.randomize)())
    data = collect(None, scs, cfg, steps=64, n_envs=2, seed=3)
    assert data["obs"].shape == (64, 10 + 10 * cfg.n_targets) and data["action"].shape == (64,)
    # a ship alone on its route (the other far abeam on a parallel course): the expert holds
    # the route, whose bearing is dead ahead: the label is "no heading change"
    alone = (
        ScenarioBuilder("alone")
        .ship(
            "own",
            preset="oil_tanker",
            position=(0, 0),
            heading_deg=0.0,
            speed_kn=10.0,
            destination=(9000, 0),
        )
        .ship("far", preset="oil_tanker", position=(0.0, 30000.0), heading_deg=0.0, speed_kn=10)
        .simulation(dt_s=1.0, max_steps=100)
        .build()
    )
    quiet = collect(None, [alone], cfg, steps=8, n_envs=1)
    assert quiet["action"].tolist() == [cfg.heading_changes_deg.index(0.0)] * 8
    # in the four-ship scene it alters at once: the first label is the heading change nearest
    # to the heading the colreg agent orders at the start
    order = ColregAgent().predict(AgentObservation(state=_start(scs[0], cfg), index=0))[0]
    assert data["action"][0] == expert_label(order.heading, 0.0, cfg)
    again = collect(None, scs, cfg, steps=64, n_envs=2, seed=3)
    assert np.array_equal(again["action"], data["action"])  # seeded
    venv = ShipVecEnv(scs, n_envs=2, config=cfg)
    model = PPO("MlpPolicy", venv, device="cpu", seed=0, n_steps=32, batch_size=32)
    agree = fit_policy(model.policy, data, epochs=40, batch_size=64, learning_rate=3e-3)
    assert agree >= 0.9  # 64 samples of a few labels are learnt by heart


def _start(sc: shiplab.Scenario, cfg: EnvConfig) -> shiplab.SimState:
    """The start state of ``sc`` as a training environment steps it (at its step length)."""
    env = ShipVecEnv([sc], n_envs=1, config=cfg)
    env.seed(0)
    env.reset()
    return env.sim.state


def test_range_lengths_scales_the_observation_by_the_own_ship() -> None:
    from shiplab.agents.sb3 import observe_as_trained

    sc = make_suite("head_on", ships=["kvlcc2"])[0]
    state = shiplab.make_state(sc)
    length = float(state.params.table[C.LENGTH, 0])
    u_max = float(state.params.table[C.U_MAX, 0])
    cfg = EnvConfig(range_lengths=60.0)
    obs = observe_as_trained(state, 0, cfg)
    dist = math.hypot(state.x[1] - state.x[0], state.y[1] - state.y[0])
    assert dist < 60.0 * length  # the target is seen
    assert obs[10] == 1.0 and obs[13] == pytest.approx(dist / (60.0 * length), rel=1e-6)
    # the default keeps the fixed 6000 m range: the target (further) is not seen
    assert dist > EnvConfig().ais_range_m and observe_as_trained(state, 0, EnvConfig())[10] == 0.0
    # the environment computes the same observation
    env = ShipVecEnv([sc], n_envs=1, config=cfg.with_(randomize=type(cfg.randomize)()))
    env.seed(0)
    first = env.reset()[0]
    np.testing.assert_allclose(first, obs, atol=1e-6)
    assert cfg.for_ship(length, u_max).tcpa_scale_s == pytest.approx(60.0 * length / u_max)


def test_cli_trains_on_a_suite_with_a_warm_start(tmp_path, capsys) -> None:
    out = tmp_path / "run"
    args = ["train", "--suite", "four_ship", "--ships", "oil_tanker", "--suite-n", "1"]
    args += ["--steps", "64", "--n-envs", "1", "--quiet", "--out", str(out), "--dt", "30"]
    args += ["--eval-freq", "100000", "--net-arch", "16"]
    args += ["--pretrain", "colreg", "--pretrain-steps", "64", "--pretrain-rounds", "2"]
    args += ["--range-lengths", "25"]
    assert main(args) == 0
    meta = json.loads((out / "model.shiplab.json").read_text())
    assert meta["pretrain"]["expert"] == "colreg" and len(meta["pretrain"]["rounds"]) == 2
    assert meta["config"]["range_lengths"] == 25.0
    assert meta["scenarios"] == ["four_ship_train1-v1/oil_tanker/000"]
    assert meta["eval_scenarios"] == ["four_ship_train2-v1/oil_tanker/000"]  # validation draw
    assert meta["hold_s"] == 30.0
    curve = (out / "evaluations.csv").read_text().splitlines()
    assert curve[0].startswith("timesteps,success,return,collisions,min_distance_m")
    assert curve[1].startswith("0,")  # the cloned policy, before PPO
    assert main(["train", "--suite", "four_ship", "--steps", "8", "--out", str(out)]) != 0
    assert "--ships" in capsys.readouterr().err
