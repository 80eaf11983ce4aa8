"""RL Baselines3 Zoo hyperparameters of the package's recipes, one file per algorithm
(hyperparams/<algo>.yml), made from the training configs so that the two never differ.

    python -m agents.training.zoo            # check hyperparams/ against the recipes
    python -m agents.training.zoo --write    # rewrite hyperparams/ from the recipes

Each entry is keyed by the env id the recipe trains on (its variant); what a variant's
preset does not hold (the people distribution, a reward weight) goes in `--env-kwargs`, as
each file's header says.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import yaml

from .config import TrainConfig, load_train_config

ROOT = Path(__file__).resolve().parents[2]
# (algorithm, env id) -> the training config of that benchmark row or recipe
RECIPES: dict[tuple[str, str], str] = {
    ("ppo", "SoftArmHRC-v0"): "configs/train/residual.yaml",
    ("sac", "SoftArmHRC-v0"): "configs/train/residual.yaml",
    ("tqc", "SoftArmHRC-v0"): "configs/train/residual.yaml",
    ("ppo", "SoftArmHRCGain-v0"): "configs/train/from_reward.yaml",
    ("ppo", "SoftArmHRCReach-v0"): "configs/train/reach.yaml",
    ("sac", "SoftArmHRCReach-v0"): "configs/train/reach.yaml",
    ("sac", "SoftArmHRCGain-v0"): "configs/train/from_reward_sac.yaml",
    ("tqc", "SoftArmHRCReach-v0"): "configs/train/reach.yaml",
    ("recurrent_ppo", "SoftArmHRCReach-v0"): "configs/train/reach_recurrent_ppo.yaml",
}
ZOO_NAMES = {"recurrent_ppo": "ppo_lstm"}  # the Zoo's --algo (and file) name where it is not ours


def zoo_name(algo: str) -> str:
    return ZOO_NAMES.get(algo, algo)


def zoo_entry(cfg: TrainConfig) -> dict:
    """The Zoo hyperparameters of a training config (its algorithm's section)."""
    env_cfg = cfg.env_config_model()
    p = cfg.algo_params()
    policy = "MlpLstmPolicy" if cfg.algo == "recurrent_ppo" else "MlpPolicy"
    entry: dict = {"n_envs": cfg.n_envs, "n_timesteps": float(cfg.total_timesteps), "policy": policy}
    if cfg.normalize:
        entry["normalize"] = f"dict(norm_obs=True, norm_reward=True, gamma={cfg.gamma(env_cfg)!r}, clip_obs=10.0)"
    entry["gamma"] = cfg.gamma(env_cfg)
    if cfg.algo in ("ppo", "recurrent_ppo"):
        entry |= {k: getattr(p, k) for k in ("n_steps", "batch_size", "n_epochs", "learning_rate", "gae_lambda", "clip_range")}
        entry |= {"ent_coef": p.ent_coef} | ({"target_kl": p.target_kl} if p.target_kl is not None else {})
        if p.use_sde:
            entry |= {"use_sde": True, "sde_sample_freq": p.sde_sample_freq}
    else:
        entry |= {k: getattr(p, k) for k in ("learning_rate", "buffer_size", "batch_size", "learning_starts", "ent_coef")}
        if (p.train_freq, p.gradient_steps) != (1, 1):  # SB3's and the Zoo's defaults otherwise
            entry |= {"train_freq": p.train_freq, "gradient_steps": p.gradient_steps}
    if cfg.algo in ("ppo", "recurrent_ppo"):
        policy_kwargs = f"net_arch={list(p.net_arch)}, log_std_init={p.log_std_init}"
    elif p.initial_log_std is None:
        policy_kwargs = f"net_arch={list(p.net_arch)}"
    else:  # train.py sets the actor's log-std layer after building it; the Zoo has no such setting
        raise ValueError(
            f"{cfg.algo}.initial_log_std {p.initial_log_std}: RL Zoo cannot start SAC/TQC's noise there (use None)"
        )
    if cfg.algo == "tqc":  # as train.py passes them: quantiles and critics to the policy, the drop to TQC
        entry["top_quantiles_to_drop_per_net"] = p.top_quantiles_to_drop_per_net
        policy_kwargs += f", n_quantiles={p.n_quantiles}, n_critics={p.n_critics}"
    entry["policy_kwargs"] = f"dict({policy_kwargs})"
    return entry


def header(algo: str) -> str:
    name = zoo_name(algo)
    lines = [
        f"# RL Baselines3 Zoo hyperparameters ({name}) of the package's recipes, written by",
        "# `python -m agents.training.zoo --write` from the training configs (tests check they agree):",
        '#   pip install -e ".[zoo]"',
    ]
    for (a, env_id), path in RECIPES.items():
        if a != algo:
            continue
        cfg = load_train_config(ROOT / path, {"algo": algo})
        kwargs = {k: v for k, v in cfg.env.items() if k != "observation"}
        lines.append(f"#   {env_id} ({path}):")
        lines.append(
            f"#     python -m rl_zoo3.train --algo {name} --env {env_id} --gym-packages softarm_env -conf hyperparams/{name}.yml"
        )
        if kwargs:
            lines.append(f'#         --env-kwargs "overrides:{kwargs}"')
    return "\n".join(lines) + "\n"


def expected_files() -> dict[Path, str]:
    """hyperparams/<algo>.yml -> its text."""
    out: dict[Path, str] = {}
    for algo in sorted({a for a, _ in RECIPES}):
        entries = {
            env_id: zoo_entry(load_train_config(ROOT / path, {"algo": algo}))
            for (a, env_id), path in RECIPES.items()
            if a == algo
        }
        out[ROOT / "hyperparams" / f"{zoo_name(algo)}.yml"] = header(algo) + yaml.safe_dump(entries, sort_keys=False)
    return out


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--write", action="store_true", help="rewrite hyperparams/ from the recipes")
    args = parser.parse_args(argv)
    stale = [p for p, text in expected_files().items() if not p.is_file() or p.read_text() != text]
    if args.write:
        for path, text in expected_files().items():
            path.write_text(text)
            print(f"wrote {path.relative_to(ROOT)}")
    elif stale:
        raise SystemExit(f"stale: {[str(p.relative_to(ROOT)) for p in stale]}; run python -m agents.training.zoo --write")
    else:
        print("hyperparams/ agree with the recipes")


if __name__ == "__main__":
    main()
