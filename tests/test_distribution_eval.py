"""Evaluation on the tracking task's distribution (slung_env.distribution, slung-evaluate
--distribution): the draws are the env's, success means no termination and no slack event,
the quantiles are numpy's, the CLI's JSON has its keys, training stays off the evaluation
seeds."""

import json

import gymnasium as gym
import numpy as np
import pytest

import slung_env  # noqa: F401  (registers the envs)
from slung_env.control.registry import make_controller
from slung_env.distribution import (
    EVALUATION_SEED_START,
    TaskDistribution,
    check_training_seeds,
    draw_quantiles,
    evaluate_distribution,
    fly_draw,
)
from slung_env.envs import TRACKING_ENV_ID
from slung_env.envs.termination import TERMINATION_NAMES, termination_name
from slung_env.scenarios.tracking_config import FAMILIES
from slung_env.sim.simulator import Simulator


@pytest.fixture(scope="module")
def distribution():
    return TaskDistribution()


@pytest.mark.parametrize("seed", [EVALUATION_SEED_START, EVALUATION_SEED_START + 7, 3])
def test_draw_is_the_envs_reset(distribution, seed):
    draw = distribution.draw(seed)
    env = gym.make(TRACKING_ENV_ID).unwrapped
    _, info = env.reset(seed=seed)
    core = env.core
    assert FAMILIES[int(info["reference_family"])] == draw.family
    times = np.linspace(0.0, 20.0, 81)
    np.testing.assert_array_equal(draw.reference.sample_many(times),
                                  core.reference.sample_many(times))
    assert draw.sim_params == core.sim_params  # drawn payload mass and cable lengths
    assert draw.disturbances == core.sim.disturbances  # wind, gusts, noise, rotors
    np.testing.assert_array_equal(draw.initial_offset_m, info["domain_initial_offset_m"])
    assert draw.episode_length_s == core.episode_length_s
    # the runner's simulator starts where the env's did (same generator state after the
    # draws); the env edits its compiled model in place, the runner compiles the drawn
    # parameters: the initial poses agree to ~1e-9 m
    _, log = fly_draw(make_controller("pd", distribution.params, None), draw, duration_s=0.01)
    np.testing.assert_allclose(log.qpos[0], env.core.sim.data.qpos, rtol=0, atol=1e-8)


def test_draws_differ_by_seed(distribution):
    a, b = distribution.draw(EVALUATION_SEED_START), distribution.draw(EVALUATION_SEED_START + 1)
    assert not np.array_equal(a.reference.sample(5.0), b.reference.sample(5.0))
    with pytest.raises(ValueError, match="seed must be an integer >= 0"):
        distribution.draw(-1)


class _CutOneVehicle:
    """AT-DEA with vehicle 0's thrust scaled by ``factor`` during [t0, t1) s."""

    name = "cut"

    def __init__(self, params, t0, t1, factor=0.0):
        self.inner = make_controller("at-dea", params, None)
        self.t0, self.t1, self.factor = t0, t1, factor

    def reset(self, state=None):
        self.inner.reset(state)

    def compute(self, t, state, reference):
        out = self.inner.compute(t, state, reference)
        if self.t0 <= t < self.t1:
            u = np.array(out.thrust_w, dtype=float)
            u[0] *= self.factor
            return out._replace(thrust_w=u, nominal_thrust_w=u, thrust_rate_w=None)
        return out


@pytest.fixture(scope="module")
def nominal():
    """Nominal plant (no noise, wind or mismatch): the flights below are deterministic."""
    return TaskDistribution(domain_randomization=False)


def test_success_of_a_clean_flight(nominal):
    s, _ = fly_draw(_CutOneVehicle(nominal.params, 0.0, 0.0), nominal.draw(6), duration_s=3.0)
    assert s["success"] and s["termination_reason"] is None and s["slack_events"] == 0


def test_slack_event_is_a_failure(nominal):
    # vehicle 0 drops for 0.3 s: its cable goes slack, the flight goes on
    s, log = fly_draw(_CutOneVehicle(nominal.params, 0.5, 0.8), nominal.draw(6), duration_s=3.0)
    assert s["termination_reason"] is None and log.cycles == 600
    assert s["slack_events"] >= 1
    assert not s["success"]


