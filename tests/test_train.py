"""Training end to end with a tiny budget: config -> model file -> held-out evaluation
table, resume from a checkpoint, and the CLI's refusals."""

import json
from pathlib import Path

import numpy as np
import pytest

from agents.evaluation.suite import Case, evaluate, write_table
from agents.policies.loading import load_policy
from agents.training.config import TrainConfig, load_train_config
from agents.training.run import prepare_run_dir, train
from softarm_env.config import ConfigError, load_config

ROOT = Path(__file__).resolve().parents[1]
TINY_ENV = {"perception": {"enabled": False}, "task": {"time_limit_s": 0.3}}


def tiny(**changes) -> TrainConfig:
    base = {
        "total_timesteps": 128,
        "n_envs": 1,
        "vec_env": "dummy",
        "env": TINY_ENV,
        "eval_freq_steps": 64,
        "eval_episodes": 2,
        "eval_per_named": 0,
        "eval_episode_s": 0.3,
        "checkpoint_freq_steps": 64,
        "progress_bar": False,
        "normalize": True,
        "ppo": {"n_steps": 64, "batch_size": 64, "n_epochs": 1},
    }
    return load_train_config(None, {**base, **changes})


@pytest.mark.slow
def test_train_evaluate_and_resume(tmp_path):
    run = tmp_path / "run"
    prepare_run_dir(run, overwrite=False, resume=False)
    final = train(tiny(), run)
    assert final.is_file() and (run / "best_model.zip").is_file()
    from agents.policies.loading import NormalizedPolicy, load_model

    assert (run / "final_model_vecnormalize.pkl").is_file() and (run / "best_model_vecnormalize.pkl").is_file()
    assert isinstance(load_model(final), NormalizedPolicy)  # the statistics travel with the model
    assert load_config(run / "env.yaml").task.time_limit_s == 0.3  # the exact env config, loadable
    rows = (run / "eval.csv").read_text().splitlines()
    assert rows[1].startswith("0,") and rows[1].endswith("baseline") and len(rows) >= 3
    n_rows = len(rows)
    from agents.training.curves import plot_run

    assert plot_run(run).is_file()
    checkpoints = sorted((run / "checkpoints").glob("*.zip"), key=lambda p: int(p.stem.split("_")[1]))
    assert checkpoints
    # resume from the checkpoint to a larger budget, at the config's new learning rate and clipping
    fine_tune = {"n_steps": 64, "batch_size": 64, "n_epochs": 1, "learning_rate": 1e-5, "clip_range": 0.05}
    resumed = train(tiny(total_timesteps=256, ppo=fine_tune), run, resume=checkpoints[-1])
    from stable_baselines3 import PPO

    model = PPO.load(resumed)
    assert model.num_timesteps >= 256
    assert model.learning_rate == 1e-5 and model.lr_schedule(0.5) == 1e-5 and model.clip_range(0.5) == 0.05
    written = (run / "train.yaml").read_text()
    with pytest.raises(ValueError, match="cannot change the network"):  # refused before anything is written
        train(tiny(total_timesteps=320, ppo={**fine_tune, "net_arch": [8]}), run, resume=resumed)
    assert (run / "train.yaml").read_text() == written
    rows = (run / "eval.csv").read_text().splitlines()
    assert sum(r.endswith("baseline") for r in rows) == 1  # the baseline is not evaluated again
    resumed_at = int(checkpoints[-1].stem.split("_")[1])
    assert int(rows[n_rows].split(",")[0]) > resumed_at  # the next check comes after the resumed step
    # the model through the held-out evaluation, next to the baseline
    env_cfg = load_config(run / "env.yaml")
    cases = [Case("empty", 5), Case("empty", 6)]
    results = {
        spec: evaluate(load_policy(spec, env_cfg)[0], env_cfg, cases, episode_s=0.3) for spec in ("baseline", str(final))
    }
    md = write_table(results, tmp_path)
    assert "baseline" in md and str(final) in md and (tmp_path / "suite.csv").is_file()
    assert all(np.isfinite(r["impulse_ns"]) for rows in results.values() for r in rows)


