"""The demonstrations as Minari datasets: written by one command, loaded back with
minari.load_dataset, each episode the rollout the suite's runner gives on its seed."""

from __future__ import annotations

import numpy as np
import pytest

pytest.importorskip("minari", reason="the datasets extra: pip install -e '.[datasets]'")

import gymnasium as gym  # noqa: E402

from agents.evaluation.datasets import Recorder, dataset_id, main  # noqa: E402
from agents.evaluation.episodes import cases, run_episode, scenario_config  # noqa: E402
from agents.policies.loading import load_policy  # noqa: E402
from softarm_env.config import load_config  # noqa: E402


def test_a_dataset_loads_back_as_the_rollout_it_recorded(tmp_path, monkeypatch):
    import minari

    monkeypatch.setenv("MINARI_DATASETS_PATH", str(tmp_path))
    env_cfg = "models/ppo_residual.yaml"
    ids = main(
        ["--policy", "baseline", "--env-config", env_cfg, "--episodes", "2", "--per-named", "0", "--root", str(tmp_path)]
    )
    assert ids == [dataset_id("baseline", "validation")] == ["softarm-hrc/baseline-validation-v0"]
    dataset = minari.load_dataset(ids[0])
    assert dataset.total_episodes == 2
    episode = next(dataset.iterate_episodes())
    case = cases("validation", 2, 0)[0]
    policy, cfg = load_policy("baseline", load_config(env_cfg))
    env = Recorder(gym.make("SoftArmHRC-v0", config=scenario_config(cfg, case.scenario)))
    row = run_episode(policy, env, case.seed)
    assert len(episode.actions) == row["decisions"] == len(env.steps["actions"])
    np.testing.assert_allclose(episode.observations, np.array(env.steps["observations"]), rtol=1e-6, atol=1e-6)
    np.testing.assert_allclose(episode.rewards, env.steps["rewards"], rtol=1e-6, atol=1e-9)
    assert bool(episode.terminations[-1]) == row["success"]
    with pytest.raises(SystemExit, match="exists"):  # never overwritten
        main(["--policy", "baseline", "--env-config", env_cfg, "--episodes", "2", "--per-named", "0", "--root", str(tmp_path)])