def test_termination_is_a_failure(nominal):
    # vehicle 0 without thrust for 0.4 s: the env's termination test ends the flight
    s, log = fly_draw(_CutOneVehicle(nominal.params, 0.5, 0.9), nominal.draw(6), duration_s=3.0)
    assert s["termination_reason"] in TERMINATION_NAMES[1:]
    assert log.cycles < 600 and log.terminated == s["termination_reason"]
    assert not s["success"]


def test_accelerometer_noise_is_the_envs_and_reproducible(distribution):
    """The draw's generator spawns the env's accelerometer stream (a child of the seed's
    SeedSequence): the first reading's noise is the env's, and two flights of the draw by a
    controller that reads the accelerometer (at-dea-robust's thrust-gain estimate) agree."""
    seed = next(s for s in range(EVALUATION_SEED_START, EVALUATION_SEED_START + 50)
                if distribution.draw(s).disturbances.noise.accelerometer_m_s2 > 0)
    draw = distribution.draw(seed)
    env = gym.make(TRACKING_ENV_ID).unwrapped
    env.reset(seed=seed)
    core = env.core
    env_noise = core.measured.uav_specific_force_b - core.state.uav_specific_force_b
    sim = Simulator(draw.sim_params, draw.disturbances)
    sim.reset(rng=draw.generator())
    noise = sim.measured_state().uav_specific_force_b - sim.state().uav_specific_force_b
    assert np.abs(env_noise).max() > 0
    np.testing.assert_allclose(noise, env_noise, rtol=0, atol=1e-12)
    logs = [fly_draw(make_controller("at-dea-robust", distribution.params, None), draw,
                     duration_s=0.5)[1] for _ in range(2)]
    np.testing.assert_array_equal(logs[0].thrust_cmd, logs[1].thrust_cmd)


def test_termination_matches_the_env(nominal):
    """The same flight through SlungLoad-v1 (residual mode on the same controller, zero
    residual, nominal plant: no noise) ends at the same step for the same reason."""
    draw = nominal.draw(6)
    params = nominal.params

    def cut():
        return _CutOneVehicle(params, 0.5, 0.9)

    s, log = fly_draw(cut(), draw, duration_s=3.0)
    env = gym.make(TRACKING_ENV_ID, action_mode="residual", base_controller=cut(),
                   domain_randomization=False, episode_length_s=3.0).unwrapped
    env.reset(seed=6)
    terminated = truncated = False
    while not (terminated or truncated):
        _, _, terminated, truncated, info = env.step(np.zeros(6))
    assert terminated and termination_name(info["termination_code"]) == s["termination_reason"]
    assert env.core.steps == log.cycles


def test_quantiles_against_numpy():
    values = [0.1, 0.4, 0.2, 0.9, 0.3]
    q = draw_quantiles(values)
    assert q["median"] == pytest.approx(0.3)
    assert q["p90"] == pytest.approx(0.7)  # sorted: 0.4 + 0.6 * (0.9 - 0.4)
    assert q["mean"] == pytest.approx(0.38) and q["max"] == 0.9
    x = np.random.default_rng(0).lognormal(size=37)
    q = draw_quantiles(x)
    assert q["median"] == np.median(x) and q["p90"] == np.percentile(x, 90)
    with pytest.raises(ValueError):
        draw_quantiles([])


def test_report_aggregates_its_draws(distribution):
    r = evaluate_distribution("pd", 3, EVALUATION_SEED_START, distribution=distribution,
                              duration_s=0.5)
    assert r["seeds"] == [EVALUATION_SEED_START, EVALUATION_SEED_START + 2]
    assert [d["seed"] for d in r["per_draw"]] == list(range(EVALUATION_SEED_START,
                                                            EVALUATION_SEED_START + 3))
    assert r["successes"] == sum(d["success"] for d in r["per_draw"])
    assert r["success_rate"] == r["successes"] / 3
    for a in "xyz":
        assert r["rmse_m"][a] == draw_quantiles([d["rmse_m"][a] for d in r["per_draw"]])
    with pytest.raises(ValueError, match="draws must be"):
        evaluate_distribution("pd", 0)