def test_existing_run_folder_is_refused(tmp_path):
    (tmp_path / "run").mkdir()
    (tmp_path / "run" / "final_model.zip").write_text("a user's model")
    with pytest.raises(FileExistsError, match="--overwrite"):
        prepare_run_dir(tmp_path / "run", overwrite=False, resume=False)
    assert (tmp_path / "run" / "final_model.zip").read_text() == "a user's model"


def test_bad_training_configs_fail_before_training_naming_the_key():
    with pytest.raises(ConfigError, match="n_step"):
        load_train_config(None, {"ppo": {"n_step": 5}})
    with pytest.raises(ConfigError, match="bogus"):
        load_train_config(None, {"env": {"task": {"bogus": 1}}})
    with pytest.raises(ConfigError, match="algo"):
        load_train_config(None, {"algo": "dqn"})


@pytest.mark.parametrize("path", sorted((ROOT / "configs" / "train").glob("*.yaml")), ids=lambda p: p.name)
def test_every_shipped_training_config_loads_with_its_env_config(path):
    cfg = load_train_config(path)  # a key renamed in the code and not in a recipe fails here, by name
    cfg.env_config_model()


@pytest.mark.parametrize("path", sorted((ROOT / "configs" / "sweep").glob("*.yaml")), ids=lambda p: p.name)
def test_every_shipped_sweep_config_loads_with_its_trials(path):
    from agents.training.sweep import load_sweep_config

    assert load_sweep_config(path).seeds


def test_default_training_config_is_the_from_reward_recipe():
    cfg = load_train_config(ROOT / "configs" / "train" / "default.yaml")
    assert cfg == load_train_config(ROOT / "configs" / "train" / "from_reward.yaml")
    assert cfg.env_config_model().people.scenario == "random" and not cfg.warm_start.teacher  # no teacher


def test_an_episode_video_is_written(tmp_path):
    import imageio.v2 as imageio

    from agents.evaluation.video import record

    out = tmp_path / "episode.gif"
    cfg = tmp_path / "env.yaml"
    cfg.write_text("perception: {enabled: false}\nrender: {width_px: 160, height_px: 120}\n")
    n = record("baseline", out, scenario="static_hand", seed=0, every=10, env_config=str(cfg), seconds=0.3)
    frames = imageio.mimread(out)
    assert n == len(frames) >= 3 and frames[0].shape[:2] == (120, 160)
    rgb = frames[0][..., :3].astype(int)
    skin = (abs(rgb[..., 0] - 242) < 30) & (abs(rgb[..., 1] - 191) < 30) & (abs(rgb[..., 2] - 153) < 30)
    assert skin.sum() > 5  # the person's hand and forearm are in the picture (10 pixels; 1 with the forearm out of view)


def test_model_selection_prefers_low_impulse_at_the_baselines_success_then_success_then_time():
    from agents.training.run import selection_key

    def key(success, impulse, time_s):
        return selection_key({"success": success, "impulse_ns": impulse, "time_to_target_s": time_s}, 0.8, 0.05)

    assert key(0.75, 9.0, 5.0) > key(0.70, 0.0, 1.0)  # both short of the baseline: success decides
    assert key(0.75, 9.0, 5.0) < key(0.75, 1.0, 5.0)  # both within the tolerance: lower impulse
    assert key(0.75, 1.0, 5.0) > key(1.0, 2.0, 1.0)  # at the baseline's success: impulse first
    assert key(0.9, 0.0, 3.0) > key(0.8, 0.01, 1.0)  # impulse tie: higher success
    assert key(0.8, 0.0, 2.0) > key(0.8, 0.0, 2.5)  # then the shorter time
    assert key(0.8, 0.0, 9.0) > key(0.8, 0.0, float("nan"))  # no success at all: no time to target


