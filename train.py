"""Train a policy on a SoftArmHRC variant with stable-baselines3 (PPO, SAC, TQC, RecurrentPPO);
by default the from-reward recipe (configs/train/from_reward.yaml: PPO on SoftArmHRCGain-v0).

    python train.py                                    # configs/train/default.yaml -> runs/<name>
    python train.py --config configs/train/default.yaml --out runs/my_run --total-timesteps 100000
    python train.py --out runs/my_run --resume runs/my_run/checkpoints/model_100000_steps.zip
    tensorboard --logdir runs/my_run/tb

The run folder (see agents/training/run.py) gets the training and env configs first, then
TensorBoard logs, checkpoints (written atomically), validation checks (eval.csv), best_model.zip
(by the config's select_by) and final_model.zip. An existing run folder is
never overwritten unless --overwrite is given. Evaluate a model on the held-out suite with
`python -m agents.suite --policy runs/my_run/best_model.zip --env-config runs/my_run/env.yaml`.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from agents.policies.loading import check_model_file
from agents.training.config import load_train_config
from agents.training.curves import plot_run
from agents.training.run import check_start_model, prepare_run_dir, resume_stats_path, train
from softarm_env.config import ConfigError

DEFAULT_CONFIG = Path(__file__).resolve().parent / "configs" / "train" / "default.yaml"


def main(argv: list[str] | None = None) -> Path:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--config", default=str(DEFAULT_CONFIG), help="training config (YAML)")
    parser.add_argument("--out", default=None, help="run folder (default runs/<algo>_seed<seed>)")
    parser.add_argument("--total-timesteps", type=int, default=None)
    parser.add_argument("--seed", type=int, default=None)
    parser.add_argument("--n-envs", type=int, default=None)
    parser.add_argument("--resume", default=None, help="a checkpoint .zip to continue from")
    parser.add_argument("--overwrite", action="store_true", help="replace an existing run folder")
    parser.add_argument("--init-from", default=None, help="a PPO model .zip whose networks a new run starts from")
    args = parser.parse_args(argv)
    overrides = {
        k: v
        for k, v in (("total_timesteps", args.total_timesteps), ("seed", args.seed), ("n_envs", args.n_envs))
        if v is not None
    }
    if args.init_from is not None:
        if args.resume is not None:
            raise SystemExit("--init-from starts a new run from a model's networks; --resume continues a run: give one")
        try:
            check_model_file(args.init_from)
        except ValueError as exc:
            raise SystemExit(f"--init-from {args.init_from!r}: {exc}") from None
        overrides["warm_start"] = {"model": args.init_from}
    try:
        cfg = load_train_config(args.config, overrides)  # fails here, naming the key, before any work
    except ConfigError as exc:
        raise SystemExit(str(exc)) from None
    run_dir = Path(args.out or f"runs/{cfg.algo}_seed{cfg.seed}")
    if args.resume is not None:  # a cut-off checkpoint is refused by name before any folder is made
        try:
            check_model_file(args.resume)
        except ValueError as exc:
            raise SystemExit(f"--resume {args.resume!r}: {exc}") from None
    try:
        if args.resume is not None and cfg.normalize:
            resume_stats_path(args.resume)
        check_start_model(cfg)
    except (FileNotFoundError, ValueError) as exc:
        raise SystemExit(f"{'--resume' if args.resume else '--init-from'}: {exc}") from None
    try:
        prepare_run_dir(run_dir, args.overwrite, resume=args.resume is not None)
    except FileExistsError as exc:
        raise SystemExit(str(exc)) from None
    final = train(cfg, run_dir, resume=args.resume)
    curve = plot_run(run_dir)
    print(
        f"final model {final}; best model {run_dir / 'best_model.zip'}; evaluations {run_dir / 'eval.csv'}; "
        f"learning curve {curve}"
    )
    print(f"reproduce: python train.py {' '.join(sys.argv[1:])}")
    return final


if __name__ == "__main__":
    main()
