"""A sweep on Ray Tune end to end with tiny budgets (config -> trials -> table), resumed
without redoing finished trials, and never overwriting an earlier sweep."""

import csv

import pytest
import yaml

pytest.importorskip("ray", reason="the sweep extra: pip install -e '.[sweep]' (CI installs it)")

from agents.training.sweep import SweepConfig, load_sweep_config, run_sweep  # noqa: E402

TINY_TRAIN = {
    "total_timesteps": 128,
    "n_envs": 1,
    "vec_env": "dummy",
    "eval_freq_steps": 64,
    "eval_episodes": 1,
    "eval_per_named": 0,
    "eval_episode_s": 0.3,
    "checkpoint_freq_steps": 64,
    "ppo": {"n_steps": 64, "batch_size": 64, "n_epochs": 1},
    "env": {"perception": {"enabled": False}, "task": {"time_limit_s": 0.3}},
}


@pytest.mark.slow
def test_a_two_trial_sweep_runs_writes_its_table_and_resumes(tmp_path):
    train_path = tmp_path / "train.yaml"
    train_path.write_text(yaml.safe_dump(TINY_TRAIN))
    sweep_path = tmp_path / "sweep.yaml"
    sweep_path.write_text(
        yaml.safe_dump(
            {
                "name": "tiny",
                "train_config": str(train_path),
                "grid": {"env.controller.residual_scale": [0.1, 0.3]},
                "seeds": [0],
                "suite_episodes": 2,
                "suite_per_named": 0,
            }
        )
    )
    cfg = load_sweep_config(sweep_path)
    out = tmp_path / "sweep"
    rows = run_sweep(cfg, out, num_cpus=2)
    assert sorted(r["configuration"] for r in rows) == ["residual_scale=0.1", "residual_scale=0.3"]
    trials = sorted(p.name for p in (out / "trials").iterdir())
    assert trials == ["residual_scale=0.1_seed0", "residual_scale=0.3_seed0"]
    for t in trials:
        run = out / "trials" / t
        assert (run / "best_model.zip").is_file() and (run / "train.yaml").is_file()
        assert yaml.safe_load((run / "train.yaml").read_text())["env"]["controller"]["residual_scale"] in (0.1, 0.3)
    table = list(csv.DictReader((out / "results.csv").open()))
    assert len(table) == 2 and all(0.0 <= float(r["success_mean"]) <= 1.0 for r in table)
    assert (out / "results.md").is_file() and (out / "results.png").stat().st_size > 0

    with pytest.raises(FileExistsError, match="--resume"):
        run_sweep(cfg, out, num_cpus=2)  # never overwrites an earlier sweep
    stamps = {
        t: {f: (out / "trials" / t / f).stat().st_mtime_ns for f in ("best_model.zip", "final_model.zip")} for t in trials
    }
    (out / "trials" / trials[1] / "result.json").unlink()  # as if cut off during its evaluation
    again = run_sweep(cfg, out, resume=True, num_cpus=2)
    for t in trials:  # neither trial trained again
        assert {f: (out / "trials" / t / f).stat().st_mtime_ns for f in stamps[t]} == stamps[t], t
    assert (out / "trials" / trials[1] / "result.json").is_file()
    assert sorted(r["configuration"] for r in again) == sorted(r["configuration"] for r in rows)

    broken = out / "trials" / trials[0]  # as if cut off before its first checkpoint
    for f in ["result.json", "final_model.zip", "best_model.zip", *(p.name for p in (broken / "checkpoints").glob("*"))]:
        (broken / f if not f.startswith("model_") else broken / "checkpoints" / f).unlink()
    run_sweep(cfg, out, resume=True, num_cpus=2)
    assert (broken / "result.json").is_file() and (broken / "final_model.zip").is_file()


def test_seeds_of_one_configuration_are_summarised_together_with_a_student_t_interval(tmp_path):
    import json

    import numpy as np

    from agents.evaluation.suite import METRICS
    from agents.training.sweep import summarise_sweep

    for seed, success in enumerate((0.6, 0.7, 0.8)):
        trial = tmp_path / f"default_seed{seed}"
        trial.mkdir()
        trial.joinpath("result.json").write_text(json.dumps({**{m: 1.0 for m in METRICS}, "success": success, "wall_s": 10.0}))
    (row,) = summarise_sweep(SweepConfig(name="s"), tmp_path)
    assert row["configuration"] == "default" and row["seeds"] == 3
    mean, half = row["success"]
    assert mean == pytest.approx(0.7) and half == pytest.approx(4.303 * 0.1 / np.sqrt(3))


def test_sweep_configs_are_checked_before_any_trial(tmp_path):
    from softarm_env.config import ConfigError, validate

    bad = tmp_path / "bad.yaml"
    bad.write_text(yaml.safe_dump({"name": "bad", "grid": {"ppo.n_step": [8]}}))
    with pytest.raises(ConfigError, match="n_step"):
        load_sweep_config(bad)
    with pytest.raises(ConfigError, match="name"):
        validate(SweepConfig, {"name": "a b"})


def test_the_shipped_sweep_configs_load():
    from pathlib import Path

    root = Path(__file__).resolve().parents[1]
    for name in ("residual_scale", "ppo_search"):
        load_sweep_config(root / "configs" / "sweep" / f"{name}.yaml")


@pytest.mark.parametrize(
    "space, named",
    [
        ({"ppo.learning_rate": {"loguniform": [0.0, 0.1]}}, "low > 0"),
        ({"ppo.learning_rate": {"normal": [0.0, 0.1]}}, "must be one of"),
        ({"ppo.learning_rate": {"uniform": [0.1, 0.01]}}, "low < high"),
        ({"ppo.n_step": {"choice": [8, 16]}}, "n_step"),
        ({"ppo.clip_range": {"uniform": [-1.0, 0.3]}}, "clip_range"),
    ],
)
def test_a_search_space_is_checked_before_any_trial(tmp_path, space, named):
    from softarm_env.config import ConfigError

    path = tmp_path / "search.yaml"
    path.write_text(yaml.safe_dump({"name": "s", "search": {"space": space}}))
    with pytest.raises(ConfigError, match=named):
        load_sweep_config(path)


@pytest.mark.slow
def test_the_sweep_runs_unchanged_on_a_two_node_cluster(tmp_path):
    """A simulated two-node Ray cluster (ray.cluster_utils.Cluster), one CPU per node, joined
    by --address as a real cluster would be: two one-CPU trials run, one on each node."""
    import json

    import ray
    from ray.cluster_utils import Cluster

    from agents.training.sweep import main

    train_path = tmp_path / "train.yaml"
    train_path.write_text(yaml.safe_dump(TINY_TRAIN))
    sweep_path = tmp_path / "sweep.yaml"
    sweep_path.write_text(
        yaml.safe_dump(
            {
                "name": "two_nodes",
                "train_config": str(train_path),
                "seeds": [0, 1],
                "cpus_per_trial": 1,
                "suite_episodes": 1,
                "suite_per_named": 0,
            }
        )
    )
    cluster = Cluster(initialize_head=True, head_node_args={"num_cpus": 1})
    try:
        cluster.add_node(num_cpus=1)
        cluster.wait_for_nodes()
        out = tmp_path / "sweep"
        rows = main(["--config", str(sweep_path), "--out", str(out), "--address", cluster.address])
        assert len(rows) == 1 and rows[0]["seeds"] == 2
        nodes = {json.loads(p.read_text())["ray_node_id"] for p in (out / "trials").glob("*/result.json")}
        assert len(nodes) == 2, nodes  # one trial per node
    finally:
        ray.shutdown()
        cluster.shutdown()