def test_the_zoo_hyperparameters_are_the_recipes():
    """hyperparams/<algo>.yml is what agents.training.zoo makes of the training configs, and
    an entry holds the recipe's numbers (a wrong field would show here)."""
    import yaml

    from agents.training.zoo import expected_files

    for path, text in expected_files().items():
        assert path.read_text() == text, f"{path}: run python -m agents.training.zoo --write"
    zoo = yaml.safe_load((ROOT / "hyperparams" / "ppo.yml").read_text())["SoftArmHRC-v0"]
    cfg = load_train_config(ROOT / "configs" / "train" / "residual.yaml")
    p = cfg.ppo
    assert zoo["n_envs"] == cfg.n_envs and zoo["n_timesteps"] == cfg.total_timesteps
    for key in ("n_steps", "batch_size", "n_epochs", "learning_rate", "gae_lambda", "clip_range"):
        assert zoo[key] == getattr(p, key), key
    assert "target_kl" not in zoo and p.target_kl is None  # SB3's default: no limit
    assert zoo["gamma"] == pytest.approx(np.exp(-0.01 / 2.0))  # 2 s horizon at 100 Hz decisions
    assert zoo["policy_kwargs"] == f"dict(net_arch={list(p.net_arch)}, log_std_init={p.log_std_init})"
    sac = yaml.safe_load((ROOT / "hyperparams" / "sac.yml").read_text())["SoftArmHRC-v0"]
    s = load_train_config(ROOT / "configs" / "train" / "residual_sac.yaml").sac
    assert (sac["train_freq"], sac["gradient_steps"]) == (s.train_freq, s.gradient_steps) == (5, 1)
    reach = yaml.safe_load((ROOT / "hyperparams" / "sac.yml").read_text())["SoftArmHRCReach-v0"]
    assert reach["gamma"] == pytest.approx(np.exp(-0.05 / 2.0))  # 2 s horizon at 20 Hz decisions
    tqc = yaml.safe_load((ROOT / "hyperparams" / "tqc.yml").read_text())["SoftArmHRCReach-v0"]
    t = load_train_config(ROOT / "configs" / "train" / "reach_tqc.yaml").tqc
    assert tqc["top_quantiles_to_drop_per_net"] == t.top_quantiles_to_drop_per_net
    assert f"n_quantiles={t.n_quantiles}" in tqc["policy_kwargs"] and f"net_arch={list(t.net_arch)}" in tqc["policy_kwargs"]
    lstm = yaml.safe_load((ROOT / "hyperparams" / "ppo_lstm.yml").read_text())["SoftArmHRCReach-v0"]  # the Zoo's name
    r = load_train_config(ROOT / "configs" / "train" / "reach_recurrent_ppo.yaml")
    assert r.algo == "recurrent_ppo" and lstm["policy"] == "MlpLstmPolicy" and lstm["n_steps"] == r.ppo.n_steps


def test_an_episode_strip_is_written_as_a_png(tmp_path):
    import imageio.v2 as imageio

    from agents.evaluation.video import STRIP_FRAMES, record

    cfg = tmp_path / "env.yaml"
    cfg.write_text("perception: {enabled: false}\nrender: {width_px: 80, height_px: 60}\n")
    record("baseline", tmp_path / "strip.png", scenario="static_hand", seed=0, every=5, env_config=str(cfg), seconds=0.3)
    assert imageio.imread(tmp_path / "strip.png").shape[:2] == (60, 80 * STRIP_FRAMES)


def test_a_run_shorter_than_eval_freq_steps_still_has_a_checked_best_model(tmp_path):
    run = tmp_path / "short"
    prepare_run_dir(run, overwrite=False, resume=False)
    train(tiny(total_timesteps=64, eval_freq_steps=10_000, checkpoint_freq_steps=10_000, normalize=False), run)
    assert (run / "best_model.zip").is_file()
    rows = (run / "eval.csv").read_text().splitlines()
    header = rows[0].split(",")
    assert header[:4] == ["timesteps", "control_steps", "success", "time_to_target_s"] and "d_success_mean" in header
    assert len(rows) == 3 and rows[2].split(",")[0] == "64" and rows[2].endswith("yes")  # the end's check


