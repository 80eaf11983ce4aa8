"""Short versions of the paper's experiments: each claim the README's "Reproducing the paper"
section says holds."""

import numpy as np
import pytest

from agents.paper import evaluate
from agents.paper.reproduce import FIG12_CASES, hand_entering, stuck_episode, table_one


@pytest.fixture(scope="module")
def crash():
    return {m: evaluate.run("crash", "md", m)["impact"] for m in ("max", "min", "v_vst", "cf_vstb")}


@pytest.mark.slow
def test_table_one_orderings_in_the_crash(crash):
    peak = {m: r["peak_force_n"] for m, r in crash.items()}
    impulse = {m: r["impulse_after_impact_ns"] for m, r in crash.items()}
    assert peak["max"] == max(peak.values()) and impulse["max"] == max(impulse.values())
    assert peak["cf_vstb"] == min(peak.values()) and impulse["cf_vstb"] == min(impulse.values())
    assert impulse["min"] < impulse["max"]
    assert impulse["v_vst"] > 0.9 * impulse["max"]  # V-VST crashes as hard as MAX
    # the risk that does not cancel inside the C-obstacle: CF-VSTb well below MAX (README: 0.26x;
    # the paper's 0.05x is not reached)
    assert impulse["cf_vstb"] < 0.3 * impulse["max"]


@pytest.mark.slow
def test_table_one_markdown_has_ratios_to_max(crash):
    rows = [
        {"method": m, "crash_peak_n": r["peak_force_n"], "crash_impulse_3s_ns": r["impulse_after_impact_ns"]}
        for m, r in crash.items()
    ]
    rows.append({**rows[-1], "method": "cf_vsta"})
    md = table_one(rows)
    assert "| MAX | 175.7 |" in md and md.count("\n") == 6
    min_row = next(line for line in md.splitlines() if line.startswith("| MIN"))
    ratio = crash["min"]["peak_force_n"] / crash["max"]["peak_force_n"]
    assert min_row.split(" | ")[4] == f"{ratio:.2f}" and min_row.split(" | ")[3] == "0.71"  # ours, the paper's


@pytest.mark.slow
def test_v_vst_is_stiff_when_slow_and_soft_when_fast():
    step = evaluate.run("step_response", "md", "v_vst")
    fraction = step["stiffness_fraction"].min(axis=1)
    assert fraction.min() < 0.72  # at its 68 % floor while fast
    assert fraction[-1] > 0.99  # stiff again at rest
    stiff = evaluate.run("step_response", "md", "max")
    assert step["error_rad"].mean() > stiff["error_rad"].mean()  # softer tracks worse


@pytest.mark.slow
def test_fig12_a_quasi_static_hand_is_avoided_and_a_fast_one_hits(tmp_path):
    slow, fast = (hand_entering(case, tmp_path / "scene.yaml") for case in FIG12_CASES.values())
    assert slow["impact"]["peak_force_n"] == 0.0 and slow["reached_s"] is not None
    assert fast["impact"]["peak_force_n"] > 50.0 and fast["reached_s"] is not None
    assert fast["stiffness_fraction"].min() < 0.7  # CF-VST softened the arm for the hit
    assert fast["withdrawals"] >= 1 and slow["withdrawals"] == 0  # the hit hand pulled back


@pytest.mark.slow
def test_cf_vst_keeps_max_free_motion_performance():
    cf, stiff = (evaluate.run("step_response", "md", m)["error_rad"] for m in ("cf_vsta", "max"))
    np.testing.assert_array_equal(cf, stiff)  # nothing near: CF-VST is MAX


FIG11_CONFIG = {"people": {"scenario": "static_hand"}, "task": {"time_limit_s": 8.0}}
FIG11_SEEDS = tuple(range(12))


@pytest.mark.slow
def test_fig11_about_half_of_the_tasks_past_a_static_hand_end_stuck_some_in_a_local_minimum():
    """Over several seeds, not one: a single seed's end depends on the last bits of a
    chaotic trajectory (docs/numerics.md)."""
    import gymnasium as gym

    env = gym.make("SoftArmHRC-v0", config=FIG11_CONFIG, render_mode="rgb_array")
    stuck = [s for s in (stuck_episode(env, seed) for seed in FIG11_SEEDS) if s is not None]
    env.close()
    kinds = [s["kind"] for s in stuck]
    assert 0.25 * len(FIG11_SEEDS) <= len(stuck) <= 0.75 * len(FIG11_SEEDS), kinds
    minima = [s for s in stuck if s["kind"] == "local minimum"]
    assert minima, kinds  # the C-force field holds the baseline short of its target
    assert max(np.linalg.norm(s["cforce_nm"]) for s in minima) > 0.2
    assert all(s["target_clearance_m"] < 0.05 for s in stuck if s["kind"] == "target occupied")


@pytest.fixture(scope="module")
def static_hand_env():
    import gymnasium as gym

    env = gym.make("SoftArmHRC-v0", config=FIG11_CONFIG)
    yield env
    env.close()


FREE_TARGET_RAD = [1.29, 1.01, -0.05]  # 0.36 m from the hand, its cell and neighbourhood free
STUCK_AT_RAD = [-1.3, 0.49, 0.34]  # as far, its neighbourhood free


@pytest.mark.parametrize(
    "target, path, kind",
    [
        (FREE_TARGET_RAD, "still", "local minimum"),
        (FREE_TARGET_RAD, "oscillating", "limit cycle"),
        (FREE_TARGET_RAD, "approaching", "time limit"),
        ([0.07, 0.05, 0.87], "still", "target occupied"),  # the arm at the target would cut the hand
    ],
)
def test_fig11_end_classes_on_constructed_paths(static_hand_env, target, path, kind):
    from agents.evaluation.ends import PROGRESS_WINDOW_S, classify_end

    env = static_hand_env
    env.reset(seed=0, options={"start_rad": STUCK_AT_RAD, "target_rad": target})
    n = int(PROGRESS_WINDOW_S / env.unwrapped.dt) + 5
    q = np.tile(STUCK_AT_RAD, (n, 1))
    if path == "oscillating":  # 0.1 rad back and forth, no nearer on the whole
        q[:, 1] += 0.1 * np.sin(np.arange(n))
    elif path == "approaching":  # 0.2 rad nearer over the window
        q = q + np.linspace(0.0, 0.2, n)[:, None] * (np.asarray(target) - STUCK_AT_RAD) / np.linalg.norm(
            np.asarray(target) - STUCK_AT_RAD
        )
    facts = classify_end(env, q, success=False)
    assert facts["kind"].startswith(kind), facts
    assert classify_end(env, q, success=True)["kind"] == "success"
