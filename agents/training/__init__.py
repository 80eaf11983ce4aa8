"""Training: policies trained with stable-baselines3 and sb3-contrib. Its config (config), the
run (run: vectorised envs, model selection on the validation split, atomic checkpoints,
callbacks; train.py is its command), the impulse as a
constraint (lagrangian), the warm start from a teacher (warm_start), learning curves (curves),
Ray Tune sweeps of runs (sweep) and the RL Zoo hyperparameter files (zoo). Uses
agents.policies and agents.evaluation."""