def test_model_selection_runs_the_validation_split_not_the_test_suite():
    from agents.evaluation.episodes import cases
    from agents.training.run import validation_cases

    val = set(validation_cases(load_train_config(ROOT / "configs" / "train" / "default.yaml")))
    assert len(val) == 40 + 7 and val.isdisjoint(cases("test", 500, 100))


def test_an_old_config_with_the_default_eval_seed_loads_and_another_is_refused(tmp_path):
    old = tmp_path / "train.yaml"
    old.write_text("eval_seed: 1000000\n")
    assert load_train_config(old).eval_episodes == 40
    old.write_text("eval_seed: 7\n")
    with pytest.raises(ConfigError, match="eval_seed = 7"):
        load_train_config(old)


def test_a_recipe_s_reward_is_the_one_its_zoo_command_passes():
    """The residual benchmark recipe trains on the env's default reward and its RL Zoo command adds
    only the people; the from-reward recipe prices contact at 60 per N s and its Zoo command passes that."""
    from softarm_env.config import RewardConfig

    header = (ROOT / "hyperparams" / "ppo.yml").read_text().split("\nSoftArmHRC-v0:")[0]
    residual = load_train_config(ROOT / "configs" / "train" / "residual.yaml")
    assert "reward" not in residual.env and residual.env_config_model().reward == RewardConfig()
    command = header.split("SoftArmHRC-v0 (configs/train/residual.yaml):")[1].split("#   SoftArmHRC")[0]
    assert "reward" not in command and "'scenario': 'random'" in command
    recipe = load_train_config(ROOT / "configs" / "train" / "from_reward.yaml")
    assert recipe.env_config_model().reward.impulse_weight_per_ns == 60.0
    command = header.split("SoftArmHRCGain-v0 (configs/train/from_reward.yaml):")[1].split("#   SoftArmHRC")[0]
    assert "'impulse_weight_per_ns': 60.0" in command


def test_model_selection_by_success_keeps_the_impulse_at_the_baselines():
    from agents.training.run import selection_key

    def key(success, impulse):
        s = {"success": success, "impulse_ns": impulse, "time_to_target_s": 2.0}
        return selection_key(s, 0.7, 0.05, "success", baseline_impulse_ns=0.5)

    assert key(0.9, 0.54) > key(0.8, 0.1)  # impulse within the baseline's + 0.05: success decides
    assert key(0.8, 0.1) > key(0.99, 0.6)  # more impulse than the baseline's: ranked below
    assert key(0.8, 0.1) > key(0.8, 0.3)  # equal success: lower impulse
    assert key(0.5, 0.6) > key(0.9, 0.9)  # both above the limit: the lower impulse
    with pytest.raises(ValueError, match="baseline_impulse_ns"):
        selection_key({"success": 1.0, "impulse_ns": 0.0, "time_to_target_s": 1.0}, 0.7, 0.05, "success")
    with pytest.raises(ValueError, match="'fastest'"):
        selection_key({"success": 1.0, "impulse_ns": 0.0, "time_to_target_s": 1.0}, 0.7, 0.05, "fastest")