def test_cli_json_keys(tmp_path):
    from agents.cli import evaluate_main
    out = tmp_path / "d.json"
    evaluate_main(["--controller", "pd", "--distribution", "2", "--duration", "0.5",
                   "--json", str(out)])
    r = json.loads(out.read_text())
    assert {"controller", "draws", "seeds", "success_rate", "successes", "rmse_m",
            "termination_reasons", "slack_events", "draws_with_slack",
            "per_draw"} <= set(r)
    assert r["controller"] == "pd" and r["draws"] == 2
    assert r["seeds"] == [EVALUATION_SEED_START, EVALUATION_SEED_START + 1]
    assert set(r["rmse_m"]["x"]) == {"mean", "median", "p90", "max"}
    assert {"seed", "success", "termination_reason", "slack_events", "rmse_m",
            "domain"} <= set(r["per_draw"][0])


def test_cli_rejects_bad_arguments(capsys):
    from agents.cli import evaluate_main
    for argv in (["--controller", "pd", "--distribution", "0"],
                 ["--controller", "pd", "--distribution", "2", "--scenario", "hover"],
                 ["--controller", "pd", "--scenario", "hover", "--duration", "1"]):
        with pytest.raises(SystemExit):
            evaluate_main(argv)
    assert "--distribution" in capsys.readouterr().err


def test_comparison_distribution_table(tmp_path):
    from agents.comparison import run_comparison
    run_comparison(["pd"], ["hover"], [0], tmp_path, plots=False, verbose=False,
                   distribution=2, distribution_duration_s=0.5)
    doc = json.loads((tmp_path / "comparison.json").read_text())
    (row,) = doc["distribution"]
    assert row["policy"] == "pd" and row["draws"] == 2
    assert row["success_rate"] == row["successes"] / 2
    assert "Tracking-task distribution (2 draws" in (tmp_path / "comparison.md").read_text()


# ------------------------------------------------------------------ seed ranges
def test_training_seeds_stay_out_of_the_evaluation_range():
    check_training_seeds(0, 8)
    check_training_seeds(EVALUATION_SEED_START - 4, 4)
    with pytest.raises(ValueError, match="reserved for evaluation"):
        check_training_seeds(EVALUATION_SEED_START - 4, 5, "train.seed")
    with pytest.raises(ValueError, match="train.seed"):
        check_training_seeds(EVALUATION_SEED_START, 1, "train.seed")


def test_training_env_factories_refuse_evaluation_seeds():
    pytest.importorskip("stable_baselines3")
    import dataclasses

    from agents.common import make_env, make_vec_env
    from agents.config import TrainingConfig
    cfg = TrainingConfig(algo="ppo")
    with pytest.raises(ValueError, match="reserved for evaluation"):
        make_env(cfg, EVALUATION_SEED_START)
    cfg = dataclasses.replace(cfg, train=dataclasses.replace(
        cfg.train, seed=EVALUATION_SEED_START - 1, n_envs=2))
    with pytest.raises(ValueError, match="train.seed"):
        make_vec_env(cfg)


def test_shipped_training_configs_use_training_seeds():
    """Every shipped training config's env seeds (the vector env's, the imitation
    collectors' and the validation episodes') lie below the evaluation range."""
    pytest.importorskip("torch")
    from agents.config import load_config
    from agents.imitation import validation_rmse
    from slung_env import resources
    validation = validation_rmse.__defaults__[0]
    assert max(validation) < EVALUATION_SEED_START
    configs = sorted(resources.config_dir("training").glob("*.yaml"))
    assert configs
    for path in configs:
        if path.name.startswith("rllib_"):  # RLlib seeds its env runners from train.seed
            from agents.rllib.config import load_rllib_config
            check_training_seeds(load_rllib_config(path).train.seed, 1, str(path))
            continue
        cfg = load_config(path)
        check_training_seeds(cfg.train.seed, cfg.train.n_envs, str(path))
        if cfg.bc is not None:  # agents.imitation's collectors: seed + 100 + k
            check_training_seeds(cfg.train.seed + 100, cfg.bc.collect_envs, str(path))
