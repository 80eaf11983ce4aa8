"""Checkpoints and models are written atomically; a damaged checkpoint is refused by name
before anything is written; a run killed while it saves resumes from what is left."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import pytest
import yaml

from agents.policies.loading import check_model_file, load_model

ROOT = Path(__file__).resolve().parents[1]
TINY = {
    "algo": "ppo",
    "env_id": "SoftArmHRCReach-v0",
    "total_timesteps": 1536,
    "n_envs": 1,
    "vec_env": "dummy",
    "normalize": True,
    "eval_freq_steps": 100000,
    "eval_episodes": 1,
    "eval_per_named": 0,
    "eval_episode_s": 1.0,
    "checkpoint_freq_steps": 512,
    "progress_bar": False,
    "env": {"task": {"time_limit_s": 1.0}},
    "ppo": {"n_steps": 256, "batch_size": 64, "n_epochs": 1},
}


def write_config(folder: Path) -> Path:
    path = folder / "tiny.yaml"
    path.write_text(yaml.safe_dump(TINY))
    return path


def run_train(*args: str, cwd: Path) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, str(ROOT / "train.py"), *args], cwd=cwd, capture_output=True, text=True, timeout=600
    )


def test_a_cut_checkpoint_is_refused_by_name_before_a_run_folder_is_made(tmp_path):
    whole = ROOT / "models" / "ppo_residual.zip"
    cut = tmp_path / "model_2048_steps.zip"
    cut.write_bytes(whole.read_bytes()[:20_000])
    with pytest.raises(ValueError, match="model_2048_steps.zip is damaged"):
        check_model_file(cut)
    with pytest.raises(ValueError, match="damaged"):
        load_model(cut)
    check_model_file(whole)  # a whole file passes
    out = run_train("--config", str(write_config(tmp_path)), "--resume", str(cut), "--out", str(tmp_path / "r2"), cwd=tmp_path)
    assert out.returncode != 0
    assert "model_2048_steps.zip" in out.stderr and "damaged" in out.stderr and "Traceback" not in out.stderr
    assert not (tmp_path / "r2").exists()


# the second checkpoint's model file is written half, then the process hangs until it is killed
SLOW_SAVE = textwrap.dedent(
    """
    import sys, time
    import stable_baselines3.common.base_class as base
    original, calls = base.save_to_zip_file, []

    def slow(save_path, *args, **kwargs):
        calls.append(str(save_path))
        if "checkpoints" in str(save_path) and len([c for c in calls if "checkpoints" in c]) == 2:
            with open(save_path, "wb") as fh:
                fh.write(b"PK" + b"x" * 20000)
                fh.flush()
            time.sleep(600)
        return original(save_path, *args, **kwargs)

    base.save_to_zip_file = slow
    sys.argv = ["train.py"] + sys.argv[1:]
    sys.path.insert(0, {root!r})
    import runpy
    runpy.run_path({train!r}, run_name="__main__")
    """
)


@pytest.mark.slow
def test_a_run_killed_while_it_saves_resumes_from_what_is_left(tmp_path):
    script = tmp_path / "slow_save.py"
    script.write_text(SLOW_SAVE.format(root=str(ROOT), train=str(ROOT / "train.py")))
    run = tmp_path / "run"
    proc = subprocess.Popen(
        [sys.executable, str(script), "--config", str(write_config(tmp_path)), "--out", str(run)],
        cwd=tmp_path,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
    )
    checkpoints = run / "checkpoints"
    deadline = time.time() + 300

    def cut_second() -> bool:  # the first checkpoint whole, the second's temporary file begun
        first = checkpoints / "model_512_steps.zip"
        return first.is_file() and any(p.name.startswith(".model_") for p in checkpoints.glob("*.zip"))

    while time.time() < deadline and not cut_second():
        time.sleep(0.2)
    time.sleep(0.5)
    os.kill(proc.pid, signal.SIGKILL)
    proc.wait()
    assert any(p.name.startswith(".") for p in checkpoints.glob("*.zip")), "the second checkpoint never started"
    models = sorted(checkpoints.glob("model_*_steps.zip"))
    assert [m.name for m in models] == ["model_512_steps.zip"]  # the cut one never took a checkpoint's name
    check_model_file(models[0])
    assert (checkpoints / "model_vecnormalize_512_steps.pkl").is_file()
    out = run_train("--config", str(write_config(tmp_path)), "--resume", str(models[0]), "--out", str(run), cwd=tmp_path)
    assert out.returncode == 0, out.stderr[-2000:]
    check_model_file(run / "final_model.zip")
    assert load_model(run / "final_model.zip").model.num_timesteps >= TINY["total_timesteps"]
