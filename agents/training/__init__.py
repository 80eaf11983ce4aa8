"""Training: a residual policy trained with stable-baselines3. Its config (config), the run
(run: vectorised envs, model selection on the validation split, callbacks; train.py is its
command), the warm start from a teacher (warm_start), learning curves (curves) and Ray Tune
sweeps of runs (sweep). Uses agents.policies and agents.evaluation."""
