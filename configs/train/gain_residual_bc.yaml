# Issue 21's recipe, warm-started: the gain residual of gain_residual.yaml, but the policy
# starts as a clone of the `escape` rule (behaviour cloning of its actions into the policy's
# mean and of its returns into the value function, agents/training/warm_start.py), and PPO fine-tunes
# it with small, KL-limited steps and little exploration (gSDE, log_std_init -3: action std
# about 0.2), so the first updates refine the clone rather than undo it. The clone itself is
# checked at step 0 and is a candidate in model selection, so what PPO adds is visible.
# The teacher lets go only while no person the cameras see is within 5 cm of the arm
# (escape:0.5:0:0.05, picked on the validation split over escape and a 10 cm clearance:
# docs/training.md), so its observation has the seen-person distance slot. After the first
# fit, two DAgger rounds: the clone drives, the teacher labels its states, and the policy
# is fitted again on everything (a plain clone of this sharper rule drifted off it).
# The env hands back to the baseline once the arm has been in contact for 0.3 s without a
# break (controller.contact_latch_s, chosen on the validation split).
# The action has the contact reflex entry (controller.residual_reflex_gain 0.3, the gain
# chosen on the validation split): set to 1, the torque yields along the felt contact torque
# for 0.3 s after each contact; the teacher always sets it. The seen-person distance is
# clipped to 0.3 m: normalised over the camera range, 0 and 5 cm lay 0.04 standard deviations
# apart, and a clone escaped while touching a hand (docs/training.md, "The contact reflex").
# reflex_clone_v7 (models/candidates/, shipped in 2026-12-18) was trained with this file
# as it is; its env (models/candidates/reflex_clone_v7.yaml) adds
# controller.reflex_after_latch: true, chosen afterwards on the validation split (the latch
# acts after the policy, so the network is the same). The shipped model's recipe,
# near_target_bc.yaml, builds on this file.
algo: ppo
total_timesteps: 1000000
seed: 0
n_envs: 1
vec_env: dummy
env:
  people: {scenario: random}
  observation: {info_level: minimal, progress_memory: true, seen_person_distance: true, seen_person_distance_max_m: 0.3}
  controller: {residual_torque: cforce_gain, contact_latch_s: 0.3, residual_reflex_gain: 0.3}
eval_freq_steps: 25000
eval_episodes: 30
eval_per_named: 1
checkpoint_freq_steps: 25000
normalize: true
select_by: success
warm_start:
  teacher: escape:0.5:0:0.05
  steps: 30000
  epochs: 40
  batch_size: 256
  learning_rate: 0.001
  dagger_rounds: 2
  dagger_steps: 15000
ppo:
  n_steps: 2048
  batch_size: 256
  n_epochs: 5
  learning_rate: 0.0001
  gamma: 0.995
  gae_lambda: 0.95
  clip_range: 0.1
  target_kl: 0.01
  ent_coef: 0.0
  log_std_init: -3.0
  net_arch: [64, 64]
  use_sde: true
  sde_sample_freq: 50
