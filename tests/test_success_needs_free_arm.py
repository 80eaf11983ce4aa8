"""Success needs the arm free of contact: an episode does not end, and its impulse does not stop
being counted, while a person presses on the arm at its target."""

import numpy as np

# a held-out suite episode (random:hand_approach) in which a hand presses on the baseline's arm
# at its target with 306 N from control step 140 until the hand withdraws
PRESSED_AT_TARGET_SEED = 2_000_060


def _episode(make_env, needs_free_arm: bool) -> tuple[int, float, list[dict]]:
    task = {"time_limit_s": 8.0, "success_needs_free_arm": needs_free_arm}
    env = make_env(config={"task": task, "people": {"scenario": "random"}})
    env.reset(seed=PRESSED_AT_TARGET_SEED)
    impulse, infos = 0.0, []
    while True:
        _, _, terminated, truncated, info = env.step(np.zeros(env.action_space.shape, np.float32))
        impulse += info["impulse_ns"]
        infos.append(info)
        if terminated or truncated:
            return env.unwrapped.elapsed_steps, impulse, infos


def test_an_episode_does_not_end_in_success_while_the_arm_is_pressed(make_env):
    steps, impulse, infos = _episode(make_env, True)
    end = infos[-1]
    assert end["is_success"] and end["peak_contact_force_n"] == 0.0  # ended at the target, free
    assert not any(i["is_success"] for i in infos if i["peak_contact_force_n"] > 0.0)
    # by the state alone the episode ends at the target with the hand still pressing, and
    # the rest of the contact's impulse is never counted
    steps_old, impulse_old, infos_old = _episode(make_env, False)
    assert infos_old[-1]["is_success"] and infos_old[-1]["peak_contact_force_n"] > 100.0
    assert steps_old < steps and impulse_old < 0.8 * impulse, (steps_old, steps, impulse_old, impulse)
    # the same episode until the old end
    np.testing.assert_allclose([i["impulse_ns"] for i in infos_old], [i["impulse_ns"] for i in infos[:steps_old]])