def test_seed_curves_average_the_checks_every_run_reached(tmp_path):
    import matplotlib.image as mpimg

    from agents.training.curves import main, plot_seeds, seed_table
    from agents.training.run import EVAL_COLUMNS, PAIRED_COLUMNS

    header = ",".join(["timesteps", *EVAL_COLUMNS, *PAIRED_COLUMNS, "wall_s", "best"])
    runs = []
    for seed, checks in enumerate(([0.7, 0.8], [0.7, 0.9, 0.95])):  # the second run has one check more
        run = tmp_path / f"s{seed}"
        run.mkdir()
        zeros = ",".join(["0"] * (len(EVAL_COLUMNS) - 1 + len(PAIRED_COLUMNS)))
        lines = [header, f"0,0.6,{zeros},1,baseline"]
        lines += [f"{50_000 * (i + 1)},{s},{zeros},1," for i, s in enumerate(checks)]
        (run / "eval.csv").write_text("\n".join(lines) + "\n")
        runs.append(run)
    steps, base, table = seed_table(runs)
    assert steps == [50_000, 100_000] and base["success"] == 0.6
    np.testing.assert_allclose(table["success"], [[0.7, 0.8], [0.7, 0.9]])
    out = plot_seeds(runs, tmp_path / "curves.png")
    assert mpimg.imread(out).shape[1] > 500
    with pytest.raises(SystemExit, match="overwrite"):
        main(["curves", *map(str, runs), "--out", str(out)])
    with pytest.raises(SystemExit, match="no eval.csv"):
        main(["curves", str(tmp_path / "missing"), "--out", str(tmp_path / "other.png")])
    # a run resumed into a new folder: its phases make one curve, the later check at a step winning
    later = tmp_path / "s0_resumed"
    later.mkdir()
    zeros = ",".join(["0"] * (len(EVAL_COLUMNS) - 1 + len(PAIRED_COLUMNS)))
    later_checks = [header, f"0,0.6,{zeros},1,baseline", f"100000,0.85,{zeros},1,", f"150000,0.97,{zeros},1,"]
    (later / "eval.csv").write_text("\n".join(later_checks) + "\n")
    steps, _, table = seed_table([[runs[0], later], runs[1]])
    assert steps == [50_000, 100_000, 150_000]
    np.testing.assert_allclose(table["success"], [[0.7, 0.85, 0.97], [0.7, 0.9, 0.95]])
    assert main(["curves", f"{runs[0]}+{later}", str(runs[1]), "--out", str(tmp_path / "phases.png")]).is_file()
    # a phase resumed from an earlier checkpoint replaces the checks after it
    branch = tmp_path / "s1_branch"
    branch.mkdir()
    (branch / "eval.csv").write_text("\n".join([header, f"100000,0.5,{zeros},1,"]) + "\n")
    steps, _, table = seed_table([[runs[1], branch]])
    assert steps == [50_000, 100_000] and table["success"].tolist() == [[0.7, 0.5]]
    with pytest.raises(SystemExit):  # an empty phase is refused, not read as the current folder
        main(["curves", f"{runs[0]}+", "--out", str(tmp_path / "empty.png")])


def test_a_resume_finds_the_statistics_of_a_checkpoint_or_a_saved_model_or_refuses(tmp_path):
    from agents.training.run import resume_stats_path

    checkpoint = tmp_path / "checkpoints" / "model_50000_steps.zip"
    checkpoint.parent.mkdir()
    checkpoint.write_text("")
    (tmp_path / "checkpoints" / "model_vecnormalize_50000_steps.pkl").write_text("")
    assert resume_stats_path(checkpoint).name == "model_vecnormalize_50000_steps.pkl"
    final = tmp_path / "final_model.zip"
    final.write_text("")
    with pytest.raises(FileNotFoundError, match="final_model_vecnormalize.pkl"):
        resume_stats_path(final)  # fresh statistics would not be what the policy was trained on
    (tmp_path / "final_model_vecnormalize.pkl").write_text("")
    assert resume_stats_path(final).name == "final_model_vecnormalize.pkl"


