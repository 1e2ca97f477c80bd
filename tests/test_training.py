"""teleop-gym train / evaluate: checkpoints that survive a kill, --resume, evaluation
with confidence intervals, and the package boundary (no torch on import, no top-level
``agents`` package)."""

import json
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
import tomllib

from teleop_gym.core.config import ConfigError
from teleop_gym.learning.evaluation import mean_ci, t_quantile_975
from teleop_gym.learning.training import load_training_config

ROOT = Path(__file__).resolve().parents[1]

TINY = """
algorithm: PPO
env: {id: TeleopGym/ContourFollowing-v2, config: {episode_length: 1.0}}
timesteps: 4096
seeds: [3]
hyperparameters: {n_steps: 256, batch_size: 64, n_epochs: 2}
normalize_reward: true
eval: {every: 1024, episodes: 1, seed: 7}
checkpoint_every: 256
"""


def cli(*args, **kwargs):
    return [sys.executable, "-m", "teleop_gym.app.cli", *args]


@pytest.mark.slow
def test_training_survives_a_kill_resumes_and_evaluates(tmp_path):
    config = tmp_path / "tiny.yaml"
    config.write_text(TINY)
    out = tmp_path / "run"
    run = out / "seed_3"
    process = subprocess.Popen(cli("train", str(config), "--out", str(out)), cwd=tmp_path)
    deadline = time.time() + 600
    steps = 0
    while time.time() < deadline and process.poll() is None:
        marker = run / "checkpoint.json"
        if marker.exists():
            steps = json.loads(marker.read_text())["timesteps"]
            if steps >= 512:
                break
        time.sleep(0.05)
    process.send_signal(signal.SIGKILL)
    process.wait()
    assert 512 <= steps < 4096, steps  # killed in the middle
    assert not (run / "model.zip").exists()
    resumed = subprocess.run(
        cli("train", str(config), "--out", str(out), "--resume"),
        cwd=tmp_path,
        capture_output=True,
        text=True,
        timeout=900,
    )
    assert resumed.returncode == 0, resumed.stderr
    assert "resuming at" in resumed.stdout
    card = json.loads((run / "card.json").read_text())
    assert card["timesteps"] == 4096 and card["seed"] == 3
    assert card["env_id"] == "TeleopGym/ContourFollowing-v2"
    assert (run / "reward_normalizer.pkl").is_file()  # checkpointed with the model
    rows = [json.loads(line) for line in (run / "evaluations.jsonl").read_text().splitlines()]
    assert rows and all("return_ci95" in r for r in rows)
    evaluated = subprocess.run(
        cli("evaluate", str(run / "model.zip"), "--episodes", "3", "--json"),
        cwd=tmp_path,
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert evaluated.returncode == 0, evaluated.stderr
    summary = json.loads(evaluated.stdout)
    assert summary["episodes"] == 3 and np.isfinite(summary["return_ci95"])


@pytest.mark.slow
def test_sac_trains_and_saves_a_card(tmp_path):
    from teleop_gym.learning.training import train

    config = tmp_path / "sac.yaml"
    config.write_text(
        TINY.replace("algorithm: PPO", "algorithm: SAC")
        .replace("timesteps: 4096", "timesteps: 300")
        .replace(
            "hyperparameters: {n_steps: 256, batch_size: 64, n_epochs: 2}",
            "hyperparameters: {learning_starts: 100, batch_size: 32}",
        )
    )
    (path,) = train(load_training_config(config), tmp_path / "run", log=lambda *_: None)
    card = json.loads((path.parent / "card.json").read_text())
    assert card["algorithm"] == "SAC" and card["timesteps"] == 300
    from teleop_gym.learning.training import load_model

    assert type(load_model(path)).__name__ == "SAC"


@pytest.mark.parametrize("wrapper", ["goal_belief", "goal_direct"])
def test_a_learner_on_the_goal_filter_trains_and_evaluates_through_the_filter(tmp_path, wrapper):
    """wrapper: goal_belief / goal_direct: the card records it and a loaded model acts
    on the plain env through its own filter, its levers the filter's plus the model's
    residual (goal_belief) or the model's own (goal_direct)."""
    import gymnasium as gym

    from teleop_gym.learning.evaluation import evaluate_policy, make_policy
    from teleop_gym.learning.goal_belief import GoalBelief, GoalResidualPolicy, residual_action
    from teleop_gym.learning.training import train

    config = tmp_path / "goal.yaml"
    config.write_text(
        TINY.replace(
            "env: {id: TeleopGym/ContourFollowing-v2, config: {episode_length: 1.0}}",
            "env: {id: TeleopGym/AssistedGoal-v0, config: {episode_length: 1.0}}\n"
            f"wrapper: {wrapper}",
        ).replace("timesteps: 4096", "timesteps: 512")
    )
    (path,) = train(load_training_config(config), tmp_path / "run", log=lambda *_: None)
    assert json.loads((path.parent / "card.json").read_text())["wrapper"] == wrapper
    env = gym.make("TeleopGym/AssistedGoal-v0", config={"episode_length": 1.0}).unwrapped
    policy = make_policy(str(path), env)
    assert isinstance(policy, GoalResidualPolicy)
    observation, _ = env.reset(seed=4)
    check = GoalBelief(env)  # a second filter fed the same observations
    for k in range(5):
        action, _ = policy.predict(observation)
        seen, levers = check.observe(observation, start=k == 0)
        out, _ = policy.model.predict(np.clip(seen, -1, 1), deterministic=True)
        if wrapper == "goal_belief":
            assert np.array_equal(action, residual_action(out, levers))
        else:
            assert np.array_equal(action, np.clip(out, -1, 1).astype(np.float32))
        assert not np.array_equal(action, levers)  # the model is there
        observation, *_ = env.step(action)
    summary = evaluate_policy(str(path), "TeleopGym/AssistedGoal-v0", {"episode_length": 1.0}, 2)
    assert np.isfinite(summary["summary"]["return"])
    path_bad = tmp_path / "bad.yaml"
    path_bad.write_text(TINY + "wrapper: goal\n")
    with pytest.raises(ConfigError, match="wrapper"):
        load_training_config(path_bad)


@pytest.mark.parametrize("wrapper", ["goal_blend_residual", "goal_station_residual"])
def test_a_residual_on_the_blend_is_the_blend_where_the_residual_is_zero(wrapper):
    """wrappers goal_blend_residual and goal_station_residual (the station memory seen
    too): with a model that puts out zeros the policy acts as goal_blend_assist does,
    step by step; the training wrapper adds its action to the same levers (a plain env
    fed blend + residual stays bit-identical) and shows the memory's 11 entries after
    the belief's; an unknown base is refused by name."""
    import gymnasium as gym

    from teleop_gym.core.config import ConfigError
    from teleop_gym.learning.evaluation import make_policy
    from teleop_gym.learning.goal_belief import GoalBeliefWrapper, residual_action, wrap_policy

    class Zero:
        def predict(self, observation, deterministic=True):
            return np.zeros(4, np.float32), None

    def goal_env():
        return gym.make("TeleopGym/AssistedGoal-v1", config={"episode_length": 3.0}).unwrapped

    env, other = goal_env(), goal_env()
    policy, blend = (
        wrap_policy(Zero(), env, wrapper),
        make_policy("goal_blend_assist", other),
    )
    observation, _ = env.reset(seed=8)
    mirror, _ = other.reset(seed=8)
    for k in range(150):
        action, _ = policy.predict(observation, episode_start=np.array([k == 0]))
        expected, _ = blend.predict(mirror, episode_start=np.array([k == 0]))
        assert np.array_equal(action, expected), k
        observation, *_ = env.step(action)
        mirror, *_ = other.step(expected)
    memory = wrapper == "goal_station_residual"
    wrapped, plain = GoalBeliefWrapper(goal_env(), base="blend", memory=memory), goal_env()
    seen, _ = wrapped.reset(seed=8)
    assert wrapped.observation_space.shape == seen.shape == ((55,) if memory else (42,))
    observation, _ = plain.reset(seed=8)
    blend = make_policy("goal_blend_assist", plain)
    residual = np.array([0.0, 0.3, -0.2, 0.1], np.float32)
    for k in range(50):
        levers, _ = blend.predict(observation, episode_start=np.array([k == 0]))
        assert np.array_equal(wrapped.levers, levers), k
        seen, *_ = wrapped.step(residual)
        observation, *_ = plain.step(residual_action(residual, levers))
        assert np.array_equal(seen[:23], np.clip(observation, -1, 1)), k
    with pytest.raises(ConfigError, match="base = 'mean'; allowed"):
        GoalBeliefWrapper(goal_env(), base="mean")


def test_a_learner_over_goals_chooses_a_station_and_the_goal_law_drives(tmp_path):
    """wrapper goal_station_choice: the learner sees the belief and the station memory
    (55) and chooses one of the 6 stations (GoalBelief.order: the nearest third); the goal law
    drives there (a plain env fed station_levers stays bit-identical). PPO trains on it,
    and a loaded model acts on the plain env through its own filter and memory. A
    choice out of range is refused by name."""
    import gymnasium as gym

    from teleop_gym.learning.evaluation import make_policy
    from teleop_gym.learning.goal_belief import (
        GoalBelief,
        GoalStationPolicy,
        GoalStationWrapper,
        station_levers,
    )
    from teleop_gym.learning.training import train

    def goal_env():
        return gym.make("TeleopGym/AssistedGoal-v1", config={"episode_length": 2.0}).unwrapped

    wrapped, plain = GoalStationWrapper(goal_env()), goal_env()
    assert wrapped.action_space == gym.spaces.Discrete(6)
    seen, _ = wrapped.reset(seed=5)
    observation, _ = plain.reset(seed=5)
    check = GoalBelief(plain, memory=True)
    assert seen.shape == wrapped.observation_space.shape == (55,)
    for k in range(60):
        check.observe(observation, start=k == 0)
        choice = (k // 20) % 6  # two stations back, one back, the nearest
        levers = station_levers(check, observation, choice)
        gaps = check.filter.gaps(observation)
        gaps = gaps[check.order(gaps)]
        assert np.sign(levers[1]) == np.sign(gaps[choice]) or abs(gaps[choice]) < 1e-3
        seen, *_ = wrapped.step(np.int64(choice))
        observation, *_ = plain.step(levers)
        assert np.array_equal(seen[:23], np.clip(observation, -1, 1)), k
    with pytest.raises(ValueError, match="station choice 6: expected an integer in"):
        wrapped.step(6)
    config = tmp_path / "goal.yaml"
    config.write_text(
        TINY.replace(
            "env: {id: TeleopGym/ContourFollowing-v2, config: {episode_length: 1.0}}",
            "env: {id: TeleopGym/AssistedGoal-v1, config: {episode_length: 1.0}}\n"
            "wrapper: goal_station_choice",
        ).replace("timesteps: 4096", "timesteps: 512")
    )
    (path,) = train(load_training_config(config), tmp_path / "run", log=lambda *_: None)
    env = goal_env()
    policy = make_policy(str(path), env)
    assert isinstance(policy, GoalStationPolicy)
    observation, _ = env.reset(seed=4)
    check = GoalBelief(env, memory=True)
    for k in range(5):
        action, _ = policy.predict(observation)
        seen, _ = check.observe(observation, start=k == 0)
        choice, _ = policy.model.predict(np.clip(seen, -1, 1), deterministic=True)
        assert np.array_equal(action, station_levers(check, observation, int(choice)))
        observation, *_ = env.step(action)


def test_a_training_file_with_an_unknown_key_or_a_bad_value_is_refused(tmp_path):
    path = tmp_path / "bad.yaml"
    path.write_text(TINY + "learning_rte: 3\n")
    with pytest.raises(ConfigError, match="learning_rte"):
        load_training_config(path)
    path.write_text(TINY.replace("algorithm: PPO", "algorithm: DQN"))
    with pytest.raises(ConfigError, match="algorithm = 'DQN'"):
        load_training_config(path)
    path.write_text(TINY.replace("seeds: [3]", "seeds: []"))
    with pytest.raises(ConfigError, match="seeds"):
        load_training_config(path)
    path.write_text(TINY.replace("ContourFollowing-v2", "ContourFollowing-v9"))
    with pytest.raises(ConfigError, match="env.id"):
        load_training_config(path)


def test_every_shipped_training_file_loads():
    files = sorted((ROOT / "configs" / "train").glob("*.yaml"))
    assert files
    for path in files:
        config = load_training_config(path)
        assert config["timesteps"] > 0


def test_confidence_intervals_follow_students_t():
    assert t_quantile_975(1) == pytest.approx(12.706)
    assert t_quantile_975(49) == pytest.approx(2.0096, abs=2e-3)  # tables: 2.0096
    assert t_quantile_975(1000) == pytest.approx(1.9623, abs=1e-3)
    mean, half = mean_ci([1.0, 2.0, 3.0])
    assert mean == 2.0 and half == pytest.approx(4.303 * 1.0 / np.sqrt(3), rel=1e-4)


def test_agents_is_not_installed_as_a_top_level_package():
    project = tomllib.loads((ROOT / "pyproject.toml").read_text())
    packages = project["tool"]["setuptools"]["packages"]
    assert all(p == "teleop_gym" or p.startswith("teleop_gym.") for p in packages)


@pytest.mark.slow
def test_seeds_train_at_once_resume_each_and_evaluate_as_a_folder(tmp_path):
    """``--seeds 0,1 --jobs 2``: two seeds in two processes, each its own folder and
    card; a --resume finds both done; ``evaluate FOLDER`` evaluates each seed and
    aggregates them (IQM with a bootstrap interval, as rliable does)."""
    config = tmp_path / "tiny.yaml"
    config.write_text(TINY.replace("timesteps: 4096", "timesteps: 512"))
    out = tmp_path / "run"
    args = ("train", str(config), "--out", str(out), "--seeds", "0,1", "--jobs", "2")
    done = subprocess.run(cli(*args), cwd=tmp_path, capture_output=True, text=True, timeout=900)
    assert done.returncode == 0, done.stderr
    for seed in (0, 1):
        card = json.loads((out / f"seed_{seed}" / "card.json").read_text())
        assert card["seed"] == seed and card["timesteps"] >= 512
    first = (out / "seed_0" / "model.zip").read_bytes()
    again = subprocess.run(
        cli(*args, "--resume"), cwd=tmp_path, capture_output=True, text=True, timeout=900
    )
    assert again.returncode == 0, again.stderr
    assert (out / "seed_0" / "model.zip").read_bytes() == first  # done: not trained again
    evaluated = subprocess.run(
        cli("evaluate", str(out), "--episodes", "2", "--json"),
        cwd=tmp_path,
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert evaluated.returncode == 0, evaluated.stderr
    result = json.loads(evaluated.stdout)
    assert sorted(result["seeds"]) == ["seed_0", "seed_1"] and result["metric"] == "return"
    means = [r["return"] for r in result["seeds"].values()]
    aggregate = result["aggregate"]
    assert aggregate["seeds"] == 2 and aggregate["iqm"] == pytest.approx(np.mean(means))
    assert aggregate["iqm_ci95"][0] <= aggregate["iqm"] <= aggregate["iqm_ci95"][1]


def test_the_interquartile_mean_trims_a_quarter_each_side():
    from teleop_gym.learning.evaluation import interquartile_mean, seed_aggregate

    assert interquartile_mean([0, 1, 2, 3, 100, -50, 4, 5]) == pytest.approx(2.5)
    assert interquartile_mean([1.0, 2.0, 9.0]) == pytest.approx(4.0)  # 3 seeds: none cut
    low, high = seed_aggregate([1.0, 2.0, 3.0, 4.0])["iqm_ci95"]
    assert 1.0 <= low < high <= 4.0


def test_the_stratified_bootstrap_resamples_seeds_within_each_task():
    """rliable's stratified bootstrap: seeds that agree within every task leave no
    interval however far apart the tasks are (a pooled bootstrap would mix the tasks
    and give a wide one); seeds that disagree give one that holds the IQM."""
    from teleop_gym.learning.evaluation import interquartile_mean, stratified_aggregate

    agree = np.array([[10.0, 50.0, 90.0, 20.0, 70.0]] * 3)  # 3 seeds x 5 tasks
    out = stratified_aggregate(agree)
    assert out["iqm"] == pytest.approx(interquartile_mean(agree.ravel()))
    assert out["iqm_ci95"][0] == pytest.approx(out["iqm_ci95"][1])
    assert out["task_means"] == pytest.approx([10, 50, 90, 20, 70])
    spread = agree + np.array([[-5.0], [0.0], [5.0]])
    low, high = stratified_aggregate(spread)["iqm_ci95"]
    assert low < interquartile_mean(spread.ravel()) < high and high - low > 1.0
    with pytest.raises(ValueError, match="seeds, tasks"):
        stratified_aggregate([1.0, 2.0])


@pytest.mark.slow
def test_seeds_train_as_ray_tasks(tmp_path):
    """``--backend ray``: each seed a Ray task on a local instance, into its folder."""
    pytest.importorskip("ray")
    config = tmp_path / "tiny.yaml"
    config.write_text(TINY.replace("timesteps: 4096", "timesteps: 256"))
    out = tmp_path / "run"
    args = ("train", str(config), "--out", str(out), "--seeds", "4", "--backend", "ray")
    done = subprocess.run(cli(*args), cwd=tmp_path, capture_output=True, text=True, timeout=900)
    assert done.returncode == 0, done.stderr
    card = json.loads((out / "seed_4" / "card.json").read_text())
    assert card["seed"] == 4 and card["timesteps"] >= 256
    assert "seed 4:" in done.stdout


def run_goal_imitation_script(monkeypatch, capsys, *args) -> tuple[int, str]:
    """agents/train_goal_imitation.py's main() in this process (its refusals come
    before any work, so a subprocess would time only the imports): (exit code, stderr)."""
    import importlib.util

    script = ROOT / "agents" / "train_goal_imitation.py"
    monkeypatch.syspath_prepend(str(script.parent))  # as `python agents/...py` has it
    spec = importlib.util.spec_from_file_location("train_goal_imitation", script)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    monkeypatch.setattr(sys, "argv", [str(script), *args])
    with pytest.raises(SystemExit) as stopped:
        module.main()
    return stopped.value.code, capsys.readouterr().err


@pytest.mark.parametrize("teacher", ["magic", "station:soon", "station:-1", "station:0.4:slow"])
def test_the_goal_imitation_trainer_refuses_a_bad_teacher_by_name(
    tmp_path, monkeypatch, capsys, teacher
):
    """agents/train_goal_imitation.py --teacher: oracle or station:WAIT (WAIT >= 0)."""
    monkeypatch.chdir(tmp_path)
    code, err = run_goal_imitation_script(
        monkeypatch, capsys, "--teacher", teacher, "--out", str(tmp_path / "o")
    )
    assert code == 2
    assert f"--teacher {teacher!r}: expected oracle or station:WAIT" in err
    assert not (tmp_path / "o").exists()


def test_the_goal_imitation_trainer_refuses_a_station_choice_without_a_station_teacher(
    tmp_path, monkeypatch, capsys
):
    """--action station learns the station the teacher drives to: the station oracle's,
    from the memory's inputs; anything else is refused before a run starts."""
    monkeypatch.chdir(tmp_path)
    for extra in (["--inputs", "station"], ["--teacher", "station:0.4"]):
        code, err = run_goal_imitation_script(
            monkeypatch, capsys, "--action", "station", *extra, "--out", str(tmp_path / "o")
        )
        assert code == 2, extra
        assert "--action station needs --teacher station:WAIT" in err
        assert not (tmp_path / "o").exists()


# one tiny DAgger round of a station choice (the trainer's arguments)
TINY_STATION_RUN = ["--action", "station", "--inputs", "station", "--teacher", "station:0.4"]
TINY_STATION_RUN += ["--rounds", "1", "--episodes", "5", "--epochs", "1", "--jobs", "1"]


def test_the_goal_imitation_trainer_learns_a_station_choice_that_loads_as_a_policy(tmp_path):
    """One tiny DAgger round of a station choice (2 s episodes): the model card names
    the wrapper and the run; the model acts on the plain env as a GoalStationPolicy."""
    import gymnasium as gym

    from teleop_gym.learning.evaluation import make_policy
    from teleop_gym.learning.goal_belief import GoalStationPolicy

    script = ROOT / "agents" / "train_goal_imitation.py"
    out = tmp_path / "run"
    args = [*TINY_STATION_RUN, "--config", '{"episode_length": 2.0}', "--out", str(out)]
    done = subprocess.run(
        [sys.executable, str(script), *args],
        capture_output=True,
        text=True,
        cwd=tmp_path,
        timeout=600,
    )
    assert done.returncode == 0, done.stderr
    card = json.loads((out / "card.json").read_text())
    assert card["wrapper"] == "goal_station_choice" and card["timesteps"] == 5 * 100
    assert card["hyperparameters"]["net"] == [55, 256, 256, 6]
    (row,) = [json.loads(line) for line in (out / "evaluations.jsonl").read_text().splitlines()]
    assert np.isfinite(row["return"])
    env = gym.make("TeleopGym/AssistedGoal-v1", config={"episode_length": 2.0}).unwrapped
    policy = make_policy(str(out / "model.zip"), env)
    assert isinstance(policy, GoalStationPolicy)
    observation, _ = env.reset(seed=1)
    action, _ = policy.predict(observation)
    assert action.shape == (4,) and np.all(np.abs(action) <= 1.0)


def test_the_goal_imitation_trainer_mixture_roll_in_lets_the_teacher_act(monkeypatch):
    """--mixture: in a round of DAgger's mixture roll-in the teacher acts at each step
    with the round's probability; at 1 the episode is the teacher's own (its return
    that of station_oracle evaluated alone), at 0 the student's."""
    from teleop_gym.learning.evaluation import evaluate_policy

    monkeypatch.syspath_prepend(str(ROOT / "agents"))
    import train_goal_imitation as trainer

    config = {"episode_length": 2.0}
    import torch

    net = trainer._network(None, "station", "station")
    with torch.no_grad():  # a student that always drives to the station farthest ahead
        net[-1].weight.zero_()
        net[-1].bias.copy_(torch.tensor([0.0, 0, 0, 0, 0, 1]))
    student = net.state_dict()
    job = ("TeleopGym/AssistedGoal-v1", config, "station", "none", (0.4, False), "station")
    returns = {m: trainer._episodes((student, [7], *job, m))[2][0] for m in (0.0, 0.5, 1.0)}
    alone = evaluate_policy("station_oracle:0.4", "TeleopGym/AssistedGoal-v1", config, 1, 7)
    assert returns[1.0] == pytest.approx(alone["episodes"][0]["return"], abs=1e-9)
    assert len({round(r, 6) for r in returns.values()}) == 3, returns


@pytest.mark.slow
def test_the_ppo_fine_tune_trains_the_value_net_alone_first_then_the_policy(tmp_path):
    """agents/finetune_goal_ppo.py from a tiny DAgger station student (2 s episodes):
    during --warmup only the value network learns (the policy's weights as loaded),
    then the policy too; the result loads as a GoalStationPolicy with its start's card."""
    import gymnasium as gym
    import torch
    from stable_baselines3 import PPO

    from teleop_gym.learning.evaluation import make_policy
    from teleop_gym.learning.goal_belief import GoalStationPolicy

    config = '{"episode_length": 2.0}'
    start = tmp_path / "dagger"
    script = ROOT / "agents" / "train_goal_imitation.py"
    run = dict(capture_output=True, text=True, cwd=tmp_path, timeout=600)
    args = [*TINY_STATION_RUN, "--config", config, "--out", str(start)]
    done = subprocess.run([sys.executable, str(script), *args], **run)
    assert done.returncode == 0, done.stderr
    out = tmp_path / "ppo"
    tune = ["--init", str(start), "--steps", "640", "--warmup", "320", "--n-steps", "64"]
    tune += ["--batch-size", "64", "--epochs", "2", "--eval-every", "320"]
    tune += ["--eval-episodes", "1", "--learning-rate", "0.01", "--config", config]
    script = ROOT / "agents" / "finetune_goal_ppo.py"
    done = subprocess.run([sys.executable, str(script), *tune, "--out", str(out)], **run)
    assert done.returncode == 0, done.stderr

    def weights(path):
        policy = PPO.load(path, device="cpu").policy
        actor = [*policy.mlp_extractor.policy_net.parameters(), *policy.action_net.parameters()]
        critic = [*policy.mlp_extractor.value_net.parameters(), *policy.value_net.parameters()]
        return torch.cat([p.flatten() for p in actor]), torch.cat([p.flatten() for p in critic])

    actor0, critic0 = weights(start / "model.zip")
    actor1, critic1 = weights(out / "checkpoints" / "320" / "model.zip")
    actor2, _ = weights(out / "model.zip")
    assert torch.equal(actor0, actor1) and not torch.equal(critic0, critic1)
    assert not torch.equal(actor1, actor2)
    rows = [json.loads(line) for line in (out / "evaluations.jsonl").read_text().splitlines()]
    assert [r["timesteps"] for r in rows] == [0, 320, 640] and all(
        np.isfinite(r["return"]) for r in rows
    )
    card = json.loads((out / "card.json").read_text())
    assert card["algorithm"] == "PPO" and card["init"]["algorithm"] == "DAgger"
    assert card["wrapper"] == "goal_station_choice" and card["timesteps"] == 640
    env = gym.make("TeleopGym/AssistedGoal-v1", config={"episode_length": 2.0}).unwrapped
    assert isinstance(make_policy(str(out / "model.zip"), env), GoalStationPolicy)


def _station_student(monkeypatch, folder, seed):
    """A random station student written as the DAgger trainer writes one."""
    import gymnasium as gym
    import torch

    monkeypatch.syspath_prepend(str(ROOT / "agents"))
    import train_goal_imitation as trainer

    torch.manual_seed(seed)
    net = trainer._network(None, "station", "station")
    env = gym.make("TeleopGym/AssistedGoal-v1").unwrapped
    model = trainer.student_model(net.state_dict(), env, "station", "none", "station")
    folder.mkdir(parents=True)
    model.save(folder / "model.zip")
    card = {"algorithm": "DAgger", "env_id": "TeleopGym/AssistedGoal-v1", "env_config": {}}
    card |= {"wrapper": "goal_station_choice", "seed": seed, "timesteps": 10, "wall_time_s": 1.0}
    (folder / "card.json").write_text(json.dumps(card))
    return net


@pytest.mark.slow
def test_an_ensemble_of_station_students_is_one_model_with_their_mean_logits(tmp_path, monkeypatch):
    """teleop-gym ensemble (agents/ensemble_students.py): the members side by side, the logits the
    mean of theirs; it loads as a GoalStationPolicy whose choice is their mean's
    argmax; a single member or a member that is not a station student is refused."""
    import gymnasium as gym
    import torch

    from teleop_gym.learning.evaluation import make_policy
    from teleop_gym.learning.goal_belief import GoalStationPolicy
    from teleop_gym.learning.models import load_card, load_model

    nets = [_station_student(monkeypatch, tmp_path / f"s{i}", i) for i in range(3)]
    script = ROOT / "agents" / "ensemble_students.py"
    run = dict(capture_output=True, text=True, cwd=tmp_path, timeout=300)
    members = [str(tmp_path / f"s{i}") for i in range(3)]
    out = tmp_path / "ensemble"
    done = subprocess.run([sys.executable, str(script), *members, "--out", str(out)], **run)
    assert done.returncode == 0, done.stderr
    policy = load_model(out / "model.zip").policy
    x = torch.as_tensor(np.random.default_rng(5).uniform(-1, 1, (200, 55)), dtype=torch.float32)
    with torch.no_grad():
        ours = policy.action_net(policy.mlp_extractor.forward_actor(x))
        mean = sum(net(x) for net in nets) / 3
    torch.testing.assert_close(ours, mean, atol=1e-5, rtol=0)
    assert not torch.allclose(mean, nets[0](x), atol=1e-3)  # the members differ
    card = load_card(out / "model.zip")
    assert card["seed"] == [0, 1, 2] and card["timesteps"] == 30
    assert card["hyperparameters"]["net"] == [55, 768, 768, 6]
    env = gym.make("TeleopGym/AssistedGoal-v1").unwrapped
    student = make_policy(str(out / "model.zip"), env)
    assert isinstance(student, GoalStationPolicy)
    observation, _ = env.reset(seed=2)
    for _ in range(30):
        action, _ = student.predict(observation)
        with torch.no_grad():
            seen = torch.as_tensor(student.seen[None])
            expected = int((sum(net(seen) for net in nets)).argmax())
        assert student.choice == expected
        observation, *_ = env.step(action)
    done = subprocess.run([sys.executable, str(script), members[0], "--out", "x"], **run)
    assert done.returncode == 2 and "an ensemble needs 2 or more" in done.stderr
    card = json.loads((tmp_path / "s2" / "card.json").read_text())
    (tmp_path / "s2" / "card.json").write_text(json.dumps({**card, "wrapper": "goal_direct"}))
    done = subprocess.run([sys.executable, str(script), *members, "--out", "x"], **run)
    assert done.returncode == 2 and "its wrapper is 'goal_direct'" in done.stderr
    assert not (tmp_path / "x").exists()


def test_the_ppo_fine_tune_refuses_a_start_that_is_not_a_station_student(tmp_path):
    """--init: a run folder with model.zip and card.json, its wrapper a station choice."""
    script = ROOT / "agents" / "finetune_goal_ppo.py"
    run = dict(capture_output=True, text=True, cwd=tmp_path, timeout=300)
    empty = tmp_path / "empty"
    empty.mkdir()
    done = subprocess.run([sys.executable, str(script), "--init", str(empty), "--out", "o"], **run)
    assert done.returncode == 2 and "expected a run folder with model.zip and card.json" in (
        done.stderr
    )
    (empty / "model.zip").write_bytes(b"")
    (empty / "card.json").write_text(json.dumps({"wrapper": "goal_direct"}))
    done = subprocess.run([sys.executable, str(script), "--init", str(empty), "--out", "o"], **run)
    assert done.returncode == 2 and "its wrapper is 'goal_direct'" in done.stderr
    assert not (tmp_path / "o").exists()


def test_train_into_a_finished_run_is_refused_without_force(tmp_path):
    """A finished seed (model.zip and card.json) is never overwritten by accident:
    the same command again is refused with what to do; --resume skips it, --force
    trains it again (and --force with --resume is refused)."""
    from teleop_gym.learning.training import train

    path = tmp_path / "tiny.yaml"
    path.write_text(TINY)
    config = load_training_config(path)
    run = tmp_path / "run" / "seed_3"
    run.mkdir(parents=True)
    (run / "model.zip").write_bytes(b"a finished model")
    (run / "card.json").write_text("{}")
    with pytest.raises(ConfigError, match=r"seed\(s\) \[3\] finished before.*--force"):
        train(config, tmp_path / "run", log=lambda *_: None)
    assert (run / "model.zip").read_bytes() == b"a finished model"
    with pytest.raises(ConfigError, match="choose one"):
        train(config, tmp_path / "run", resume=True, force=True, log=lambda *_: None)
    out = subprocess.run(
        cli("train", str(path), "--out", str(tmp_path / "run")), capture_output=True, text=True
    )
    assert out.returncode != 0 and "--force" in out.stderr


def test_one_seed_folder_prints_no_nan(tmp_path, monkeypatch, capsys):
    """`evaluate FOLDER` with one seed: its mean, without an interval over seeds."""
    import argparse

    import teleop_gym.app.cli as app

    run = tmp_path / "run" / "seed_0"
    run.mkdir(parents=True)
    (run / "model.zip").write_bytes(b"")

    def fake(args):
        print(json.dumps({"return": 5.0, "return_ci95": 1.0}))

    monkeypatch.setattr(app, "_evaluate", fake)
    args = argparse.Namespace(model=str(tmp_path / "run"), json=False, episodes=3)
    app._evaluate_seeds(args)
    text = capsys.readouterr().out
    assert "nan" not in text and "over 1 seed: return 5.0" in text