def test_a_training_config_can_name_a_base_and_change_a_few_keys(tmp_path):
    (tmp_path / "base.yaml").write_text("seed: 3\nenv: {task: {time_limit_s: 2.0}, people: {scenario: random}}\n")
    (tmp_path / "child.yaml").write_text("base: base.yaml\nenv: {task: {time_limit_s: 4.0}}\n")
    cfg = load_train_config(tmp_path / "child.yaml")
    assert cfg.seed == 3 and cfg.env == {"task": {"time_limit_s": 4.0}, "people": {"scenario": "random"}}
    (tmp_path / "loop.yaml").write_text("base: loop.yaml\n")
    with pytest.raises(ConfigError, match="its own base"):
        load_train_config(tmp_path / "loop.yaml")
    (tmp_path / "missing.yaml").write_text("base: nowhere.yaml\n")
    with pytest.raises(ConfigError, match="nowhere.yaml"):
        load_train_config(tmp_path / "missing.yaml")
    near = load_train_config(ROOT / "configs" / "train" / "near_target_bc.yaml")
    shipped = load_train_config(ROOT / "configs" / "train" / "gain_residual_bc.yaml")
    assert near.warm_start.teacher == "escape:0.5:0:0.05:1.0" and near.ppo == shipped.ppo
    assert (
        near.env_config_model().controller.reflex_after_latch and not shipped.env_config_model().controller.reflex_after_latch
    )


def test_learner_threads_leave_the_env_workers_their_cores(monkeypatch):
    """With SubprocVecEnv workers the learner takes the cores they leave (at least 1); one
    in-process env keeps torch's choice; a configured count wins; 0 is refused by name."""
    import pydantic

    from agents.policies import cores
    from agents.training.config import TrainConfig
    from agents.training.run import learner_threads

    monkeypatch.setattr(cores, "usable_cores", lambda: 8)
    assert learner_threads(TrainConfig(n_envs=2)) == 6
    assert learner_threads(TrainConfig(n_envs=12)) == 1
    assert learner_threads(TrainConfig(n_envs=2, vec_env="dummy")) is None
    assert learner_threads(TrainConfig(n_envs=1)) is None
    assert learner_threads(TrainConfig(n_envs=2, torch_threads=3)) == 3
    with pytest.raises(pydantic.ValidationError, match="torch_threads"):
        TrainConfig(torch_threads=0)


def test_usable_cores_follow_a_schedulers_omp_num_threads(monkeypatch):
    """A trial given 1 CPU by its scheduler (OMP_NUM_THREADS=1) takes 1 learner thread, not the machine's."""
    from agents.policies.cores import threads_beside, usable_cores

    monkeypatch.setenv("OMP_NUM_THREADS", "1")
    assert usable_cores() == 1
    assert threads_beside(0) == 1
    monkeypatch.setenv("OMP_NUM_THREADS", "not a number")  # ignored
    assert usable_cores() >= 1


def test_a_run_started_from_a_model_records_it_and_keeps_it_on_resume(tmp_path):
    """train.py --init-from: the run starts from the model's networks (warm_start.json), its
    train.yaml names the model also after a resume; --init-from with --resume, or a model whose
    statistics the config would not use, is refused before any folder is made."""
    import yaml

    import train as train_script
    from agents.training.run import check_start_model

    start = tmp_path / "start"
    prepare_run_dir(start, overwrite=False, resume=False)
    train(tiny(total_timesteps=64, eval_freq_steps=10_000), start)
    model = start / "final_model.zip"
    run = tmp_path / "run"
    prepare_run_dir(run, overwrite=False, resume=False)
    train(tiny(warm_start={"model": str(model)}), run)
    assert json.loads((run / "warm_start.json").read_text())["action_entries"] == [6, 6]
    checkpoint = run / "checkpoints" / "model_64_steps.zip"
    train(tiny(total_timesteps=192), run, resume=checkpoint)
    assert yaml.safe_load((run / "train.yaml").read_text())["warm_start"]["model"] == str(model)
    with pytest.raises(SystemExit, match="give one"):
        train_script.main(["--init-from", str(model), "--resume", str(checkpoint), "--out", str(tmp_path / "x")])
    with pytest.raises(ValueError, match="normalize: false"):
        check_start_model(tiny(normalize=False, warm_start={"model": str(model)}))
    assert not (tmp_path / "x").exists()
